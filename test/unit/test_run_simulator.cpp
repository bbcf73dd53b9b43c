// Unit tests of the simulated robot runs (run_simulator.h): routes, odometry drift, laser, camera and depth camera.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "semantic_places/core/run_simulator.h"
#include "semantic_places/core/scan_simulator.h"
#include "semantic_places/core/world_generator.h"

using namespace semantic_places;

namespace
{
constexpr double PI = 3.14159265358979323846;

/**
 * A 10 x 6 m world at 0.05 m/cell, origin (0, 0): a corridor (room 0, x < 4.95) and an office (room 1, x > 5.10)
 * separated by a 0.15 m wall (x in [4.95, 5.10]) with a 1 m doorway at y in [2.5, 3.5] (door 0, centre (5.0, 3.0),
 * yaw 0 from the corridor into the office, hinge on the +y side). Outer walls 0.1 m. A desk (0.75 m) at
 * [9.0, 9.9] x [0.5, 1.5], a monitor in the office at (8.0, 3.0, 1.0), a plant in the corridor at (2.0, 1.0, 0.5).
 */
World twoRoomWorld(DoorState state)
{
  World w;
  const int cols = 200;
  const int rows = 120;
  w.resolution = 0.05;
  w.origin_x = 0.0;
  w.origin_y = 0.0;
  w.occupancy = cv::Mat(rows, cols, CV_8UC1, cv::Scalar(OCCUPANCY_FREE));
  w.labels = cv::Mat(rows, cols, CV_8UC1, cv::Scalar(0));
  w.wall_thickness = 0.15;
  w.classes = {{CLASS_CORRIDOR, "corridor"}, {CLASS_DOORWAY, "doorway"}, {CLASS_OFFICE, "office"}};
  auto setCell = [&](double x, double y, uint8_t occ)
  {
    int c = 0, r = 0;
    if (w.worldToCell(x, y, &c, &r))
    {
      w.occupancy.at<uint8_t>(r, c) = occ;
    }
  };
  for (int r = 0; r < rows; ++r)
  {
    for (int c = 0; c < cols; ++c)
    {
      double x = 0.0, y = 0.0;
      w.cellToWorld(c, r, &x, &y);
      const bool outer = x < 0.1 || x > 9.9 || y < 0.1 || y > 5.9;
      const bool wall = x > 4.95 && x < 5.10 && !(y > 2.5 && y < 3.5);
      const bool desk = x > 9.0 && x < 9.9 && y > 0.5 && y < 1.5;
      if (outer || wall || desk)
      {
        w.occupancy.at<uint8_t>(r, c) = OCCUPANCY_OCCUPIED;
      }
      else
      {
        w.labels.at<uint8_t>(r, c) = x < 4.95 ? CLASS_CORRIDOR : (x < 5.10 ? CLASS_DOORWAY : CLASS_OFFICE);
      }
    }
  }
  WorldRoom corridor;
  corridor.id = 0;
  corridor.class_id = CLASS_CORRIDOR;
  corridor.type = "corridor";
  corridor.outline = WorldRect{0.0, 0.0, 5.0, 6.0};
  corridor.interior = {WorldRect{0.1, 0.1, 4.95, 5.9}};
  corridor.door_ids = {0};
  WorldRoom office;
  office.id = 1;
  office.class_id = CLASS_OFFICE;
  office.type = "office";
  office.outline = WorldRect{5.0, 0.0, 10.0, 6.0};
  office.interior = {WorldRect{5.10, 0.1, 9.9, 5.9}};
  office.door_ids = {0};
  w.rooms = {corridor, office};
  WorldDoor d;
  d.id = 0;
  d.x = 5.0;
  d.y = 3.0;
  d.yaw = 0.0;
  d.width = 1.0;
  d.state = state;
  d.opening_angle = state == DoorState::OPEN ? PI / 2.0 : (state == DoorState::HALF_OPEN ? 1.0 : 0.0);
  d.hinge_side = 1;
  d.room_a = 0;
  d.room_b = 1;
  w.doors = {d};
  if (state == DoorState::CLOSED)
  {
    for (double y = 2.525; y < 3.5; y += 0.05)
    {
      setCell(5.025, y, OCCUPANCY_OCCUPIED);  // one cell column across the opening, as generateWorld() does
    }
  }
  else
  {
    PathPoint hinge, tip;
    doorLeafSegment(w, d, &hinge, &tip);
    for (double u = 0.0; u <= 1.0; u += 0.01)
    {
      setCell(hinge.x + u * (tip.x - hinge.x), hinge.y + u * (tip.y - hinge.y), OCCUPANCY_OCCUPIED);
    }
  }
  WorldFurniture desk;
  desk.kind = "desk";
  desk.rect = WorldRect{9.0, 0.5, 9.9, 1.5};
  desk.height = 0.75;
  desk.room_id = 1;
  w.furniture = {desk};
  WorldObject monitor;
  monitor.id = 0;
  monitor.type = "monitor";
  monitor.x = 8.0;
  monitor.y = 3.0;
  monitor.z = 1.0;
  monitor.room_id = 1;
  WorldObject plant;
  plant.id = 1;
  plant.type = "plant";
  plant.x = 2.0;
  plant.y = 1.0;
  plant.z = 0.5;
  plant.room_id = 0;
  w.objects = {monitor, plant};
  return w;
}

/// A quiet config for sensor tests: no laser noise, camera and depth on.
RunConfig sensorConfig()
{
  RunConfig c;
  c.scanner.range_noise_sigma = 0.0;
  c.camera = true;
  c.depth = true;
  return c;
}

RunSimulator makeSim(const World& world, const RunConfig& config)
{
  RunSimulator sim;
  std::string error;
  EXPECT_TRUE(sim.setup(world, config, &error)) << error;
  return sim;
}

/// The default generated building, made once.
const World& generatedWorld()
{
  static const World world = generateWorld(WorldConfig(), 1);
  return world;
}

/// Collects everything a run produces.
struct Collector : RunSink
{
  std::vector<OdometrySample> odometry;
  std::vector<ScanSample> scans;
  std::vector<CameraSample> camera;
  std::vector<DepthSample> depth;
  std::vector<double> progress;
  bool onOdometry(const OdometrySample& s, std::string* /*error*/) override
  {
    odometry.push_back(s);
    return true;
  }
  bool onScan(const ScanSample& s, std::string* /*error*/) override
  {
    scans.push_back(s);
    return true;
  }
  bool onCamera(const CameraSample& s, std::string* /*error*/) override
  {
    camera.push_back(s);
    return true;
  }
  bool onDepth(const DepthSample& s, std::string* /*error*/) override
  {
    depth.push_back(s);
    return true;
  }
  void onProgress(double fraction) override
  {
    progress.push_back(fraction);
  }
};

Collector runOnce(const World& world, const RunConfig& config, RunSimulator* out = nullptr)
{
  RunSimulator sim;
  std::string error;
  EXPECT_TRUE(sim.setup(world, config, &error)) << error;
  Collector c;
  EXPECT_TRUE(sim.run(&c, &error)) << error;
  if (out != nullptr)
  {
    *out = sim;
  }
  return c;
}

int centreDepthPixel(const DepthCameraConfig& d)
{
  return static_cast<int>(std::lround(d.cx));
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------------
// Laser.

TEST(RunSimulator, ScanAtAPoseEqualsScanSimulator)
{
  const World w = twoRoomWorld(DoorState::OPEN);
  RunConfig config;  // the default scanner, 1 cm noise
  config.scanner.sensor_x = 0.12;
  RunSimulator sim = makeSim(w, config);
  cv::Mat states(w.occupancy.size(), CV_8UC1);
  for (int r = 0; r < states.rows; ++r)
  {
    for (int c = 0; c < states.cols; ++c)
    {
      states.at<uint8_t>(r, c) =
          static_cast<uint8_t>(w.occupancy.at<uint8_t>(r, c) == OCCUPANCY_FREE ? CellState::FREE : CellState::OCCUPIED);
    }
  }
  LabelledMap map;
  std::string error;
  ASSERT_TRUE(LabelledMap::create(states, w.labels, w.resolution, 0.0, 0.0, 0.0, w.classes, &map, &error)) << error;
  ScanSimulator direct;
  ASSERT_TRUE(direct.setup(map, config.scanner, &error)) << error;
  const Pose2D pose{3.0, 2.0, 0.4};
  std::mt19937_64 rng_a(7);
  std::mt19937_64 rng_b(7);
  LaserScan a, b;
  sim.scanAt(pose, &rng_a, &a);
  direct.simulate(pose.x, pose.y, pose.theta, &rng_b, &b);
  ASSERT_EQ(a.ranges.size(), 360u);
  EXPECT_EQ(a.ranges, b.ranges);
  EXPECT_DOUBLE_EQ(a.angle_min, b.angle_min);
  EXPECT_DOUBLE_EQ(a.range_max, 20.0);
  // Beam 180 looks along +x (angle 0) from the laser at x = 3.12: the wall face at 4.95 is 1.83 m away.
  LaserScan clean;
  sim.scanAt(pose, nullptr, &clean);
  const Pose2D ahead{3.0, 2.0, 0.0};
  sim.scanAt(ahead, nullptr, &clean);
  EXPECT_NEAR(clean.ranges[180], 1.83, 1e-4);
}

TEST(RunSimulator, RunScansAreTheScansAtTheTruePoseWithTheTrueLabel)
{
  RunConfig config;
  config.duration = 30.0;
  config.scanner.range_noise_sigma = 0.0;
  RunSimulator sim;
  const Collector c = runOnce(generatedWorld(), config, &sim);
  ASSERT_EQ(c.scans.size(), 300u);
  const World& w = generatedWorld();
  for (std::size_t i = 0; i < c.scans.size(); i += 7)
  {
    const ScanSample& s = c.scans[i];
    LaserScan expected;
    sim.scanAt(s.truth, nullptr, &expected);
    EXPECT_EQ(s.scan.ranges, expected.ranges) << "scan " << i;
    int col = 0, row = 0;
    ASSERT_TRUE(w.worldToCell(s.truth.x, s.truth.y, &col, &row));
    const int id = w.labels.at<uint8_t>(row, col);
    EXPECT_EQ(s.class_id, id);
    EXPECT_EQ(s.label, id == 0 ? std::string("unlabelled") : w.classes.at(id));
    EXPECT_NEAR(s.t, 1000.0 + 0.1 * static_cast<double>(i), 1e-9);
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Routes.

TEST(RunSimulator, ClosedDoorIsAWallForThePlanner)
{
  std::vector<PathPoint> path;
  {
    RunSimulator open = makeSim(twoRoomWorld(DoorState::OPEN), RunConfig());
    ASSERT_TRUE(open.planPath(2.0, 3.0, 8.0, 2.0, &path));
    // The route crosses the wall line inside the opening.
    bool through_gap = false;
    for (std::size_t k = 0; k + 1 < path.size(); ++k)
    {
      const PathPoint& a = path[k];
      const PathPoint& b = path[k + 1];
      if ((a.x - 5.0) * (b.x - 5.0) <= 0.0 && a.x != b.x)
      {
        const double y = a.y + (5.0 - a.x) / (b.x - a.x) * (b.y - a.y);
        through_gap = y > 2.5 + 0.3 && y < 3.5 - 0.3;  // at least robot_radius + margin from the jambs
      }
    }
    EXPECT_TRUE(through_gap);
  }
  RunSimulator closed = makeSim(twoRoomWorld(DoorState::CLOSED), RunConfig());
  EXPECT_FALSE(closed.planPath(2.0, 3.0, 8.0, 2.0, &path));
  EXPECT_TRUE(closed.planPath(2.0, 3.0, 3.0, 5.0, &path));
}

TEST(RunSimulator, PlannedRoutesKeepTheInflatedClearance)
{
  RunConfig config;
  RunSimulator sim = makeSim(generatedWorld(), config);
  const World& w = generatedWorld();
  const double inflation = config.motion.robot_radius + config.motion.planning_margin;
  const Pose2D start = sim.startPose();
  int planned = 0;
  int via_doorway = 0;
  for (std::size_t r = 1; r < w.rooms.size() && planned < 12; r += 7)
  {
    const WorldRect& in = w.rooms[r].interior[0];
    const double gx = 0.5 * (in.x_min + in.x_max);
    const double gy = 0.5 * (in.y_min + in.y_max);
    std::vector<PathPoint> path;
    if (!sim.traversable(gx, gy) || !sim.planPath(start.x, start.y, gx, gy, &path))
    {
      continue;
    }
    ++planned;
    bool doorway = false;
    for (std::size_t k = 0; k + 1 < path.size(); ++k)
    {
      const double len = std::hypot(path[k + 1].x - path[k].x, path[k + 1].y - path[k].y);
      for (double u = 0.0; u <= len; u += 0.01)
      {
        const double x = path[k].x + (path[k + 1].x - path[k].x) * u / std::max(len, 1e-9);
        const double y = path[k].y + (path[k + 1].y - path[k].y) * u / std::max(len, 1e-9);
        ASSERT_GE(sim.clearance(x, y), inflation - 0.5 * w.resolution - 1e-9)
            << "room " << r << " at " << x << ", " << y;
        int col = 0, row = 0;
        w.worldToCell(x, y, &col, &row);
        doorway = doorway || w.labels.at<uint8_t>(row, col) == CLASS_DOORWAY;
      }
    }
    via_doorway += doorway ? 1 : 0;
  }
  EXPECT_GE(planned, 5);
  EXPECT_EQ(via_doorway, planned);  // the start is in the corridor, every goal in a room
}

TEST(RunSimulator, RobotVisitsRoomsThroughDoorwaysAndStops)
{
  RunConfig config;
  config.duration = 240.0;
  config.motion.stop_probability = 1.0;
  RunSimulator sim;
  const Collector c = runOnce(generatedWorld(), config, &sim);
  const RunStatistics& st = sim.statistics();
  ASSERT_EQ(c.odometry.size(), 4800u);
  ASSERT_EQ(c.scans.size(), 2400u);
  EXPECT_GE(st.rooms_visited.size(), 3u);
  EXPECT_GE(st.room_changes, 3);
  EXPECT_GE(st.goals_reached, 2);
  EXPECT_GT(st.distance, 50.0);  // at most 0.5 m/s
  EXPECT_LE(st.distance, 0.5 * 240.0);
  // The body never touches an obstacle.
  EXPECT_GE(st.min_clearance, config.motion.robot_radius);
  for (const auto& o : c.odometry)
  {
    ASSERT_GE(sim.clearance(o.truth.x, o.truth.y), config.motion.robot_radius) << "t " << o.t;
  }
  // Scans in doorways, and stationary periods of >= 2 s (the shortest stop) with the pose exactly unchanged.
  std::size_t doorway_scans = 0;
  for (const auto& s : c.scans)
  {
    doorway_scans += s.label == "doorway" ? 1 : 0;
  }
  EXPECT_GT(doorway_scans, 5u);
  EXPECT_GE(st.stops, 2);
  double longest = 0.0;
  double run = 0.0;
  double speed_max = 0.0;
  for (std::size_t i = 1; i < c.odometry.size(); ++i)
  {
    const Pose2D& a = c.odometry[i - 1].truth;
    const Pose2D& b = c.odometry[i].truth;
    run = (a.x == b.x && a.y == b.y && a.theta == b.theta) ? run + 0.05 : 0.0;
    longest = std::max(longest, run);
    speed_max = std::max(speed_max, std::hypot(b.x - a.x, b.y - a.y) / 0.05);
  }
  EXPECT_GE(longest, 1.9);
  EXPECT_LE(speed_max, config.motion.max_linear_speed + 1e-6);
  EXPECT_GT(st.stationary_time, 2.0);
  // Progress in tenths.
  ASSERT_EQ(c.progress.size(), 10u);
  EXPECT_DOUBLE_EQ(c.progress.back(), 1.0);
}

TEST(RunSimulator, RobotLooksAroundOnceInEachRoomWhenAsked)
{
  // Full circles on the spot, found in the scans' true poses: counter-clockwise runs with the position unchanged
  // (a turn to a heading after the circle may go either way, so each run ends at a clockwise step).
  // Returns the room of each.
  auto fullCircles = [](const Collector& c)
  {
    std::vector<int> rooms;
    double turned = 0.0;
    for (std::size_t i = 1; i <= c.scans.size(); ++i)
    {
      const ScanSample* a = &c.scans[i - 1];
      const double step =
          i < c.scans.size() ? std::remainder(c.scans[i].truth.theta - a->truth.theta, 2.0 * M_PI) : 0.0;
      const bool still =
          i < c.scans.size() && std::hypot(c.scans[i].truth.x - a->truth.x, c.scans[i].truth.y - a->truth.y) < 1e-9;
      if (still && step >= 0.0)
      {
        turned += step;
        continue;
      }
      if (turned > 2.0 * M_PI - 0.05)
      {
        rooms.push_back(a->room_id);
      }
      turned = 0.0;
    }
    return rooms;
  };
  RunConfig config;
  config.duration = 240.0;
  RunSimulator plain_sim;
  const Collector plain = runOnce(generatedWorld(), config, &plain_sim);
  config.motion.look_around = true;
  RunSimulator sim;
  const Collector looking = runOnce(generatedWorld(), config, &sim);
  EXPECT_TRUE(fullCircles(plain).empty());  // a turn at a goal is to a heading, at most half a circle
  EXPECT_EQ(plain_sim.statistics().look_arounds, 0);
  const std::vector<int> rooms = fullCircles(looking);
  EXPECT_GE(rooms.size(), 2u);
  EXPECT_EQ(static_cast<int>(rooms.size()), sim.statistics().look_arounds);
  // In rooms, not the corridor (room 0), and once per room.
  for (const int r : rooms)
  {
    EXPECT_GT(r, 0);
  }
  EXPECT_EQ(std::set<int>(rooms.begin(), rooms.end()).size(), rooms.size());
}

TEST(RunSimulator, SameSeedSameRunOtherSensorsDoNotChangeIt)
{
  RunConfig config;
  config.duration = 40.0;
  const Collector a = runOnce(generatedWorld(), config);
  const Collector b = runOnce(generatedWorld(), config);
  RunConfig with_camera = config;
  with_camera.camera = true;
  const Collector c = runOnce(generatedWorld(), with_camera);
  RunConfig other = config;
  other.seed = 2;
  const Collector d = runOnce(generatedWorld(), other);
  ASSERT_EQ(a.scans.size(), b.scans.size());
  ASSERT_EQ(a.scans.size(), c.scans.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i)
  {
    ASSERT_EQ(a.scans[i].scan.ranges, b.scans[i].scan.ranges);
    ASSERT_EQ(a.scans[i].scan.ranges, c.scans[i].scan.ranges);
    ASSERT_EQ(a.scans[i].truth.x, c.scans[i].truth.x);
    ASSERT_EQ(a.scans[i].odom.theta, b.scans[i].odom.theta);
  }
  EXPECT_FALSE(c.camera.empty());
  EXPECT_TRUE(a.camera.empty());
  EXPECT_NE(a.scans.back().truth.x, d.scans.back().truth.x);
}

TEST(RunSimulator, StartPoseIsUsedAndOdometryStartsAtZero)
{
  RunConfig config;
  config.duration = 5.0;
  config.has_start_pose = true;
  config.start_pose = Pose2D{2.0, 3.0, 0.5};
  const Collector c = runOnce(twoRoomWorld(DoorState::OPEN), config);
  ASSERT_FALSE(c.odometry.empty());
  EXPECT_DOUBLE_EQ(c.odometry[0].truth.x, 2.0);
  EXPECT_DOUBLE_EQ(c.odometry[0].truth.theta, 0.5);
  EXPECT_DOUBLE_EQ(c.odometry[0].odom.x, 0.0);
  EXPECT_DOUBLE_EQ(c.odometry[0].odom.theta, 0.0);
  EXPECT_DOUBLE_EQ(c.odometry[0].t, 1000.0);
  config.start_pose = Pose2D{5.02, 1.0, 0.0};  // inside the wall
  RunSimulator sim;
  std::string error;
  EXPECT_FALSE(sim.setup(twoRoomWorld(DoorState::OPEN), config, &error));
  EXPECT_NE(error.find("start_pose"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------------------------
// Odometry.

namespace
{
/// Final odometry errors of n straight 10 m drives (step metres per update) from (0, 0, 0).
void straightDrives(const OdometryNoiseConfig& noise, double step, int n, double* sd_along, double* sd_heading,
                    double* mean_along)
{
  std::mt19937_64 rng(11);
  double s1 = 0.0, s2 = 0.0, h2 = 0.0;
  for (int k = 0; k < n; ++k)
  {
    OdometrySimulator odo(noise);
    odo.reset(Pose2D());
    const int steps = static_cast<int>(std::lround(10.0 / step));
    for (int i = 1; i <= steps; ++i)
    {
      odo.advance(Pose2D{i * step, 0.0, 0.0}, &rng);
    }
    const double along = odo.pose().x - 10.0;
    s1 += along;
    s2 += along * along;
    h2 += odo.pose().theta * odo.pose().theta;
  }
  *mean_along = s1 / n;
  *sd_along = std::sqrt(s2 / n - (s1 / n) * (s1 / n));
  *sd_heading = std::sqrt(h2 / n);
}

}  // namespace

TEST(OdometrySimulator, DriftScalesWithTheConfiguredNoiseNotWithTheRate)
{
  OdometryNoiseConfig noise;
  noise.alpha1 = 0.0;
  noise.alpha2 = 2e-4;
  noise.alpha3 = 4e-4;
  noise.alpha4 = 0.0;
  double sd_along = 0.0, sd_heading = 0.0, mean = 0.0;
  straightDrives(noise, 0.02, 600, &sd_along, &sd_heading, &mean);
  // Straight motion: rot1 = rot2 = 0, var(trans) = alpha3 d, var(theta) = 2 alpha2 d (rot1 and rot2).
  EXPECT_NEAR(sd_along, std::sqrt(4e-4 * 10.0), 0.1 * std::sqrt(4e-4 * 10.0));
  EXPECT_NEAR(sd_heading, std::sqrt(2.0 * 2e-4 * 10.0), 0.1 * std::sqrt(2.0 * 2e-4 * 10.0));
  EXPECT_NEAR(mean, 0.0, 0.01);
  // Four times the alphas: twice the spread.
  OdometryNoiseConfig four = noise;
  four.alpha2 *= 4.0;
  four.alpha3 *= 4.0;
  double sd_along4 = 0.0, sd_heading4 = 0.0;
  straightDrives(four, 0.02, 600, &sd_along4, &sd_heading4, &mean);
  EXPECT_NEAR(sd_along4 / sd_along, 2.0, 0.3);
  EXPECT_NEAR(sd_heading4 / sd_heading, 2.0, 0.3);
  // Five times coarser updates: the same spread (variances linear in the increments).
  double sd_along_c = 0.0, sd_heading_c = 0.0;
  straightDrives(noise, 0.1, 600, &sd_along_c, &sd_heading_c, &mean);
  EXPECT_NEAR(sd_along_c / sd_along, 1.0, 0.15);
  EXPECT_NEAR(sd_heading_c / sd_heading, 1.0, 0.15);
}

TEST(OdometrySimulator, RotationNoiseAndBiases)
{
  OdometryNoiseConfig noise;
  noise.alpha1 = 5e-4;
  noise.alpha2 = 0.0;
  noise.alpha3 = 0.0;
  noise.alpha4 = 0.0;
  std::mt19937_64 rng(3);
  double h2 = 0.0;
  const int n = 800;
  for (int k = 0; k < n; ++k)
  {
    OdometrySimulator odo(noise);
    odo.reset(Pose2D());
    for (int i = 1; i <= 100; ++i)
    {
      odo.advance(Pose2D{0.0, 0.0, -PI + std::fmod(PI + i * (2.0 * PI) / 100.0, 2.0 * PI)}, &rng);
    }
    h2 += std::pow(std::remainder(odo.pose().theta, 2.0 * PI), 2);
    EXPECT_DOUBLE_EQ(odo.pose().x, 0.0);  // turning on the spot with alpha4 = 0 does not translate
  }
  // One full turn in place: rot1 = 0, var(theta) = alpha1 * 2 pi.
  EXPECT_NEAR(std::sqrt(h2 / n), std::sqrt(5e-4 * 2.0 * PI), 0.1 * std::sqrt(5e-4 * 2.0 * PI));
  // Noise-free with biases: a 2 % long translation, a 5 % strong rotation, exactly.
  OdometryNoiseConfig bias;
  bias.alpha1 = bias.alpha2 = bias.alpha3 = bias.alpha4 = 0.0;
  bias.translation_bias = 0.02;
  bias.rotation_bias = 0.05;
  OdometrySimulator odo(bias);
  odo.reset(Pose2D{5.0, 5.0, 1.0});
  odo.advance(Pose2D{5.0 + 10.0 * std::cos(1.0), 5.0 + 10.0 * std::sin(1.0), 1.0}, &rng);
  EXPECT_NEAR(odo.pose().x, 10.2, 1e-9);
  EXPECT_NEAR(odo.pose().y, 0.0, 1e-9);
  odo.advance(Pose2D{5.0 + 10.0 * std::cos(1.0), 5.0 + 10.0 * std::sin(1.0), 2.0}, &rng);
  EXPECT_NEAR(odo.pose().theta, 1.05, 1e-9);
  // Standing still draws nothing and changes nothing.
  std::mt19937_64 before = rng;
  odo.advance(Pose2D{5.0 + 10.0 * std::cos(1.0), 5.0 + 10.0 * std::sin(1.0), 2.0}, &rng);
  EXPECT_EQ(before(), rng());
}

TEST(RunSimulator, RunOdometryDriftsOnlyWithNoise)
{
  RunConfig config;
  config.duration = 60.0;
  config.odometry.alpha1 = config.odometry.alpha2 = config.odometry.alpha3 = config.odometry.alpha4 = 0.0;
  const Collector exact = runOnce(generatedWorld(), config);
  const Pose2D s = exact.odometry.front().truth;
  double worst = 0.0;
  for (const auto& o : exact.odometry)
  {
    // odom = start^-1 * truth
    const double dx = o.truth.x - s.x;
    const double dy = o.truth.y - s.y;
    const double ox = std::cos(s.theta) * dx + std::sin(s.theta) * dy;
    const double oy = -std::sin(s.theta) * dx + std::cos(s.theta) * dy;
    worst = std::max(worst, std::hypot(o.odom.x - ox, o.odom.y - oy));
  }
  EXPECT_LT(worst, 1e-6);
  config.odometry = OdometryNoiseConfig();
  const Collector noisy = runOnce(generatedWorld(), config);
  const Pose2D& a = noisy.odometry.back().odom;
  const Pose2D& b = exact.odometry.back().odom;
  EXPECT_GT(std::hypot(a.x - b.x, a.y - b.y), 1e-3);
  EXPECT_DOUBLE_EQ(noisy.odometry.back().truth.x, exact.odometry.back().truth.x);  // odometry never steers
}

// ---------------------------------------------------------------------------------------------------------------
// Camera.

TEST(RunSimulator, CameraSeesAnObjectThroughAnOpenDoorAtTheRightBearingAndRange)
{
  RunSimulator sim = makeSim(twoRoomWorld(DoorState::OPEN), sensorConfig());
  std::vector<SimulatedDetection> d;
  // Camera at (3.1, 2.6, 1.0) (mount x = 0.1): the monitor (8, 3, 1) is 4.9 m ahead, 0.4 m to the left; the line
  // of sight crosses the wall inside the opening.
  sim.detectAt(Pose2D{3.0, 2.6, 0.0}, nullptr, &d);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].type, "monitor");
  EXPECT_EQ(d[0].object_id, 0);
  EXPECT_NEAR(d[0].bearing, std::atan2(0.4, 4.9), 1e-9);
  EXPECT_NEAR(d[0].range, std::hypot(0.4, 4.9), 1e-9);
  // Turned by 0.3 rad to the left, the bearing drops by 0.3 (counter-clockwise positive).
  sim.detectAt(Pose2D{3.0, 2.6, 0.3}, nullptr, &d);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0].bearing, std::atan2(0.4, 4.9) - 0.3, 0.02);
  // Behind the wall: from (3, 1.4) the line of sight meets the wall below the opening.
  sim.detectAt(Pose2D{3.0, 1.4, 0.0}, nullptr, &d);
  EXPECT_TRUE(d.empty());
  // Facing away: out of the field of view.
  sim.detectAt(Pose2D{3.0, 2.6, PI}, nullptr, &d);
  EXPECT_TRUE(d.empty());
  // Out of range (6 m).
  sim.detectAt(Pose2D{1.5, 3.0, 0.0}, nullptr, &d);
  EXPECT_TRUE(d.empty());
}

TEST(RunSimulator, CameraDoesNotSeeThroughAClosedDoor)
{
  RunSimulator sim = makeSim(twoRoomWorld(DoorState::CLOSED), sensorConfig());
  std::vector<SimulatedDetection> d;
  sim.detectAt(Pose2D{3.0, 2.6, 0.0}, nullptr, &d);
  EXPECT_TRUE(d.empty());
  // Inside the office the monitor is visible (the plant is behind the camera).
  sim.detectAt(Pose2D{6.0, 3.0, 0.0}, nullptr, &d);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0].range, 1.9, 1e-9);
}

TEST(RunSimulator, CameraDoesNotSeeAWallObjectFromTheRoomBehindTheWall)
{
  // A fire extinguisher on the office side of the 0.15 m wall, 0.1 m in front of its face (x 5.10). From the
  // corridor the wall lies in the last occlusion_tolerance (0.3 m) of the line of sight, which is skipped for the
  // object's own support: a full-height wall there still blocks.
  World w = twoRoomWorld(DoorState::OPEN);
  WorldObject ext;
  ext.id = static_cast<int>(w.objects.size());
  ext.type = "fire_extinguisher";
  ext.x = 5.2;
  ext.y = 1.0;
  ext.z = 0.8;
  ext.yaw = 0.0;
  ext.room_id = 1;
  w.objects.push_back(ext);
  RunSimulator sim = makeSim(w, sensorConfig());
  ASSERT_GE(sim.config().camera_config.occlusion_tolerance, 0.25);  // the wall is within the skipped end
  std::vector<SimulatedDetection> d;
  sim.detectAt(Pose2D{3.0, 1.0, 0.0}, nullptr, &d);  // corridor, facing the wall
  for (const auto& det : d)
  {
    EXPECT_NE(det.type, "fire_extinguisher") << "seen through the wall";
  }
  sim.detectAt(Pose2D{7.5, 1.0, PI}, nullptr, &d);  // in the office, facing it
  bool seen = false;
  for (const auto& det : d)
  {
    seen = seen || det.type == "fire_extinguisher";
  }
  EXPECT_TRUE(seen);
}

TEST(RunSimulator, CameraReportsFurnitureListedAsObjects)
{
  // The desk [9.0, 9.9] x [0.5, 1.5], 0.75 m: with addFurnitureObjects() it is an object at the centre of its top.
  World w = twoRoomWorld(DoorState::OPEN);
  std::string error;
  ASSERT_TRUE(addFurnitureObjects({"desk"}, &w, nullptr, &error)) << error;
  RunSimulator sim = makeSim(w, sensorConfig());
  std::vector<SimulatedDetection> d;
  sim.detectAt(Pose2D{6.9, 1.0, 0.0}, nullptr, &d);  // camera at (7.0, 1.0, 1.0), 2.45 m before the top's centre
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].type, "desk");
  EXPECT_EQ(d[0].object_id, 2);
  EXPECT_NEAR(d[0].range, 2.45, 1e-9);
  EXPECT_NEAR(d[0].bearing, 0.0, 1e-9);
}

