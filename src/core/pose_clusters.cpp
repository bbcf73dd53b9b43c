#include "semantic_places/core/pose_clusters.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace semantic_places
{
namespace
{
/// A bin index packed into one integer: 24 bits each for x and y (offset), 16 for theta.
int64_t packBin(int64_t ix, int64_t iy, int64_t it)
{
  constexpr int64_t OFFSET = int64_t(1) << 23;
  return ((ix + OFFSET) << 40) | ((iy + OFFSET) << 16) | it;
}

double wrap(double a)
{
  return std::remainder(a, 2.0 * M_PI);
}
}  // namespace

std::vector<PoseCluster> clusterPoses(const std::vector<Pose2D>& poses, const std::vector<double>& weights,
                                      double cell_xy, double cell_theta)
{
  std::vector<PoseCluster> clusters;
  if (!(std::isfinite(cell_xy) && cell_xy > 0.0 && std::isfinite(cell_theta) && cell_theta > 0.0))
  {
    return clusters;
  }
  const std::size_t n = std::min(poses.size(), weights.size());
  // Whole bins round the circle (the last one takes the remainder), so that the first and last are neighbours.
  const int64_t n_theta = std::max<int64_t>(1, static_cast<int64_t>(std::floor(2.0 * M_PI / cell_theta + 1e-9)));
  constexpr double MAX_CELL = double(int64_t(1) << 22);  // bins beyond this (absurd poses) are left out

  // 1. Occupied bins: bin key -> bin number; particle -> bin number (-1: left out).
  std::unordered_map<int64_t, int> bin_of_key;
  std::vector<std::array<int64_t, 3>> bins;
  std::vector<int> bin_of_particle(n, -1);
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const Pose2D& p = poses[i];
    const double w = weights[i];
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta) && std::isfinite(w) && w > 0.0))
    {
      continue;
    }
    const double fx = std::floor(p.x / cell_xy);
    const double fy = std::floor(p.y / cell_xy);
    if (std::abs(fx) > MAX_CELL || std::abs(fy) > MAX_CELL)
    {
      continue;
    }
    const int64_t ix = static_cast<int64_t>(fx);
    const int64_t iy = static_cast<int64_t>(fy);
    const int64_t it =
        std::clamp<int64_t>(static_cast<int64_t>(std::floor((wrap(p.theta) + M_PI) / cell_theta)), 0, n_theta - 1);
    const auto inserted = bin_of_key.emplace(packBin(ix, iy, it), static_cast<int>(bins.size()));
    if (inserted.second)
    {
      bins.push_back({ix, iy, it});
    }
    bin_of_particle[i] = inserted.first->second;
    total += w;
  }
  if (bins.empty())
  {
    return clusters;
  }

  // 2. Connected bins (26-neighbourhood, theta cyclic): breadth-first labelling.
  std::vector<int> cluster_of_bin(bins.size(), -1);
  int n_clusters = 0;
  std::vector<int> queue;
  for (std::size_t b = 0; b < bins.size(); ++b)
  {
    if (cluster_of_bin[b] >= 0)
    {
      continue;
    }
    cluster_of_bin[b] = n_clusters;
    queue.assign(1, static_cast<int>(b));
    while (!queue.empty())
    {
      const std::array<int64_t, 3> c = bins[static_cast<std::size_t>(queue.back())];
      queue.pop_back();
      for (int64_t dx = -1; dx <= 1; ++dx)
      {
        for (int64_t dy = -1; dy <= 1; ++dy)
        {
          for (int64_t dt = -1; dt <= 1; ++dt)
          {
            const int64_t it = ((c[2] + dt) % n_theta + n_theta) % n_theta;
            const auto found = bin_of_key.find(packBin(c[0] + dx, c[1] + dy, it));
            if (found != bin_of_key.end() && cluster_of_bin[static_cast<std::size_t>(found->second)] < 0)
            {
              cluster_of_bin[static_cast<std::size_t>(found->second)] = n_clusters;
              queue.push_back(found->second);
            }
          }
        }
      }
    }
    ++n_clusters;
  }

  // 3. Weight, mean (circular for theta) and covariance per cluster.
  clusters.assign(static_cast<std::size_t>(n_clusters), PoseCluster{});
  std::vector<std::array<double, 4>> sums(static_cast<std::size_t>(n_clusters), {0.0, 0.0, 0.0, 0.0});  // x y cos sin
  for (std::size_t i = 0; i < n; ++i)
  {
    if (bin_of_particle[i] < 0)
    {
      continue;
    }
    const std::size_t k = static_cast<std::size_t>(cluster_of_bin[static_cast<std::size_t>(bin_of_particle[i])]);
    const double w = weights[i] / total;
    clusters[k].weight += w;
    ++clusters[k].count;
    sums[k][0] += w * poses[i].x;
    sums[k][1] += w * poses[i].y;
    sums[k][2] += w * std::cos(poses[i].theta);
    sums[k][3] += w * std::sin(poses[i].theta);
  }
  for (std::size_t k = 0; k < clusters.size(); ++k)
  {
    clusters[k].mean.x = sums[k][0] / clusters[k].weight;
    clusters[k].mean.y = sums[k][1] / clusters[k].weight;
    clusters[k].mean.theta = std::atan2(sums[k][3], sums[k][2]);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    if (bin_of_particle[i] < 0)
    {
      continue;
    }
    PoseCluster& c = clusters[static_cast<std::size_t>(cluster_of_bin[static_cast<std::size_t>(bin_of_particle[i])])];
    const double w = weights[i] / total / c.weight;
    const double d[3] = {poses[i].x - c.mean.x, poses[i].y - c.mean.y, wrap(poses[i].theta - c.mean.theta)};
    for (std::size_t r = 0; r < 3; ++r)
    {
      for (std::size_t col = 0; col < 3; ++col)
      {
        c.covariance[r * 3 + col] += w * d[r] * d[col];
      }
    }
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const PoseCluster& a, const PoseCluster& b)
                   { return a.weight != b.weight ? a.weight > b.weight : a.count > b.count; });
  return clusters;
}

}  // namespace semantic_places
