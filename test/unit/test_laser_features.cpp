/**
 * @file test_laser_features.cpp
 * @brief LaserFeatureExtractor: every feature against hand-computed values on synthetic shapes (exact analytic ray
 *        casting), OpenCV references for area, perimeter and Hu invariants, degenerate scans, threads, real scans.
 */
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "semantic_places/core/laser_features.h"
#include "semantic_places/core/laser_scan.h"

namespace sp = semantic_places;

namespace
{
constexpr double PI = 3.14159265358979323846;
constexpr double DEG = PI / 180.0;

struct Wall
{
  double ax, ay, bx, by;
};

void addBox(std::vector<Wall>* world, double x0, double y0, double x1, double y1)
{
  world->push_back({x0, y0, x1, y0});
  world->push_back({x1, y0, x1, y1});
  world->push_back({x1, y1, x0, y1});
  world->push_back({x0, y1, x0, y0});
}

/// Exact ray cast: nearest intersection of the ray from the origin at angle phi with any wall, +Inf when none.
double castRay(const std::vector<Wall>& world, double phi)
{
  const double dx = std::cos(phi);
  const double dy = std::sin(phi);
  double best = std::numeric_limits<double>::infinity();
  for (const Wall& w : world)
  {
    const double ex = w.bx - w.ax;
    const double ey = w.by - w.ay;
    const double den = dx * ey - dy * ex;
    if (std::fabs(den) < 1e-15)
    {
      continue;
    }
    const double t = (w.ax * ey - w.ay * ex) / den;
    const double u = (w.ax * dy - w.ay * dx) / den;
    if (t > 1e-12 && u >= -1e-12 && u <= 1.0 + 1e-12)
    {
      best = std::min(best, t);
    }
  }
  return best;
}

sp::CleanScan fromRanges(const std::vector<double>& ranges, double angle_min, double inc, double l_max, bool full)
{
  sp::CleanScan scan;
  scan.max_range_value = l_max;
  scan.angle_increment = inc;
  scan.full_circle = full;
  for (std::size_t i = 0; i < ranges.size(); ++i)
  {
    scan.angles.push_back(angle_min + static_cast<double>(i) * inc);
    scan.ranges.push_back(std::min(ranges[i], l_max));
    scan.max_range.push_back(ranges[i] >= l_max ? 1 : 0);
  }
  return scan;
}

sp::CleanScan castScan(const std::vector<Wall>& world, std::size_t m, double angle_min, double inc, double l_max)
{
  std::vector<double> ranges;
  for (std::size_t i = 0; i < m; ++i)
  {
    ranges.push_back(castRay(world, angle_min + static_cast<double>(i) * inc));
  }
  return fromRanges(ranges, angle_min, inc, l_max, static_cast<double>(m) * inc >= 2.0 * PI - 0.5 * inc);
}

sp::CleanScan fullScan(const std::vector<Wall>& world, double l_max = 20.0)
{
  return castScan(world, 360, -PI, DEG, l_max);
}

/// Features by name.
class Features
{
public:
  Features(const sp::LaserFeatureExtractor& fx, const sp::CleanScan& scan) : fx_(fx), values_(fx.size())
  {
    std::string error;
    ok_ = fx.extract(scan, values_.data(), &error);
    EXPECT_TRUE(ok_) << error;
  }
  double operator[](const std::string& name) const
  {
    const std::size_t i = fx_.indexOf(name);
    EXPECT_LT(i, fx_.size()) << "no feature " << name;
    return i < fx_.size() ? static_cast<double>(values_[i]) : std::numeric_limits<double>::quiet_NaN();
  }
  const std::vector<float>& values() const
  {
    return values_;
  }

private:
  const sp::LaserFeatureExtractor& fx_;
  std::vector<float> values_;
  bool ok_ = false;
};

/// Float tolerance for a value of magnitude v.
double ftol(double v, double extra = 0.0)
{
  return 2e-6 * std::max(1.0, std::fabs(v)) + extra;
}

std::vector<cv::Point2f> polygonOf(const sp::CleanScan& scan)
{
  std::vector<cv::Point2f> contour;
  for (std::size_t i = 0; i < scan.size(); ++i)
  {
    contour.emplace_back(static_cast<float>(scan.ranges[i] * std::cos(scan.angles[i])),
                         static_cast<float>(scan.ranges[i] * std::sin(scan.angles[i])));
  }
  if (!scan.full_circle)
  {
    contour.emplace_back(0.0f, 0.0f);
  }
  return contour;
}

sp::CleanScan randomScan(unsigned seed, std::size_t m, double fov, double l_max)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> base(1.0, 6.0);
  std::vector<double> ranges;
  double r = base(rng);
  for (std::size_t i = 0; i < m; ++i)
  {
    if (rng() % 17 == 0)
    {
      r = base(rng);  // a depth jump
    }
    r = std::max(0.2, r + std::normal_distribution<double>(0.0, 0.05)(rng));
    ranges.push_back(rng() % 29 == 0 ? l_max : r);
  }
  const bool full = fov >= 2.0 * PI - 1e-9;
  const double inc = full ? fov / static_cast<double>(m) : fov / static_cast<double>(m - 1);
  return fromRanges(ranges, -0.5 * fov, inc, l_max, full);
}

}  // namespace

