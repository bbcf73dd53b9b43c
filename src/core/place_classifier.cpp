#include "semantic_places/core/place_classifier.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace semantic_places
{
namespace
{
std::string formatDouble(double v)
{
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

bool parseDouble(const std::string& text, double* v)
{
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(text.c_str(), &end);
  return !text.empty() && errno == 0 && *end == '\0';
}
}  // namespace

std::vector<std::pair<std::string, std::string>> scannerToModel(const ScanSimulatorConfig& sensor, double robot_radius)
{
  return {
      {"fov", formatDouble(sensor.fov)},                              // rad
      {"beams", std::to_string(sensor.beams)},                        //
      {"angle_min", formatDouble(sensor.effectiveAngleMin())},        // rad
      {"max_range", formatDouble(sensor.max_range)},                  // m, also L_max of the beam rules
      {"range_noise_sigma", formatDouble(sensor.range_noise_sigma)},  // m
      {"no_return", toString(sensor.no_return)},
      {"unknown_is_occupied", sensor.unknown_is_occupied ? "true" : "false"},
      {"robot_radius", formatDouble(robot_radius)},  // m, clearance of sampled training poses
  };
}

bool scannerFromModel(const std::vector<std::pair<std::string, std::string>>& scanner, ScanSimulatorConfig* sensor,
                      double* robot_radius, std::string* error)
{
  for (const auto& kv : scanner)
  {
    double v = 0.0;
    const bool numeric = parseDouble(kv.second, &v);
    auto bad = [&]()
    {
      *error = "scanner." + kv.first + ": bad value '" + kv.second + "'";
      return false;
    };
    if (kv.first == "no_return")
    {
      if (!parseNoReturnEncoding(kv.second, &sensor->no_return))
      {
        return bad();
      }
    }
    else if (kv.first == "unknown_is_occupied")
    {
      if (kv.second != "true" && kv.second != "false")
      {
        return bad();
      }
      sensor->unknown_is_occupied = kv.second == "true";
    }
    else if (!numeric || !std::isfinite(v))
    {
      // Unknown non-numeric keys are provenance the caller added; only the keys above are interpreted.
      if (kv.first == "fov" || kv.first == "beams" || kv.first == "angle_min" || kv.first == "max_range" ||
          kv.first == "range_noise_sigma" || kv.first == "robot_radius")
      {
        return bad();
      }
    }
    else if (kv.first == "fov")
    {
      sensor->fov = v;
    }
    else if (kv.first == "beams")
    {
      sensor->beams = static_cast<int>(v);
    }
    else if (kv.first == "angle_min")
    {
      sensor->angle_min = v;
    }
    else if (kv.first == "max_range")
    {
      sensor->max_range = v;
    }
    else if (kv.first == "range_noise_sigma")
    {
      sensor->range_noise_sigma = v;
    }
    else if (kv.first == "robot_radius")
    {
      *robot_radius = v;
    }
  }
  return sensor->validate(error);
}

bool PlaceClassifier::load(const std::string& path, PlaceClassifier* out, std::string* error)
{
  PlaceModel model;
  if (!loadPlaceModel(path, &model, error))
  {
    return false;
  }
  if (!fromModel(std::move(model), out, error))
  {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

bool PlaceClassifier::fromModel(PlaceModel model, PlaceClassifier* out, std::string* error)
{
  FeatureConfig config;
  if (!FeatureConfig::fromKeyValues(model.feature_config, &config, error))
  {
    *error = "features.config: " + *error;
    return false;
  }
  auto extractor = std::make_shared<const LaserFeatureExtractor>(config);
  if (model.feature_version != LaserFeatureExtractor::VERSION)
  {
    *error = "feature version " + std::to_string(model.feature_version) + " but this build extracts version " +
             std::to_string(LaserFeatureExtractor::VERSION) + "; retrain the model";
    return false;
  }
  // A laser + vision model expects the laser features followed by the vision counts (place_model.h).
  std::vector<std::string> names = extractor->names();
  for (const std::string& t : model.vision_types)
  {
    names.push_back(visionFeatureName(t));
  }
  if (!checkFeatureCompatibility(model, extractor->featureSetId(), names, error))
  {
    return false;
  }
  ScanSimulatorConfig scanner;
  double robot_radius = 0.2;
  if (!scannerFromModel(model.scanner, &scanner, &robot_radius, error))
  {
    return false;
  }
  out->model_ = std::move(model);
  out->extractor_ = std::move(extractor);
  out->scanner_ = scanner;
  out->robot_radius_ = robot_radius;
  out->policy_ = ScanPolicy();
  out->policy_.max_range = scanner.max_range;
  return true;
}

bool PlaceClassifier::classify(const LaserScan& scan, PlaceEstimate* out, std::string* error) const
{
  if (!model_.vision_types.empty())
  {
    *error = "the model also needs " + std::to_string(model_.vision_types.size()) +
             " vision counts; use classify(scan, vision_counts, ...)";
    return false;
  }
  std::vector<float> x(extractor_->size());
  if (!extractor_->extract(scan, policy_, x.data(), error))
  {
    return false;
  }
  classifyFeatures(x.data(), out);
  return true;
}

bool PlaceClassifier::classify(const LaserScan& scan, const std::vector<float>& vision_counts, PlaceEstimate* out,
                               std::string* error) const
{
  if (vision_counts.size() != model_.vision_types.size())
  {
    *error = "the model needs " + std::to_string(model_.vision_types.size()) + " vision counts, got " +
             std::to_string(vision_counts.size());
    return false;
  }
  std::vector<float> x(extractor_->size() + vision_counts.size());
  if (!extractor_->extract(scan, policy_, x.data(), error))
  {
    return false;
  }
  std::copy(vision_counts.begin(), vision_counts.end(), x.begin() + static_cast<std::ptrdiff_t>(extractor_->size()));
  classifyFeatures(x.data(), out);
  return true;
}

void PlaceClassifier::classifyFeatures(const float* features, PlaceEstimate* out) const
{
  out->label = model_.classifier.classify(features);
  out->probabilities.resize(model_.classifier.numClasses());
  model_.classifier.probabilities(features, out->probabilities.data());
}

}  // namespace semantic_places
