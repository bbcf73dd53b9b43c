/**
 * @file test_polygon_approximation.cpp
 * @brief Region moments vs cv::moments / cv::HuMoments, and the Hough polygonal approximation with its Siemiatkowska
 *        shape parameters on synthetic rooms (exact analytic ray casting).
 */
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "semantic_places/core/laser_scan.h"
#include "semantic_places/core/polygon_approximation.h"

namespace sp = semantic_places;

namespace
{
constexpr double PI = 3.14159265358979323846;
constexpr double DEG = PI / 180.0;

struct Wall
{
  double ax, ay, bx, by;
};

/// The four walls of the axis-aligned rectangle [x0, x1] x [y0, y1].
void addBox(std::vector<Wall>* world, double x0, double y0, double x1, double y1)
{
  world->push_back({x0, y0, x1, y0});
  world->push_back({x1, y0, x1, y1});
  world->push_back({x1, y1, x0, y1});
  world->push_back({x0, y1, x0, y0});
}

/// Exact ray cast: nearest intersection of the ray from (ox, oy) at angle phi with any wall, +Inf when none.
double castRay(const std::vector<Wall>& world, double ox, double oy, double phi)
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
    const double qx = w.ax - ox;
    const double qy = w.ay - oy;
    const double t = (qx * ey - qy * ex) / den;
    const double u = (qx * dy - qy * dx) / den;
    if (t > 1e-12 && u >= -1e-12 && u <= 1.0 + 1e-12)
    {
      best = std::min(best, t);
    }
  }
  return best;
}

/// A clean scan cast in double precision: m beams from angle_min in steps of inc, lengths clipped at l_max.
sp::CleanScan castScan(const std::vector<Wall>& world, double ox, double oy, std::size_t m, double angle_min,
                       double inc, double l_max)
{
  sp::CleanScan scan;
  scan.max_range_value = l_max;
  scan.angle_increment = inc;
  scan.full_circle = static_cast<double>(m) * inc >= 2.0 * PI - 0.5 * inc;
  for (std::size_t i = 0; i < m; ++i)
  {
    const double phi = angle_min + static_cast<double>(i) * inc;
    const double t = castRay(world, ox, oy, phi);
    scan.angles.push_back(phi);
    scan.ranges.push_back(std::min(t, l_max));
    scan.max_range.push_back(t >= l_max ? 1 : 0);
  }
  return scan;
}

sp::CleanScan fullScan(const std::vector<Wall>& world, double l_max = 20.0)
{
  return castScan(world, 0.0, 0.0, 360, -PI, DEG, l_max);
}

sp::ApproxPolygon approximate(const sp::CleanScan& scan, const sp::HoughPolygonConfig& config = {})
{
  sp::ApproxPolygon polygon;
  std::string error;
  EXPECT_TRUE(sp::approximatePolygon(scan, config, &polygon, &error)) << error;
  return polygon;
}

bool hasVertexNear(const sp::ApproxPolygon& p, double x, double y, double tol)
{
  for (const sp::Point2& v : p.vertices)
  {
    if (std::hypot(v.x - x, v.y - y) < tol)
    {
      return true;
    }
  }
  return false;
}

std::vector<cv::Point2f> toCv(const std::vector<double>& x, const std::vector<double>& y)
{
  std::vector<cv::Point2f> contour;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    contour.emplace_back(static_cast<float>(x[i]), static_cast<float>(y[i]));
  }
  return contour;
}

/// A random star-shaped polygon around the origin, with float-representable vertices.
void randomStar(unsigned seed, std::size_t n, std::vector<double>* x, std::vector<double>* y)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> radius(0.5, 6.0);
  x->clear();
  y->clear();
  for (std::size_t i = 0; i < n; ++i)
  {
    const double phi = -PI + 2.0 * PI * static_cast<double>(i) / static_cast<double>(n);
    const double r = radius(rng);
    x->push_back(static_cast<float>(r * std::cos(phi) + 1.5));
    y->push_back(static_cast<float>(r * std::sin(phi) - 0.7));
  }
}

}  // namespace