TEST(LaserFeatures, NamesAreStableUniqueAndCountedAsDocumented)
{
  const sp::LaserFeatureExtractor fx;
  // B: 2 + 50 + 50 + 2 + 50 + 1 + 2 + 2 + 2 + 1 + 1; X1; P: 3 + 2 + 23 + 3 + 7 + 7; S: 6.
  EXPECT_EQ(fx.size(), 163u + 1u + 45u + 6u);
  EXPECT_EQ(fx.names().size(), fx.size());
  for (std::size_t i = 0; i < fx.size(); ++i)
  {
    EXPECT_EQ(fx.indexOf(fx.names()[i]), i) << "duplicate " << fx.names()[i];
  }
  EXPECT_EQ(fx.names()[0], "B1_mean_diff");
  EXPECT_EQ(fx.names()[2], "B3_mean_diff_cut_0.15");
  EXPECT_EQ(fx.names()[51], "B3_mean_diff_cut_7.5");  // integer counter: 50 cuts, the last one 7.5
  EXPECT_EQ(fx.names()[52], "B4_std_diff_cut_0.15");
  EXPECT_LT(fx.indexOf("B3_mean_diff_cut_0.45"), fx.size());
  EXPECT_LT(fx.indexOf("B7_gaps_per_beam_thr_7.5"), fx.size());
  EXPECT_EQ(fx.indexOf("B7_gaps_per_beam_thr_7.65"), fx.size());
  EXPECT_LT(fx.indexOf("B15_rel_gaps_per_beam_thr_0.5"), fx.size());
  EXPECT_LT(fx.indexOf("P5_fourier_n-1"), fx.size());
  EXPECT_LT(fx.indexOf("P5_fourier_n+12"), fx.size());
  EXPECT_LT(fx.indexOf("P5_fourier_n-12"), fx.size());
  EXPECT_EQ(fx.indexOf("P5_fourier_n+13"), fx.size());
  EXPECT_EQ(fx.names().back(), "S_span_ratio");
}

TEST(LaserFeatures, FeatureSetIdNamesVersionAndHashesConfig)
{
  const sp::LaserFeatureExtractor a;
  const sp::LaserFeatureExtractor b;
  const std::string id = a.featureSetId();
  const std::string prefix = "mozos_bp+siemiatkowska/v1/";
  ASSERT_EQ(id.size(), prefix.size() + 8) << id;
  EXPECT_EQ(id.substr(0, prefix.size()), prefix);
  EXPECT_EQ(id.find_first_not_of("0123456789abcdef", prefix.size()), std::string::npos) << id;
  EXPECT_EQ(a.featureSetId(), b.featureSetId());
  sp::FeatureConfig config;
  config.hough.inlier_distance = 0.04;  // same names, other values
  EXPECT_NE(sp::LaserFeatureExtractor(config).featureSetId(), a.featureSetId());
}

TEST(LaserFeatures, KeyValuesRoundTripAndRejectBadInput)
{
  sp::FeatureConfig config;
  config.cut_count = 7;
  config.normalise_counts = false;
  config.hough.max_lines = 12;
  config.minima_smoothing = 0.1;
  sp::FeatureConfig back;
  std::string error;
  ASSERT_TRUE(sp::FeatureConfig::fromKeyValues(config.toKeyValues(), &back, &error)) << error;
  EXPECT_EQ(back.toKeyValues(), config.toKeyValues());
  EXPECT_EQ(sp::LaserFeatureExtractor(back).featureSetId(), sp::LaserFeatureExtractor(config).featureSetId());

  ASSERT_TRUE(sp::FeatureConfig::fromKeyValues({{"gap_count", 3}}, &back, &error));  // missing keys: defaults
  EXPECT_EQ(back.gap_count, 3);
  EXPECT_EQ(back.cut_count, 50);
  EXPECT_FALSE(sp::FeatureConfig::fromKeyValues({{"no_such_key", 1}}, &back, &error));
  EXPECT_FALSE(sp::FeatureConfig::fromKeyValues({{"cut_count", 3}, {"cut_count", 4}}, &back, &error));
  EXPECT_FALSE(sp::FeatureConfig::fromKeyValues({{"cut_count", 2.5}}, &back, &error));
  EXPECT_FALSE(sp::FeatureConfig::fromKeyValues({{"normalise_counts", 2}}, &back, &error));
  EXPECT_FALSE(sp::FeatureConfig::fromKeyValues({{"cut_step", -0.1}}, &back, &error));
  EXPECT_FALSE(sp::FeatureConfig::fromKeyValues({{"fourier_samples", 16}, {"fourier_count", 23}}, &back, &error));
  EXPECT_FALSE(error.empty());
}

TEST(LaserFeatures, ConstructorRejectsInvalidConfig)
{
  sp::FeatureConfig config;
  config.fourier_samples = 4;
  EXPECT_THROW(sp::LaserFeatureExtractor{config}, std::invalid_argument);
}