TEST(RunSimulator, CameraMissesFalseAlarmsAndNoise)
{
  RunConfig config = sensorConfig();
  config.camera_config.miss_rate = 0.2;
  config.camera_config.false_alarm_rate = 0.5;
  RunSimulator sim = makeSim(twoRoomWorld(DoorState::OPEN), config);
  std::mt19937_64 rng(5);
  int hits = 0, false_alarms = 0;
  double sum_b = 0.0, sum_b2 = 0.0;
  const int n = 3000;
  const double truth = std::atan2(0.4, 4.9);
  std::vector<SimulatedDetection> d;
  for (int i = 0; i < n; ++i)
  {
    sim.detectAt(Pose2D{3.0, 2.6, 0.0}, &rng, &d);
    for (const auto& x : d)
    {
      if (x.object_id == 0)
      {
        ++hits;
        sum_b += x.bearing - truth;
        sum_b2 += (x.bearing - truth) * (x.bearing - truth);
        EXPECT_GE(x.score, 0.01);
        EXPECT_LE(x.score, 1.0);
      }
      else
      {
        ASSERT_EQ(x.object_id, -1);
        ++false_alarms;
        EXPECT_TRUE(x.type == "monitor" || x.type == "plant") << x.type;
        EXPECT_LE(std::fabs(x.bearing), 0.5 * config.camera_config.fov);
      }
    }
  }
  EXPECT_NEAR(static_cast<double>(hits) / n, 0.8, 0.03);
  EXPECT_NEAR(static_cast<double>(false_alarms) / n, 0.5, 0.05);
  EXPECT_NEAR(std::sqrt(sum_b2 / hits), config.camera_config.bearing_noise, 0.002);
  EXPECT_NEAR(sum_b / hits, 0.0, 0.002);
}

