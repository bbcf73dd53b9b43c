/**
 * @file dataset.h
 * @brief A labelled feature matrix: the common currency of the feature extractor, the boosting
 *        trainer, the evaluation code and the tools.
 */
#ifndef SEMANTIC_PLACES_CORE_DATASET_H
#define SEMANTIC_PLACES_CORE_DATASET_H

#include <cstddef>
#include <string>
#include <vector>

namespace semantic_places
{
/// N examples of F float features, row-major, each with a class index into class_names.
struct Dataset
{
  std::vector<std::string> feature_names;  ///< F names, in column order
  std::vector<std::string> class_names;    ///< K class names; labels index into this
  std::vector<float> values;               ///< N * F, row-major
  std::vector<int> labels;                 ///< N class indices in [0, K)

  std::size_t numFeatures() const
  {
    return feature_names.size();
  }
  std::size_t size() const
  {
    return labels.size();
  }
  const float* row(std::size_t i) const
  {
    return values.data() + i * numFeatures();
  }
  float value(std::size_t i, std::size_t f) const
  {
    return values[i * numFeatures() + f];
  }
  /// Appends one example; x must hold numFeatures() values.
  void add(const float* x, int label)
  {
    values.insert(values.end(), x, x + numFeatures());
    labels.push_back(label);
  }
};

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_DATASET_H