TEST(PolygonMoments, MatchOpenCvOnRandomStarPolygons)
{
  for (unsigned seed = 1; seed <= 5; ++seed)
  {
    std::vector<double> x, y;
    randomStar(seed, 90, &x, &y);
    const sp::PolygonMoments m = sp::polygonMoments(x.data(), y.data(), x.size());
    const cv::Moments ref = cv::moments(toCv(x, y));
    const double scale = ref.m00 * ref.m00;  // magnitude of the second-order moments
    EXPECT_NEAR(m.m00, ref.m00, 1e-9 * ref.m00) << seed;
    EXPECT_NEAR(m.cx, ref.m10 / ref.m00, 1e-9) << seed;
    EXPECT_NEAR(m.cy, ref.m01 / ref.m00, 1e-9) << seed;
    EXPECT_NEAR(m.mu20, ref.mu20, 1e-9 * scale) << seed;
    EXPECT_NEAR(m.mu11, ref.mu11, 1e-9 * scale) << seed;
    EXPECT_NEAR(m.mu02, ref.mu02, 1e-9 * scale) << seed;
    const double scale3 = scale * std::sqrt(ref.m00);
    EXPECT_NEAR(m.mu30, ref.mu30, 1e-8 * scale3) << seed;
    EXPECT_NEAR(m.mu21, ref.mu21, 1e-8 * scale3) << seed;
    EXPECT_NEAR(m.mu12, ref.mu12, 1e-8 * scale3) << seed;
    EXPECT_NEAR(m.mu03, ref.mu03, 1e-8 * scale3) << seed;
  }
}

TEST(PolygonMoments, HuInvariantsMatchCvHuMoments)
{
  for (unsigned seed = 10; seed <= 14; ++seed)
  {
    std::vector<double> x, y;
    randomStar(seed, 120, &x, &y);
    double hu[7];
    sp::huInvariants(sp::polygonMoments(x.data(), y.data(), x.size()), hu);
    double ref[7];
    cv::HuMoments(cv::moments(toCv(x, y)), ref);
    for (int k = 0; k < 7; ++k)
    {
      EXPECT_NEAR(hu[k], ref[k], 1e-7 * std::fabs(ref[k]) + 1e-12) << "seed " << seed << " phi" << k + 1;
    }
  }
}

TEST(PolygonMoments, AreaAndPerimeterMatchContourAreaAndArcLength)
{
  std::vector<double> x, y;
  randomStar(3, 200, &x, &y);
  const std::vector<cv::Point2f> contour = toCv(x, y);
  EXPECT_NEAR(sp::polygonMoments(x.data(), y.data(), x.size()).m00, cv::contourArea(contour), 1e-4);
  EXPECT_NEAR(sp::polygonPerimeter(x.data(), y.data(), x.size()), cv::arcLength(contour, true), 1e-4);
}

TEST(PolygonMoments, RectangleMomentsAreAnalyticAndOrientationFree)
{
  // a x b rectangle: mu20 = a^3 b / 12, mu02 = a b^3 / 12 (laser_features.md "Analytic test values").
  const std::vector<double> x{1.0, 5.0, 5.0, 1.0};
  const std::vector<double> y{-1.0, -1.0, 0.0, 0.0};
  const sp::PolygonMoments ccw = sp::polygonMoments(x.data(), y.data(), 4);
  EXPECT_NEAR(ccw.m00, 4.0, 1e-12);
  EXPECT_NEAR(ccw.cx, 3.0, 1e-12);
  EXPECT_NEAR(ccw.cy, -0.5, 1e-12);
  EXPECT_NEAR(ccw.mu20, 64.0 / 12.0, 1e-12);
  EXPECT_NEAR(ccw.mu02, 4.0 / 12.0, 1e-12);
  EXPECT_NEAR(ccw.mu11, 0.0, 1e-12);
  EXPECT_NEAR(sp::momentEccentricity(ccw), 15.0 / 17.0, 1e-12);  // 0.882
  EXPECT_NEAR(sp::conicEccentricity(ccw), std::sqrt(1.0 - 1.0 / 16.0), 1e-12);
  const std::vector<double> xr(x.rbegin(), x.rend());
  const std::vector<double> yr(y.rbegin(), y.rend());
  const sp::PolygonMoments cw = sp::polygonMoments(xr.data(), yr.data(), 4);
  EXPECT_NEAR(cw.m00, 4.0, 1e-12);
  EXPECT_NEAR(cw.mu20, ccw.mu20, 1e-12);
  EXPECT_NEAR(cw.mu02, ccw.mu02, 1e-12);
}