// ---------------------------------------------------------------------------------------------------------------
// Depth camera.

TEST(RunSimulator, DepthOfAFlatWallIsItsDistance)
{
  RunConfig config = sensorConfig();
  RunSimulator sim = makeSim(twoRoomWorld(DoorState::OPEN), config);
  const DepthCameraConfig& dc = config.depth_config;
  DepthImage im;
  // Camera at x = 3.1 facing +x: the wall face at x = 4.95 is 1.85 m ahead (optical z) for every pixel on it.
  sim.depthAt(Pose2D{3.0, 1.5, 0.0}, nullptr, &im);
  ASSERT_EQ(im.width, 320);
  ASSERT_EQ(im.height, 240);
  for (int v = 0; v < im.height; v += 7)
  {
    for (int u = 110; u < 210; u += 3)
    {
      ASSERT_NEAR(im.depth(u, v), 1.85, 1e-5) << u << ", " << v;
    }
  }
  // Optical frame: x right, y down.
  const std::size_t k = 3 * (static_cast<std::size_t>(200) * 320 + 300);
  EXPECT_NEAR(im.xyz[k], (300 - dc.cx) / dc.fx * 1.85, 1e-5);
  EXPECT_NEAR(im.xyz[k + 1], (200 - dc.cy) / dc.fy * 1.85, 1e-5);
  // With noise: sigma = 1.5e-3 z^2, about 1 % dropout.
  std::mt19937_64 rng(9);
  double s1 = 0.0, s2 = 0.0;
  int n = 0, missing = 0;
  for (int frame = 0; frame < 3; ++frame)
  {
    sim.depthAt(Pose2D{3.0, 1.5, 0.0}, &rng, &im);
    for (int v = 0; v < im.height; ++v)
    {
      for (int u = 110; u < 210; ++u)
      {
        const float z = im.depth(u, v);
        if (std::isnan(z))
        {
          ++missing;
          continue;
        }
        s1 += z - 1.85;
        s2 += (z - 1.85) * (z - 1.85);
        ++n;
      }
    }
  }
  const double sigma = 1.5e-3 * 1.85 * 1.85;
  EXPECT_NEAR(std::sqrt(s2 / n), sigma, 0.05 * sigma);
  EXPECT_NEAR(s1 / n, 0.0, 0.1 * sigma);
  EXPECT_NEAR(static_cast<double>(missing) / (n + missing), 0.01, 0.003);
}