TEST(LaserFeatures, CircularRoomCentre)
{
  // Robot at the centre of a circular room of radius 3 m: every beam is 3 m (laser_features.md: B1 = B6 = 0).
  const sp::LaserFeatureExtractor fx;
  const Features f(fx, fromRanges(std::vector<double>(360, 3.0), -PI, DEG, 10.0, true));
  EXPECT_EQ(f["B1_mean_diff"], 0.0);
  EXPECT_EQ(f["B2_std_diff"], 0.0);
  EXPECT_EQ(f["B3_mean_diff_cut_1.5"], 0.0);
  EXPECT_NEAR(f["B5_mean_length"], 3.0, ftol(3.0));
  EXPECT_EQ(f["B6_std_length"], 0.0);
  EXPECT_EQ(f["B7_gaps_per_beam_thr_0.15"], 0.0);
  EXPECT_EQ(f["B9_minima_distance"], 0.0);  // no minimum at all
  EXPECT_EQ(f["B10_minima_angle"], 0.0);
  EXPECT_EQ(f["B11_mean_ratio"], 1.0);
  EXPECT_EQ(f["B12_std_ratio"], 0.0);
  EXPECT_EQ(f["B13_mean_norm_length"], 1.0);
  EXPECT_EQ(f["B14_std_norm_length"], 0.0);
  EXPECT_EQ(f["B15_rel_gaps_per_beam_thr_0.5"], 0.0);
  EXPECT_EQ(f["B16_kurtosis"], 0.0);  // sigma = 0 guard
  EXPECT_EQ(f["X1_max_range_fraction"], 0.0);
  // The beam polygon is a regular 360-gon: nearly a disk.
  const double n = 360.0;
  EXPECT_NEAR(f["P1_area"], 0.5 * n * 9.0 * std::sin(2.0 * PI / n), ftol(28.0));
  EXPECT_NEAR(f["P2_perimeter"], 2.0 * n * 3.0 * std::sin(PI / n), ftol(19.0));
  EXPECT_NEAR(f["P3_mean_centroid_dist"], 3.0, 1e-5);
  EXPECT_NEAR(f["P4_std_centroid_dist"], 0.0, 1e-5);
  EXPECT_NEAR(f["P5_fourier_n-1"], 0.0, 1e-5);
  EXPECT_NEAR(f["P5_fourier_n+2"], 0.0, 1e-5);
  EXPECT_NEAR(f["P6_ellipse_major_semi_axis"], 3.0, 1e-3);
  EXPECT_NEAR(f["P7_ellipse_minor_semi_axis"], 3.0, 1e-3);
  EXPECT_NEAR(f["P6b_ellipse_axis_ratio"], 1.0, 1e-5);
  EXPECT_NEAR(f["P8_hu1"], 1.0 / (2.0 * PI), 1e-5);  // disk: (mu20 + mu02) / mu00^2 = 1 / (2 pi)
  EXPECT_NEAR(f["P8_hu2"], 0.0, 1e-9);
  EXPECT_NEAR(f["P9_norm_compactness"], 1.0, 1e-4);
  EXPECT_NEAR(f["P10_norm_eccentricity"], 0.0, 1e-6);
  EXPECT_NEAR(f["P11_form_factor_area_over_circumcircle"], 1.0, 1e-4);
  EXPECT_NEAR(f["P12_circularity"], 4.0 * PI, 1e-3);
  EXPECT_NEAR(f["P13_norm_circularity"], 1.0, 1e-4);
  EXPECT_NEAR(f["P14_mean_norm_centroid_dist"], 1.0, 1e-6);
  EXPECT_NEAR(f["P15_std_norm_centroid_dist"], 0.0, 1e-5);
}

TEST(LaserFeatures, SquareRoomCentre)
{
  std::vector<Wall> world;
  addBox(&world, -2, -2, 2, 2);
  const sp::CleanScan scan = fullScan(world);
  const sp::LaserFeatureExtractor fx;
  const Features f(fx, scan);
  // Each of the 8 half walls takes l from 2 to 2 sqrt 2 monotonically (corners hit by the 45-deg beams).
  const double variation = 8.0 * (2.0 * std::sqrt(2.0) - 2.0);
  EXPECT_NEAR(f["B1_mean_diff"], variation / 360.0, ftol(0.0));
  EXPECT_NEAR(f["B3_mean_diff_cut_3"], variation / 360.0, ftol(0.0));  // cut above every beam
  EXPECT_NEAR(f["B3_mean_diff_cut_2.4"], 8.0 * 0.4 / 360.0, ftol(0.0));
  EXPECT_EQ(f["B3_mean_diff_cut_1.95"], 0.0);  // every beam cut to 1.95
  EXPECT_EQ(f["B4_std_diff_cut_1.95"], 0.0);
  EXPECT_EQ(f["B7_gaps_per_beam_thr_0.15"], 0.0);  // largest step 2 sin/cos^2 * 1 deg = 0.049 m
  EXPECT_NEAR(f["B8_fraction_beams_on_lines"], 1.0, ftol(1.0));
  EXPECT_NEAR(f["B13_mean_norm_length"], f["B5_mean_length"] / (2.0 * std::sqrt(2.0)), ftol(1.0));
  // Polygon set (laser_features.md "Analytic test values"): square of side 4.
  EXPECT_NEAR(f["P1_area"], 16.0, ftol(16.0));
  EXPECT_NEAR(f["P2_perimeter"], 16.0, ftol(16.0));
  EXPECT_NEAR(f["P2b_area_over_perimeter"], 1.0, ftol(1.0));
  EXPECT_NEAR(f["P3_mean_centroid_dist"], f["B5_mean_length"], ftol(2.0));  // area centroid = robot
  EXPECT_NEAR(f["P9_norm_compactness"], 3.0 / PI, ftol(1.0));
  EXPECT_NEAR(f["P10_norm_eccentricity"], 0.0, 1e-6);
  EXPECT_NEAR(f["P11_form_factor_area_over_circumcircle"], 2.0 / PI, ftol(1.0));  // 16 / (pi 8)
  EXPECT_NEAR(f["P12_circularity"], 16.0, ftol(16.0));
  EXPECT_NEAR(f["P13_norm_circularity"], PI / 4.0, ftol(1.0));
  EXPECT_NEAR(f["P14_mean_norm_centroid_dist"], f["P3_mean_centroid_dist"] / (2.0 * std::sqrt(2.0)), ftol(1.0));
  // Fourier descriptors of a square: only n = 1 (mod 4), |a_n| / |a_1| = 1 / n^2.
  EXPECT_NEAR(f["P5_fourier_n-3"], 1.0 / 9.0, 1e-3);
  EXPECT_NEAR(f["P5_fourier_n+5"], 1.0 / 25.0, 1e-3);
  EXPECT_NEAR(f["P5_fourier_n-7"], 1.0 / 49.0, 1e-3);
  EXPECT_NEAR(f["P5_fourier_n-1"], 0.0, 1e-5);
  EXPECT_NEAR(f["P5_fourier_n+2"], 0.0, 1e-5);
  EXPECT_NEAR(f["P5_fourier_n+3"], 0.0, 1e-5);
  EXPECT_NEAR(f["P6b_ellipse_axis_ratio"], 1.0, 1e-5);
  // Siemiatkowska on the Hough polygon.
  EXPECT_EQ(f["S_hough_ok"], 1.0);
  EXPECT_NEAR(f["S_compactness"], 16.0, ftol(16.0));
  EXPECT_NEAR(f["S_eccentricity"], 0.0, 1e-6);
  EXPECT_NEAR(f["S_max_side_length"], 4.0, ftol(4.0));
  EXPECT_NEAR(f["S_span_ratio"], std::sqrt(2.0), ftol(1.0));
}

