#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/scan_sequence.h"
#include "semantic_places/core/scan_simulator.h"

namespace sp = semantic_places;

namespace
{
constexpr double PI = 3.14159265358979323846;
constexpr uint8_t FREE = static_cast<uint8_t>(sp::CellState::FREE);
constexpr uint8_t OCC = static_cast<uint8_t>(sp::CellState::OCCUPIED);
constexpr uint8_t UNK = static_cast<uint8_t>(sp::CellState::UNKNOWN);

std::string dataDir()
{
  const char* env = std::getenv("SEMANTIC_PLACES_DATA");
  return env != nullptr && *env != '\0' ? env : "/work/shared/data";
}

/// w x h cells, a one-cell wall all round, everything inside free and labelled 1.
sp::LabelledMap rectangularRoom(int w, int h, double res, double ox, double oy, double yaw = 0.0)
{
  cv::Mat states(h, w, CV_8UC1, cv::Scalar(OCC));
  states(cv::Rect(1, 1, w - 2, h - 2)).setTo(FREE);
  cv::Mat labels(h, w, CV_8UC1, cv::Scalar(1));
  sp::LabelledMap map;
  std::string error;
  EXPECT_TRUE(sp::LabelledMap::create(states, labels, res, ox, oy, yaw, {{1, "room"}}, &map, &error)) << error;
  return map;
}

/// Distance from (x, y) along angle a to the inside of the box [x0, x1] x [y0, y1] (the point is inside).
double boxDistance(double x, double y, double a, double x0, double x1, double y0, double y1)
{
  const double c = std::cos(a);
  const double s = std::sin(a);
  double t = std::numeric_limits<double>::infinity();
  if (c > 1e-12)
  {
    t = std::min(t, (x1 - x) / c);
  }
  if (c < -1e-12)
  {
    t = std::min(t, (x0 - x) / c);
  }
  if (s > 1e-12)
  {
    t = std::min(t, (y1 - y) / s);
  }
  if (s < -1e-12)
  {
    t = std::min(t, (y0 - y) / s);
  }
  return t;
}

sp::ScanSimulator makeSimulator(const sp::LabelledMap& map, const sp::ScanSimulatorConfig& config)
{
  sp::ScanSimulator sim;
  std::string error;
  EXPECT_TRUE(sim.setup(map, config, &error)) << error;
  return sim;
}

/**
 * Two rooms side by side (6 m x 3 m at 0.05 m): left "office" (id 1), right "kitchen" (id 4), separated by a
 * two-cell wall with a 0.8 m (16-cell) doorway (id 2). The top 5 rows of the office are free but unlabelled,
 * every wall cell carries a label (as hand-drawn polygons do), and a 10 x 10 block of the kitchen is UNKNOWN.
 */
sp::LabelledMap twoRooms()
{
  const int w = 120;
  const int h = 60;
  cv::Mat states(h, w, CV_8UC1, cv::Scalar(OCC));
  cv::Mat labels(h, w, CV_8UC1, cv::Scalar(0));
  states(cv::Rect(1, 1, w - 2, h - 2)).setTo(FREE);
  states(cv::Rect(59, 0, 2, h)).setTo(OCC);
  states(cv::Rect(59, 22, 2, 16)).setTo(FREE);
  labels(cv::Rect(0, 0, 60, h)).setTo(1);
  labels(cv::Rect(60, 0, 60, h)).setTo(4);
  labels(cv::Rect(59, 22, 2, 16)).setTo(2);
  labels(cv::Rect(1, 1, 58, 5)).setTo(0);
  states(cv::Rect(90, 40, 10, 10)).setTo(UNK);
  sp::LabelledMap map;
  std::string error;
  EXPECT_TRUE(sp::LabelledMap::create(states, labels, 0.05, 0.0, 0.0, 0.0,
                                      {{1, "office"}, {2, "doorway"}, {4, "kitchen"}}, &map, &error))
      << error;
  return map;
}

/// Brute force: distance from the centre of (col, row) to the nearest blocked cell centre, in cells.
double bruteCentreDistance(const sp::LabelledMap& map, int col, int row)
{
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < map.height(); ++r)
  {
    for (int c = 0; c < map.width(); ++c)
    {
      if (map.state(c, r) != sp::CellState::FREE)
      {
        best = std::min(best, std::hypot(c - col, r - row));
      }
    }
  }
  return best;
}
}  // namespace