TEST(RunSimulator, DepthClosedLeafVersusOpenDoorway)
{
  RunConfig config = sensorConfig();
  const DepthCameraConfig& dc = config.depth_config;
  const int uc = centreDepthPixel(dc);
  const int vc = static_cast<int>(std::lround(dc.cy));
  RunSimulator closed = makeSim(twoRoomWorld(DoorState::CLOSED), config);
  RunSimulator open = makeSim(twoRoomWorld(DoorState::OPEN), config);
  DepthImage a, b;
  const Pose2D facing_door{3.0, 3.0, 0.0};  // camera at 3.1, the leaf cells at x in [5.0, 5.05]
  closed.depthAt(facing_door, nullptr, &a);
  open.depthAt(facing_door, nullptr, &b);
  EXPECT_NEAR(a.depth(uc, vc), 1.9, 1e-5);
  EXPECT_TRUE(std::isnan(b.depth(uc, vc)));  // through the doorway: the office wall is 6.8 m away
  // The bottom row: the floor of the office behind the open door, the leaf of the closed one.
  const double g = (239 - dc.cy) / dc.fy;  // downward slope per metre of depth
  EXPECT_NEAR(b.depth(uc, 239), 1.0 / g, 1e-5);
  EXPECT_NEAR(a.depth(uc, 239), 1.9, 1e-5);
  // The jambs: left and right of the opening the wall face (4.95) is hit.
  EXPECT_NEAR(b.depth(uc + 100, vc), 1.85, 1e-5);
  // From farther back the top rows see the lintel (2.05 .. 2.8 m) over the open doorway.
  open.depthAt(Pose2D{1.0, 3.0, 0.0}, nullptr, &b);
  EXPECT_NEAR(b.depth(uc, 0), 3.85, 1e-5);
  EXPECT_TRUE(std::isnan(b.depth(uc, vc)));
}