TEST(LaserFeatures, RectangleAndCorridorMatchTheReferenceTable)
{
  const sp::LaserFeatureExtractor fx;
  std::vector<Wall> rect;
  addBox(&rect, -2, -0.5, 2, 0.5);
  const Features r(fx, fullScan(rect));
  // Beam polygon: the 4 corners (14.04 deg) fall between beams, so P10 is only close to 15/17 = 0.882.
  EXPECT_NEAR(r["P10_norm_eccentricity"], 15.0 / 17.0, 5e-3);
  EXPECT_NEAR(r["S_eccentricity"], 15.0 / 17.0, ftol(1.0));  // the Hough polygon has the exact corners
  EXPECT_NEAR(r["S_eccentricity_conic"], std::sqrt(1.0 - 1.0 / 16.0), ftol(1.0));
  EXPECT_NEAR(r["S_compactness"], 25.0, ftol(25.0));
  EXPECT_NEAR(r["S_max_side_length"], 4.0, ftol(4.0));
  EXPECT_NEAR(r["S_span_ratio"], std::sqrt(17.0), ftol(4.0));
  EXPECT_GT(r["P6b_ellipse_axis_ratio"], 1.5);  // elongated
  std::vector<Wall> corridor;
  addBox(&corridor, -5, -1, 5, 1);
  const Features c(fx, fullScan(corridor));
  EXPECT_NEAR(c["S_compactness"], 28.8, ftol(28.8));
  EXPECT_NEAR(c["S_eccentricity"], 96.0 / 104.0, ftol(1.0));
  EXPECT_NEAR(c["S_max_side_length"], 10.0, ftol(10.0));
}

TEST(LaserFeatures, DoorwayMinimaAreTheTwoJambs)
{
  // Robot in a 0.9 m door of a 0.2 m thick wall between two 6 x 4 rooms: the jamb faces at 0 and 180 deg are the two
  // nearest walls (0.45 m). B9 = their distance on the 5-beam smoothed scan, B10 = pi.
  std::vector<Wall> world;
  addBox(&world, -3, -4, 3, 4);
  addBox(&world, -3, -0.1, -0.45, 0.1);
  addBox(&world, 0.45, -0.1, 3, 0.1);
  const sp::LaserFeatureExtractor fx;
  const Features f(fx, fullScan(world));
  double smoothed = 0.0;
  for (int k = -2; k <= 2; ++k)
  {
    smoothed += 0.45 / std::cos(k * DEG) / 5.0;
  }
  EXPECT_NEAR(f["B9_minima_distance"], 2.0 * smoothed, ftol(1.0));
  EXPECT_NEAR(f["B10_minima_angle"], PI, ftol(PI));
}