TEST(PolygonMoments, DegeneratePolygonsGiveZeroArea)
{
  const std::vector<double> x{0.0, 1.0, 2.0};
  const std::vector<double> y{0.0, 1.0, 2.0};
  const sp::PolygonMoments m = sp::polygonMoments(x.data(), y.data(), 3);
  EXPECT_EQ(m.m00, 0.0);
  EXPECT_NEAR(m.cx, 1.0, 1e-12);
  double hu[7];
  sp::huInvariants(m, hu);
  for (double h : hu)
  {
    EXPECT_EQ(h, 0.0);
  }
  EXPECT_EQ(sp::momentEccentricity(m), 0.0);
  EXPECT_EQ(sp::conicEccentricity(m), 0.0);
  EXPECT_EQ(sp::polygonMoments(x.data(), y.data(), 0).m00, 0.0);
}

TEST(ShapeOf, SquareAndRectangleValues)
{
  const std::vector<sp::Point2> square{{-2, -2}, {2, -2}, {2, 2}, {-2, 2}};
  const sp::PolygonShape s = sp::shapeOf(square.data(), square.size());
  EXPECT_NEAR(s.area, 16.0, 1e-12);
  EXPECT_NEAR(s.perimeter, 16.0, 1e-12);
  EXPECT_NEAR(s.compactness, 16.0, 1e-12);  // Siemiatkowska Eq. 1, square
  EXPECT_NEAR(s.eccentricity, 0.0, 1e-12);
  EXPECT_NEAR(s.max_side, 4.0, 1e-12);
  EXPECT_NEAR(s.span_ratio, std::sqrt(2.0), 1e-12);  // diagonal / side
  EXPECT_EQ(s.n_sides, 4u);
  // Clockwise 10 x 2 corridor: c = 24^2 / 20 = 28.8, e = (100 - 4) / (100 + 4).
  const std::vector<sp::Point2> corridor{{-5, 1}, {5, 1}, {5, -1}, {-5, -1}};
  const sp::PolygonShape c = sp::shapeOf(corridor.data(), corridor.size());
  EXPECT_NEAR(c.compactness, 28.8, 1e-12);
  EXPECT_NEAR(c.eccentricity, 96.0 / 104.0, 1e-12);
  EXPECT_NEAR(c.eccentricity_conic, std::sqrt(1.0 - 4.0 / 100.0), 1e-12);
  EXPECT_NEAR(c.max_side, 10.0, 1e-12);
  EXPECT_NEAR(c.span_ratio, std::sqrt(104.0) / 2.0, 1e-12);
}

TEST(ShapeOf, DegenerateInputsStayFinite)
{
  const std::vector<sp::Point2> segment{{0, 0}, {3, 0}};
  const sp::PolygonShape s = sp::shapeOf(segment.data(), segment.size());
  EXPECT_EQ(s.area, 0.0);
  EXPECT_EQ(s.compactness, sp::SHAPE_RATIO_CAP);
  EXPECT_EQ(s.span_ratio, sp::SHAPE_RATIO_CAP);
  EXPECT_NEAR(s.max_side, 3.0, 1e-12);
  const std::vector<sp::Point2> point{{1, 1}, {1, 1}, {1, 1}};
  const sp::PolygonShape p = sp::shapeOf(point.data(), point.size());
  EXPECT_EQ(p.span_ratio, 1.0);
  EXPECT_EQ(p.perimeter, 0.0);
  EXPECT_EQ(sp::shapeOf(nullptr, 0).area, 0.0);
}

TEST(HoughPolygon, ApproximatesSquareRoomByItsCorners)
{
  std::vector<Wall> world;
  addBox(&world, -2, -2, 2, 2);
  const sp::CleanScan scan = fullScan(world);
  const sp::ApproxPolygon p = approximate(scan);
  ASSERT_EQ(p.lines.size(), 4u);
  ASSERT_EQ(p.vertices.size(), 4u);
  EXPECT_FALSE(p.closed_through_origin);
  EXPECT_TRUE(hasVertexNear(p, 2, 2, 1e-9));
  EXPECT_TRUE(hasVertexNear(p, -2, 2, 1e-9));
  EXPECT_TRUE(hasVertexNear(p, -2, -2, 1e-9));
  EXPECT_TRUE(hasVertexNear(p, 2, -2, 1e-9));
  EXPECT_EQ(p.n_beams_on_lines, 360u);  // every beam hits a wall
  for (const sp::PolygonSide& side : p.sides)
  {
    EXPECT_EQ(side.kind, sp::SideKind::kLine);
    EXPECT_GE(side.line, 0);
  }
  const sp::PolygonShape s = sp::shapeOf(p);
  EXPECT_NEAR(s.compactness, 16.0, 1e-9);
  EXPECT_NEAR(s.eccentricity, 0.0, 1e-9);
  EXPECT_NEAR(s.max_side, 4.0, 1e-9);
}