TEST(RunSimulator, DepthSeesTheOpenLeafRotatedAboutItsHinge)
{
  RunConfig config = sensorConfig();
  RunSimulator sim = makeSim(twoRoomWorld(DoorState::OPEN), config);
  PathPoint hinge, tip;
  const World w = twoRoomWorld(DoorState::OPEN);
  doorLeafSegment(w, w.doors[0], &hinge, &tip);
  // Open: the leaf stands perpendicular to the wall, along the +y jamb, into the office.
  EXPECT_NEAR(hinge.x, 5.125, 1e-9);
  EXPECT_NEAR(hinge.y, 3.525, 1e-9);
  EXPECT_NEAR(tip.x, 6.125, 1e-9);
  EXPECT_NEAR(tip.y, 3.525, 1e-9);
  DepthImage im;
  // Camera at (5.6, 4.7) looking down -y: the leaf plane y = 3.525 is 1.175 m ahead.
  sim.depthAt(Pose2D{5.6, 4.8, -PI / 2.0}, nullptr, &im);
  const int uc = centreDepthPixel(config.depth_config);
  const int vc = static_cast<int>(std::lround(config.depth_config.cy));
  EXPECT_NEAR(im.depth(uc, vc), 1.175, 1e-5);
  EXPECT_NEAR(im.depth(60, 0), 1.175, 1e-5);  // 0.41 m to the left (+x) and 0.49 m up: still on the leaf
  // Half-open by 1 rad: the tip swings towards the opening.
  World half = twoRoomWorld(DoorState::HALF_OPEN);
  doorLeafSegment(half, half.doors[0], &hinge, &tip);
  EXPECT_NEAR(tip.x, 5.125 + std::sin(1.0), 1e-9);
  EXPECT_NEAR(tip.y, 3.525 - std::cos(1.0), 1e-9);
}