TEST(LaserFeatures, HandComputedBeamStatistics)
{
  // Partial scan l = (1, 1, 1, 5): pairs Delta = (0, 0, 4), r = (1, 1, 0.2); no wrap across the blind sector.
  const sp::LaserFeatureExtractor fx;
  const Features f(fx, fromRanges({1, 1, 1, 5}, 0.0, 0.1, 10.0, false));
  EXPECT_NEAR(f["B1_mean_diff"], 4.0 / 3.0, ftol(1.0));
  EXPECT_NEAR(f["B2_std_diff"], std::sqrt(32.0 / 9.0), ftol(1.0));
  EXPECT_NEAR(f["B3_mean_diff_cut_3"], 2.0 / 3.0, ftol(1.0));  // (1, 1, 1, 3)
  EXPECT_NEAR(f["B4_std_diff_cut_3"], std::sqrt(8.0 / 9.0), ftol(1.0));
  EXPECT_NEAR(f["B3_mean_diff_cut_1.05"], 0.05 / 3.0, ftol(0.0));
  EXPECT_EQ(f["B3_mean_diff_cut_0.9"], 0.0);
  EXPECT_NEAR(f["B5_mean_length"], 2.0, ftol(2.0));
  EXPECT_NEAR(f["B6_std_length"], std::sqrt(3.0), ftol(2.0));
  EXPECT_NEAR(f["B7_gaps_per_beam_thr_0.15"], 1.0 / 3.0, ftol(1.0));
  EXPECT_NEAR(f["B7_gaps_per_beam_thr_3.9"], 1.0 / 3.0, ftol(1.0));
  EXPECT_EQ(f["B7_gaps_per_beam_thr_4.05"], 0.0);
  EXPECT_NEAR(f["B11_mean_ratio"], 2.2 / 3.0, ftol(1.0));
  const double r_mean = 2.2 / 3.0;
  EXPECT_NEAR(f["B12_std_ratio"],
              std::sqrt((2.0 * (1.0 - r_mean) * (1.0 - r_mean) + (0.2 - r_mean) * (0.2 - r_mean)) / 3.0), ftol(1.0));
  EXPECT_NEAR(f["B13_mean_norm_length"], 0.4, ftol(1.0));
  EXPECT_NEAR(f["B14_std_norm_length"], std::sqrt(3.0) / 5.0, ftol(1.0));
  EXPECT_NEAR(f["B15_rel_gaps_per_beam_thr_0.5"], 1.0 / 3.0, ftol(1.0));
  EXPECT_NEAR(f["B16_kurtosis"], 21.0 / 9.0 - 3.0, ftol(1.0));  // m4 = 21, sigma^4 = 9

  // The same lengths on a closed 360-degree scan (4 beams at 90 deg) add the wrap pair 5 -> 1.
  const Features g(fx, fromRanges({1, 1, 1, 5}, -PI, 0.5 * PI, 10.0, true));
  EXPECT_NEAR(g["B1_mean_diff"], 2.0, ftol(2.0));
  EXPECT_NEAR(g["B7_gaps_per_beam_thr_0.15"], 0.5, ftol(1.0));
  EXPECT_NEAR(g["B15_rel_gaps_per_beam_thr_0.5"], 0.5, ftol(1.0));
}

TEST(LaserFeatures, ThresholdsAreStrict)
{
  const sp::LaserFeatureExtractor fx;
  // Delta = 0.9 exactly (1.8 - 0.9): a gap for theta_g = 0.75, not for theta_g = 0.9.
  const Features f(fx, fromRanges({1.8, 0.9}, 0.0, 0.1, 10.0, false));
  EXPECT_EQ(f["B7_gaps_per_beam_thr_0.75"], 1.0);
  EXPECT_EQ(f["B7_gaps_per_beam_thr_0.9"], 0.0);
  // r = 0.5 exactly is not a relative gap (r < 0.5).
  EXPECT_EQ(f["B15_rel_gaps_per_beam_thr_0.5"], 0.0);
  const Features g(fx, fromRanges({1.8, 0.89}, 0.0, 0.1, 10.0, false));
  EXPECT_EQ(g["B15_rel_gaps_per_beam_thr_0.5"], 1.0);
}

TEST(LaserFeatures, RawCountsWhenNormalisationIsOff)
{
  sp::FeatureConfig config;
  config.normalise_counts = false;
  const sp::LaserFeatureExtractor fx(config);
  EXPECT_EQ(fx.indexOf("B7_gaps_per_beam_thr_0.15"), fx.size());
  const Features f(fx, fromRanges({1, 1, 1, 5}, 0.0, 0.1, 10.0, false));
  EXPECT_EQ(f["B7_gap_count_thr_0.15"], 1.0);
  EXPECT_EQ(f["B15_rel_gap_count_thr_0.5"], 1.0);
  std::vector<Wall> world;
  addBox(&world, -2, -2, 2, 2);
  const Features g(fx, fullScan(world));
  EXPECT_EQ(g["B8_count_beams_on_lines"], 360.0);
}

TEST(LaserFeatures, CountsDoNotScaleWithBeamCount)
{
  // The same square room with 360 and with 720 beams: B8 is a fraction, B7 a per-pair rate.
  std::vector<Wall> world;
  addBox(&world, -2, -2, 2, 2);
  const sp::LaserFeatureExtractor fx;
  const Features a(fx, castScan(world, 360, -PI, DEG, 20.0));
  const Features b(fx, castScan(world, 720, -PI, 0.5 * DEG, 20.0));
  EXPECT_NEAR(a["B8_fraction_beams_on_lines"], b["B8_fraction_beams_on_lines"], 1e-6);
  EXPECT_NEAR(a["P1_area"], b["P1_area"], 1e-4);
  EXPECT_NEAR(a["S_compactness"], b["S_compactness"], 1e-4);
}

