/**
 * @file pose_clusters.h
 * @brief Clusters of a weighted particle set, for the pose a localizer reports (amcl's pf_cluster_stats idea): the
 *        particles are binned in (x, y, theta) cells, and occupied cells that touch (26-neighbourhood, theta
 *        cyclic) form one cluster. amcl publishes the mean of the cluster of highest total weight, which stays
 *        meaningful while the particle set is multimodal (after a global localization), where the mean of all
 *        particles lies between the modes.
 *
 * Per cluster: total weight, weighted mean (circular mean of theta, atan2 of the weighted sine and cosine sums),
 * and the weighted covariance of (x, y, theta) about that mean, theta differences wrapped to (-pi, pi].
 */
#ifndef SEMANTIC_PLACES_CORE_POSE_CLUSTERS_H
#define SEMANTIC_PLACES_CORE_POSE_CLUSTERS_H

#include <array>
#include <cstddef>
#include <vector>

#include "semantic_places/core/semantic_localizer.h"

namespace semantic_places
{
/// One cluster of particles.
struct PoseCluster
{
  double weight = 0.0;                 ///< sum of the normalised weights of its particles (all clusters sum to 1)
  std::size_t count = 0;               ///< number of particles
  Pose2D mean;                         ///< weighted mean, theta in (-pi, pi]
  std::array<double, 9> covariance{};  ///< weighted 3x3 covariance over (x, y, theta), row-major
};

/**
 * Clusters poses (with weights >= 0, any scale; non-finite poses or weights are left out) in bins of
 * cell_xy x cell_xy metres x cell_theta radians (amcl: 0.5 m, 10 deg).
 * @return the clusters, heaviest first (ties: more particles first); empty when no particle has a positive weight
 *         or the cell sizes are not finite and > 0.
 */
std::vector<PoseCluster> clusterPoses(const std::vector<Pose2D>& poses, const std::vector<double>& weights,
                                      double cell_xy, double cell_theta);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_POSE_CLUSTERS_H