TEST(RunSimulator, DepthSeesFurnitureFrontAndTop)
{
  RunConfig config = sensorConfig();
  RunSimulator sim = makeSim(twoRoomWorld(DoorState::OPEN), config);
  const DepthCameraConfig& dc = config.depth_config;
  DepthImage im;
  // Camera at (8.3, 1.0, 1.0) facing the desk [9.0, 9.9] x [0.5, 1.5], 0.75 m high, 0.7 m ahead.
  sim.depthAt(Pose2D{8.2, 1.0, 0.0}, nullptr, &im);
  const int uc = centreDepthPixel(dc);
  // Row 230 passes x = 9.0 at 1 - 0.7 * 110.5 / 285 = 0.73 m: the front face.
  EXPECT_NEAR(im.depth(uc, 230), 0.7, 1e-5);
  // Row 205 passes x = 9.0 at 0.79 m and comes down to the top (0.75 m) at depth 0.25 / (85.5 / 285).
  EXPECT_NEAR(im.depth(uc, 205), 0.25 / ((205 - dc.cy) / dc.fy), 1e-5);
  // From 1.9 m away the top would be seen at more than 75 degrees incidence: no return, the front face instead.
  sim.depthAt(Pose2D{7.0, 1.0, 0.0}, nullptr, &im);
  EXPECT_NEAR(im.depth(uc, 200), 1.9, 1e-5);
  EXPECT_TRUE(std::isnan(im.depth(uc, 150)));
}