TEST(LaserFeatures, MaxRangeFraction)
{
  // Walls y = +-1 beyond L_max = 8 m along the axis: |sin phi| < 1/8 for k = -7..7 deg around 0 and 180 deg.
  std::vector<Wall> world;
  world.push_back({-30, -1, 30, -1});
  world.push_back({-30, 1, 30, 1});
  const sp::LaserFeatureExtractor fx;
  const Features f(fx, fullScan(world, 8.0));
  EXPECT_NEAR(f["X1_max_range_fraction"], 30.0 / 360.0, ftol(1.0));
  EXPECT_NEAR(f["B13_mean_norm_length"], f["B5_mean_length"] / 8.0, ftol(1.0));
  sp::FeatureConfig config;
  config.include_max_range_fraction = false;
  EXPECT_EQ(sp::LaserFeatureExtractor(config).size(), fx.size() - 1);
}

TEST(LaserFeatures, PartialFieldOfViewClosesThroughOriginWithoutWrap)
{
  // 180-degree scan (181 beams) in the 4 x 4 square room: half the room, closed at the robot.
  std::vector<Wall> world;
  addBox(&world, -2, -2, 2, 2);
  const sp::LaserFeatureExtractor fx;
  const Features half(fx, castScan(world, 181, -PI / 2, DEG, 20.0));
  const Features whole(fx, fullScan(world));
  const double variation = 4.0 * (2.0 * std::sqrt(2.0) - 2.0);
  EXPECT_NEAR(half["B1_mean_diff"], variation / 180.0, ftol(0.0));  // 180 pairs, not 181
  EXPECT_NEAR(half["P1_area"], 8.0, ftol(8.0));
  EXPECT_NEAR(half["P2_perimeter"], 12.0, ftol(12.0));  // 2 + 4 + 2 + two 2 m sides through the origin
  EXPECT_NEAR(half["P13_norm_circularity"], 4.0 * PI * 8.0 / 144.0, ftol(1.0));
  EXPECT_NEAR(half["S_compactness"], 18.0, ftol(18.0));
  EXPECT_NEAR(half["S_max_side_length"], 4.0, ftol(4.0));
  EXPECT_EQ(half["S_hough_ok"], 1.0);
  EXPECT_NEAR(whole["P1_area"], 16.0, ftol(16.0));
  // A 270-degree 1081-beam Hokuyo scan of the same room gives the same names and finite values.
  const Features hokuyo(fx, castScan(world, 1081, -0.75 * PI, 0.25 * DEG, 30.0));
  EXPECT_NEAR(hokuyo["P1_area"], 16.0 - 4.0, ftol(16.0));  // the quarter behind, minus the origin triangle
  EXPECT_NEAR(hokuyo["S_compactness"], std::pow(12.0 + 2.0 * 2.0 * std::sqrt(2.0), 2.0) / 12.0, 1e-4);
}

TEST(LaserFeatures, AgreesWithOpenCvOnRandomScans)
{
  const sp::LaserFeatureExtractor fx;
  const std::vector<std::pair<std::size_t, double>> setups{{360, 2.0 * PI}, {181, PI}, {541, 1.5 * PI}};
  unsigned seed = 21;
  for (const auto& setup : setups)
  {
    const sp::CleanScan scan = randomScan(seed++, setup.first, setup.second, 8.0);
    const Features f(fx, scan);
    const std::vector<cv::Point2f> contour = polygonOf(scan);
    const double area = cv::contourArea(contour);
    EXPECT_NEAR(f["P1_area"], area, 1e-5 * area);
    EXPECT_NEAR(f["P2_perimeter"], cv::arcLength(contour, true), 1e-5 * cv::arcLength(contour, true));
    const cv::Moments m = cv::moments(contour);
    double hu[7];
    cv::HuMoments(m, hu);
    for (int k = 0; k < 7; ++k)
    {
      EXPECT_NEAR(f["P8_hu" + std::to_string(k + 1)], hu[k], 1e-4 * std::fabs(hu[k]) + 1e-12) << k;
    }
    EXPECT_NEAR(f["P10_norm_eccentricity"],
                std::sqrt((m.mu20 - m.mu02) * (m.mu20 - m.mu02) + 4 * m.mu11 * m.mu11) / (m.mu20 + m.mu02), 1e-5);
    EXPECT_NEAR(f["P9_norm_compactness"], m.m00 * m.m00 / (2 * PI * (m.mu20 + m.mu02)), 1e-5);
    // P3 about the area centroid of cv::moments, over the beam endpoints only.
    const double cx = m.m10 / m.m00;
    const double cy = m.m01 / m.m00;
    double sum = 0.0;
    for (std::size_t i = 0; i < scan.size(); ++i)
    {
      sum += std::hypot(contour[i].x - cx, contour[i].y - cy);
    }
    EXPECT_NEAR(f["P3_mean_centroid_dist"], sum / static_cast<double>(scan.size()), 1e-4);
  }
}

TEST(LaserFeatures, CutGridMatchesDirectComputation)
{
  // The O(M + K) difference-array evaluation of B3/B4 against one pass per cut, on full and partial scans.
  const sp::LaserFeatureExtractor fx;
  for (int full = 0; full < 2; ++full)
  {
    const sp::CleanScan scan = randomScan(5 + full, 300, full ? 2 * PI : 1.2 * PI, 8.0);
    const Features f(fx, scan);
    const std::size_t m = scan.size();
    const std::size_t nd = full ? m : m - 1;
    for (int k = 0; k < 50; ++k)
    {
      const double t = 0.15 + k * 0.15;
      std::vector<double> d;
      for (std::size_t i = 0; i < nd; ++i)
      {
        d.push_back(std::fabs(std::min(scan.ranges[i], t) - std::min(scan.ranges[(i + 1) % m], t)));
      }
      double mean = 0.0;
      for (double v : d)
      {
        mean += v / static_cast<double>(nd);
      }
      double var = 0.0;
      for (double v : d)
      {
        var += (v - mean) * (v - mean) / static_cast<double>(nd);
      }
      const sp::LaserFeatureExtractor& e = fx;
      EXPECT_NEAR(f[e.names()[2 + k]], mean, 1e-6) << t;
      EXPECT_NEAR(f[e.names()[52 + k]], std::sqrt(var), 1e-6) << t;
    }
  }
}

