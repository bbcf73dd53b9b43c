// clusterPoses(): the amcl-style clusters of a weighted particle set (hand-computed weights, means, covariances).
#include <gtest/gtest.h>
#include <semantic_places/core/pose_clusters.h>

#include <cmath>
#include <limits>
#include <vector>

namespace sp = semantic_places;

namespace
{
constexpr double CELL_XY = 0.5;
constexpr double CELL_THETA = 10.0 * M_PI / 180.0;
}  // namespace

TEST(PoseClusters, HeaviestClusterFirstWithWeightedMeanAndCovariance)
{
  // A: two particles of weight 1 near the origin; B: weights 3 and 1 near (10, 0) facing +y. Total 6.
  const std::vector<sp::Pose2D> poses = {
      {0.0, 0.0, 0.0}, {0.2, 0.0, 0.0}, {10.0, 0.0, M_PI / 2}, {10.2, 0.2, M_PI / 2}};
  const std::vector<double> weights = {1.0, 1.0, 3.0, 1.0};
  const auto clusters = sp::clusterPoses(poses, weights, CELL_XY, CELL_THETA);
  ASSERT_EQ(clusters.size(), 2u);
  const sp::PoseCluster& b = clusters[0];
  EXPECT_NEAR(b.weight, 4.0 / 6.0, 1e-12);
  EXPECT_EQ(b.count, 2u);
  EXPECT_NEAR(b.mean.x, 10.05, 1e-12);  // (3 * 10 + 10.2) / 4
  EXPECT_NEAR(b.mean.y, 0.05, 1e-12);   // (3 * 0 + 0.2) / 4
  EXPECT_NEAR(b.mean.theta, M_PI / 2, 1e-12);
  // Deviations x: -0.05 (w 3/4), 0.15 (w 1/4); y the same: 3/4 0.0025 + 1/4 0.0225 = 0.0075 for xx, yy and xy.
  EXPECT_NEAR(b.covariance[0], 0.0075, 1e-12);
  EXPECT_NEAR(b.covariance[4], 0.0075, 1e-12);
  EXPECT_NEAR(b.covariance[1], 0.0075, 1e-12);
  EXPECT_NEAR(b.covariance[3], 0.0075, 1e-12);
  EXPECT_NEAR(b.covariance[8], 0.0, 1e-12);
  const sp::PoseCluster& a = clusters[1];
  EXPECT_NEAR(a.weight, 2.0 / 6.0, 1e-12);
  EXPECT_NEAR(a.mean.x, 0.1, 1e-12);
  EXPECT_NEAR(a.covariance[0], 0.01, 1e-12);  // deviations +-0.1, equal weights
}

TEST(PoseClusters, HeadingsAcrossPiFormOneClusterWithCircularMean)
{
  // pi - 0.05 and -pi + 0.05 fall in the last and the first heading bin, which are neighbours.
  const std::vector<sp::Pose2D> poses = {{1.0, 1.0, M_PI - 0.05}, {1.0, 1.0, -M_PI + 0.05}};
  const auto clusters = sp::clusterPoses(poses, {1.0, 1.0}, CELL_XY, CELL_THETA);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_NEAR(std::abs(std::remainder(clusters[0].mean.theta - M_PI, 2.0 * M_PI)), 0.0, 1e-9);  // not 0
  EXPECT_NEAR(clusters[0].covariance[8], 0.05 * 0.05, 1e-12);  // wrapped deviations +-0.05
}

TEST(PoseClusters, TouchingBinsChainIntoOneClusterAGapSplits)
{
  // Bins 0, 1, 2, 3 along x touch one another; x = 2.6 is bin 5, one empty bin away.
  const std::vector<sp::Pose2D> poses = {
      {0.1, 0.1, 0.0}, {0.6, 0.1, 0.0}, {1.1, 0.1, 0.0}, {1.6, 0.1, 0.0}, {2.6, 0.1, 0.0}};
  const auto clusters = sp::clusterPoses(poses, {1.0, 1.0, 1.0, 1.0, 2.0}, CELL_XY, CELL_THETA);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].count, 4u);  // weight 4/6 beats the single particle's 2/6
  EXPECT_NEAR(clusters[0].weight, 4.0 / 6.0, 1e-12);
  EXPECT_NEAR(clusters[1].mean.x, 2.6, 1e-12);
}

TEST(PoseClusters, BadParticlesAreLeftOutAndNothingUsableGivesNoCluster)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<sp::Pose2D> poses = {{nan, 0.0, 0.0}, {0.0, 0.0, 0.0}, {5.0, 5.0, 0.0}};
  const auto clusters = sp::clusterPoses(poses, {10.0, 1.0, 0.0}, CELL_XY, CELL_THETA);
  ASSERT_EQ(clusters.size(), 1u);  // the NaN pose and the zero weight are left out
  EXPECT_NEAR(clusters[0].weight, 1.0, 1e-12);
  EXPECT_TRUE(sp::clusterPoses({}, {}, CELL_XY, CELL_THETA).empty());
  EXPECT_TRUE(sp::clusterPoses(poses, {0.0, 0.0, 0.0}, CELL_XY, CELL_THETA).empty());
  EXPECT_TRUE(sp::clusterPoses(poses, {1.0, 1.0, 1.0}, 0.0, CELL_THETA).empty());
  EXPECT_TRUE(sp::clusterPoses(poses, {1.0, 1.0, 1.0}, CELL_XY, nan).empty());
}