TEST(HoughPolygon, LinesAreOrderedByBeamAngleWithFittedGeometry)
{
  std::vector<Wall> world;
  addBox(&world, -3, -1, 1, 2);
  std::vector<sp::LineSegment> lines;
  std::size_t on_lines = 0;
  std::string error;
  ASSERT_TRUE(sp::extractLines(fullScan(world), sp::HoughPolygonConfig(), &lines, &on_lines, &error)) << error;
  ASSERT_EQ(lines.size(), 4u);
  for (std::size_t k = 1; k < lines.size(); ++k)
  {
    EXPECT_LT(lines[k - 1].mean_angle, lines[k].mean_angle);
  }
  for (const sp::LineSegment& l : lines)
  {
    // Every fitted line is one of the walls x = -3, x = 1, y = -1, y = 2.
    const double c = std::cos(l.normal_angle);
    const double s = std::sin(l.normal_angle);
    const bool vertical = std::fabs(s) < 1e-9;
    const bool horizontal = std::fabs(c) < 1e-9;
    ASSERT_TRUE(vertical || horizontal) << l.normal_angle;
    const double offset = vertical ? l.rho / c : l.rho / s;
    EXPECT_TRUE(vertical ? (std::fabs(offset + 3) < 1e-9 || std::fabs(offset - 1) < 1e-9)
                         : (std::fabs(offset + 1) < 1e-9 || std::fabs(offset - 2) < 1e-9))
        << offset;
    EXPECT_GE(l.n_points, 10u);
  }
  EXPECT_EQ(on_lines, 360u);
}

TEST(HoughPolygon, CorridorShapeParameters)
{
  // 10 x 2 corridor, robot in the middle (laser_features.md: compactness 28.8, eccentricity 0.92).
  std::vector<Wall> world;
  addBox(&world, -5, -1, 5, 1);
  const sp::ApproxPolygon p = approximate(fullScan(world));
  ASSERT_EQ(p.vertices.size(), 4u);
  const sp::PolygonShape s = sp::shapeOf(p);
  EXPECT_NEAR(s.area, 20.0, 1e-8);
  EXPECT_NEAR(s.compactness, 28.8, 1e-8);
  EXPECT_NEAR(s.eccentricity, 96.0 / 104.0, 1e-9);
  EXPECT_NEAR(s.max_side, 10.0, 1e-8);
}

TEST(HoughPolygon, RoomAspectRatiosGiveTableEccentricities)
{
  // 2:1 room: e = 0.6; 4 x 1: e = 15/17 = 0.882 and c = 25 (laser_features.md tables).
  std::vector<Wall> two_to_one;
  addBox(&two_to_one, -3, -1.5, 3, 1.5);
  EXPECT_NEAR(sp::shapeOf(approximate(fullScan(two_to_one))).eccentricity, 0.6, 1e-9);
  std::vector<Wall> four_by_one;
  addBox(&four_by_one, -2, -0.5, 2, 0.5);
  const sp::PolygonShape s = sp::shapeOf(approximate(fullScan(four_by_one)));
  EXPECT_NEAR(s.eccentricity, 15.0 / 17.0, 1e-9);
  EXPECT_NEAR(s.compactness, 25.0, 1e-8);
}