TEST(LaserFeatures, AllValuesFiniteOnDegenerateScans)
{
  const sp::LaserFeatureExtractor fx;
  std::vector<sp::CleanScan> scans;
  scans.push_back(fromRanges({2.0}, 0.0, 0.1, 10.0, false));                          // one beam
  scans.push_back(fromRanges({2.0}, 0.0, 2 * PI, 10.0, true));                        // one beam, "full circle"
  scans.push_back(fromRanges({2.0, 2.0}, 0.0, 0.1, 10.0, false));                     // two beams
  scans.push_back(fromRanges({1.0, 2.0, 3.0}, -PI, 2 * PI / 3, 10.0, true));          // triangle
  scans.push_back(fromRanges(std::vector<double>(360, 10.0), -PI, DEG, 10.0, true));  // all max range
  scans.push_back(fromRanges(std::vector<double>(181, 10.0), -PI / 2, DEG, 10.0, false));
  std::vector<double> spikes;
  for (int i = 0; i < 360; ++i)
  {
    spikes.push_back(i % 2 == 0 ? 0.01 : 10.0);
  }
  scans.push_back(fromRanges(spikes, -PI, DEG, 10.0, true));
  scans.push_back(fromRanges(std::vector<double>(100, 1e-6), -PI, 2 * PI / 100, 10.0, true));  // tiny
  scans.push_back(fromRanges(std::vector<double>(360, 1e5), -PI, DEG, 1e5, true));    // huge: no Hough accumulator
  scans.push_back(fromRanges(std::vector<double>(50, 3.0), 0.0, 1e-7, 10.0, false));  // nearly one direction
  for (std::size_t k = 0; k < scans.size(); ++k)
  {
    std::vector<float> out(fx.size(), std::numeric_limits<float>::quiet_NaN());
    std::string error;
    ASSERT_TRUE(fx.extract(scans[k], out.data(), &error)) << k << ": " << error;
    for (std::size_t i = 0; i < out.size(); ++i)
    {
      EXPECT_TRUE(std::isfinite(out[i])) << "scan " << k << " " << fx.names()[i];
    }
  }
}

TEST(LaserFeatures, RejectsScansBreakingTheCleanScanRules)
{
  const sp::LaserFeatureExtractor fx;
  std::vector<float> out(fx.size());
  std::string error;
  sp::CleanScan empty;
  empty.angle_increment = 0.1;
  EXPECT_FALSE(fx.extract(empty, out.data(), &error));
  sp::CleanScan bad = fromRanges({1.0, 2.0, 3.0}, 0.0, 0.1, 10.0, false);
  bad.ranges[1] = 0.0;
  EXPECT_FALSE(fx.extract(bad, out.data(), &error));
  bad = fromRanges({1.0, 2.0, 3.0}, 0.0, 0.1, 10.0, false);
  bad.angles[2] = bad.angles[1];
  EXPECT_FALSE(fx.extract(bad, out.data(), &error));
  bad = fromRanges({1.0, 2.0, 3.0}, 0.0, 0.1, 10.0, false);
  bad.max_range.pop_back();
  EXPECT_FALSE(fx.extract(bad, out.data(), &error));
  bad = fromRanges({1.0, 2.0, 3.0}, 0.0, 0.1, 10.0, false);
  bad.ranges[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fx.extract(bad, out.data(), &error));
  EXPECT_FALSE(error.empty());
}

TEST(LaserFeatures, LaserScanOverloadAppliesTheBeamRules)
{
  sp::LaserScan raw;
  raw.angle_min = -PI;
  raw.angle_increment = DEG;
  raw.range_min = 0.05;
  raw.range_max = 30.0;
  std::vector<Wall> world;
  addBox(&world, -3, -2, 4, 2);
  for (int i = 0; i < 360; ++i)
  {
    raw.ranges.push_back(static_cast<float>(castRay(world, -PI + i * DEG)));
  }
  raw.ranges[10] = std::numeric_limits<float>::quiet_NaN();
  sp::ScanPolicy policy;
  policy.max_range = 10.0;
  sp::CleanScan clean;
  std::string error;
  ASSERT_TRUE(sp::cleanScan(raw, policy, &clean, &error)) << error;
  const sp::LaserFeatureExtractor fx;
  std::vector<float> a(fx.size());
  std::vector<float> b(fx.size());
  ASSERT_TRUE(fx.extract(raw, policy, a.data(), &error)) << error;
  ASSERT_TRUE(fx.extract(clean, b.data(), &error)) << error;
  EXPECT_EQ(a, b);
  raw.ranges.assign(360, std::numeric_limits<float>::quiet_NaN());
  EXPECT_FALSE(fx.extract(raw, policy, a.data(), &error));  // no valid beam: no feature vector
}

