// Stub of the facade (the implementation follows in the next commits).
#include "semantic_places/core/semantic_localizer.h"

#include <cmath>
#include <limits>

#include "semantic_places/core/hmm_filter.h"
#include "semantic_places/core/labelled_map.h"

namespace semantic_places
{
std::string toString(LocalizationMode mode)
{
  switch (mode)
  {
    case LocalizationMode::SEMANTIC:
      return "semantic";
    case LocalizationMode::LASER:
      return "laser";
    case LocalizationMode::SEMANTIC_LASER:
      return "semantic_laser";
    case LocalizationMode::ODOMETRY:
      return "odometry";
  }
  return "semantic_laser";
}

bool parseLocalizationMode(const std::string& name, LocalizationMode* mode)
{
  for (LocalizationMode m : {LocalizationMode::SEMANTIC, LocalizationMode::LASER, LocalizationMode::SEMANTIC_LASER,
                             LocalizationMode::ODOMETRY})
    if (toString(m) == name)
    {
      *mode = m;
      return true;
    }
  return false;
}

PlaceObservationModel PlaceObservationModel::fromHmm(const HmmModel& hmm)
{
  PlaceObservationModel m;
  m.classes = hmm.classes;
  m.confusion = hmm.observation;
  return m;
}

PlaceObservationModel PlaceObservationModel::symmetric(const std::vector<std::string>& classes, double accuracy)
{
  PlaceObservationModel m;
  m.classes = classes;
  const std::size_t k = classes.size();
  m.confusion.assign(k * k, k > 1 ? (1.0 - accuracy) / static_cast<double>(k - 1) : 1.0);
  for (std::size_t i = 0; i < k; ++i)
    m.confusion[i * k + i] = accuracy;
  return m;
}

bool PlaceObservationModel::validate(std::string* error) const
{
  (void)error;
  return false;
}

bool PlaceObservation::valid(std::size_t k) const
{
  return probabilities.empty() ? (label >= 0 && static_cast<std::size_t>(label) < k) : probabilities.size() == k;
}

bool SemanticLocalizerConfig::validate(std::string* error) const
{
  (void)error;
  return true;
}

struct SemanticLocalizer::Impl
{
  SemanticLocalizerConfig config;
  PlaceObservationModel model;
};

SemanticLocalizer::SemanticLocalizer() : impl_(new Impl)
{
}
SemanticLocalizer::~SemanticLocalizer() = default;

bool SemanticLocalizer::init(const LabelledMap&, const PlaceObservationModel&, const SemanticLocalizerConfig&,
                             std::string* error, const std::map<std::string, std::string>&)
{
  if (error)
    *error = "not implemented yet";
  return false;
}
bool SemanticLocalizer::init(const OccupancyClassGrid&, const PlaceObservationModel&, const SemanticLocalizerConfig&,
                             std::string* error, const std::map<std::string, std::string>&)
{
  if (error)
    *error = "not implemented yet";
  return false;
}
bool SemanticLocalizer::initialized() const
{
  return false;
}
void SemanticLocalizer::resetUniformFreeSpace()
{
}
void SemanticLocalizer::resetGaussian(const Pose2D&, const std::array<double, 9>&)
{
}
LocalizerUpdate SemanticLocalizer::update(const Pose2D&, const LaserScan*, const Pose2D&, const PlaceObservation*,
                                          double, bool)
{
  return {};
}
Pose2D SemanticLocalizer::meanPose() const
{
  return {};
}
std::array<double, 9> SemanticLocalizer::covariance() const
{
  return {};
}
std::vector<Pose2D> SemanticLocalizer::particlePoses() const
{
  return {};
}
std::vector<double> SemanticLocalizer::particleWeights() const
{
  return {};
}
std::size_t SemanticLocalizer::particleCount() const
{
  return 0;
}
bool SemanticLocalizer::converged() const
{
  return false;
}
double SemanticLocalizer::lastUpdateStamp() const
{
  return std::numeric_limits<double>::quiet_NaN();
}
std::size_t SemanticLocalizer::updateCount() const
{
  return 0;
}
const SemanticLocalizerConfig& SemanticLocalizer::config() const
{
  return impl_->config;
}
const PlaceObservationModel& SemanticLocalizer::observationModel() const
{
  return impl_->model;
}
}  // namespace semantic_places