TEST(HoughPolygon, PartialFieldOfViewClosesThroughOrigin)
{
  // 180 deg scan (181 beams, -90 .. +90 deg) along the 10 x 2 corridor: the right half, closed at the robot.
  std::vector<Wall> world;
  addBox(&world, -5, -1, 5, 1);
  const sp::CleanScan scan = castScan(world, 0, 0, 181, -PI / 2, DEG, 20.0);
  ASSERT_FALSE(scan.full_circle);
  const sp::ApproxPolygon p = approximate(scan);
  ASSERT_EQ(p.lines.size(), 3u);
  EXPECT_TRUE(p.closed_through_origin);
  ASSERT_EQ(p.vertices.size(), 5u);
  EXPECT_TRUE(hasVertexNear(p, 0, -1, 1e-9));
  EXPECT_TRUE(hasVertexNear(p, 5, -1, 1e-9));
  EXPECT_TRUE(hasVertexNear(p, 5, 1, 1e-9));
  EXPECT_TRUE(hasVertexNear(p, 0, 1, 1e-9));
  EXPECT_NEAR(p.vertices.back().x, 0.0, 1e-12);
  EXPECT_NEAR(p.vertices.back().y, 0.0, 1e-12);
  EXPECT_EQ(p.sides[3].kind, sp::SideKind::kClosure);
  EXPECT_EQ(p.sides[4].kind, sp::SideKind::kClosure);
  const sp::PolygonShape s = sp::shapeOf(p);
  EXPECT_NEAR(s.area, 10.0, 1e-8);
  EXPECT_NEAR(s.perimeter, 14.0, 1e-8);
  EXPECT_NEAR(s.compactness, 19.6, 1e-7);
  EXPECT_NEAR(s.max_side, 5.0, 1e-8);
}

TEST(HoughPolygon, JoinsNearlyParallelWallsAcrossOpenEnds)
{
  // Long corridor whose ends are beyond L_max = 8 m: only the two side walls are seen, joined by two sides.
  std::vector<Wall> world;
  world.push_back({-30, -1, 30, -1});
  world.push_back({-30, 1, 30, 1});
  const sp::CleanScan scan = fullScan(world, 8.0);
  const sp::ApproxPolygon p = approximate(scan);
  ASSERT_EQ(p.lines.size(), 2u);
  ASSERT_EQ(p.vertices.size(), 4u);
  int joins = 0;
  for (const sp::PolygonSide& side : p.sides)
  {
    joins += side.kind == sp::SideKind::kJoin ? 1 : 0;
  }
  EXPECT_EQ(joins, 2);
  // Along a wall 1 m away the beam spacing cot(k deg) - cot((k+1) deg) exceeds split_gap = 0.5 m below 11 deg
  // (5.67 -> 5.14 m); the sparse far ends are split off and dropped (< min_points), so the wall ends at cot(11 deg).
  int k_end = 1;
  while (1.0 / std::tan(k_end * DEG) - 1.0 / std::tan((k_end + 1) * DEG) > 0.5)
  {
    ++k_end;
  }
  ASSERT_EQ(k_end, 11);
  const double x_end = 1.0 / std::tan(k_end * DEG);
  EXPECT_TRUE(hasVertexNear(p, x_end, 1, 1e-9));
  EXPECT_TRUE(hasVertexNear(p, -x_end, -1, 1e-9));
  const sp::PolygonShape s = sp::shapeOf(p);
  EXPECT_NEAR(s.max_side, 2.0 * x_end, 1e-8);
  EXPECT_NEAR(s.eccentricity, (4 * x_end * x_end - 4) / (4 * x_end * x_end + 4), 1e-9);  // rectangle
}

TEST(HoughPolygon, OcclusionSplitsTheWallBehindAnObject)
{
  // A box in front of the north wall: the wall is seen left and right of it, the box front in between.
  std::vector<Wall> world;
  addBox(&world, -3, -3, 3, 3);
  addBox(&world, -0.3, 1.5, 0.3, 1.8);
  const sp::ApproxPolygon p = approximate(fullScan(world));
  ASSERT_EQ(p.lines.size(), 6u);
  ASSERT_EQ(p.vertices.size(), 8u);
  int joins = 0;
  bool box_front = false;
  for (const sp::PolygonSide& side : p.sides)
  {
    joins += side.kind == sp::SideKind::kJoin ? 1 : 0;
    box_front = box_front || (side.kind == sp::SideKind::kLine && std::fabs(side.a.y - 1.5) < 1e-9 &&
                              std::fabs(side.b.y - 1.5) < 1e-9);
  }
  EXPECT_EQ(joins, 2);
  EXPECT_TRUE(box_front);
  EXPECT_TRUE(hasVertexNear(p, 3, 3, 1e-9));
  EXPECT_TRUE(hasVertexNear(p, -3, -3, 1e-9));
}

TEST(HoughPolygon, ClassicAllThetaVotingFindsTheSamePolygon)
{
  std::vector<Wall> world;
  addBox(&world, -5, -1, 5, 1);
  sp::HoughPolygonConfig classic;
  classic.vote_spread = PI / 2;
  const sp::PolygonShape s = sp::shapeOf(approximate(fullScan(world), classic));
  EXPECT_NEAR(s.compactness, 28.8, 1e-8);
}