TEST(ScanSimulator, RectangularRoomScanMatchesAnalyticDistances)
{
  // 4 m x 3 m of cells at 0.05 m; the free interior spans x in [-0.95, 2.95], y in [2.05, 4.95].
  const double res = 0.05;
  const sp::LabelledMap map = rectangularRoom(80, 60, res, -1.0, 2.0);
  sp::ScanSimulatorConfig config;
  config.max_range = 10.0;
  const sp::ScanSimulator sim = makeSimulator(map, config);
  const double x = 0.73;
  const double y = 3.41;
  const double theta = 0.3;
  sp::LaserScan scan;
  sim.simulate(x, y, theta, nullptr, &scan);
  ASSERT_EQ(scan.size(), 360u);
  EXPECT_DOUBLE_EQ(scan.angle_min, -PI);
  EXPECT_DOUBLE_EQ(scan.angle_increment, 2.0 * PI / 360.0);
  EXPECT_DOUBLE_EQ(scan.range_max, 10.0);
  double worst = 0.0;
  for (std::size_t i = 0; i < scan.size(); ++i)
  {
    const double expected = boxDistance(x, y, theta + scan.angle(i), -0.95, 2.95, 2.05, 4.95);
    worst = std::max(worst, std::fabs(scan.ranges[i] - expected));
  }
  // The exact final traversal makes this float precision, far inside the "within one cell" requirement.
  EXPECT_LT(worst, 1e-5);
  EXPECT_LT(worst, res);
}

TEST(ScanSimulator, CastRayHitsTheFirstBlockedCellBoundary)
{
  const sp::LabelledMap map = rectangularRoom(80, 60, 0.05, -1.0, 2.0);
  sp::ScanSimulatorConfig config;
  const sp::ScanSimulator sim = makeSimulator(map, config);
  EXPECT_NEAR(sim.castRay(0.0, 3.0, 0.0, 10.0), 2.95, 1e-9);
  EXPECT_NEAR(sim.castRay(0.0, 3.0, PI, 10.0), 0.95, 1e-9);
  EXPECT_NEAR(sim.castRay(0.0, 3.0, PI / 2, 10.0), 1.95, 1e-9);
  EXPECT_NEAR(sim.castRay(0.0, 3.0, -PI / 2, 10.0), 0.95, 1e-9);
  // 45 degrees from (0, 3): the bottom wall y = 2.05 is reached after 0.95 * sqrt(2).
  EXPECT_NEAR(sim.castRay(0.0, 3.0, -PI / 4, 10.0), 0.95 * std::sqrt(2.0), 1e-9);
  // Beyond max_range there is no hit; inside a wall the distance is 0.
  EXPECT_TRUE(std::isinf(sim.castRay(0.0, 3.0, 0.0, 2.9)));
  EXPECT_EQ(sim.castRay(-0.98, 3.0, 0.0, 10.0), 0.0);
}

