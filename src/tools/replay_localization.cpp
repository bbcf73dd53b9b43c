#include "replay_localization.h"

#include <algorithm>
#include <cmath>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/place_classifier.h"
#include "semantic_places/core/semantic_localizer.h"

namespace semantic_places
{
namespace tools
{
namespace
{
/// The pose b in the frame of pose a (CPose2D b (-) a): the odometry increment from a to b.
Pose2D relative(const std::array<double, 3>& a, const std::array<double, 3>& b)
{
  const double c = std::cos(a[2]), s = std::sin(a[2]);
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  return Pose2D{c * dx + s * dy, -s * dx + c * dy, std::remainder(b[2] - a[2], 2.0 * M_PI)};
}
}  // namespace

bool runReplayLocalization(const LabelledMap& map, const PlaceClassifier& classifier,
                           const std::vector<ReplayScan>& scans, const ReplayLocalizationOptions& options,
                           std::vector<ReplayLocalizationStep>* steps, std::string* error)
{
  SemanticLocalizerConfig config;
  if (!parseLocalizationMode(options.mode, &config.mode))
  {
    *error = "--loc-mode: expected semantic, laser, semantic_laser or odometry, got '" + options.mode + "'";
    return false;
  }
  config.particles = options.particles;
  config.seed = options.seed;
  if (!config.validate(error))
  {
    return false;
  }
  const PlaceObservationModel model = classifier.model().hmm
                                          ? PlaceObservationModel::fromHmm(*classifier.model().hmm)
                                          : PlaceObservationModel::symmetric(classifier.classes(), 0.8);
  // Map classes the model does not know count as its "room" (office, kitchen, ...) unless the class map says
  // otherwise, as localization_experiment does.
  std::map<std::string, std::string> class_map = options.class_map;
  const bool has_room = std::find(model.classes.begin(), model.classes.end(), "room") != model.classes.end();
  for (const auto& [id, name] : map.classes())
  {
    if (has_room && class_map.count(name) == 0 &&
        std::find(model.classes.begin(), model.classes.end(), name) == model.classes.end())
    {
      class_map[name] = "room";
    }
  }
  SemanticLocalizer loc;
  if (!loc.init(map, model, config, error, class_map))
  {
    return false;
  }
  if (options.initial_pose)
  {
    const auto& p = *options.initial_pose;
    const double vxy = options.initial_std_xy * options.initial_std_xy;
    const double vth = options.initial_std_theta * options.initial_std_theta;
    loc.resetGaussian(Pose2D{p[0], p[1], p[2]}, {vxy, 0, 0, 0, vxy, 0, 0, 0, vth});
  }
  else
  {
    loc.resetUniformFreeSpace();
  }
  const Pose2D laser_pose{options.laser_pose[0], options.laser_pose[1], options.laser_pose[2]};
  steps->clear();
  for (std::size_t i = 0; i < scans.size(); ++i)
  {
    Pose2D inc;
    if (i > 0 && scans[i].odom && scans[i - 1].odom)
    {
      inc = relative(*scans[i - 1].odom, *scans[i].odom);
    }
    PlaceObservation z;
    z.label = scans[i].label;
    const bool has_z = z.valid(model.classes.size());
    const LocalizerUpdate up = loc.update(inc, scans[i].scan, laser_pose, has_z ? &z : nullptr, scans[i].stamp, i == 0);
    if (!up.updated)
    {
      continue;
    }
    ReplayLocalizationStep st;
    st.scan_index = i;
    st.stamp = scans[i].stamp;
    const Pose2D m = loc.meanPose();
    st.x = m.x;
    st.y = m.y;
    st.theta = m.theta;
    const std::array<double, 9> cov = loc.covariance();
    // Larger eigenvalue of the 2 x 2 position covariance.
    const double a = cov[0], b = cov[1], d = cov[4];
    const double l1 = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
    st.std_xy = std::sqrt(std::max(0.0, l1));
    st.std_theta = std::sqrt(std::max(0.0, cov[8]));
    st.converged = loc.converged();
    st.particles = up.particles;
    st.seconds = up.seconds;
    steps->push_back(st);
  }
  return true;
}

}  // namespace tools
}  // namespace semantic_places