TEST(RunSimulator, DepthFramesInARun)
{
  RunConfig config;
  config.duration = 3.0;
  config.depth = true;
  const Collector c = runOnce(generatedWorld(), config);
  ASSERT_EQ(c.depth.size(), 6u);  // 2 Hz
  std::size_t valid = 0;
  for (std::size_t k = 2; k < c.depth[0].image.xyz.size(); k += 3)
  {
    valid += std::isnan(c.depth[0].image.xyz[k]) ? 0 : 1;
  }
  EXPECT_GT(valid, 1000u);
  EXPECT_NEAR(c.depth[1].t - c.depth[0].t, 0.5, 1e-9);
}

// ---------------------------------------------------------------------------------------------------------------
// Config and world files.

TEST(RunConfig, YamlRoundTripAndErrors)
{
  RunConfig c;
  c.duration = 61.5;
  c.seed = 42;
  c.scanner.no_return = NoReturnEncoding::RANGE_MAX_PLUS_1_83;
  c.motion.stop_duration = WorldRange{1.0, 2.5};
  c.camera_config.false_alarm_types = {"person", "plant"};
  c.has_start_pose = true;
  c.start_pose = Pose2D{1.0, 2.0, 0.1};
  const std::string yaml = runConfigYaml(c);
  RunConfig back;
  std::string error;
  ASSERT_TRUE(parseRunConfig(yaml, &back, &error)) << error;
  EXPECT_EQ(runConfigYaml(back), yaml);
  EXPECT_EQ(back.seed, 42u);
  EXPECT_DOUBLE_EQ(back.motion.stop_duration.max, 2.5);
  EXPECT_TRUE(back.has_start_pose);
  EXPECT_TRUE(std::isnan(back.scanner.angle_min));
  EXPECT_TRUE(back.validate(&error)) << error;

  RunConfig keep;
  EXPECT_FALSE(parseRunConfig("motion: {max_speed: 1.0}\n", &keep, &error));
  EXPECT_NE(error.find("motion.max_speed"), std::string::npos) << error;
  EXPECT_FALSE(parseRunConfig("scanner: {no_return: never}\n", &keep, &error));
  EXPECT_NE(error.find("scanner.no_return"), std::string::npos) << error;
  EXPECT_DOUBLE_EQ(keep.duration, 600.0);  // unchanged on failure
  ASSERT_TRUE(parseRunConfig("duration: 10\nmotion: {max_linear_speed: 0.3}\n", &keep, &error)) << error;
  EXPECT_DOUBLE_EQ(keep.motion.max_linear_speed, 0.3);
  keep.camera_config.fov = 4.0;
  EXPECT_FALSE(keep.validate(&error));
  EXPECT_EQ(error.rfind("camera_config.fov", 0), 0u) << error;
}