TEST(ScanSimulator, SphereTracingNeverSkipsThinObstacles)
{
  // 100 x 100 cells at 0.05 m with 4% isolated occupied cells (pillars one cell wide) and a one-cell diagonal
  // wall. Every ray is checked against the exact answer: the smallest slab entry distance over all blocked
  // cells (the image border included as unknown = blocked).
  const int n = 100;
  const double res = 0.05;
  cv::Mat states(n, n, CV_8UC1, cv::Scalar(FREE));
  std::mt19937_64 gen(17);
  for (int r = 0; r < n; ++r)
  {
    for (int c = 0; c < n; ++c)
    {
      if (sp::uniform01(&gen) < 0.04 || (r == c && r > 20 && r < 80))
      {
        states.at<uint8_t>(r, c) = OCC;
      }
    }
  }
  sp::LabelledMap map;
  std::string error;
  ASSERT_TRUE(sp::LabelledMap::create(states, cv::Mat(), res, 0.0, 0.0, 0.0, {}, &map, &error));
  const sp::ScanSimulator sim = makeSimulator(map, sp::ScanSimulatorConfig());
  auto slabEntry = [](double ox, double oy, double dx, double dy, double x0, double y0, double x1, double y1)
  {
    double t0 = 0.0;
    double t1 = std::numeric_limits<double>::infinity();
    const double o[2] = {ox, oy};
    const double d[2] = {dx, dy};
    const double lo[2] = {x0, y0};
    const double hi[2] = {x1, y1};
    for (int k = 0; k < 2; ++k)
    {
      if (d[k] == 0.0)
      {
        if (o[k] < lo[k] || o[k] > hi[k])
        {
          return std::numeric_limits<double>::infinity();
        }
        continue;
      }
      double a = (lo[k] - o[k]) / d[k];
      double b = (hi[k] - o[k]) / d[k];
      if (a > b)
      {
        std::swap(a, b);
      }
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
  };
  int checked = 0;
  for (int k = 0; k < 400; ++k)
  {
    const double x = sp::uniform01(&gen) * n * res;
    const double y = sp::uniform01(&gen) * n * res;
    int col = -1;
    int row = -1;
    map.worldToCell(x, y, &col, &row);
    if (map.state(col, row) != sp::CellState::FREE)
    {
      continue;
    }
    const double a = -PI + 2.0 * PI * sp::uniform01(&gen);
    double exact = std::numeric_limits<double>::infinity();
    for (int r = -1; r <= n; ++r)
    {
      for (int c = -1; c <= n; ++c)
      {
        const bool border = r < 0 || c < 0 || r >= n || c >= n;
        if (border || map.state(c, r) == sp::CellState::OCCUPIED)
        {
          const double cx0 = c * res;
          const double cy0 = (n - 1 - r) * res;
          exact = std::min(exact, slabEntry(x, y, std::cos(a), std::sin(a), cx0, cy0, cx0 + res, cy0 + res));
        }
      }
    }
    ASSERT_NEAR(sim.castRay(x, y, a, 100.0), exact, 1e-9) << "ray " << k;
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

TEST(ScanSimulator, NoReturnBeamsUseTheConfiguredEncoding)
{
  // 10 m x 10 m room, robot in the middle, max range 2 m: no beam can hit.
  const sp::LabelledMap map = rectangularRoom(200, 200, 0.05, 0.0, 0.0);
  sp::ScanSimulatorConfig config;
  config.max_range = 2.0;
  config.beams = 90;
  const std::map<sp::NoReturnEncoding, float> expected = {
      {sp::NoReturnEncoding::POSITIVE_INFINITY, std::numeric_limits<float>::infinity()},
      {sp::NoReturnEncoding::RANGE_MAX_PLUS_1_83, 3.83f},
      {sp::NoReturnEncoding::RANGE_MAX, 2.0f}};
  for (const auto& entry : expected)
  {
    config.no_return = entry.first;
    const sp::ScanSimulator sim = makeSimulator(map, config);
    sp::LaserScan scan;
    sim.simulate(5.0, 5.0, 0.0, nullptr, &scan);
    for (const float r : scan.ranges)
    {
      ASSERT_EQ(r, entry.second) << sp::toString(entry.first);
      ASSERT_GE(r, scan.range_max);  // every encoding is a no-return beam under laser_scan.h's rules
    }
  }
  // CARMEN's 80 m scanner: the recorded 81.83.
  config.max_range = 80.0;
  config.no_return = sp::NoReturnEncoding::RANGE_MAX_PLUS_1_83;
  const sp::LabelledMap open_map = rectangularRoom(200, 200, 0.05, 0.0, 0.0);
  cv::Mat states(10, 10, CV_8UC1, cv::Scalar(FREE));
  sp::LabelledMap empty_floor;
  std::string error;
  ASSERT_TRUE(sp::LabelledMap::create(states, cv::Mat(), 0.05, 0.0, 0.0, 0.0, {}, &empty_floor, &error));
  config.unknown_is_occupied = false;
  const sp::ScanSimulator sim = makeSimulator(empty_floor, config);
  sp::LaserScan scan;
  sim.simulate(0.25, 0.25, 0.0, nullptr, &scan);
  EXPECT_EQ(scan.ranges[0], 81.83f);
}

TEST(ScanSimulator, HitExactlyAtMaxRangeIsNoReturn)
{
  const sp::LabelledMap map = rectangularRoom(80, 60, 0.05, -1.0, 2.0);
  sp::ScanSimulatorConfig config;
  config.beams = 1;
  config.fov = 0.01;
  config.angle_min = 0.0;
  config.no_return = sp::NoReturnEncoding::RANGE_MAX;
  // The east wall is 2.95 m from (0, 3) along +x.
  config.max_range = 2.95;
  sp::LaserScan scan;
  makeSimulator(map, config).simulate(0.0, 3.0, 0.0, nullptr, &scan);
  EXPECT_EQ(scan.ranges[0], 2.95f);
  EXPECT_GE(scan.ranges[0], scan.range_max);
  config.max_range = 3.0;
  makeSimulator(map, config).simulate(0.0, 3.0, 0.0, nullptr, &scan);
  EXPECT_NEAR(scan.ranges[0], 2.95, 1e-6);
  EXPECT_LT(scan.ranges[0], scan.range_max);
}

TEST(ScanSimulator, UnknownCellsBlockOrPassAsConfigured)
{
  // A 40 x 20 room whose east wall has an UNKNOWN gap at rows 8..11; beyond it 10 free cells and a wall.
  cv::Mat states(20, 52, CV_8UC1, cv::Scalar(OCC));
  states(cv::Rect(1, 1, 38, 18)).setTo(FREE);
  states(cv::Rect(39, 8, 1, 4)).setTo(UNK);
  states(cv::Rect(40, 8, 10, 4)).setTo(FREE);
  sp::LabelledMap map;
  std::string error;
  ASSERT_TRUE(sp::LabelledMap::create(states, cv::Mat(), 0.1, 0.0, 0.0, 0.0, {}, &map, &error)) << error;
  // Row 10 from the top is y in [0.9, 1.0]; start at x = 0.55.
  sp::ScanSimulatorConfig config;
  config.unknown_is_occupied = true;
  EXPECT_NEAR(makeSimulator(map, config).castRay(0.55, 0.95, 0.0, 20.0), 3.9 - 0.55, 1e-9);
  config.unknown_is_occupied = false;
  EXPECT_NEAR(makeSimulator(map, config).castRay(0.55, 0.95, 0.0, 20.0), 5.0 - 0.55, 1e-9);
}

TEST(ScanSimulator, OutsideTheMapCountsAsUnknown)
{
  // An all-free 20 x 10 map at 0.1 m: x in [0, 2], y in [0, 1].
  cv::Mat states(10, 20, CV_8UC1, cv::Scalar(FREE));
  sp::LabelledMap map;
  std::string error;
  ASSERT_TRUE(sp::LabelledMap::create(states, cv::Mat(), 0.1, 0.0, 0.0, 0.0, {}, &map, &error));
  sp::ScanSimulatorConfig config;
  config.unknown_is_occupied = false;
  const sp::ScanSimulator open = makeSimulator(map, config);
  EXPECT_TRUE(std::isinf(open.castRay(0.5, 0.5, 0.3, 50.0)));
  EXPECT_TRUE(std::isinf(open.castRay(-3.0, 0.5, 0.0, 50.0)));  // starts outside, crosses the map, leaves
  config.unknown_is_occupied = true;
  const sp::ScanSimulator closed = makeSimulator(map, config);
  EXPECT_NEAR(closed.castRay(0.5, 0.5, 0.0, 50.0), 1.5, 1e-9);  // the map edge acts as a wall
  EXPECT_NEAR(closed.castRay(0.5, 0.5, PI / 2, 50.0), 0.5, 1e-9);
  EXPECT_EQ(closed.castRay(-3.0, 0.5, 0.0, 50.0), 0.0);  // an origin in the unknown is blocked

  // From outside into a walled room, with unknown free: the ray enters and hits the west wall's boundary.
  const sp::LabelledMap room = rectangularRoom(20, 10, 0.1, 0.0, 0.0);
  config.unknown_is_occupied = false;
  EXPECT_NEAR(makeSimulator(room, config).castRay(-3.0, 0.55, 0.0, 50.0), 3.0, 1e-9);
}

TEST(ScanSimulator, MapYawRotatesTheGridAboutTheOrigin)
{
  const double yaw = 0.7;
  const sp::LabelledMap flat = rectangularRoom(80, 60, 0.05, 0.0, 0.0, 0.0);
  const sp::LabelledMap turned = rectangularRoom(80, 60, 0.05, 1.0, -2.0, yaw);
  sp::ScanSimulatorConfig config;
  config.beams = 72;
  const sp::ScanSimulator sim_flat = makeSimulator(flat, config);
  const sp::ScanSimulator sim_turned = makeSimulator(turned, config);
  // The same local pose (1.3, 1.1, 0.4) expressed in the rotated map's world frame.
  const double lx = 1.3;
  const double ly = 1.1;
  const double wx = 1.0 + std::cos(yaw) * lx - std::sin(yaw) * ly;
  const double wy = -2.0 + std::sin(yaw) * lx + std::cos(yaw) * ly;
  sp::LaserScan a;
  sp::LaserScan b;
  sim_flat.simulate(lx, ly, 0.4, nullptr, &a);
  sim_turned.simulate(wx, wy, 0.4 + yaw, nullptr, &b);
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    ASSERT_NEAR(a.ranges[i], b.ranges[i], 1e-5) << "beam " << i;
  }
  int col = -1;
  int row = -1;
  ASSERT_TRUE(turned.worldToCell(wx, wy, &col, &row));
  EXPECT_EQ(col, 26);           // floor(1.3 / 0.05)
  EXPECT_EQ(row, 60 - 1 - 22);  // floor(1.1 / 0.05) = 22 cells up from the bottom
}

TEST(ScanSimulator, BeamGeometryDefaultsAndMatchingARealScan)
{
  sp::ScanSimulatorConfig c;
  EXPECT_DOUBLE_EQ(c.effectiveAngleMin(), -PI);
  EXPECT_DOUBLE_EQ(c.effectiveAngleIncrement(), 2.0 * PI / 360.0);  // full circle: no duplicated beam
  c.fov = PI;
  c.beams = 181;
  EXPECT_DOUBLE_EQ(c.effectiveAngleMin(), -PI / 2);
  EXPECT_DOUBLE_EQ(c.effectiveAngleIncrement(), PI / 180.0);  // first beam at -90, last at +90 degrees
  c.angle_min = -1.0;
  EXPECT_DOUBLE_EQ(c.effectiveAngleMin(), -1.0);

  // Intel's SICK: 180 beams, 1 degree apart, from -90 to +89 degrees, range_max 80.
  sp::LaserScan intel;
  intel.angle_min = -PI / 2;
  intel.angle_increment = PI / 180.0;
  intel.range_max = 80.0;
  intel.ranges.assign(180, 1.0f);
  const sp::ScanSimulatorConfig m = sp::ScanSimulatorConfig::matching(intel, 20.0);
  EXPECT_EQ(m.beams, 180);
  EXPECT_DOUBLE_EQ(m.effectiveAngleMin(), -PI / 2);
  EXPECT_DOUBLE_EQ(m.effectiveAngleIncrement(), PI / 180.0);
  EXPECT_DOUBLE_EQ(m.max_range, 20.0);
  EXPECT_DOUBLE_EQ(sp::ScanSimulatorConfig::matching(intel).max_range, 80.0);
  std::string error;
  EXPECT_TRUE(m.validate(&error)) << error;

  const sp::LabelledMap map = rectangularRoom(80, 60, 0.05, -1.0, 2.0);
  sp::LaserScan sim;
  makeSimulator(map, m).simulate(0.0, 3.0, 0.0, nullptr, &sim);
  ASSERT_EQ(sim.size(), 180u);
  EXPECT_NEAR(sim.ranges[0], 0.95, 1e-6);   // beam 0 looks right (-90 degrees): the wall at y = 2.05
  EXPECT_NEAR(sim.ranges[90], 2.95, 1e-6);  // beam 90 looks ahead
}

TEST(ScanSimulator, RejectsInvalidConfigurations)
{
  const sp::LabelledMap map = rectangularRoom(10, 10, 0.1, 0.0, 0.0);
  std::string error;
  sp::ScanSimulator sim;
  sp::ScanSimulatorConfig c;
  c.beams = 0;
  EXPECT_FALSE(sim.setup(map, c, &error));
  EXPECT_NE(error.find("beams"), std::string::npos);
  c = sp::ScanSimulatorConfig();
  c.max_range = 0.0;
  EXPECT_FALSE(sim.setup(map, c, &error));
  EXPECT_NE(error.find("max_range"), std::string::npos);
  c = sp::ScanSimulatorConfig();
  c.fov = 7.0;
  EXPECT_FALSE(sim.setup(map, c, &error));
  c = sp::ScanSimulatorConfig();
  c.range_noise_sigma = -0.1;
  EXPECT_FALSE(sim.setup(map, c, &error));
  c = sp::ScanSimulatorConfig();
  c.range_min = 40.0;
  EXPECT_FALSE(sim.setup(map, c, &error));
  EXPECT_FALSE(sim.setup(sp::LabelledMap(), sp::ScanSimulatorConfig(), &error));
  EXPECT_FALSE(sim.ready());
  sp::NoReturnEncoding e = sp::NoReturnEncoding::RANGE_MAX;
  EXPECT_TRUE(sp::parseNoReturnEncoding("range_max+1.83", &e));
  EXPECT_EQ(e, sp::NoReturnEncoding::RANGE_MAX_PLUS_1_83);
  EXPECT_TRUE(sp::parseNoReturnEncoding(sp::toString(sp::NoReturnEncoding::POSITIVE_INFINITY), &e));
  EXPECT_EQ(e, sp::NoReturnEncoding::POSITIVE_INFINITY);
  EXPECT_FALSE(sp::parseNoReturnEncoding("81.83", &e));
}

TEST(ScanSimulator, SensorMountingOffsetMovesTheRayOrigin)
{
  const sp::LabelledMap map = rectangularRoom(80, 60, 0.05, -1.0, 2.0);
  sp::ScanSimulatorConfig mounted;
  mounted.beams = 45;
  mounted.sensor_x = 0.3;
  mounted.sensor_y = -0.1;
  mounted.sensor_yaw = 0.2;
  sp::ScanSimulatorConfig plain = mounted;
  plain.sensor_x = plain.sensor_y = plain.sensor_yaw = 0.0;
  const double x = 0.5;
  const double y = 3.5;
  const double th = 1.0;
  sp::LaserScan a;
  sp::LaserScan b;
  makeSimulator(map, mounted).simulate(x, y, th, nullptr, &a);
  makeSimulator(map, plain)
      .simulate(x + std::cos(th) * 0.3 + std::sin(th) * 0.1, y + std::sin(th) * 0.3 - std::cos(th) * 0.1, th + 0.2,
                nullptr, &b);
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    ASSERT_NEAR(a.ranges[i], b.ranges[i], 1e-5);
  }
}

TEST(ScanSimulator, RangeNoiseIsGaussianAndClipped)
{
  // 1000 beams within 0.001 rad straight at the east wall 1.5 m away.
  const sp::LabelledMap map = rectangularRoom(80, 60, 0.05, -1.0, 2.0);
  sp::ScanSimulatorConfig config;
  config.fov = 0.001;
  config.beams = 1000;
  config.range_noise_sigma = 0.03;
  const sp::ScanSimulator sim = makeSimulator(map, config);
  std::mt19937_64 rng(7);
  double sum = 0.0;
  double sum2 = 0.0;
  std::size_t n = 0;
  sp::LaserScan scan;
  for (int k = 0; k < 20; ++k)
  {
    sim.simulate(1.45, 3.0, 0.0, &rng, &scan);
    for (const float r : scan.ranges)
    {
      sum += r - 1.5;
      sum2 += (r - 1.5) * (r - 1.5);
      ++n;
    }
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::fabs(mean), 4.0 * 0.03 / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(sd, 0.03, 0.03 * 0.03);  // 20000 draws: the sd of the sd is ~0.5%

  // Without an rng there is no noise.
  sim.simulate(1.45, 3.0, 0.0, nullptr, &scan);
  EXPECT_NEAR(scan.ranges[500], 1.5, 1e-6);

  // Large noise near max range: every hit stays a valid return in [range_min, range_max).
  config.range_noise_sigma = 1.0;
  config.max_range = 1.6;
  config.range_min = 0.5;
  const sp::ScanSimulator wide = makeSimulator(map, config);
  std::size_t at_top = 0;
  std::size_t at_bottom = 0;
  wide.simulate(1.45, 3.0, 0.0, &rng, &scan);
  for (const float r : scan.ranges)
  {
    ASSERT_GE(r, 0.5f);
    ASSERT_LT(r, 1.6f);
    at_top += r > 1.599f ? 1 : 0;
    at_bottom += r == 0.5f ? 1 : 0;
  }
  EXPECT_GT(at_top, 300u);  // P(noise > 0.1 sigma) ~ 46%
  EXPECT_GT(at_bottom, 100u);
}

TEST(ScanSimulator, HitsCloserThanRangeMinAreReportedUnchanged)
{
  const sp::LabelledMap map = rectangularRoom(80, 60, 0.05, -1.0, 2.0);
  sp::ScanSimulatorConfig config;
  config.beams = 1;
  config.fov = 0.01;
  config.angle_min = 0.0;
  config.range_min = 0.2;
  config.range_noise_sigma = 0.05;
  std::mt19937_64 rng(1);
  sp::LaserScan scan;
  makeSimulator(map, config).simulate(2.85, 3.0, 0.0, &rng, &scan);
  EXPECT_NEAR(scan.ranges[0], 0.1, 1e-6);  // as a real scanner reports a too-close return: invalid, not clipped
}

TEST(ScanSimulator, SamplesOnlyFreeLabelledCellsWithClearance)
{
  const sp::LabelledMap map = twoRooms();
  sp::ScanSimulatorConfig config;
  config.beams = 36;
  const sp::ScanSimulator sim = makeSimulator(map, config);
  sp::SamplingOptions options;  // robot radius 0.2 m = 4 cells
  std::mt19937_64 rng(3);
  std::vector<sp::SimulatedSample> samples;
  std::string error;
  ASSERT_TRUE(sim.sampleLabelled(600, options, &rng, &samples, &error)) << error;
  ASSERT_EQ(samples.size(), 600u);
  std::map<int, int> seen;
  for (const sp::SimulatedSample& s : samples)
  {
    int col = -1;
    int row = -1;
    ASSERT_TRUE(map.worldToCell(s.x, s.y, &col, &row));
    ASSERT_EQ(map.state(col, row), sp::CellState::FREE);
    ASSERT_NE(map.classId(col, row), 0);
    ASSERT_EQ(map.classId(col, row), s.class_id);
    ASSERT_EQ(map.classNameOf(s.class_id), s.class_name);
    // Clearance = (centre distance to the nearest blocked cell centre - 0.5 cell) * res >= 0.2 m.
    ASSERT_GE((bruteCentreDistance(map, col, row) - 0.5) * 0.05, 0.2 - 1e-9);
    ASSERT_GE(s.theta, -PI);
    ASSERT_LT(s.theta, PI);
    ASSERT_EQ(s.scan.size(), 36u);
    ++seen[s.class_id];
  }
  // The 0.8 m doorway (centre clearance 0.375 m) is reachable; the unlabelled strip never is.
  EXPECT_GT(seen[2], 0);
  EXPECT_GT(seen[1], 0);
  EXPECT_GT(seen[4], 0);

  // Candidate counts by hand: the doorway is 16 rows x 2 cols; with a 4-cell radius the rows 26..33 qualify
  // (centre distance >= 4.5 cells to rows 21 and 38): 8 rows x 2 cols.
  const std::map<int, std::size_t> counts = sim.candidateCounts(options);
  ASSERT_EQ(counts.count(2), 1u);
  EXPECT_EQ(counts.at(2), 16u);
  sp::SamplingOptions wide = options;
  wide.robot_radius = 0.4;  // wider than half the doorway
  EXPECT_EQ(sim.candidateCounts(wide).count(2), 0u);
}

TEST(ScanSimulator, BalancedSamplingGivesEqualCountsPerClass)
{
  const sp::LabelledMap map = twoRooms();
  sp::ScanSimulatorConfig config;
  config.beams = 8;
  const sp::ScanSimulator sim = makeSimulator(map, config);
  sp::SamplingOptions options;
  options.balance_classes = true;
  std::mt19937_64 rng(11);
  std::vector<sp::SimulatedSample> samples;
  std::string error;
  ASSERT_TRUE(sim.sampleLabelled(301, options, &rng, &samples, &error)) << error;
  std::map<int, int> counts;
  for (const auto& s : samples)
  {
    ++counts[s.class_id];
  }
  EXPECT_EQ(counts[1], 101);  // 301 = 3 x 100 + 1: the lowest id gets the extra one
  EXPECT_EQ(counts[2], 100);
  EXPECT_EQ(counts[4], 100);
  // The classes are shuffled, not in blocks.
  EXPECT_NE(samples[0].class_id == samples[1].class_id && samples[1].class_id == samples[2].class_id &&
                samples[2].class_id == samples[3].class_id && samples[3].class_id == samples[4].class_id,
            true);

  options.class_ids = {2, 4};
  ASSERT_TRUE(sim.sampleLabelled(10, options, &rng, &samples, &error)) << error;
  counts.clear();
  for (const auto& s : samples)
  {
    ++counts[s.class_id];
  }
  EXPECT_EQ(counts[2], 5);
  EXPECT_EQ(counts[4], 5);
  EXPECT_EQ(counts.count(1), 0u);
}

TEST(ScanSimulator, ProportionalSamplingFollowsTheArea)
{
  const sp::LabelledMap map = twoRooms();
  sp::ScanSimulatorConfig config;
  config.beams = 4;
  const sp::ScanSimulator sim = makeSimulator(map, config);
  sp::SamplingOptions options;
  const std::map<int, std::size_t> cells = sim.candidateCounts(options);
  double total = 0.0;
  for (const auto& c : cells)
  {
    total += static_cast<double>(c.second);
  }
  std::mt19937_64 rng(5);
  std::vector<sp::SimulatedSample> samples;
  std::string error;
  const int n = 4000;
  ASSERT_TRUE(sim.sampleLabelled(n, options, &rng, &samples, &error)) << error;
  std::map<int, int> counts;
  for (const auto& s : samples)
  {
    ++counts[s.class_id];
  }
  for (const auto& c : cells)
  {
    const double p = static_cast<double>(c.second) / total;
    const double sd = std::sqrt(n * p * (1.0 - p));
    EXPECT_NEAR(counts[c.first], n * p, 4.0 * sd + 1.0) << "class " << c.first;
  }
}

TEST(ScanSimulator, SamplingIsDeterministicForASeed)
{
  const sp::LabelledMap map = twoRooms();
  sp::SamplingConfig config;
  config.sensor.beams = 30;
  config.sensor.range_noise_sigma = 0.02;
  config.sensor.seed = 99;
  std::string error;
  const auto a = sp::sampleLabelled(map, 50, config, &error);
  const auto b = sp::sampleLabelled(map, 50, config, &error);
  std::mt19937_64 rng(99);
  const auto c = sp::sampleLabelled(map, 50, config, &rng, &error);
  config.sensor.seed = 100;
  const auto d = sp::sampleLabelled(map, 50, config, &error);
  ASSERT_EQ(a.size(), 50u);
  ASSERT_EQ(b.size(), 50u);
  ASSERT_EQ(c.size(), 50u);
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    ASSERT_EQ(a[i].x, b[i].x);
    ASSERT_EQ(a[i].y, c[i].y);
    ASSERT_EQ(a[i].theta, b[i].theta);
    ASSERT_EQ(a[i].scan.ranges, b[i].scan.ranges);
    ASSERT_EQ(a[i].scan.ranges, c[i].scan.ranges);
  }
  EXPECT_NE(a[0].x, d[0].x);
}

TEST(ScanSimulator, SamplingReportsImpossibleRequests)
{
  const sp::LabelledMap map = twoRooms();
  const sp::ScanSimulator sim = makeSimulator(map, sp::ScanSimulatorConfig());
  std::mt19937_64 rng(1);
  std::vector<sp::SimulatedSample> samples;
  std::string error;
  sp::SamplingOptions options;
  options.robot_radius = 5.0;
  EXPECT_FALSE(sim.sampleLabelled(10, options, &rng, &samples, &error));
  EXPECT_NE(error.find("clearance"), std::string::npos);
  options = sp::SamplingOptions();
  options.class_ids = {7};
  EXPECT_FALSE(sim.sampleLabelled(10, options, &rng, &samples, &error));
  EXPECT_NE(error.find("class id 7"), std::string::npos);
  EXPECT_FALSE(sim.sampleLabelled(10, sp::SamplingOptions(), nullptr, &samples, &error));
  EXPECT_TRUE(sim.sampleLabelled(0, sp::SamplingOptions(), &rng, &samples, &error));
  EXPECT_TRUE(samples.empty());
}

TEST(ScanSimulator, OffsetSensorIsNeverPlacedInsideAWall)
{
  const sp::LabelledMap map = twoRooms();
  sp::ScanSimulatorConfig config;
  config.beams = 4;
  config.sensor_x = 0.78;  // the MRPT robot's laser mounting, longer than the 0.2 m robot radius
  const sp::ScanSimulator sim = makeSimulator(map, config);
  std::mt19937_64 rng(2);
  std::vector<sp::SimulatedSample> samples;
  std::string error;
  ASSERT_TRUE(sim.sampleLabelled(300, sp::SamplingOptions(), &rng, &samples, &error)) << error;
  for (const auto& s : samples)
  {
    int col = -1;
    int row = -1;
    const bool inside = map.worldToCell(s.x + 0.78 * std::cos(s.theta), s.y + 0.78 * std::sin(s.theta), &col, &row);
    ASSERT_TRUE(inside);
    ASSERT_EQ(map.state(col, row), sp::CellState::FREE);
  }
}

TEST(ScanSimulator, PortableRandomTransforms)
{
  std::mt19937_64 rng;  // default seed 5489; the standard fixes the first output
  std::mt19937_64 copy = rng;
  EXPECT_EQ(copy(), 14514284786278117030ULL);
  EXPECT_DOUBLE_EQ(sp::uniform01(&rng), static_cast<double>(14514284786278117030ULL >> 11) / 9007199254740992.0);
  std::vector<int> hist(7, 0);
  double sum = 0.0;
  double sum2 = 0.0;
  for (int i = 0; i < 70000; ++i)
  {
    const uint64_t k = sp::uniformIndex(&rng, 7);
    ASSERT_LT(k, 7u);
    ++hist[k];
    const double z = sp::standardNormal(&rng);
    sum += z;
    sum2 += z * z;
  }
  for (const int h : hist)
  {
    EXPECT_NEAR(h, 10000, 400);  // 4 sd
  }
  EXPECT_NEAR(sum / 70000.0, 0.0, 0.016);
  EXPECT_NEAR(sum2 / 70000.0, 1.0, 0.03);
}

TEST(ScanSimulator, RealIntelScansAgreeWithTheMapAtTheirPoses)
{
  const std::string data = dataDir();
  const std::string yaml = data + "/maps/ipa_vrf_intel/map.yaml";
  const std::string scans = data + "/scans/intel.scans.jsonl";
  if (!std::filesystem::exists(yaml) || !std::filesystem::exists(scans))
  {
    GTEST_SKIP() << "shared data not found under " << data << " (set SEMANTIC_PLACES_DATA)";
  }
  sp::LabelledMap map;
  std::string error;
  ASSERT_TRUE(sp::LabelledMap::load(yaml, &map, &error)) << error;
  sp::ScanSequence seq;
  ASSERT_TRUE(sp::readScanSequence(scans, &seq, &error)) << error;
  const sp::ScanSimulator sim = makeSimulator(map, sp::ScanSimulatorConfig::matching(seq.entries[0].scan, 20.0));
  // Fraction of real returns (< 20 m) that the simulator reproduces within 0.15 m, at the true pose and at a
  // pose with the map's y axis flipped (a wrong pixel convention).
  auto agreement = [&](bool flip)
  {
    std::size_t close = 0;
    std::size_t total = 0;
    sp::LaserScan s;
    for (const auto& e : seq.entries)
    {
      if (!e.pose || e.label == "unlabelled")
      {
        continue;
      }
      const double y = flip ? map.height() * map.resolution() - (*e.pose)[1] : (*e.pose)[1];
      sim.simulate((*e.pose)[0], y, flip ? -(*e.pose)[2] : (*e.pose)[2], nullptr, &s);
      for (std::size_t i = 0; i < s.size(); ++i)
      {
        if (e.scan.ranges[i] < 20.0f)
        {
          ++total;
          close += std::fabs(s.ranges[i] - e.scan.ranges[i]) < 0.15f ? 1 : 0;
        }
      }
    }
    return static_cast<double>(close) / static_cast<double>(total);
  };
  const double right = agreement(false);
  const double wrong = agreement(true);
  // Measured: 20.6% against under 7% for wrong frames (the drawing simplifies the building; see the README).
  EXPECT_GT(right, 0.17);
  EXPECT_GT(right, 2.5 * wrong);
}

TEST(ScanSimulator, RealColdMapDoorwaysCanBeSampled)
{
  const std::string yaml = dataDir() + "/maps/cold_stockholm_floor5/map.yaml";
  if (!std::filesystem::exists(yaml))
  {
    GTEST_SKIP() << "shared data not found: " << yaml;
  }
  sp::LabelledMap map;
  std::string error;
  ASSERT_TRUE(sp::LabelledMap::load(yaml, &map, &error)) << error;
  sp::ScanSimulatorConfig config;
  config.beams = 90;
  const sp::ScanSimulator sim = makeSimulator(map, config);
  sp::SamplingOptions options;
  options.balance_classes = true;
  const std::map<int, std::size_t> counts = sim.candidateCounts(options);
  ASSERT_EQ(counts.count(2), 1u);
  EXPECT_GT(counts.at(2), 1000u);  // doorway cells with 0.2 m clearance
  EXPECT_EQ(counts.size(), map.classes().size());
  std::mt19937_64 rng(4);
  std::vector<sp::SimulatedSample> samples;
  ASSERT_TRUE(sim.sampleLabelled(700, options, &rng, &samples, &error)) << error;
  std::map<int, int> per_class;
  for (const auto& s : samples)
  {
    ++per_class[s.class_id];
    int col = -1;
    int row = -1;
    ASSERT_TRUE(map.worldToCell(s.x, s.y, &col, &row));
    ASSERT_EQ(map.state(col, row), sp::CellState::FREE);
    ASSERT_EQ(map.classId(col, row), s.class_id);
  }
  EXPECT_EQ(per_class[2], 100);  // 7 classes x 100
}
