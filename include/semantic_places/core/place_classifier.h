/**
 * @file place_classifier.h
 * @brief A loaded place model ready to classify scans: the model, the feature extractor it was trained with, and the
 *        scanner assumptions (L_max, field of view, beams) that turn a raw scan into its feature vector.
 *
 * This is what the evaluate tool and the classifier nodelet run. Loading checks that the model's feature set is
 * the one this build extracts (same set id and feature names), so a stale model is refused, never misread.
 */
#ifndef SEMANTIC_PLACES_CORE_PLACE_CLASSIFIER_H
#define SEMANTIC_PLACES_CORE_PLACE_CLASSIFIER_H

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "semantic_places/core/laser_features.h"
#include "semantic_places/core/laser_scan.h"
#include "semantic_places/core/place_model.h"
#include "semantic_places/core/scan_simulator.h"

namespace semantic_places
{
/// The output for one scan.
struct PlaceEstimate
{
  int label = -1;                     ///< class index of the decision list's hard label
  std::vector<double> probabilities;  ///< per class (class index order), calibrated, summing to 1
};

/// The `scanner` section of a model file: the simulated scanner the model was trained with (SI units).
std::vector<std::pair<std::string, std::string>> scannerToModel(const ScanSimulatorConfig& sensor, double robot_radius);
/// The inverse; missing keys keep the defaults of ScanSimulatorConfig. False with the bad key in *error.
bool scannerFromModel(const std::vector<std::pair<std::string, std::string>>& scanner, ScanSimulatorConfig* sensor,
                      double* robot_radius, std::string* error);

class PlaceClassifier
{
public:
  /// Loads and checks a model file (errors name the file and the problem).
  static bool load(const std::string& path, PlaceClassifier* out, std::string* error);
  /// Wraps an in-memory model after the same checks.
  static bool fromModel(PlaceModel model, PlaceClassifier* out, std::string* error);

  /// Classifies a raw scan; false (with the reason) when the scan has no valid beam or unusable geometry, or when
  /// the model also needs vision counts (usesVision()).
  bool classify(const LaserScan& scan, PlaceEstimate* out, std::string* error) const;
  /**
   * Classifies a raw scan with the panoramic vision counts of a laser + vision model (panoramic_counts.h), one per
   * model().vision_types entry, in that order; false with the reason on a bad scan or a wrong count size.
   */
  bool classify(const LaserScan& scan, const std::vector<float>& vision_counts, PlaceEstimate* out,
                std::string* error) const;
  /// True when the model has vision count features after the laser features.
  bool usesVision() const
  {
    return !model_.vision_types.empty();
  }
  /// Classifies a feature vector of extractor().size() values (plus the vision counts for a vision model).
  void classifyFeatures(const float* features, PlaceEstimate* out) const;

  const PlaceModel& model() const
  {
    return model_;
  }
  const std::vector<std::string>& classes() const
  {
    return model_.classes;
  }
  const LaserFeatureExtractor& extractor() const
  {
    return *extractor_;
  }
  /// The beam rules' L_max is the max_range the model was trained with.
  const ScanPolicy& policy() const
  {
    return policy_;
  }
  const ScanSimulatorConfig& scanner() const
  {
    return scanner_;
  }
  double robotRadius() const
  {
    return robot_radius_;
  }

private:
  PlaceModel model_;
  std::shared_ptr<const LaserFeatureExtractor> extractor_;
  ScanPolicy policy_;
  ScanSimulatorConfig scanner_;
  double robot_radius_ = 0.2;
};

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_PLACE_CLASSIFIER_H