TEST(HoughPolygon, ToleratesRangeNoise)
{
  std::vector<Wall> world;
  addBox(&world, -5, -1, 5, 1);
  sp::CleanScan scan = fullScan(world);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (double& r : scan.ranges)
  {
    r += noise(rng);
  }
  const sp::ApproxPolygon p = approximate(scan);
  EXPECT_EQ(p.vertices.size(), 4u);
  const sp::PolygonShape s = sp::shapeOf(p);
  EXPECT_NEAR(s.compactness, 28.8, 0.3);
  EXPECT_NEAR(s.max_side, 10.0, 0.1);
}

TEST(HoughPolygon, FailsWithoutEnoughLines)
{
  // A single wall (the other beams at max range) cannot close a polygon on a 360-degree scan.
  std::vector<Wall> world;
  world.push_back({-4, 1, 4, 1});
  const sp::CleanScan scan = fullScan(world, 5.0);
  sp::ApproxPolygon p;
  std::string error;
  EXPECT_FALSE(sp::approximatePolygon(scan, sp::HoughPolygonConfig(), &p, &error));
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(p.lines.size(), 1u);  // the lines are kept for B8
  // All beams at max range: no line, no polygon.
  sp::CleanScan open = fullScan({}, 5.0);
  EXPECT_FALSE(sp::approximatePolygon(open, sp::HoughPolygonConfig(), &p, &error));
  EXPECT_TRUE(p.lines.empty());
}

TEST(HoughPolygon, RejectsInvalidConfigAndHugeAccumulator)
{
  std::vector<Wall> world;
  addBox(&world, -2, -2, 2, 2);
  const sp::CleanScan scan = fullScan(world);
  std::vector<sp::LineSegment> lines;
  std::string error;
  sp::HoughPolygonConfig bad;
  bad.rho_step = 0.0;
  EXPECT_FALSE(sp::extractLines(scan, bad, &lines, nullptr, &error));
  bad = sp::HoughPolygonConfig();
  bad.min_points = 1;
  EXPECT_FALSE(bad.validate(&error));
  bad = sp::HoughPolygonConfig();
  bad.parallel_angle = 2.0;
  EXPECT_FALSE(bad.validate(&error));
  EXPECT_TRUE(sp::HoughPolygonConfig().validate(&error));
  // A 50 km wall with 5 cm rho bins would need 360 M cells.
  std::vector<Wall> far_world;
  addBox(&far_world, -5e4, -5e4, 5e4, 5e4);
  EXPECT_FALSE(sp::extractLines(fullScan(far_world, 1e5), sp::HoughPolygonConfig(), &lines, nullptr, &error));
  EXPECT_NE(error.find("accumulator"), std::string::npos);
}

TEST(HoughPolygon, RepeatedCallsGiveIdenticalResults)
{
  // The accumulator is returned to zero after every call, so results never depend on earlier scans.
  std::vector<Wall> room;
  addBox(&room, -3, -2, 4, 2);
  std::vector<Wall> corridor;
  addBox(&corridor, -5, -1, 5, 1);
  const sp::PolygonShape first = sp::shapeOf(approximate(fullScan(room)));
  approximate(fullScan(corridor));
  approximate(castScan(corridor, 0, 0, 181, -PI / 2, DEG, 20.0));
  const sp::PolygonShape again = sp::shapeOf(approximate(fullScan(room)));
  EXPECT_EQ(first.compactness, again.compactness);
  EXPECT_EQ(first.eccentricity, again.eccentricity);
  EXPECT_EQ(first.max_side, again.max_side);
}

TEST(HoughPolygon, WorksForHokuyoScans)
{
  // 1081 beams over 270 degrees in the 10 x 2 corridor, facing +x.
  std::vector<Wall> world;
  addBox(&world, -5, -1, 5, 1);
  const sp::CleanScan scan = castScan(world, 0, 0, 1081, -0.75 * PI, 0.25 * DEG, 30.0);
  const sp::ApproxPolygon p = approximate(scan);
  EXPECT_TRUE(p.closed_through_origin);
  EXPECT_TRUE(hasVertexNear(p, 5, 1, 1e-9));
  EXPECT_TRUE(hasVertexNear(p, 5, -1, 1e-9));
  EXPECT_EQ(p.n_beams_on_lines, 1081u);
}
