// libFuzzer harness: the place model loader (place_model.h) on arbitrary text, through a file as the tools and the
// nodelet read it (loadPlaceModel). Checked: no crash, hang or sanitizer report; a model that loads can be written
// again, the written text loads to the same model, and its classifier runs on a feature vector of the size it
// declares (all-zero and all-large features) without reading out of bounds.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_common.h"
#include "semantic_places/core/place_model.h"

using semantic_places::PlaceModel;
using semantic_places::fuzz::invariantFailed;
using semantic_places::fuzz::TempDir;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size)
{
  static const TempDir dir;
  const std::string path = dir.write("model.yaml", data, size);
  PlaceModel model;
  std::string error;
  if (!semantic_places::loadPlaceModel(path, &model, &error))
  {
    if (error.find(path) == std::string::npos)
    {
      invariantFailed("the error does not name the file: " + error);
    }
    return 0;
  }
  std::string yaml;
  if (!semantic_places::placeModelToYaml(model, &yaml, &error))
  {
    invariantFailed("a loaded model cannot be written: " + error);
  }
  PlaceModel again;
  if (!semantic_places::placeModelFromYaml(yaml, "rewritten", &again, &error))
  {
    invariantFailed("a rewritten model does not load: " + error);
  }
  std::string yaml_again;
  if (!semantic_places::placeModelToYaml(again, &yaml_again, &error) || yaml_again != yaml)
  {
    invariantFailed("the model does not survive a write/read round trip");
  }
  const int needed = model.classifier.requiredFeatures();
  if (needed < 0 || static_cast<std::size_t>(needed) > model.feature_names.size())
  {
    invariantFailed("the classifier uses feature " + std::to_string(needed) + " of " +
                    std::to_string(model.feature_names.size()));
  }
  for (const float value : {0.0f, 1e30f})
  {
    const std::vector<float> x(model.feature_names.size() + 1, value);
    const int c = model.classifier.classify(x.data());
    if (c < 0 || static_cast<std::size_t>(c) >= model.classifier.numClasses())
    {
      invariantFailed("classify() returned class index " + std::to_string(c));
    }
    std::vector<double> p(model.classifier.numClasses());
    model.classifier.probabilities(x.data(), p.data());
    double sum = 0.0;
    for (const double v : p)
    {
      if (!std::isfinite(v) || v < 0.0)
      {
        invariantFailed("a class probability is negative or not finite");
      }
      sum += v;
    }
    if (std::fabs(sum - 1.0) > 1e-6)
    {
      invariantFailed("the class probabilities sum to " + std::to_string(sum));
    }
  }
  return 0;
}
