/**
 * @file test_laser_scan.cpp
 * @brief cleanScan(): the beam and geometry rules of laser_scan.h, against hand-computed values.
 */
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "semantic_places/core/laser_scan.h"

namespace sp = semantic_places;

namespace
{
constexpr double PI = 3.14159265358979323846;
constexpr float INF = std::numeric_limits<float>::infinity();
constexpr float NAN_F = std::numeric_limits<float>::quiet_NaN();

sp::LaserScan makeScan(const std::vector<float>& ranges, double angle_min, double increment, double range_min = 0.1,
                       double range_max = 30.0)
{
  sp::LaserScan scan;
  scan.angle_min = angle_min;
  scan.angle_increment = increment;
  scan.range_min = range_min;
  scan.range_max = range_max;
  scan.ranges = ranges;
  return scan;
}

sp::CleanScan cleanOrFail(const sp::LaserScan& scan, const sp::ScanPolicy& policy = sp::ScanPolicy())
{
  sp::CleanScan clean;
  std::string error;
  EXPECT_TRUE(sp::cleanScan(scan, policy, &clean, &error)) << error;
  return clean;
}

bool rejects(const sp::LaserScan& scan, const sp::ScanPolicy& policy = sp::ScanPolicy())
{
  sp::CleanScan clean;
  std::string error;
  const bool ok = sp::cleanScan(scan, policy, &clean, &error);
  EXPECT_FALSE(ok) << "expected a rejection";
  EXPECT_FALSE(error.empty());
  return !ok;
}

}  // namespace

TEST(CleanScan, KeepsValidReturnsAndComputesAngles)
{
  const sp::CleanScan c = cleanOrFail(makeScan({1.0f, 2.5f, 3.0f}, -0.5, 0.25));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_DOUBLE_EQ(c.ranges[0], 1.0);
  EXPECT_DOUBLE_EQ(c.ranges[1], 2.5);
  EXPECT_DOUBLE_EQ(c.ranges[2], 3.0);
  EXPECT_DOUBLE_EQ(c.angles[0], -0.5);
  EXPECT_DOUBLE_EQ(c.angles[1], -0.25);
  EXPECT_DOUBLE_EQ(c.angles[2], 0.0);
  EXPECT_EQ(c.max_range, (std::vector<uint8_t>{0, 0, 0}));
  EXPECT_DOUBLE_EQ(c.max_range_value, 30.0);  // policy 0: the scan's range_max
  EXPECT_DOUBLE_EQ(c.angle_increment, 0.25);
  EXPECT_FALSE(c.full_circle);
  EXPECT_EQ(c.n_interpolated, 0u);
}

TEST(CleanScan, MapsNoReturnToMaxRange)
{
  // +Inf, exactly range_max (older drivers) and beyond range_max are no-return beams.
  const sp::CleanScan c = cleanOrFail(makeScan({INF, 30.0f, 45.0f, 2.0f}, 0.0, 0.1));
  EXPECT_EQ(c.max_range, (std::vector<uint8_t>{1, 1, 1, 0}));
  EXPECT_DOUBLE_EQ(c.ranges[0], 30.0);
  EXPECT_DOUBLE_EQ(c.ranges[1], 30.0);
  EXPECT_DOUBLE_EQ(c.ranges[2], 30.0);
  EXPECT_DOUBLE_EQ(c.ranges[3], 2.0);
}

TEST(CleanScan, ClipsLongReturnsToPolicyMaxRange)
{
  sp::ScanPolicy policy;
  policy.max_range = 5.0;
  const sp::CleanScan c = cleanOrFail(makeScan({7.0f, 4.5f, 5.0f, INF}, 0.0, 0.1), policy);
  EXPECT_DOUBLE_EQ(c.max_range_value, 5.0);
  EXPECT_EQ(c.max_range, (std::vector<uint8_t>{1, 0, 1, 1}));
  EXPECT_DOUBLE_EQ(c.ranges[0], 5.0);
  EXPECT_DOUBLE_EQ(c.ranges[1], 4.5);
  EXPECT_DOUBLE_EQ(c.ranges[2], 5.0);
  EXPECT_DOUBLE_EQ(c.ranges[3], 5.0);
}