TEST(ReadWorld, ReadsWhatWriteWorldWrote)
{
  const World& w = generatedWorld();
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("test_run_simulator_world_" + std::to_string(::getpid()))).string();
  std::string error;
  ASSERT_TRUE(writeWorld(w, dir, &error)) << error;
  World back;
  ASSERT_TRUE(readWorld(dir, &back, &error)) << error;
  EXPECT_EQ(cv::countNonZero(back.occupancy != w.occupancy), 0);
  EXPECT_EQ(cv::countNonZero(back.labels != w.labels), 0);
  ASSERT_EQ(back.doors.size(), w.doors.size());
  ASSERT_EQ(back.rooms.size(), w.rooms.size());
  ASSERT_EQ(back.objects.size(), w.objects.size());
  ASSERT_EQ(back.furniture.size(), w.furniture.size());
  for (std::size_t i = 0; i < w.doors.size(); ++i)
  {
    EXPECT_EQ(back.doors[i].state, w.doors[i].state);
    EXPECT_NEAR(back.doors[i].x, w.doors[i].x, 1e-3);
    EXPECT_NEAR(back.doors[i].opening_angle, w.doors[i].opening_angle, 1e-4);
    EXPECT_EQ(back.doors[i].hinge_side, w.doors[i].hinge_side);
  }
  EXPECT_EQ(back.objects.back().type, w.objects.back().type);
  EXPECT_NEAR(back.objects.back().z, w.objects.back().z, 1e-3);
  EXPECT_EQ(back.rooms.back().interior.size(), w.rooms.back().interior.size());
  EXPECT_NEAR(back.wall_thickness, w.wall_thickness, 1e-3);
  EXPECT_EQ(back.classes, w.classes);
  // A missing file is named.
  std::filesystem::remove(std::filesystem::path(dir) / "doors.yaml");
  EXPECT_FALSE(readWorld(dir, &back, &error));
  EXPECT_NE(error.find("doors.yaml"), std::string::npos) << error;
  std::filesystem::remove_all(dir);
}
