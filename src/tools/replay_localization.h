/**
 * @file replay_localization.h
 * @brief replay_report's localizer pass: the ROS-free SemanticLocalizer over a bag's scans, odometry and place
 *        outputs, in its own translation unit (semantic_localizer.h and semantic_map.h both declare a
 *        semantic_places::PlaceObservation, so the two cannot be included in one file).
 */
#ifndef SEMANTIC_PLACES_TOOLS_REPLAY_LOCALIZATION_H
#define SEMANTIC_PLACES_TOOLS_REPLAY_LOCALIZATION_H

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "semantic_places/core/laser_scan.h"

namespace semantic_places
{
class LabelledMap;
class PlaceClassifier;

namespace tools
{
/// One scan as the localizer pass sees it.
struct ReplayScan
{
  double stamp = 0.0;                         ///< s
  const LaserScan* scan = nullptr;            ///< the scan (laser frame)
  std::optional<std::array<double, 3>> odom;  ///< odom -> base pose (m, m, rad), if any
  int label = -1;                             ///< the classifier's hard label (class index of the model), -1 none
};

/// Settings of the pass.
struct ReplayLocalizationOptions
{
  std::string mode = "semantic_laser";                ///< semantic | laser | semantic_laser | odometry
  std::size_t particles = 3000;                       ///< particles of the reset
  std::optional<std::array<double, 3>> initial_pose;  ///< map-frame start (m, m, rad); none: global localization
  double initial_std_xy = 0.3;                        ///< m, of the Gaussian start
  double initial_std_theta = 10.0 * 3.14159265358979 / 180.0;  ///< rad, of the Gaussian start
  std::array<double, 3> laser_pose{0.0, 0.0, 0.0};             ///< laser in the base frame (m, m, rad)
  std::map<std::string, std::string> class_map;                ///< map class -> model class (office=room, ...)
  unsigned long long seed = 1;
};

/// The filter after one update that ran.
struct ReplayLocalizationStep
{
  std::size_t scan_index = 0;            ///< index into the input scans
  double stamp = 0.0;                    ///< s
  double x = 0.0, y = 0.0, theta = 0.0;  ///< weighted mean pose, map frame
  double std_xy = 0.0;                   ///< m, sqrt of the larger eigenvalue of the xy covariance
  double std_theta = 0.0;                ///< rad
  bool converged = false;                ///< SemanticLocalizer::converged()
  std::size_t particles = 0;
  double seconds = 0.0;  ///< wall time of the step
};

/**
 * @brief Runs the SemanticLocalizer over the scans (odometry increments between consecutive scans that both have
 *        odometry, zero otherwise; the place observation is the classifier's hard label, the observation model the
 *        model's hmm confusion matrix or, without one, a symmetric 0.8-accurate classifier).
 * @return false with a reason in *error (bad mode, map without free space, ...).
 */
bool runReplayLocalization(const LabelledMap& map, const PlaceClassifier& classifier,
                           const std::vector<ReplayScan>& scans, const ReplayLocalizationOptions& options,
                           std::vector<ReplayLocalizationStep>* steps, std::string* error);

}  // namespace tools
}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_TOOLS_REPLAY_LOCALIZATION_H