TEST(CleanScan, InterpolatesInvalidBeamsLinearlyByIndex)
{
  // NaN, -Inf, negative, below range_min: all invalid, interpolated between 1 and 6 over 5 steps.
  const sp::CleanScan c = cleanOrFail(makeScan({1.0f, NAN_F, -INF, -2.0f, 0.05f, 6.0f}, 0.0, 0.1, 0.1));
  const std::vector<double> expected{1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  for (std::size_t i = 0; i < expected.size(); ++i)
  {
    EXPECT_NEAR(c.ranges[i], expected[i], 1e-12) << i;
    EXPECT_EQ(c.max_range[i], 0) << i;
  }
  EXPECT_EQ(c.n_interpolated, 4u);
}

TEST(CleanScan, TreatsZeroAsInvalidEvenWithZeroRangeMin)
{
  const sp::CleanScan c = cleanOrFail(makeScan({2.0f, 0.0f, 4.0f}, 0.0, 0.1, 0.0));
  EXPECT_DOUBLE_EQ(c.ranges[1], 3.0);
  EXPECT_EQ(c.n_interpolated, 1u);
}

TEST(CleanScan, CopiesNearestValidBeamAtEndsOfPartialScan)
{
  const sp::CleanScan c = cleanOrFail(makeScan({NAN_F, 2.0f, 3.0f, NAN_F, -INF}, 0.0, 0.1));
  const std::vector<double> expected{2.0, 2.0, 3.0, 3.0, 3.0};
  for (std::size_t i = 0; i < expected.size(); ++i)
  {
    EXPECT_DOUBLE_EQ(c.ranges[i], expected[i]) << i;
  }
  EXPECT_EQ(c.n_interpolated, 3u);
}

TEST(CleanScan, InterpolatesCyclicallyOnFullCircle)
{
  // 8 beams at 45 deg: beams 7 and 0 lie between beam 6 (4 m) and beam 1 (2 m), 3 steps apart.
  const sp::CleanScan c = cleanOrFail(makeScan({NAN_F, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 4.0f, NAN_F}, -PI, PI / 4.0));
  ASSERT_TRUE(c.full_circle);
  EXPECT_NEAR(c.ranges[7], 4.0 - 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(c.ranges[0], 4.0 - 4.0 / 3.0, 1e-12);
  EXPECT_EQ(c.n_interpolated, 2u);
}

TEST(CleanScan, InterpolatedBeamIsMaxRangeOnlyBetweenMaxRangeBeams)
{
  sp::ScanPolicy policy;
  policy.max_range = 10.0;
  const sp::CleanScan c = cleanOrFail(makeScan({INF, NAN_F, INF, NAN_F, 2.0f}, 0.0, 0.1), policy);
  EXPECT_EQ(c.max_range, (std::vector<uint8_t>{1, 1, 1, 0, 0}));
  EXPECT_DOUBLE_EQ(c.ranges[1], 10.0);
  EXPECT_DOUBLE_EQ(c.ranges[3], 6.0);  // halfway between L_max and 2 m
}

TEST(CleanScan, ReversesNegativeIncrement)
{
  // Beams recorded clockwise from +0.2 rad: reversed so that angles increase.
  const sp::CleanScan c = cleanOrFail(makeScan({1.0f, 2.0f, 3.0f}, 0.2, -0.1));
  EXPECT_NEAR(c.angles[0], 0.0, 1e-15);
  EXPECT_NEAR(c.angles[1], 0.1, 1e-15);
  EXPECT_NEAR(c.angles[2], 0.2, 1e-15);
  EXPECT_DOUBLE_EQ(c.ranges[0], 3.0);
  EXPECT_DOUBLE_EQ(c.ranges[2], 1.0);
  EXPECT_DOUBLE_EQ(c.angle_increment, 0.1);
}

TEST(CleanScan, RejectsZeroAndNonFiniteIncrement)
{
  EXPECT_TRUE(rejects(makeScan({1.0f, 2.0f}, 0.0, 0.0)));
  EXPECT_TRUE(rejects(makeScan({1.0f, 2.0f}, 0.0, std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(rejects(makeScan({1.0f, 2.0f}, 0.0, std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(rejects(makeScan({1.0f, 2.0f}, std::numeric_limits<double>::quiet_NaN(), 0.1)));
}

TEST(CleanScan, RejectsEmptyAndAllInvalidScans)
{
  EXPECT_TRUE(rejects(makeScan({}, 0.0, 0.1)));
  EXPECT_TRUE(rejects(makeScan({NAN_F, -INF, -1.0f, 0.0f, 0.01f}, 0.0, 0.1)));
}

TEST(CleanScan, KeepsScanOfOnlyNoReturnBeams)
{
  sp::ScanPolicy policy;
  policy.max_range = 8.0;
  const sp::CleanScan c = cleanOrFail(makeScan({INF, INF, 40.0f}, 0.0, 0.1), policy);
  for (std::size_t i = 0; i < 3; ++i)
  {
    EXPECT_DOUBLE_EQ(c.ranges[i], 8.0);
    EXPECT_EQ(c.max_range[i], 1);
  }
}

TEST(CleanScan, RejectsBadLimits)
{
  EXPECT_TRUE(rejects(makeScan({1.0f}, 0.0, 0.1, 2.0, 1.0)));  // range_max < range_min
  EXPECT_TRUE(rejects(makeScan({1.0f}, 0.0, 0.1, std::numeric_limits<double>::quiet_NaN(), 10.0)));
  EXPECT_TRUE(rejects(makeScan({1.0f}, 0.0, 0.1, -0.5, 10.0)));
  EXPECT_TRUE(rejects(makeScan({1.0f}, 0.0, 0.1, 0.1, std::numeric_limits<double>::infinity())));
  sp::ScanPolicy negative;
  negative.max_range = -1.0;
  EXPECT_TRUE(rejects(makeScan({1.0f}, 0.0, 0.1), negative));
  sp::ScanPolicy below_min;
  below_min.max_range = 0.05;
  EXPECT_TRUE(rejects(makeScan({1.0f}, 0.0, 0.1, 0.1, 10.0), below_min));
}

TEST(CleanScan, AcceptsInfiniteRangeMaxWithPolicyMaxRange)
{
  sp::ScanPolicy policy;
  policy.max_range = 12.0;
  const sp::CleanScan c =
      cleanOrFail(makeScan({3.0f, INF, 20.0f}, 0.0, 0.1, 0.1, std::numeric_limits<double>::infinity()), policy);
  EXPECT_EQ(c.max_range, (std::vector<uint8_t>{0, 1, 1}));
  EXPECT_DOUBLE_EQ(c.ranges[2], 12.0);
}

TEST(CleanScan, DetectsFullCircleAndPartialFieldOfView)
{
  const double deg = PI / 180.0;
  EXPECT_TRUE(cleanOrFail(makeScan(std::vector<float>(360, 2.0f), -PI, deg)).full_circle);
  EXPECT_TRUE(cleanOrFail(makeScan(std::vector<float>(361, 2.0f), -PI, deg)).full_circle);  // last beam = first
  EXPECT_FALSE(cleanOrFail(makeScan(std::vector<float>(361, 2.0f), -PI / 2, 0.5 * deg)).full_circle);  // 180 deg
  EXPECT_FALSE(cleanOrFail(makeScan(std::vector<float>(180, 2.0f), -PI / 2, deg)).full_circle);
  EXPECT_FALSE(cleanOrFail(makeScan(std::vector<float>(1081, 2.0f), -0.75 * PI, 0.25 * deg)).full_circle);  // 270
  EXPECT_TRUE(rejects(makeScan(std::vector<float>(362, 2.0f), -PI, deg)));  // more than one turn
}

TEST(CleanScan, LeavesOutputUsableForReuse)
{
  // A buffer reused for a shorter scan holds exactly the new scan.
  sp::CleanScan c;
  std::string error;
  ASSERT_TRUE(sp::cleanScan(makeScan(std::vector<float>(10, 1.0f), 0.0, 0.1), sp::ScanPolicy(), &c, &error));
  ASSERT_TRUE(sp::cleanScan(makeScan({NAN_F, 2.0f}, 0.0, 0.1), sp::ScanPolicy(), &c, &error));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.angles.size(), 2u);
  EXPECT_EQ(c.max_range.size(), 2u);
  EXPECT_DOUBLE_EQ(c.ranges[0], 2.0);
  EXPECT_EQ(c.n_interpolated, 1u);
}