TEST(LaserFeatures, ExtractIsReentrantAcrossThreads)
{
  const sp::LaserFeatureExtractor fx;
  std::vector<sp::CleanScan> scans;
  for (unsigned k = 0; k < 4; ++k)
  {
    scans.push_back(randomScan(100 + k, k % 2 == 0 ? 360 : 181, k % 2 == 0 ? 2 * PI : PI, 8.0));
  }
  std::vector<std::vector<float>> expected(scans.size(), std::vector<float>(fx.size()));
  std::string error;
  for (std::size_t k = 0; k < scans.size(); ++k)
  {
    ASSERT_TRUE(fx.extract(scans[k], expected[k].data(), &error));
  }
  std::vector<int> mismatches(scans.size(), 0);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < scans.size(); ++t)
  {
    threads.emplace_back(
        [&, t]
        {
          std::vector<float> out(fx.size());
          for (int rep = 0; rep < 50; ++rep)
          {
            const std::size_t k = (t + static_cast<std::size_t>(rep)) % scans.size();
            if (!fx.extract(scans[k], out.data(), nullptr) || out != expected[k])
            {
              ++mismatches[t];
            }
          }
        });
  }
  for (std::thread& th : threads)
  {
    th.join();
  }
  for (int count : mismatches)
  {
    EXPECT_EQ(count, 0);
  }
}

namespace
{
/// Reads the number after "key": in a JSON line.
bool jsonNumber(const std::string& line, const std::string& key, double* value)
{
  const std::size_t at = line.find("\"" + key + "\":");
  if (at == std::string::npos)
  {
    return false;
  }
  *value = std::strtod(line.c_str() + at + key.size() + 3, nullptr);
  return true;
}

bool jsonScan(const std::string& line, sp::LaserScan* scan)
{
  if (!jsonNumber(line, "angle_min", &scan->angle_min) ||
      !jsonNumber(line, "angle_increment", &scan->angle_increment) ||
      !jsonNumber(line, "range_min", &scan->range_min) || !jsonNumber(line, "range_max", &scan->range_max))
  {
    return false;
  }
  const std::size_t open = line.find('[', line.find("\"ranges\":"));
  const std::size_t close = line.find(']', open);
  if (open == std::string::npos || close == std::string::npos)
  {
    return false;
  }
  scan->ranges.clear();
  const char* p = line.c_str() + open + 1;
  const char* end = line.c_str() + close;
  while (p < end)
  {
    char* next = nullptr;
    const double v = std::strtod(p, &next);
    if (next == p)
    {
      break;
    }
    scan->ranges.push_back(static_cast<float>(v));
    p = next;
    while (p < end && (*p == ',' || *p == ' '))
    {
      ++p;
    }
  }
  return !scan->ranges.empty();
}
}  // namespace

TEST(LaserFeatures, RealScansGiveFiniteFeatures)
{
  const char* env = std::getenv("SEMANTIC_PLACES_DATA");
  const std::string root = env != nullptr ? env : "/work/shared/data";
  const std::vector<std::string> files{"intel", "mrpt_localization_demo", "mrpt_sena_telecom", "scan_tools_demo"};
  if (!std::ifstream(root + "/scans/intel.scans.jsonl").good())
  {
    GTEST_SKIP() << "real scans not found under " << root << "/scans (set SEMANTIC_PLACES_DATA)";
  }
  const sp::LaserFeatureExtractor fx;
  const std::size_t i_ecc = fx.indexOf("S_eccentricity");
  std::vector<float> out(fx.size());
  double ecc_corridor = 0.0, ecc_room = 0.0;
  int n_corridor = 0, n_room = 0, n_hough = 0, n_total = 0;
  for (const std::string& name : files)
  {
    std::ifstream in(root + "/scans/" + name + ".scans.jsonl");
    ASSERT_TRUE(in.good()) << name;
    std::string line;
    sp::ScanPolicy policy;
    policy.max_range = name == "scan_tools_demo" ? 0.0 : 10.0;  // the Hokuyo reaches 5.6 m only
    while (std::getline(in, line))
    {
      sp::LaserScan scan;
      ASSERT_TRUE(jsonScan(line, &scan)) << name;
      std::string error;
      if (!fx.extract(scan, policy, out.data(), &error))
      {
        ADD_FAILURE() << name << ": " << error;
        continue;
      }
      ++n_total;
      for (std::size_t i = 0; i < out.size(); ++i)
      {
        ASSERT_TRUE(std::isfinite(out[i])) << name << " " << fx.names()[i];
      }
      n_hough += out[fx.indexOf("S_hough_ok")] == 1.0f ? 1 : 0;
      if (line.find("\"label\": \"corridor\"") != std::string::npos)
      {
        ecc_corridor += out[i_ecc];
        ++n_corridor;
      }
      else if (line.find("\"label\": \"room\"") != std::string::npos)
      {
        ecc_room += out[i_ecc];
        ++n_room;
      }
    }
  }
  EXPECT_EQ(n_total, 910 + 37 + 224 + 360);
  EXPECT_GT(n_hough, n_total * 9 / 10);  // real indoor scans nearly always give a Hough polygon
  ASSERT_GT(n_corridor, 0);
  ASSERT_GT(n_room, 0);
  // Intel (180-degree SICK): corridor polygons are more elongated than room polygons on average.
  EXPECT_GT(ecc_corridor / n_corridor, ecc_room / n_room + 0.05);
}
