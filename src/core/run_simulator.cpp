/**
 * @file run_simulator.cpp
 * @brief Simulated robot runs: world loading, route planning and following, odometry drift, laser, camera and
 *        depth camera (see run_simulator.h).
 */
#include "semantic_places/core/run_simulator.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace semantic_places
{
namespace
{
constexpr double PI = 3.14159265358979323846;
constexpr double TWO_PI = 2.0 * PI;
constexpr double INF = std::numeric_limits<double>::infinity();
constexpr float NAN_F = std::numeric_limits<float>::quiet_NaN();

/// Wraps an angle into [-pi, pi).
double wrapAngle(double a)
{
  a = std::fmod(a + PI, TWO_PI);
  if (a < 0.0)
  {
    a += TWO_PI;
  }
  return a - PI;
}

double clampValue(double v, double lo, double hi)
{
  return std::min(hi, std::max(lo, v));
}

/// SplitMix64 finaliser: decorrelates the per-purpose seeds derived from one run seed.
uint64_t splitMix64(uint64_t x)
{
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Random streams of a run, one per purpose, so that switching a sensor on does not change the others.
enum StreamPurpose : uint64_t
{
  STREAM_START = 1,
  STREAM_MOTION = 2,
  STREAM_ODOMETRY = 3,
  STREAM_LASER = 4,
  STREAM_CAMERA = 5,
  STREAM_DEPTH = 6
};

std::mt19937_64 makeStream(uint64_t seed, uint64_t purpose)
{
  return std::mt19937_64(splitMix64(splitMix64(seed) ^ (purpose * 0xD1B54A32D192ED03ULL)));
}

double uniformIn(std::mt19937_64* rng, const WorldRange& r)
{
  return r.min + (r.max - r.min) * uniform01(rng);
}

/// Poisson sample by Knuth's product of uniforms (small means only).
int poisson(std::mt19937_64* rng, double mean)
{
  if (!(mean > 0.0))
  {
    return 0;
  }
  const double limit = std::exp(-mean);
  double p = uniform01(rng);
  int k = 0;
  while (p > limit && k < 1000)
  {
    p *= uniform01(rng);
    ++k;
  }
  return k;
}

/// Exact unicycle motion with constant (v, w) for dt seconds: a chord of length v dt sinc(w dt / 2) along the mean
/// heading (the usual v / w (sin - sin) form loses all precision for small w).
Pose2D integrateUnicycle(const Pose2D& p, double v, double w, double dt)
{
  const double half = 0.5 * w * dt;
  const double sinc = std::fabs(half) < 1e-4 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord = v * dt * sinc;
  Pose2D q;
  q.x = p.x + chord * std::cos(p.theta + half);
  q.y = p.y + chord * std::sin(p.theta + half);
  q.theta = wrapAngle(p.theta + w * dt);
  return q;
}

double pointSegmentDistance(double px, double py, double ax, double ay, double bx, double by)
{
  const double dx = bx - ax;
  const double dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  double u = len2 > 0.0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0.0;
  u = clampValue(u, 0.0, 1.0);
  return std::hypot(px - ax - u * dx, py - ay - u * dy);
}

// ---------------------------------------------------------------------------------------------------------------
// Reading a world folder.

struct ReadError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

YAML::Node loadYamlFile(const std::string& path)
{
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
  {
    throw ReadError(path + ": no such file");
  }
  try
  {
    return YAML::LoadFile(path);
  }
  catch (const YAML::Exception& e)
  {
    throw ReadError(path + ": " + e.what());
  }
}

const YAML::Node child(const YAML::Node& node, const char* key, const std::string& where)
{
  const YAML::Node c = node[key];
  if (!c)
  {
    throw ReadError(where + ": missing key '" + key + "'");
  }
  return c;
}

double getDouble(const YAML::Node& node, const char* key, const std::string& where)
{
  try
  {
    return child(node, key, where).as<double>();
  }
  catch (const YAML::Exception&)
  {
    throw ReadError(where + ": '" + key + "' is not a number");
  }
}

int getInt(const YAML::Node& node, const char* key, const std::string& where)
{
  try
  {
    return child(node, key, where).as<int>();
  }
  catch (const YAML::Exception&)
  {
    throw ReadError(where + ": '" + key + "' is not an integer");
  }
}

std::string getString(const YAML::Node& node, const char* key, const std::string& where)
{
  try
  {
    return child(node, key, where).as<std::string>();
  }
  catch (const YAML::Exception&)
  {
    throw ReadError(where + ": '" + key + "' is not a string");
  }
}

bool getBool(const YAML::Node& node, const char* key, const std::string& where)
{
  try
  {
    return child(node, key, where).as<bool>();
  }
  catch (const YAML::Exception&)
  {
    throw ReadError(where + ": '" + key + "' is not a boolean");
  }
}

WorldRect toRect(const YAML::Node& node, const std::string& where)
{
  if (!node.IsSequence() || node.size() != 4)
  {
    throw ReadError(where + ": a rectangle must be [x_min, y_min, x_max, y_max]");
  }
  WorldRect r;
  try
  {
    r.x_min = node[0].as<double>();
    r.y_min = node[1].as<double>();
    r.x_max = node[2].as<double>();
    r.y_max = node[3].as<double>();
  }
  catch (const YAML::Exception&)
  {
    throw ReadError(where + ": a rectangle must hold four numbers");
  }
  return r;
}

YAML::Node listOf(const YAML::Node& root, const char* key, const std::string& path)
{
  const YAML::Node list = child(root, key, path);
  if (!list.IsSequence())
  {
    throw ReadError(path + ": '" + key + "' must be a list");
  }
  return list;
}

void readDoors(const std::string& path, World* world)
{
  const YAML::Node root = loadYamlFile(path);
  world->wall_thickness = getDouble(root, "wall_thickness", path);
  if (root["style"])
  {
    world->style = getString(root, "style", path);
  }
  if (root["layout"])
  {
    WorldLayout layout = WorldLayout::LOOP;
    if (parseWorldLayout(getString(root, "layout", path), &layout))
    {
      world->layout = layout;
    }
  }
  if (root["seed"])
  {
    try
    {
      world->seed = root["seed"].as<uint64_t>();
    }
    catch (const YAML::Exception&)
    {
      throw ReadError(path + ": 'seed' is not an unsigned integer");
    }
  }
  const YAML::Node list = listOf(root, "doors", path);
  for (std::size_t i = 0; i < list.size(); ++i)
  {
    const YAML::Node& n = list[i];
    const std::string where = path + ": doors[" + std::to_string(i) + "]";
    WorldDoor d;
    d.id = getInt(n, "id", where);
    if (d.id != static_cast<int>(i))
    {
      throw ReadError(where + ": id " + std::to_string(d.id) + " out of order");
    }
    d.x = getDouble(n, "x", where);
    d.y = getDouble(n, "y", where);
    d.yaw = getDouble(n, "yaw", where);
    d.width = getDouble(n, "width", where);
    const std::string state = getString(n, "state", where);
    if (state == "open")
    {
      d.state = DoorState::OPEN;
    }
    else if (state == "half_open")
    {
      d.state = DoorState::HALF_OPEN;
    }
    else if (state == "closed")
    {
      d.state = DoorState::CLOSED;
    }
    else
    {
      throw ReadError(where + ": unknown state '" + state + "' (open, half_open, closed)");
    }
    d.opening_angle = getDouble(n, "opening_angle", where);
    d.hinge_side = getInt(n, "hinge_side", where);
    d.room_a = getInt(n, "room_a", where);
    d.room_b = getInt(n, "room_b", where);
    if (!(d.width > 0.0) || (d.hinge_side != 1 && d.hinge_side != -1))
    {
      throw ReadError(where + ": width must be > 0 and hinge_side +1 or -1");
    }
    world->doors.push_back(d);
  }
}

void readRooms(const std::string& path, World* world)
{
  const YAML::Node root = loadYamlFile(path);
  const YAML::Node rooms = listOf(root, "rooms", path);
  for (std::size_t i = 0; i < rooms.size(); ++i)
  {
    const YAML::Node& n = rooms[i];
    const std::string where = path + ": rooms[" + std::to_string(i) + "]";
    WorldRoom r;
    r.id = getInt(n, "id", where);
    if (r.id != static_cast<int>(i))
    {
      throw ReadError(where + ": id " + std::to_string(r.id) + " out of order");
    }
    r.type = getString(n, "type", where);
    r.class_id = getInt(n, "class_id", where);
    r.outline = toRect(child(n, "outline", where), where + ".outline");
    const YAML::Node interior = child(n, "interior", where);
    if (!interior.IsSequence())
    {
      throw ReadError(where + ": 'interior' must be a list of rectangles");
    }
    for (std::size_t k = 0; k < interior.size(); ++k)
    {
      r.interior.push_back(toRect(interior[k], where + ".interior[" + std::to_string(k) + "]"));
    }
    if (n["doors"])
    {
      try
      {
        r.door_ids = n["doors"].as<std::vector<int>>();
      }
      catch (const YAML::Exception&)
      {
        throw ReadError(where + ": 'doors' must be a list of door ids");
      }
    }
    world->rooms.push_back(r);
  }
  if (root["furniture"])
  {
    const YAML::Node list = listOf(root, "furniture", path);
    for (std::size_t i = 0; i < list.size(); ++i)
    {
      const YAML::Node& n = list[i];
      const std::string where = path + ": furniture[" + std::to_string(i) + "]";
      WorldFurniture f;
      f.kind = getString(n, "kind", where);
      f.rect = toRect(child(n, "rect", where), where + ".rect");
      f.height = getDouble(n, "height", where);
      f.yaw = getDouble(n, "yaw", where);
      f.round = getBool(n, "round", where);
      f.legs_only = getBool(n, "legs_only", where);
      f.room_id = getInt(n, "room", where);
      world->furniture.push_back(f);
    }
  }
}

void readObjects(const std::string& path, World* world)
{
  const YAML::Node root = loadYamlFile(path);
  const YAML::Node list = listOf(root, "objects", path);
  for (std::size_t i = 0; i < list.size(); ++i)
  {
    const YAML::Node& n = list[i];
    const std::string where = path + ": objects[" + std::to_string(i) + "]";
    WorldObject o;
    o.id = getInt(n, "id", where);
    if (o.id != static_cast<int>(i))
    {
      throw ReadError(where + ": id " + std::to_string(o.id) + " out of order");
    }
    o.type = getString(n, "type", where);
    o.x = getDouble(n, "x", where);
    o.y = getDouble(n, "y", where);
    o.z = getDouble(n, "z", where);
    o.yaw = getDouble(n, "yaw", where);
    o.room_id = getInt(n, "room", where);
    world->objects.push_back(o);
  }
}

}  // namespace

bool readWorld(const std::string& dir, World* world, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  namespace fs = std::filesystem;
  const fs::path base(dir);
  const std::string yaml_path = (base / "map.yaml").string();
  LabelledMap map;
  if (!LabelledMap::load(yaml_path, &map, err))
  {
    return false;
  }
  if (map.originYaw() != 0.0)
  {
    *err = yaml_path + ": the origin yaw must be 0 for a simulated world";
    return false;
  }
  World w;
  w.occupancy = cv::Mat(map.height(), map.width(), CV_8UC1);
  for (int r = 0; r < map.height(); ++r)
  {
    const uint8_t* st = map.states().ptr<uint8_t>(r);
    uint8_t* occ = w.occupancy.ptr<uint8_t>(r);
    for (int c = 0; c < map.width(); ++c)
    {
      const auto s = static_cast<CellState>(st[c]);
      occ[c] =
          s == CellState::FREE ? OCCUPANCY_FREE : (s == CellState::OCCUPIED ? OCCUPANCY_OCCUPIED : OCCUPANCY_UNKNOWN);
    }
  }
  w.labels = map.labels().clone();
  w.resolution = map.resolution();
  w.origin_x = map.originX();
  w.origin_y = map.originY();
  w.classes = map.classes();
  try
  {
    readDoors((base / "doors.yaml").string(), &w);
    readRooms((base / "rooms.yaml").string(), &w);
    readObjects((base / "objects.yaml").string(), &w);
  }
  catch (const ReadError& e)
  {
    *err = e.what();
    return false;
  }
  const std::string rooms_path = (base / "rooms.yaml").string();
  if (w.rooms.empty())
  {
    *err = rooms_path + ": no rooms (room 0, the corridor, is required)";
    return false;
  }
  for (const auto& d : w.doors)
  {
    const int n_rooms = static_cast<int>(w.rooms.size());
    if (d.room_a < 0 || d.room_a >= n_rooms || d.room_b < 0 || d.room_b >= n_rooms)
    {
      *err = (base / "doors.yaml").string() + ": door " + std::to_string(d.id) + " joins a room not in " + rooms_path;
      return false;
    }
  }
  *world = std::move(w);
  return true;
}

// ---------------------------------------------------------------------------------------------------------------
// Run configuration.

RunConfig::RunConfig()
{
  scanner.fov = TWO_PI;
  scanner.beams = 360;
  scanner.range_min = 0.05;
  scanner.max_range = 20.0;
  scanner.range_noise_sigma = 0.01;
  scanner.no_return = NoReturnEncoding::POSITIVE_INFINITY;
}

bool RunConfig::validate(std::string* error) const
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  auto fail = [&](const std::string& key, const std::string& what)
  {
    *err = key + ": " + what;
    return false;
  };
  auto finite = [](double v) { return std::isfinite(v); };
  auto prob = [](double p) { return p >= 0.0 && p <= 1.0; };
  auto range_ok = [](const WorldRange& r) { return std::isfinite(r.min) && r.min >= 0.0 && r.max >= r.min; };
  if (!(duration > 0.0) || !finite(duration) || duration > 1e6)
  {
    return fail("duration", "must be in (0, 1e6] s");
  }
  if (!(start_time >= 0.0) || start_time + duration > 4.0e9)
  {
    return fail("start_time", "must be >= 0 and start_time + duration <= 4e9 s (ros::Time)");
  }
  if (!(scan_rate > 0.0) || scan_rate > 1000.0)
  {
    return fail("scan_rate", "must be in (0, 1000] Hz");
  }
  if (!(odom_rate > 0.0) || odom_rate > 1000.0)
  {
    return fail("odom_rate", "must be in (0, 1000] Hz");
  }
  std::string why;
  if (!scanner.validate(&why))
  {
    return fail("scanner", why);
  }
  if (!finite(laser_z))
  {
    return fail("laser_z", "must be finite");
  }
  const MotionConfig& m = motion;
  if (!(m.robot_radius > 0.0) || !(m.planning_margin >= 0.0) || !finite(m.robot_radius + m.planning_margin))
  {
    return fail("motion.robot_radius", "robot_radius must be > 0 and planning_margin >= 0");
  }
  if (!(m.preferred_clearance >= 0.0) || !(m.clearance_weight >= 0.0) || !finite(m.preferred_clearance) ||
      !finite(m.clearance_weight))
  {
    return fail("motion.preferred_clearance", "preferred_clearance and clearance_weight must be >= 0");
  }
  if (m.planning_stride < 1 || m.planning_stride > 20)
  {
    return fail("motion.planning_stride", "must be in [1, 20]");
  }
  if (!(m.max_linear_speed > 0.0) || !(m.max_angular_speed > 0.0) || !(m.linear_acceleration > 0.0) ||
      !(m.angular_acceleration > 0.0) ||
      !finite(m.max_linear_speed + m.max_angular_speed + m.linear_acceleration + m.angular_acceleration))
  {
    return fail("motion.max_linear_speed", "speeds and accelerations must be finite and > 0");
  }
  if (!(m.lookahead > 0.0) || !(m.goal_tolerance > 0.0) || !finite(m.lookahead + m.goal_tolerance))
  {
    return fail("motion.lookahead", "lookahead and goal_tolerance must be > 0");
  }
  if (!(m.control_rate >= 5.0) || m.control_rate > 1000.0)
  {
    return fail("motion.control_rate", "must be in [5, 1000] Hz");
  }
  if (!(m.goal_locality > 0.0) || !finite(m.goal_locality))
  {
    return fail("motion.goal_locality", "must be > 0");
  }
  if (!prob(m.corridor_goal_probability) || !prob(m.stop_probability) || !prob(m.turn_probability))
  {
    return fail("motion.stop_probability", "probabilities must be in [0, 1]");
  }
  if (!range_ok(m.stop_duration) || !range_ok(m.transit_stop_duration) || !(m.transit_stop_rate >= 0.0) ||
      !finite(m.transit_stop_rate))
  {
    return fail("motion.stop_duration", "durations must be [min, max] with 0 <= min <= max, rates >= 0");
  }
  const OdometryNoiseConfig& o = odometry;
  if (!(o.alpha1 >= 0.0) || !(o.alpha2 >= 0.0) || !(o.alpha3 >= 0.0) || !(o.alpha4 >= 0.0) ||
      !finite(o.alpha1 + o.alpha2 + o.alpha3 + o.alpha4))
  {
    return fail("odometry.alpha1", "alpha1..alpha4 must be finite and >= 0");
  }
  if (!(o.translation_bias > -1.0) || !(o.rotation_bias > -1.0) || !finite(o.translation_bias + o.rotation_bias))
  {
    return fail("odometry.translation_bias", "biases must be finite and > -1");
  }
  if (!finite(camera_mount.x + camera_mount.y + camera_mount.yaw) || !(camera_mount.z > 0.0) ||
      !(camera_mount.z < extrusion.wall_height))
  {
    return fail("camera_mount.z", "the camera must be between the floor and the ceiling (0 < z < wall_height)");
  }
  const CameraConfig& c = camera_config;
  if (!(c.rate > 0.0) || c.rate > 1000.0)
  {
    return fail("camera_config.rate", "must be in (0, 1000] Hz");
  }
  if (!(c.fov > 0.0) || !(c.fov < PI) || !(c.vertical_fov > 0.0) || !(c.vertical_fov < PI))
  {
    return fail("camera_config.fov", "fov and vertical_fov must be in (0, pi)");
  }
  if (!(c.min_range >= 0.0) || !(c.max_range > c.min_range) || !finite(c.max_range))
  {
    return fail("camera_config.max_range", "need 0 <= min_range < max_range");
  }
  if (!prob(c.miss_rate) || !(c.false_alarm_rate >= 0.0) || c.false_alarm_rate > 100.0)
  {
    return fail("camera_config.miss_rate", "miss_rate in [0, 1], false_alarm_rate in [0, 100]");
  }
  if (!(c.bearing_noise >= 0.0) || !(c.range_noise >= 0.0) || !(c.range_noise_fraction >= 0.0) ||
      !(c.score_sigma >= 0.0) || !(c.occlusion_tolerance >= 0.0) ||
      !finite(c.bearing_noise + c.range_noise + c.range_noise_fraction + c.score_sigma + c.occlusion_tolerance +
              c.score_mean + c.false_alarm_score_mean))
  {
    return fail("camera_config.bearing_noise", "noise levels and occlusion_tolerance must be finite and >= 0");
  }
  const DepthCameraConfig& d = depth_config;
  if (!(d.rate > 0.0) || d.rate > 100.0)
  {
    return fail("depth_config.rate", "must be in (0, 100] Hz");
  }
  if (d.width < 1 || d.height < 1 || d.width > 4096 || d.height > 4096)
  {
    return fail("depth_config.width", "width and height must be in [1, 4096]");
  }
  if (!(d.fx > 0.0) || !(d.fy > 0.0) || !finite(d.fx + d.fy + d.cx + d.cy))
  {
    return fail("depth_config.fx", "fx, fy must be > 0 and cx, cy finite");
  }
  if (!(d.min_depth >= 0.0) || !(d.max_depth > d.min_depth) || !finite(d.max_depth))
  {
    return fail("depth_config.max_depth", "need 0 <= min_depth < max_depth");
  }
  if (!(d.noise_coefficient >= 0.0) || !finite(d.noise_coefficient) || !prob(d.dropout) || !(d.max_incidence > 0.0) ||
      d.max_incidence > PI / 2.0)
  {
    return fail("depth_config.noise_coefficient",
                "noise_coefficient >= 0, dropout in [0, 1], max_incidence in (0, pi/2]");
  }
  const ExtrusionConfig& e = extrusion;
  if (!(e.door_height > 0.0) || !(e.wall_height > e.door_height) || !finite(e.wall_height) ||
      !(e.table_top_thickness > 0.0) || !finite(e.table_top_thickness))
  {
    return fail("extrusion.wall_height", "need 0 < door_height < wall_height and table_top_thickness > 0");
  }
  if (has_start_pose && !finite(start_pose.x + start_pose.y + start_pose.theta))
  {
    return fail("start_pose", "must be finite");
  }
  return true;
}

namespace
{
/// One YAML key of RunConfig: its section ("" for top level), name, kind, where it lives and its unit.
struct ConfigKey
{
  enum Kind
  {
    DOUBLE,
    INT,
    UINT64,
    BOOL,
    RANGE,
    STRINGS,
    NO_RETURN
  };
  const char* section;
  const char* name;
  Kind kind;
  void* value;
  const char* comment;
};

std::vector<ConfigKey> configKeys(RunConfig* c)
{
  using K = ConfigKey;
  MotionConfig& m = c->motion;
  OdometryNoiseConfig& o = c->odometry;
  CameraMount& cm = c->camera_mount;
  CameraConfig& cc = c->camera_config;
  DepthCameraConfig& d = c->depth_config;
  ExtrusionConfig& e = c->extrusion;
  ScanSimulatorConfig& s = c->scanner;
  return {
      {"", "duration", K::DOUBLE, &c->duration, "s of simulated time"},
      {"", "start_time", K::DOUBLE, &c->start_time, "s, stamp of the first sample"},
      {"", "seed", K::UINT64, &c->seed, "random seed"},
      {"", "scan_rate", K::DOUBLE, &c->scan_rate, "Hz"},
      {"", "odom_rate", K::DOUBLE, &c->odom_rate, "Hz, /odom and /tf"},
      {"", "laser_z", K::DOUBLE, &c->laser_z, "m, laser height (tf only)"},
      {"", "camera", K::BOOL, &c->camera, "simulate object detections"},
      {"", "depth", K::BOOL, &c->depth, "simulate depth clouds"},
      {"scanner", "fov", K::DOUBLE, &s.fov, "rad, field of view"},
      {"scanner", "beams", K::INT, &s.beams, "beam count"},
      {"scanner", "angle_min", K::DOUBLE, &s.angle_min, "rad, first beam; .nan = centred (-fov/2)"},
      {"scanner", "angle_increment", K::DOUBLE, &s.angle_increment, "rad; 0 = derived from fov and beams"},
      {"scanner", "range_min", K::DOUBLE, &s.range_min, "m"},
      {"scanner", "max_range", K::DOUBLE, &s.max_range, "m, also range_max of the scans"},
      {"scanner", "range_noise_sigma", K::DOUBLE, &s.range_noise_sigma, "m, Gaussian"},
      {"scanner", "no_return", K::NO_RETURN, &s.no_return, "inf | range_max+1.83 | range_max"},
      {"scanner", "x", K::DOUBLE, &s.sensor_x, "m, mounting in base_link"},
      {"scanner", "y", K::DOUBLE, &s.sensor_y, "m"},
      {"scanner", "yaw", K::DOUBLE, &s.sensor_yaw, "rad"},
      {"motion", "robot_radius", K::DOUBLE, &m.robot_radius, "m"},
      {"motion", "planning_margin", K::DOUBLE, &m.planning_margin, "m, added to robot_radius for planning"},
      {"motion", "preferred_clearance", K::DOUBLE, &m.preferred_clearance, "m"},
      {"motion", "clearance_weight", K::DOUBLE, &m.clearance_weight, "cost weight of low clearance"},
      {"motion", "planning_stride", K::INT, &m.planning_stride, "planner node every N map cells"},
      {"motion", "max_linear_speed", K::DOUBLE, &m.max_linear_speed, "m/s"},
      {"motion", "max_angular_speed", K::DOUBLE, &m.max_angular_speed, "rad/s"},
      {"motion", "linear_acceleration", K::DOUBLE, &m.linear_acceleration, "m/s^2"},
      {"motion", "angular_acceleration", K::DOUBLE, &m.angular_acceleration, "rad/s^2"},
      {"motion", "lookahead", K::DOUBLE, &m.lookahead, "m"},
      {"motion", "goal_tolerance", K::DOUBLE, &m.goal_tolerance, "m"},
      {"motion", "control_rate", K::DOUBLE, &m.control_rate, "Hz"},
      {"motion", "goal_locality", K::DOUBLE, &m.goal_locality, "m"},
      {"motion", "corridor_goal_probability", K::DOUBLE, &m.corridor_goal_probability, ""},
      {"motion", "stop_probability", K::DOUBLE, &m.stop_probability, "at a reached goal"},
      {"motion", "stop_duration", K::RANGE, &m.stop_duration, "s, [min, max]"},
      {"motion", "turn_probability", K::DOUBLE, &m.turn_probability, "turn on the spot at a goal"},
      {"motion", "look_around", K::BOOL, &m.look_around, "a full circle at the first goal in each room"},
      {"motion", "transit_stop_rate", K::DOUBLE, &m.transit_stop_rate, "1/s"},
      {"motion", "transit_stop_duration", K::RANGE, &m.transit_stop_duration, "s, [min, max]"},
      {"odometry", "alpha1", K::DOUBLE, &o.alpha1, "rad^2 per rad"},
      {"odometry", "alpha2", K::DOUBLE, &o.alpha2, "rad^2 per m"},
      {"odometry", "alpha3", K::DOUBLE, &o.alpha3, "m^2 per m"},
      {"odometry", "alpha4", K::DOUBLE, &o.alpha4, "m^2 per rad"},
      {"odometry", "translation_bias", K::DOUBLE, &o.translation_bias, "relative"},
      {"odometry", "rotation_bias", K::DOUBLE, &o.rotation_bias, "relative"},
      {"camera_mount", "x", K::DOUBLE, &cm.x, "m, camera_link in base_link"},
      {"camera_mount", "y", K::DOUBLE, &cm.y, "m"},
      {"camera_mount", "z", K::DOUBLE, &cm.z, "m"},
      {"camera_mount", "yaw", K::DOUBLE, &cm.yaw, "rad"},
      {"camera_config", "rate", K::DOUBLE, &cc.rate, "Hz"},
      {"camera_config", "fov", K::DOUBLE, &cc.fov, "rad, horizontal"},
      {"camera_config", "vertical_fov", K::DOUBLE, &cc.vertical_fov, "rad"},
      {"camera_config", "min_range", K::DOUBLE, &cc.min_range, "m"},
      {"camera_config", "max_range", K::DOUBLE, &cc.max_range, "m"},
      {"camera_config", "miss_rate", K::DOUBLE, &cc.miss_rate, ""},
      {"camera_config", "false_alarm_rate", K::DOUBLE, &cc.false_alarm_rate, "per frame"},
      {"camera_config", "bearing_noise", K::DOUBLE, &cc.bearing_noise, "rad"},
      {"camera_config", "range_noise", K::DOUBLE, &cc.range_noise, "m"},
      {"camera_config", "range_noise_fraction", K::DOUBLE, &cc.range_noise_fraction, ""},
      {"camera_config", "score_mean", K::DOUBLE, &cc.score_mean, ""},
      {"camera_config", "score_sigma", K::DOUBLE, &cc.score_sigma, ""},
      {"camera_config", "false_alarm_score_mean", K::DOUBLE, &cc.false_alarm_score_mean, ""},
      {"camera_config", "occlusion_tolerance", K::DOUBLE, &cc.occlusion_tolerance, "m"},
      {"camera_config", "false_alarm_types", K::STRINGS, &cc.false_alarm_types, "[] = the world's object types"},
      {"depth_config", "rate", K::DOUBLE, &d.rate, "Hz"},
      {"depth_config", "width", K::INT, &d.width, "px"},
      {"depth_config", "height", K::INT, &d.height, "px"},
      {"depth_config", "fx", K::DOUBLE, &d.fx, "px"},
      {"depth_config", "fy", K::DOUBLE, &d.fy, "px"},
      {"depth_config", "cx", K::DOUBLE, &d.cx, "px"},
      {"depth_config", "cy", K::DOUBLE, &d.cy, "px"},
      {"depth_config", "min_depth", K::DOUBLE, &d.min_depth, "m"},
      {"depth_config", "max_depth", K::DOUBLE, &d.max_depth, "m"},
      {"depth_config", "noise_coefficient", K::DOUBLE, &d.noise_coefficient, "sigma_z = k z^2"},
      {"depth_config", "dropout", K::DOUBLE, &d.dropout, ""},
      {"depth_config", "max_incidence", K::DOUBLE, &d.max_incidence, "rad"},
      {"extrusion", "wall_height", K::DOUBLE, &e.wall_height, "m"},
      {"extrusion", "door_height", K::DOUBLE, &e.door_height, "m"},
      {"extrusion", "table_top_thickness", K::DOUBLE, &e.table_top_thickness, "m"},
  };
}

const char* const CONFIG_SECTIONS[] = {"scanner",       "motion",       "odometry", "camera_mount",
                                       "camera_config", "depth_config", "extrusion"};

void setKey(const ConfigKey& key, const YAML::Node& node, const std::string& where)
{
  try
  {
    switch (key.kind)
    {
      case ConfigKey::DOUBLE:
      {
        const std::string text = node.as<std::string>();
        if (text == ".nan" || text == "nan" || text == ".NaN")
        {
          *static_cast<double*>(key.value) = std::numeric_limits<double>::quiet_NaN();
        }
        else
        {
          *static_cast<double*>(key.value) = node.as<double>();
        }
        break;
      }
      case ConfigKey::INT:
        *static_cast<int*>(key.value) = node.as<int>();
        break;
      case ConfigKey::UINT64:
        *static_cast<uint64_t*>(key.value) = node.as<uint64_t>();
        break;
      case ConfigKey::BOOL:
        *static_cast<bool*>(key.value) = node.as<bool>();
        break;
      case ConfigKey::RANGE:
      {
        if (!node.IsSequence() || node.size() != 2)
        {
          throw ReadError(where + ": expected [min, max]");
        }
        auto* r = static_cast<WorldRange*>(key.value);
        r->min = node[0].as<double>();
        r->max = node[1].as<double>();
        break;
      }
      case ConfigKey::STRINGS:
        if (node.IsNull())
        {
          static_cast<std::vector<std::string>*>(key.value)->clear();
        }
        else
        {
          *static_cast<std::vector<std::string>*>(key.value) = node.as<std::vector<std::string>>();
        }
        break;
      case ConfigKey::NO_RETURN:
        if (!parseNoReturnEncoding(node.as<std::string>(), static_cast<NoReturnEncoding*>(key.value)))
        {
          throw ReadError(where + ": expected inf, range_max+1.83 or range_max");
        }
        break;
    }
  }
  catch (const YAML::Exception&)
  {
    throw ReadError(where + ": malformed value");
  }
}

std::string formatDouble(double v)
{
  if (std::isnan(v))
  {
    return ".nan";
  }
  if (std::isinf(v))
  {
    return v > 0 ? ".inf" : "-.inf";
  }
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision)
  {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v)
    {
      break;
    }
  }
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos)
  {
    s += ".0";
  }
  return s;
}

}  // namespace

bool parseRunConfig(const std::string& yaml_text, RunConfig* config, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  RunConfig c = *config;
  std::vector<ConfigKey> keys = configKeys(&c);
  try
  {
    YAML::Node root;
    try
    {
      root = YAML::Load(yaml_text);
    }
    catch (const YAML::Exception& e)
    {
      throw ReadError(std::string("<yaml>: ") + e.what());
    }
    if (root.IsNull())
    {
      *config = c;
      return true;
    }
    if (!root.IsMap())
    {
      throw ReadError("<yaml>: the run config must be a mapping");
    }
    for (const auto& kv : root)
    {
      const std::string name = kv.first.as<std::string>();
      const bool is_section = std::find_if(std::begin(CONFIG_SECTIONS), std::end(CONFIG_SECTIONS),
                                           [&](const char* s) { return name == s; }) != std::end(CONFIG_SECTIONS);
      if (is_section)
      {
        if (kv.second.IsNull())
        {
          continue;
        }
        if (!kv.second.IsMap())
        {
          throw ReadError("<yaml>: " + name + " must be a mapping");
        }
        for (const auto& inner : kv.second)
        {
          const std::string key = inner.first.as<std::string>();
          auto it = std::find_if(keys.begin(), keys.end(),
                                 [&](const ConfigKey& k) { return name == k.section && key == k.name; });
          if (it == keys.end())
          {
            throw ReadError("<yaml>: unknown key '" + name + "." + key + "'");
          }
          setKey(*it, inner.second, "<yaml>: " + name + "." + key);
        }
        continue;
      }
      if (name == "start_pose")
      {
        if (kv.second.IsNull())
        {
          c.has_start_pose = false;
          continue;
        }
        std::vector<double> p;
        try
        {
          p = kv.second.as<std::vector<double>>();
        }
        catch (const YAML::Exception&)
        {
          throw ReadError("<yaml>: start_pose must be [x, y, theta] or null");
        }
        if (p.size() != 3)
        {
          throw ReadError("<yaml>: start_pose must be [x, y, theta] or null");
        }
        c.has_start_pose = true;
        c.start_pose = Pose2D{p[0], p[1], p[2]};
        continue;
      }
      auto it = std::find_if(keys.begin(), keys.end(),
                             [&](const ConfigKey& k) { return k.section[0] == '\0' && name == k.name; });
      if (it == keys.end())
      {
        throw ReadError("<yaml>: unknown key '" + name + "'");
      }
      setKey(*it, kv.second, "<yaml>: " + name);
    }
  }
  catch (const ReadError& e)
  {
    *err = e.what();
    return false;
  }
  catch (const YAML::Exception& e)
  {
    *err = std::string("<yaml>: ") + e.what();
    return false;
  }
  *config = c;
  return true;
}

bool loadRunConfig(const std::string& path, RunConfig* config, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  std::string text;
  {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
    {
      *err = path + ": no such file";
      return false;
    }
    FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr)
    {
      *err = path + ": cannot open";
      return false;
    }
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0)
    {
      text.append(buf, n);
    }
    std::fclose(f);
  }
  if (!parseRunConfig(text, config, err))
  {
    if (err->rfind("<yaml>", 0) == 0)
    {
      *err = path + err->substr(6);
    }
    return false;
  }
  return true;
}

std::string runConfigYaml(const RunConfig& config)
{
  RunConfig c = config;
  const std::vector<ConfigKey> keys = configKeys(&c);
  std::ostringstream os;
  os << "# semantic_places simulate_run configuration (SI units: m, rad, s, Hz).\n";
  std::string section = "-";
  for (const ConfigKey& k : keys)
  {
    if (section != k.section)
    {
      section = k.section;
      if (!section.empty())
      {
        os << section << ":\n";
      }
    }
    os << (section.empty() ? "" : "  ") << k.name << ": ";
    switch (k.kind)
    {
      case ConfigKey::DOUBLE:
        os << formatDouble(*static_cast<const double*>(k.value));
        break;
      case ConfigKey::INT:
        os << *static_cast<const int*>(k.value);
        break;
      case ConfigKey::UINT64:
        os << *static_cast<const uint64_t*>(k.value);
        break;
      case ConfigKey::BOOL:
        os << (*static_cast<const bool*>(k.value) ? "true" : "false");
        break;
      case ConfigKey::RANGE:
      {
        const auto* r = static_cast<const WorldRange*>(k.value);
        os << "[" << formatDouble(r->min) << ", " << formatDouble(r->max) << "]";
        break;
      }
      case ConfigKey::STRINGS:
      {
        const auto* v = static_cast<const std::vector<std::string>*>(k.value);
        os << "[";
        for (std::size_t i = 0; i < v->size(); ++i)
        {
          os << (i == 0 ? "" : ", ") << "\"" << (*v)[i] << "\"";
        }
        os << "]";
        break;
      }
      case ConfigKey::NO_RETURN:
        os << "\"" << toString(*static_cast<const NoReturnEncoding*>(k.value)) << "\"";
        break;
    }
    if (k.comment[0] != '\0')
    {
      os << "  # " << k.comment;
    }
    os << "\n";
    if (section.empty() && std::string(k.name) == "depth")
    {
      os << "start_pose: ";
      if (c.has_start_pose)
      {
        os << "[" << formatDouble(c.start_pose.x) << ", " << formatDouble(c.start_pose.y) << ", "
           << formatDouble(c.start_pose.theta) << "]";
      }
      else
      {
        os << "null";
      }
      os << "  # [x, y, theta] in the map frame, or null: random in the corridor\n";
    }
  }
  return os.str();
}

// ---------------------------------------------------------------------------------------------------------------
// Odometry.

void OdometrySimulator::reset(const Pose2D& truth, const Pose2D& odom)
{
  last_truth_ = truth;
  odom_ = odom;
}

const Pose2D& OdometrySimulator::advance(const Pose2D& truth, std::mt19937_64* rng)
{
  const double dx = truth.x - last_truth_.x;
  const double dy = truth.y - last_truth_.y;
  double trans = std::hypot(dx, dy);
  const double dtheta = wrapAngle(truth.theta - last_truth_.theta);
  if (trans == 0.0 && dtheta == 0.0)
  {
    last_truth_ = truth;
    return odom_;
  }
  // Probabilistic Robotics Table 5.6 lines 2-4: the motion as rot1, trans, rot2.
  double rot1 = 0.0;
  if (trans > 1e-9)
  {
    rot1 = wrapAngle(std::atan2(dy, dx) - last_truth_.theta);
    if (std::fabs(rot1) > PI / 2.0)
    {
      // Backwards motion: a negative translation, not a half turn.
      rot1 = wrapAngle(rot1 - PI);
      trans = -trans;
    }
  }
  const double rot2 = wrapAngle(dtheta - rot1);
  const double at = std::fabs(trans);
  const double a1 = std::fabs(rot1);
  const double a2 = std::fabs(rot2);
  const OdometryNoiseConfig& c = config_;
  // Table 5.6 lines 5-7, with variances linear in the increments (file comment of run_simulator.h).
  const double n1 = standardNormal(rng);
  const double n2 = standardNormal(rng);
  const double n3 = standardNormal(rng);
  const double r1 = rot1 * (1.0 + c.rotation_bias) + std::sqrt(c.alpha1 * a1 + c.alpha2 * at) * n1;
  const double tr = trans * (1.0 + c.translation_bias) + std::sqrt(c.alpha3 * at + c.alpha4 * (a1 + a2)) * n2;
  const double r2 = rot2 * (1.0 + c.rotation_bias) + std::sqrt(c.alpha1 * a2 + c.alpha2 * at) * n3;
  // Table 5.6 lines 8-10.
  odom_.x += tr * std::cos(odom_.theta + r1);
  odom_.y += tr * std::sin(odom_.theta + r1);
  odom_.theta = wrapAngle(odom_.theta + r1 + r2);
  last_truth_ = truth;
  return odom_;
}

// ---------------------------------------------------------------------------------------------------------------
// The extruded world.

namespace
{
/// Distance from a door centre along its yaw to room_b's interior face; wall_thickness / 2 when not found.
double doorFaceOffset(const World& world, const WorldDoor& door)
{
  const double nx = std::cos(door.yaw);
  const double ny = std::sin(door.yaw);
  double best = INF;
  if (door.room_b >= 0 && door.room_b < static_cast<int>(world.rooms.size()))
  {
    for (const WorldRect& r : world.rooms[static_cast<std::size_t>(door.room_b)].interior)
    {
      double face = INF;
      bool along_ok = false;
      if (nx > 0.5)
      {
        face = r.x_min - door.x;
        along_ok = door.y >= r.y_min && door.y <= r.y_max;
      }
      else if (nx < -0.5)
      {
        face = door.x - r.x_max;
        along_ok = door.y >= r.y_min && door.y <= r.y_max;
      }
      else if (ny > 0.5)
      {
        face = r.y_min - door.y;
        along_ok = door.x >= r.x_min && door.x <= r.x_max;
      }
      else
      {
        face = door.y - r.y_max;
        along_ok = door.x >= r.x_min && door.x <= r.x_max;
      }
      if (along_ok && face > -1e-6 && face < best)
      {
        best = face;
      }
    }
  }
  return std::isfinite(best) && best < 2.0 * std::max(world.wall_thickness, world.resolution) + 1e-6
             ? best
             : 0.5 * world.wall_thickness;
}

}  // namespace

void doorLeafSegment(const World& world, const WorldDoor& door, PathPoint* hinge, PathPoint* tip)
{
  const double nx = std::cos(door.yaw);
  const double ny = std::sin(door.yaw);
  const double lx = -ny * door.hinge_side;  // towards the hinge jamb
  const double ly = nx * door.hinge_side;
  const double face = doorFaceOffset(world, door);
  const double half_cell = 0.5 * world.resolution;
  hinge->x = door.x + lx * (0.5 * door.width + half_cell) + nx * (face + half_cell);
  hinge->y = door.y + ly * (0.5 * door.width + half_cell) + ny * (face + half_cell);
  const double c = std::cos(door.opening_angle);
  const double s = std::sin(door.opening_angle);
  tip->x = hinge->x + door.width * (-lx * c + nx * s);
  tip->y = hinge->y + door.width * (-ly * c + ny * s);
}

bool ExtrudedWorld::setup(const World& world, const ExtrusionConfig& config, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  if (world.occupancy.empty() || world.occupancy.type() != CV_8UC1 || !(world.resolution > 0.0))
  {
    *err = "ExtrudedWorld: empty world";
    return false;
  }
  if (!(config.door_height > 0.0) || !(config.wall_height > config.door_height))
  {
    *err = "ExtrudedWorld: need 0 < door_height < wall_height";
    return false;
  }
  config_ = config;
  width_ = world.occupancy.cols;
  height_ = world.occupancy.rows;
  resolution_ = world.resolution;
  origin_x_ = world.origin_x;
  origin_y_ = world.origin_y;
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  spans_.assign(n, Spans());
  leaves_.clear();
  outside_ = Spans();
  outside_.n = 1;
  outside_.lo[0] = -1e9f;
  outside_.hi[0] = 1e9f;
  const float wall_h = static_cast<float>(config.wall_height);
  const float door_h = static_cast<float>(config.door_height);
  auto index = [&](int c, int j) { return static_cast<std::size_t>(j) * static_cast<std::size_t>(width_) + c; };
  auto blocked = [&](int c, int j) { return world.occupancy.at<uint8_t>(height_ - 1 - j, c) != OCCUPANCY_FREE; };
  auto centre = [&](int c, int j, double* x, double* y)
  {
    *x = origin_x_ + (c + 0.5) * resolution_;
    *y = origin_y_ + (j + 0.5) * resolution_;
  };
  // Cell ranges (columns, rows upwards) whose centres may lie in a rectangle.
  auto cellRange = [&](const WorldRect& r, double margin, int* c0, int* c1, int* j0, int* j1)
  {
    *c0 = std::max(0, static_cast<int>(std::floor((r.x_min - margin - origin_x_) / resolution_)));
    *c1 = std::min(width_ - 1, static_cast<int>(std::floor((r.x_max + margin - origin_x_) / resolution_)));
    *j0 = std::max(0, static_cast<int>(std::floor((r.y_min - margin - origin_y_) / resolution_)));
    *j1 = std::min(height_ - 1, static_cast<int>(std::floor((r.y_max + margin - origin_y_) / resolution_)));
  };
  for (int j = 0; j < height_; ++j)
  {
    for (int c = 0; c < width_; ++c)
    {
      if (blocked(c, j))
      {
        Spans& s = spans_[index(c, j)];
        s.n = 1;
        s.lo[0] = 0.0f;
        s.hi[0] = wall_h;
      }
    }
  }
  // Room interiors and furniture footprints.
  std::vector<uint8_t> inside(n, 0);
  std::vector<uint8_t> furnished(n, 0);
  for (const WorldRoom& room : world.rooms)
  {
    for (const WorldRect& r : room.interior)
    {
      int c0 = 0, c1 = 0, j0 = 0, j1 = 0;
      cellRange(r, 0.0, &c0, &c1, &j0, &j1);
      for (int j = j0; j <= j1; ++j)
      {
        for (int c = c0; c <= c1; ++c)
        {
          double x = 0.0, y = 0.0;
          centre(c, j, &x, &y);
          if (r.contains(x, y))
          {
            inside[index(c, j)] = 1;
          }
        }
      }
    }
  }
  for (const WorldFurniture& f : world.furniture)
  {
    int c0 = 0, c1 = 0, j0 = 0, j1 = 0;
    cellRange(f.rect, 0.0, &c0, &c1, &j0, &j1);
    const float h = static_cast<float>(std::min(f.height, config.wall_height));
    const float top_lo = static_cast<float>(std::max(0.0, f.height - config.table_top_thickness));
    for (int j = j0; j <= j1; ++j)
    {
      for (int c = c0; c <= c1; ++c)
      {
        double x = 0.0, y = 0.0;
        centre(c, j, &x, &y);
        if (!f.rect.contains(x, y, 0.5 * resolution_))
        {
          continue;
        }
        const std::size_t k = index(c, j);
        furnished[k] = 1;
        Spans& s = spans_[k];
        if (blocked(c, j))
        {
          s.n = 1;
          s.lo[0] = 0.0f;
          s.hi[0] = h;
        }
        else if (f.legs_only && s.n == 0)
        {
          s.n = 1;
          s.lo[0] = top_lo;
          s.hi[0] = h;
        }
      }
    }
  }
  // Doorways: the lintel over the free cells of the opening; open / half-open leaves as analytic rectangles.
  for (const WorldDoor& d : world.doors)
  {
    const double nx = std::cos(d.yaw);
    const double ny = std::sin(d.yaw);
    const double reach = 0.5 * d.width + world.wall_thickness + 2.0 * resolution_;
    const WorldRect box{d.x - reach, d.y - reach, d.x + reach, d.y + reach};
    int c0 = 0, c1 = 0, j0 = 0, j1 = 0;
    cellRange(box, 0.0, &c0, &c1, &j0, &j1);
    for (int j = j0; j <= j1; ++j)
    {
      for (int c = c0; c <= c1; ++c)
      {
        double x = 0.0, y = 0.0;
        centre(c, j, &x, &y);
        const double along = -ny * (x - d.x) + nx * (y - d.y);
        const double normal = nx * (x - d.x) + ny * (y - d.y);
        const std::size_t k = index(c, j);
        if (std::fabs(along) < 0.5 * d.width && std::fabs(normal) < world.wall_thickness + resolution_ &&
            inside[k] == 0 && !blocked(c, j))
        {
          Spans& s = spans_[k];
          s.n = 1;
          s.lo[0] = door_h;
          s.hi[0] = wall_h;
        }
      }
    }
    if (d.state == DoorState::CLOSED && !config.closed_leaf_centred)
    {
      continue;  // the closed leaf is its occupied cells (full height, with the lintel above it)
    }
    PathPoint hinge, tip;
    if (d.state == DoorState::CLOSED)
    {
      // The leaf cells carry only the lintel; the leaf is the analytic plane across the opening's centre line.
      for (int j = j0; j <= j1; ++j)
      {
        for (int c = c0; c <= c1; ++c)
        {
          double x = 0.0, y = 0.0;
          centre(c, j, &x, &y);
          const double along = -ny * (x - d.x) + nx * (y - d.y);
          const double normal = nx * (x - d.x) + ny * (y - d.y);
          const std::size_t k = index(c, j);
          if (std::fabs(along) < 0.5 * d.width && std::fabs(normal) < 0.5 * world.wall_thickness + 0.5 * resolution_ &&
              inside[k] == 0 && furnished[k] == 0 && blocked(c, j))
          {
            Spans& s = spans_[k];
            s.n = 1;
            s.lo[0] = door_h;
            s.hi[0] = wall_h;
          }
        }
      }
      Leaf leaf;
      leaf.x0 = d.x + ny * 0.5 * d.width;
      leaf.y0 = d.y - nx * 0.5 * d.width;
      leaf.x1 = d.x - ny * 0.5 * d.width;
      leaf.y1 = d.y + nx * 0.5 * d.width;
      leaf.nx = nx;
      leaf.ny = ny;
      leaves_.push_back(leaf);
      continue;
    }
    doorLeafSegment(world, d, &hinge, &tip);
    Leaf leaf;
    leaf.x0 = hinge.x;
    leaf.y0 = hinge.y;
    leaf.x1 = tip.x;
    leaf.y1 = tip.y;
    const double len = std::hypot(tip.x - hinge.x, tip.y - hinge.y);
    leaf.nx = -(tip.y - hinge.y) / len;
    leaf.ny = (tip.x - hinge.x) / len;
    leaves_.push_back(leaf);
    const WorldRect lbox{std::min(hinge.x, tip.x), std::min(hinge.y, tip.y), std::max(hinge.x, tip.x),
                         std::max(hinge.y, tip.y)};
    cellRange(lbox, 2.0 * resolution_, &c0, &c1, &j0, &j1);
    for (int j = j0; j <= j1; ++j)
    {
      for (int c = c0; c <= c1; ++c)
      {
        const std::size_t k = index(c, j);
        if (!blocked(c, j) || inside[k] == 0 || furnished[k] != 0)
        {
          continue;
        }
        double x = 0.0, y = 0.0;
        centre(c, j, &x, &y);
        if (pointSegmentDistance(x, y, hinge.x, hinge.y, tip.x, tip.y) <= 1.5 * resolution_)
        {
          spans_[k].n = 0;  // a leaf cell: the analytic leaf stands for it
        }
      }
    }
  }
  return true;
}

void ExtrudedWorld::marchColumn(double x, double y, double dx, double dy, double t_max,
                                std::vector<Event>* events) const
{
  events->clear();
  const float wall_h = static_cast<float>(config_.wall_height);
  // Amanatides & Woo traversal in cell units; t in metres along the horizontal direction (dx, dy).
  const double gx = (x - origin_x_) / resolution_;
  const double gy = (y - origin_y_) / resolution_;
  int i = static_cast<int>(std::floor(gx));
  int j = static_cast<int>(std::floor(gy));
  const int step_i = dx > 0.0 ? 1 : -1;
  const int step_j = dy > 0.0 ? 1 : -1;
  const double t_delta_x = std::fabs(dx) > 1e-12 ? resolution_ / std::fabs(dx) : INF;
  const double t_delta_y = std::fabs(dy) > 1e-12 ? resolution_ / std::fabs(dy) : INF;
  double t_next_x = std::fabs(dx) > 1e-12 ? ((dx > 0.0 ? (i + 1 - gx) : (gx - i)) * resolution_) / std::fabs(dx) : INF;
  double t_next_y = std::fabs(dy) > 1e-12 ? ((dy > 0.0 ? (j + 1 - gy) : (gy - j)) * resolution_) / std::fabs(dy) : INF;
  double t = 0.0;
  double cos_h = 1.0;
  double t_stop = t_max;
  while (t <= t_max)
  {
    const double t_exit = std::min(t_next_x, t_next_y);
    if (i < 0 || j < 0 || i >= width_ || j >= height_)
    {
      events->push_back(Event{t, INF, &outside_, cos_h});
      t_stop = t;
      break;
    }
    const Spans& s = spans_[static_cast<std::size_t>(j) * static_cast<std::size_t>(width_) + i];
    if (s.n > 0)
    {
      events->push_back(Event{t, t_exit, &s, cos_h});
      if (s.n == 1 && s.lo[0] <= 0.0f && s.hi[0] >= wall_h)
      {
        t_stop = t;
        break;  // floor-to-ceiling: nothing behind it is visible
      }
    }
    if (t_next_x < t_next_y)
    {
      t = t_next_x;
      t_next_x += t_delta_x;
      i += step_i;
      cos_h = std::fabs(dx);
    }
    else
    {
      t = t_next_y;
      t_next_y += t_delta_y;
      j += step_j;
      cos_h = std::fabs(dy);
    }
  }
  // Leaves hit before the march stopped.
  const std::size_t n_cells = events->size();
  for (const Leaf& leaf : leaves_)
  {
    const double ex = leaf.x1 - leaf.x0;
    const double ey = leaf.y1 - leaf.y0;
    const double den = dx * ey - dy * ex;
    if (std::fabs(den) < 1e-12)
    {
      continue;
    }
    const double wx = leaf.x0 - x;
    const double wy = leaf.y0 - y;
    const double tr = (wx * ey - wy * ex) / den;  // along the ray
    const double ul = (wx * dy - wy * dx) / den;  // along the leaf
    if (tr > 0.0 && tr <= t_stop && ul >= 0.0 && ul <= 1.0)
    {
      events->push_back(Event{tr, tr, nullptr, std::fabs(dx * leaf.nx + dy * leaf.ny)});
    }
  }
  if (events->size() > n_cells)
  {
    std::stable_sort(events->begin(), events->end(), [](const Event& a, const Event& b) { return a.t0 < b.t0; });
  }
}

bool ExtrudedWorld::lineOfSight(double x0, double y0, double z0, double x1, double y1, double z1, double skip_end) const
{
  const double d = std::hypot(x1 - x0, y1 - y0);
  if (!(d > 1e-9))
  {
    return true;
  }
  const double t_end = d - skip_end;
  const double dx = (x1 - x0) / d;
  const double dy = (y1 - y0) / d;
  const double g = (z1 - z0) / d;
  std::vector<Event> events;
  marchColumn(x0, y0, dx, dy, d, &events);
  const double door_h = config_.door_height;
  const float wall_top = static_cast<float>(config_.wall_height) - 1e-3f;
  for (const Event& ev : events)
  {
    if (ev.t0 >= d)
    {
      break;
    }
    if (ev.spans == nullptr)
    {
      // A door leaf is never an object's support: it blocks in the skipped end too.
      const double z = z0 + g * ev.t0;
      if (z >= 0.0 && z <= door_h)
      {
        return false;
      }
      continue;
    }
    if (ev.t0 > t_end)
    {
      // The skipped end is the object's own support (furniture, its footprint); a full-height column there is the
      // wall between the object and the camera (a wall object seen from the room behind it), which blocks.
      if (ev.spans->n == 1 && ev.spans->lo[0] <= 0.0f && ev.spans->hi[0] >= wall_top)
      {
        return false;
      }
      continue;
    }
    const double za = z0 + g * ev.t0;
    const double zb = z0 + g * std::min(ev.t1, t_end);
    const double zlo = std::min(za, zb);
    const double zhi = std::max(za, zb);
    for (int k = 0; k < ev.spans->n; ++k)
    {
      if (zhi >= ev.spans->lo[k] && zlo <= ev.spans->hi[k])
      {
        return false;
      }
    }
  }
  return true;
}

void ExtrudedWorld::renderDepth(double x, double y, double z, double yaw, const DepthCameraConfig& config,
                                std::mt19937_64* rng, DepthImage* image) const
{
  const int w = config.width;
  const int h = config.height;
  image->width = w;
  image->height = h;
  image->xyz.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, NAN_F);
  std::vector<double> depth(static_cast<std::size_t>(w) * static_cast<std::size_t>(h),
                            std::numeric_limits<double>::quiet_NaN());
  const double cos_limit = std::cos(config.max_incidence);
  const double wall_h = config_.wall_height;
  const double door_h = config_.door_height;
  std::vector<Event> events;
  for (int u = 0; u < w; ++u)
  {
    // Camera_link: forward 1, left l per unit of optical depth; the horizontal distance is t = z_opt * hu.
    const double l = -(u - config.cx) / config.fx;
    const double hu = std::sqrt(1.0 + l * l);
    const double psi = yaw + std::atan(l);
    const double dx = std::cos(psi);
    const double dy = std::sin(psi);
    marchColumn(x, y, dx, dy, config.max_depth * hu, &events);
    for (int v = 0; v < h; ++v)
    {
      const double g = -(v - config.cy) / config.fy / hu;  // height gained per horizontal metre
      const double norm = std::sqrt(1.0 + g * g);
      double best = INF;
      double best_cos = 0.0;
      if (g < -1e-12)
      {
        best = -z / g;  // floor
        best_cos = -g / norm;
      }
      else if (g > 1e-12)
      {
        best = (wall_h - z) / g;  // ceiling
        best_cos = g / norm;
      }
      for (const Event& ev : events)
      {
        if (ev.t0 >= best)
        {
          break;
        }
        if (ev.spans == nullptr)
        {
          const double zt = z + g * ev.t0;
          if (zt >= 0.0 && zt <= door_h)
          {
            best = ev.t0;
            best_cos = ev.cos_h / norm;
            break;
          }
          continue;
        }
        const double z0 = z + g * ev.t0;
        const double z1 = z + g * ev.t1;
        double hit = INF;
        double hit_cos = 0.0;
        for (int k = 0; k < ev.spans->n; ++k)
        {
          const double lo = ev.spans->lo[k];
          const double hi = ev.spans->hi[k];
          double th = INF;
          double ch = 0.0;
          if (z0 >= lo && z0 <= hi)
          {
            th = ev.t0;  // the vertical face the ray entered through
            ch = ev.cos_h / norm;
          }
          else if (z0 > hi && z1 <= hi && g < 0.0)
          {
            th = (hi - z) / g;  // a top surface (desk, table)
            ch = -g / norm;
          }
          else if (z0 < lo && z1 >= lo && g > 0.0)
          {
            th = (lo - z) / g;  // an underside (lintel, table top)
            ch = g / norm;
          }
          if (th < hit)
          {
            hit = th;
            hit_cos = ch;
          }
        }
        if (hit < best)
        {
          best = hit;
          best_cos = hit_cos;
          break;
        }
      }
      const double zo = best / hu;
      if (std::isfinite(zo) && zo >= config.min_depth && zo <= config.max_depth && best_cos >= cos_limit)
      {
        depth[static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + u] = zo;
      }
    }
  }
  // Noise and dropout, row-major.
  for (int v = 0; v < h; ++v)
  {
    for (int u = 0; u < w; ++u)
    {
      const std::size_t k = static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + u;
      double zo = depth[k];
      if (rng != nullptr)
      {
        const double drop = uniform01(rng);
        const double noise = standardNormal(rng);
        if (drop < config.dropout)
        {
          continue;
        }
        zo += config.noise_coefficient * zo * zo * noise;  // sigma_z = k z^2 (Khoshelham & Oude Elberink 2012)
      }
      if (!std::isfinite(zo) || zo < config.min_depth || zo > config.max_depth)
      {
        continue;
      }
      image->xyz[3 * k] = static_cast<float>((u - config.cx) / config.fx * zo);
      image->xyz[3 * k + 1] = static_cast<float>((v - config.cy) / config.fy * zo);
      image->xyz[3 * k + 2] = static_cast<float>(zo);
    }
  }
}

// ---------------------------------------------------------------------------------------------------------------
// The run simulator.

bool RunSimulator::setup(const World& world, const RunConfig& config, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  if (!config.validate(err))
  {
    return false;
  }
  if (world.occupancy.empty() || world.labels.size() != world.occupancy.size() || world.rooms.empty())
  {
    *err = "the world is empty or has no rooms";
    return false;
  }
  config_ = config;
  world_ = world;
  if (!worldToLabelledMap(world, &map_, err))
  {
    return false;
  }
  if (!scan_sim_.setup(map_, config.scanner, err))
  {
    *err = "scanner: " + *err;
    return false;
  }
  if (!extruded_.setup(world_, config.extrusion, err))
  {
    return false;
  }
  // Room of every cell.
  const int W = world.occupancy.cols;
  const int H = world.occupancy.rows;
  const double res = world.resolution;
  room_grid_.assign(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), -1);
  room_centres_.assign(world.rooms.size(), PathPoint());
  for (const WorldRoom& room : world.rooms)
  {
    double area = 0.0, sx = 0.0, sy = 0.0;
    for (const WorldRect& r : room.interior)
    {
      area += r.area();
      sx += r.area() * 0.5 * (r.x_min + r.x_max);
      sy += r.area() * 0.5 * (r.y_min + r.y_max);
      const int c0 = std::max(0, static_cast<int>(std::floor((r.x_min - world.origin_x) / res)));
      const int c1 = std::min(W - 1, static_cast<int>(std::floor((r.x_max - world.origin_x) / res)));
      const int j0 = std::max(0, static_cast<int>(std::floor((r.y_min - world.origin_y) / res)));
      const int j1 = std::min(H - 1, static_cast<int>(std::floor((r.y_max - world.origin_y) / res)));
      for (int j = j0; j <= j1; ++j)
      {
        for (int c = c0; c <= c1; ++c)
        {
          const double x = world.origin_x + (c + 0.5) * res;
          const double y = world.origin_y + (j + 0.5) * res;
          if (r.contains(x, y))
          {
            room_grid_[static_cast<std::size_t>(H - 1 - j) * static_cast<std::size_t>(W) + c] =
                static_cast<int16_t>(room.id);
          }
        }
      }
    }
    if (area > 0.0 && room.id >= 0 && room.id < static_cast<int>(room_centres_.size()))
    {
      room_centres_[static_cast<std::size_t>(room.id)] = PathPoint{sx / area, sy / area};
    }
  }
  // Nearest blocked (occupied or unknown) cell of every cell, for clearance().
  {
    cv::Mat free_mask(H, W, CV_8UC1);
    for (int r = 0; r < H; ++r)
    {
      const uint8_t* occ = world.occupancy.ptr<uint8_t>(r);
      uint8_t* f = free_mask.ptr<uint8_t>(r);
      for (int c = 0; c < W; ++c)
      {
        f[c] = occ[c] == OCCUPANCY_FREE ? 255 : 0;
      }
    }
    nearest_blocked_.assign(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), -1);
    if (cv::countNonZero(free_mask) < W * H)
    {
      cv::Mat dist, labels;
      cv::distanceTransform(free_mask, dist, labels, cv::DIST_L2, 5, cv::DIST_LABEL_PIXEL);
      // Label -> index of its blocked pixel.
      std::vector<int> pixel_of_label(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) + 1, -1);
      for (int r = 0; r < H; ++r)
      {
        const uint8_t* f = free_mask.ptr<uint8_t>(r);
        const int* lab = labels.ptr<int>(r);
        for (int c = 0; c < W; ++c)
        {
          if (f[c] == 0)
          {
            pixel_of_label[static_cast<std::size_t>(lab[c])] = r * W + c;
          }
        }
      }
      for (int r = 0; r < H; ++r)
      {
        const int* lab = labels.ptr<int>(r);
        for (int c = 0; c < W; ++c)
        {
          nearest_blocked_[static_cast<std::size_t>(r) * W + c] = pixel_of_label[static_cast<std::size_t>(lab[c])];
        }
      }
    }
  }
  // Planner nodes: centres of every stride-th cell.
  const int s = config.motion.planning_stride;
  const int off = s / 2;
  node_cols_ = (W - off + s - 1) / s;
  node_rows_ = (H - off + s - 1) / s;
  nodes_.assign(static_cast<std::size_t>(node_cols_) * static_cast<std::size_t>(node_rows_), Node());
  const double inflation = config.motion.robot_radius + config.motion.planning_margin;
  for (int b = 0; b < node_rows_; ++b)
  {
    for (int a = 0; a < node_cols_; ++a)
    {
      Node& nd = nodes_[static_cast<std::size_t>(b) * node_cols_ + a];
      const int c = a * s + off;
      const int j = b * s + off;
      nd.x = world.origin_x + (c + 0.5) * res;
      nd.y = world.origin_y + (j + 0.5) * res;
      const double cl = clearance(nd.x, nd.y);
      nd.clearance = std::isfinite(cl) ? static_cast<float>(cl) : 0.0f;
      nd.room = roomAt(nd.x, nd.y);
      nd.component = nd.clearance >= inflation ? 0 : -1;
    }
  }
  // Connected components (8-connected without corner cutting, as the planner moves).
  int n_comp = 0;
  {
    std::vector<int> label(nodes_.size(), -1);
    std::vector<int> stack;
    for (std::size_t k = 0; k < nodes_.size(); ++k)
    {
      if (nodes_[k].component < 0 || label[k] >= 0)
      {
        continue;
      }
      label[k] = n_comp;
      stack.assign(1, static_cast<int>(k));
      while (!stack.empty())
      {
        const int cur = stack.back();
        stack.pop_back();
        const int a = cur % node_cols_;
        const int b = cur / node_cols_;
        for (int db = -1; db <= 1; ++db)
        {
          for (int da = -1; da <= 1; ++da)
          {
            const int na = a + da;
            const int nb = b + db;
            if ((da == 0 && db == 0) || na < 0 || nb < 0 || na >= node_cols_ || nb >= node_rows_)
            {
              continue;
            }
            const int nk = nb * node_cols_ + na;
            if (nodes_[static_cast<std::size_t>(nk)].component < 0 || label[static_cast<std::size_t>(nk)] >= 0)
            {
              continue;
            }
            if (da != 0 && db != 0 &&
                (nodes_[static_cast<std::size_t>(b * node_cols_ + na)].component < 0 ||
                 nodes_[static_cast<std::size_t>(nb * node_cols_ + a)].component < 0))
            {
              continue;
            }
            label[static_cast<std::size_t>(nk)] = n_comp;
            stack.push_back(nk);
          }
        }
      }
      ++n_comp;
    }
    for (std::size_t k = 0; k < nodes_.size(); ++k)
    {
      nodes_[k].component = label[k];
    }
  }
  if (n_comp == 0)
  {
    *err =
        "the world has no cell with clearance >= robot_radius + planning_margin (" + std::to_string(inflation) + " m)";
    return false;
  }
  // False-alarm types.
  false_alarm_types_ = config.camera_config.false_alarm_types;
  if (false_alarm_types_.empty())
  {
    std::set<std::string> types;
    for (const auto& o : world.objects)
    {
      types.insert(o.type);
    }
    false_alarm_types_.assign(types.begin(), types.end());
  }
  std::mt19937_64 rng = makeStream(config.seed, STREAM_START);
  if (!chooseStart(&rng, err))
  {
    return false;
  }
  // Goal nodes per room: reachable nodes with the most clearance in the room.
  room_goal_nodes_.assign(world.rooms.size(), {});
  std::vector<float> best(world.rooms.size(), 0.0f);
  for (const Node& nd : nodes_)
  {
    if (nd.component == component_ && nd.room >= 0 && nd.room < static_cast<int>(best.size()))
    {
      best[static_cast<std::size_t>(nd.room)] = std::max(best[static_cast<std::size_t>(nd.room)], nd.clearance);
    }
  }
  for (std::size_t k = 0; k < nodes_.size(); ++k)
  {
    const Node& nd = nodes_[k];
    if (nd.component == component_ && nd.room >= 0 && nd.room < static_cast<int>(best.size()) &&
        nd.clearance >= std::max(inflation, 0.8 * best[static_cast<std::size_t>(nd.room)]))
    {
      room_goal_nodes_[static_cast<std::size_t>(nd.room)].push_back(static_cast<int>(k));
    }
  }
  return true;
}

bool RunSimulator::chooseStart(std::mt19937_64* rng, std::string* error)
{
  const double inflation = config_.motion.robot_radius + config_.motion.planning_margin;
  if (config_.has_start_pose)
  {
    const int k = nearestNode(config_.start_pose.x, config_.start_pose.y, 0.5);
    if (k < 0 || !traversable(config_.start_pose.x, config_.start_pose.y))
    {
      *error = "start_pose: (" + std::to_string(config_.start_pose.x) + ", " + std::to_string(config_.start_pose.y) +
               ") is not drivable (clearance below robot_radius + planning_margin)";
      return false;
    }
    component_ = nodes_[static_cast<std::size_t>(k)].component;
    start_ = config_.start_pose;
    start_.theta = wrapAngle(start_.theta);
    return true;
  }
  // The largest component; a corridor node with generous clearance in it.
  std::map<int, int> sizes;
  for (const Node& nd : nodes_)
  {
    if (nd.component >= 0)
    {
      ++sizes[nd.component];
    }
  }
  int best_comp = -1;
  int best_size = 0;
  for (const auto& kv : sizes)
  {
    if (kv.second > best_size)
    {
      best_size = kv.second;
      best_comp = kv.first;
    }
  }
  component_ = best_comp;
  std::vector<int> candidates;
  for (const double extra : {0.2, 0.0})
  {
    for (int room : {0, -2})
    {
      candidates.clear();
      for (std::size_t k = 0; k < nodes_.size(); ++k)
      {
        const Node& nd = nodes_[k];
        if (nd.component == component_ && (room == -2 || nd.room == room) && nd.clearance >= inflation + extra)
        {
          candidates.push_back(static_cast<int>(k));
        }
      }
      if (!candidates.empty())
      {
        break;
      }
    }
    if (!candidates.empty())
    {
      break;
    }
  }
  if (candidates.empty())
  {
    *error = "no start pose found";
    return false;
  }
  const Node& nd = nodes_[static_cast<std::size_t>(candidates[uniformIndex(rng, candidates.size())])];
  start_.x = nd.x;
  start_.y = nd.y;
  start_.theta = wrapAngle(-PI + TWO_PI * uniform01(rng));
  return true;
}

double RunSimulator::clearance(double x, double y) const
{
  const int W = world_.occupancy.cols;
  const int H = world_.occupancy.rows;
  const double res = world_.resolution;
  const double gx = (x - world_.origin_x) / res;
  const double gy = (y - world_.origin_y) / res;
  const int c = static_cast<int>(std::floor(gx));
  const int j = static_cast<int>(std::floor(gy));
  if (c < 0 || j < 0 || c >= W || j >= H || nearest_blocked_.empty())
  {
    return 0.0;  // outside the map counts as unknown, i.e. blocked
  }
  // The nearest blocked cell of this cell and of its 8 neighbours; exact distance to each one's square.
  double best = INF;
  for (int dj = -1; dj <= 1; ++dj)
  {
    for (int dc = -1; dc <= 1; ++dc)
    {
      const int cc = c + dc;
      const int jj = j + dj;
      if (cc < 0 || jj < 0 || cc >= W || jj >= H)
      {
        continue;
      }
      const int b = nearest_blocked_[static_cast<std::size_t>(H - 1 - jj) * static_cast<std::size_t>(W) + cc];
      if (b < 0)
      {
        continue;
      }
      const int bc = b % W;
      const int bj = H - 1 - b / W;
      const double ex = std::max(0.0, std::fabs(gx - (bc + 0.5)) - 0.5);
      const double ey = std::max(0.0, std::fabs(gy - (bj + 0.5)) - 0.5);
      best = std::min(best, std::hypot(ex, ey) * res);
    }
  }
  return std::isfinite(best) ? best : 1e9;
}

bool RunSimulator::traversable(double x, double y) const
{
  return clearance(x, y) >= config_.motion.robot_radius + config_.motion.planning_margin;
}

int RunSimulator::roomAt(double x, double y) const
{
  int col = 0, row = 0;
  if (!world_.worldToCell(x, y, &col, &row) || room_grid_.empty())
  {
    return -1;
  }
  return room_grid_[static_cast<std::size_t>(row) * static_cast<std::size_t>(world_.occupancy.cols) + col];
}

int RunSimulator::nearestNode(double x, double y, double radius) const
{
  const double step = config_.motion.planning_stride * world_.resolution;
  const int off = config_.motion.planning_stride / 2;
  const double a0 = (x - world_.origin_x) / world_.resolution - 0.5 - off;
  const double b0 = (y - world_.origin_y) / world_.resolution - 0.5 - off;
  const int ac = static_cast<int>(std::lround(a0 / config_.motion.planning_stride));
  const int bc = static_cast<int>(std::lround(b0 / config_.motion.planning_stride));
  const int r = static_cast<int>(std::ceil(radius / step)) + 1;
  int best = -1;
  double best_d = INF;
  for (int b = std::max(0, bc - r); b <= std::min(node_rows_ - 1, bc + r); ++b)
  {
    for (int a = std::max(0, ac - r); a <= std::min(node_cols_ - 1, ac + r); ++a)
    {
      const int k = b * node_cols_ + a;
      const Node& nd = nodes_[static_cast<std::size_t>(k)];
      if (nd.component < 0)
      {
        continue;
      }
      const double d = std::hypot(nd.x - x, nd.y - y);
      if (d <= radius && d < best_d)
      {
        best_d = d;
        best = k;
      }
    }
  }
  return best;
}

bool RunSimulator::segmentClear(double x0, double y0, double x1, double y1, double min_clearance) const
{
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * world_.resolution))));
  for (int i = 0; i <= n; ++i)
  {
    const double u = static_cast<double>(i) / n;
    if (clearance(x0 + u * (x1 - x0), y0 + u * (y1 - y0)) < min_clearance)
    {
      return false;
    }
  }
  return true;
}

bool RunSimulator::planPath(double x0, double y0, double x1, double y1, std::vector<PathPoint>* path) const
{
  path->clear();
  const int start = nearestNode(x0, y0, 0.5);
  const int goal = nearestNode(x1, y1, 0.5);
  if (start < 0 || goal < 0 ||
      nodes_[static_cast<std::size_t>(start)].component != nodes_[static_cast<std::size_t>(goal)].component)
  {
    return false;
  }
  const MotionConfig& m = config_.motion;
  const double step = m.planning_stride * world_.resolution;
  const double pref = m.preferred_clearance;
  // A* with the octile heuristic (admissible: every step costs at least its length).
  const std::size_t n = nodes_.size();
  std::vector<double> cost(n, INF);
  std::vector<int> parent(n, -1);
  std::vector<uint8_t> closed(n, 0);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int ga = goal % node_cols_;
  const int gb = goal / node_cols_;
  auto heuristic = [&](int k)
  {
    const int da = std::abs(k % node_cols_ - ga);
    const int db = std::abs(k / node_cols_ - gb);
    return step * (std::max(da, db) + (std::sqrt(2.0) - 1.0) * std::min(da, db));
  };
  cost[static_cast<std::size_t>(start)] = 0.0;
  open.emplace(heuristic(start), start);
  bool found = false;
  while (!open.empty())
  {
    const int cur = open.top().second;
    open.pop();
    if (closed[static_cast<std::size_t>(cur)] != 0)
    {
      continue;
    }
    closed[static_cast<std::size_t>(cur)] = 1;
    if (cur == goal)
    {
      found = true;
      break;
    }
    const int a = cur % node_cols_;
    const int b = cur / node_cols_;
    for (int db = -1; db <= 1; ++db)
    {
      for (int da = -1; da <= 1; ++da)
      {
        const int na = a + da;
        const int nb = b + db;
        if ((da == 0 && db == 0) || na < 0 || nb < 0 || na >= node_cols_ || nb >= node_rows_)
        {
          continue;
        }
        const int nk = nb * node_cols_ + na;
        const Node& nd = nodes_[static_cast<std::size_t>(nk)];
        if (nd.component < 0 || closed[static_cast<std::size_t>(nk)] != 0)
        {
          continue;
        }
        if (da != 0 && db != 0 &&
            (nodes_[static_cast<std::size_t>(b * node_cols_ + na)].component < 0 ||
             nodes_[static_cast<std::size_t>(nb * node_cols_ + a)].component < 0))
        {
          continue;  // no corner cutting
        }
        const double len = (da != 0 && db != 0) ? step * std::sqrt(2.0) : step;
        const double penalty = pref > 0.0 ? std::max(0.0, pref - nd.clearance) / pref : 0.0;
        const double c = cost[static_cast<std::size_t>(cur)] + len * (1.0 + m.clearance_weight * penalty);
        if (c < cost[static_cast<std::size_t>(nk)])
        {
          cost[static_cast<std::size_t>(nk)] = c;
          parent[static_cast<std::size_t>(nk)] = cur;
          open.emplace(c + heuristic(nk), nk);
        }
      }
    }
  }
  if (!found)
  {
    return false;
  }
  std::vector<int> chain;
  for (int k = goal; k >= 0; k = parent[static_cast<std::size_t>(k)])
  {
    chain.push_back(k);
  }
  std::reverse(chain.begin(), chain.end());
  std::vector<PathPoint> pts;
  std::vector<double> cl;
  pts.push_back(PathPoint{x0, y0});
  cl.push_back(clearance(x0, y0));
  for (int k : chain)
  {
    const Node& nd = nodes_[static_cast<std::size_t>(k)];
    if (pts.size() == 1 && std::hypot(nd.x - x0, nd.y - y0) < 1e-9)
    {
      continue;
    }
    pts.push_back(PathPoint{nd.x, nd.y});
    cl.push_back(nd.clearance);
  }
  // String pulling: keep a shortcut while it is as clear as the A* route was (capped at pref).
  const double tol = 0.5 * world_.resolution;
  path->push_back(pts[0]);
  std::size_t i = 0;
  while (i + 1 < pts.size())
  {
    std::size_t best = i + 1;
    double cmin = std::min(cl[i], cl[i + 1]);
    for (std::size_t j = i + 2; j < pts.size(); ++j)
    {
      cmin = std::min(cmin, cl[j]);
      const double threshold = std::min(pref, cmin) - tol;
      if (!segmentClear(pts[i].x, pts[i].y, pts[j].x, pts[j].y, threshold))
      {
        break;
      }
      best = j;
    }
    path->push_back(pts[best]);
    i = best;
  }
  if (path->size() == 1)
  {
    path->push_back(pts[0]);  // start == goal: a zero-length route
  }
  return true;
}

void RunSimulator::scanAt(const Pose2D& pose, std::mt19937_64* rng, LaserScan* scan) const
{
  scan_sim_.simulate(pose.x, pose.y, pose.theta, rng, scan);
}

void RunSimulator::detectAt(const Pose2D& pose, std::mt19937_64* rng, std::vector<SimulatedDetection>* detections) const
{
  detections->clear();
  const CameraMount& mount = config_.camera_mount;
  const CameraConfig& c = config_.camera_config;
  const double ct = std::cos(pose.theta);
  const double st = std::sin(pose.theta);
  const double cx = pose.x + ct * mount.x - st * mount.y;
  const double cy = pose.y + st * mount.x + ct * mount.y;
  const double cyaw = pose.theta + mount.yaw;
  const double cc = std::cos(cyaw);
  const double sc = std::sin(cyaw);
  for (const WorldObject& o : world_.objects)
  {
    const double dx = o.x - cx;
    const double dy = o.y - cy;
    const double fwd = cc * dx + sc * dy;
    const double left = -sc * dx + cc * dy;
    const double range = std::hypot(fwd, left);
    if (range < c.min_range || range > c.max_range)
    {
      continue;
    }
    const double bearing = std::atan2(left, fwd);
    const double elevation = std::atan2(o.z - mount.z, range);
    if (std::fabs(bearing) > 0.5 * c.fov || std::fabs(elevation) > 0.5 * c.vertical_fov)
    {
      continue;
    }
    if (!extruded_.lineOfSight(cx, cy, mount.z, o.x, o.y, o.z, c.occlusion_tolerance))
    {
      continue;
    }
    SimulatedDetection d;
    d.type = o.type;
    d.object_id = o.id;
    d.bearing = bearing;
    d.range = range;
    d.score = c.score_mean;
    if (rng != nullptr)
    {
      // Draws: one uniform (miss), then three standard normals (bearing, range, score).
      if (uniform01(rng) < c.miss_rate)
      {
        continue;
      }
      d.bearing = wrapAngle(bearing + c.bearing_noise * standardNormal(rng));
      d.range = std::max(0.0, range + (c.range_noise + c.range_noise_fraction * range) * standardNormal(rng));
      d.score = clampValue(c.score_mean + c.score_sigma * standardNormal(rng), 0.01, 1.0);
    }
    detections->push_back(d);
  }
  if (rng == nullptr || false_alarm_types_.empty())
  {
    return;
  }
  const int n_false = poisson(rng, c.false_alarm_rate);
  for (int i = 0; i < n_false; ++i)
  {
    SimulatedDetection d;
    d.type = false_alarm_types_[uniformIndex(rng, false_alarm_types_.size())];
    d.bearing = (uniform01(rng) - 0.5) * c.fov;
    d.range = c.min_range + (c.max_range - c.min_range) * uniform01(rng);
    d.score = clampValue(c.false_alarm_score_mean + c.score_sigma * standardNormal(rng), 0.01, 1.0);
    d.object_id = -1;
    detections->push_back(d);
  }
}

void RunSimulator::depthAt(const Pose2D& pose, std::mt19937_64* rng, DepthImage* image) const
{
  const CameraMount& mount = config_.camera_mount;
  const double ct = std::cos(pose.theta);
  const double st = std::sin(pose.theta);
  extruded_.renderDepth(pose.x + ct * mount.x - st * mount.y, pose.y + st * mount.x + ct * mount.y, mount.z,
                        pose.theta + mount.yaw, config_.depth_config, rng, image);
}

namespace
{
/// rad: the robot drives forward only while the carrot is within this angle of its heading (else it turns).
constexpr double HEADING_GATE = 0.5;
/// m: the safety check brakes before the clearance ahead drops below robot_radius + SAFETY_MARGIN.
constexpr double SAFETY_MARGIN = 0.03;

/// What the robot is doing.
enum class Mode
{
  PLAN,
  FOLLOW,
  PAUSE,
  STOP,
  TURN,
  LOOK  ///< a full circle on the spot (MotionConfig::look_around), then the mode drawn at the goal
};

/// Sample times of one stream: k / rate in integer nanoseconds.
struct Schedule
{
  double rate = 0.0;
  bool enabled = false;
  int64_t k = 0;
  int64_t next() const
  {
    return static_cast<int64_t>(std::llround(static_cast<double>(k) * 1e9 / rate));
  }
};

}  // namespace

bool RunSimulator::run(RunSink* sink, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  if (!scan_sim_.ready() || nodes_.empty())
  {
    *err = "RunSimulator::run() before a successful setup()";
    return false;
  }
  stats_ = RunStatistics();
  const MotionConfig& m = config_.motion;
  std::mt19937_64 motion_rng = makeStream(config_.seed, STREAM_MOTION);
  std::mt19937_64 odom_rng = makeStream(config_.seed, STREAM_ODOMETRY);
  std::mt19937_64 laser_rng = makeStream(config_.seed, STREAM_LASER);
  std::mt19937_64 camera_rng = makeStream(config_.seed, STREAM_CAMERA);
  std::mt19937_64 depth_rng = makeStream(config_.seed, STREAM_DEPTH);
  OdometrySimulator odometry(config_.odometry);
  odometry.reset(start_);

  const int64_t dt_ns = std::max<int64_t>(1, std::llround(1e9 / m.control_rate));
  const double dt = static_cast<double>(dt_ns) * 1e-9;
  const int64_t end_ns = static_cast<int64_t>(std::llround(config_.duration * 1e9));
  // Streams in tie order: odometry, scan, camera, depth.
  Schedule sched[4];
  sched[0].rate = config_.odom_rate;
  sched[0].enabled = true;
  sched[1].rate = config_.scan_rate;
  sched[1].enabled = true;
  sched[2].rate = config_.camera_config.rate;
  sched[2].enabled = config_.camera;
  sched[3].rate = config_.depth_config.rate;
  sched[3].enabled = config_.depth;

  Pose2D pose = start_;
  double v = 0.0;
  double w = 0.0;
  Mode mode = Mode::PLAN;
  Mode after_pause = Mode::PLAN;
  double mode_until = 0.0;
  double deadline = 0.0;
  double turn_target = 0.0;
  int goal_room = -1;            // room of the current goal
  std::set<int> looked_around;   // rooms in which the full circle was turned
  double look_turned = 0.0;      // rad turned so far in LOOK
  Mode after_look = Mode::PLAN;  // mode drawn at the goal, entered after LOOK
  double look_hold = 0.0;        // s of STOP drawn at the goal, served after LOOK
  std::vector<PathPoint> path;
  std::vector<double> seg_len;
  std::size_t seg = 0;
  int last_room = roomAt(pose.x, pose.y);
  if (last_room >= 0)
  {
    stats_.rooms_visited.insert(last_room);
  }
  stats_.min_clearance = clearance(pose.x, pose.y);
  const double vertex_tolerance = 0.05;
  int next_progress = 1;

  // Turn angle at path vertex k (0 < k < n - 1).
  auto turnAt = [&](std::size_t k)
  {
    const double a0 = std::atan2(path[k].y - path[k - 1].y, path[k].x - path[k - 1].x);
    const double a1 = std::atan2(path[k + 1].y - path[k].y, path[k + 1].x - path[k].x);
    return std::fabs(wrapAngle(a1 - a0));
  };
  auto vertexSpeed = [&](std::size_t k)
  {
    if (k + 1 >= path.size())
    {
      return 0.0;
    }
    const double turn = turnAt(k);
    return turn < 0.3 ? m.max_linear_speed : std::max(0.05, m.max_linear_speed * (1.0 - turn / (0.5 * PI)));
  };
  auto chooseGoal = [&](double now)
  {
    for (int attempt = 0; attempt < 12; ++attempt)
    {
      // Candidate rooms: reachable and not the current one.
      std::vector<int> rooms;
      std::vector<double> weights;
      const bool corridor = uniform01(&motion_rng) < m.corridor_goal_probability;
      for (std::size_t r = 0; r < room_goal_nodes_.size(); ++r)
      {
        if (room_goal_nodes_[r].empty() || static_cast<int>(r) == last_room || (corridor != (r == 0)))
        {
          continue;
        }
        const double d = std::hypot(room_centres_[r].x - pose.x, room_centres_[r].y - pose.y);
        rooms.push_back(static_cast<int>(r));
        weights.push_back(std::exp(-d / m.goal_locality));
      }
      if (rooms.empty())
      {
        continue;
      }
      double total = 0.0;
      for (double x : weights)
      {
        total += x;
      }
      double u = uniform01(&motion_rng) * total;
      std::size_t pick = 0;
      while (pick + 1 < rooms.size() && u >= weights[pick])
      {
        u -= weights[pick];
        ++pick;
      }
      const int room = rooms[pick];
      const std::vector<int>& cands = room_goal_nodes_[static_cast<std::size_t>(room)];
      int node = cands[uniformIndex(&motion_rng, cands.size())];
      if (room == 0)
      {
        // The corridor is long: a node drawn with the same locality weight, at least 2 m away.
        std::vector<double> node_w(cands.size(), 0.0);
        double node_total = 0.0;
        for (std::size_t q = 0; q < cands.size(); ++q)
        {
          const Node& nd = nodes_[static_cast<std::size_t>(cands[q])];
          const double d = std::hypot(nd.x - pose.x, nd.y - pose.y);
          node_w[q] = d > 2.0 ? std::exp(-d / m.goal_locality) : 0.0;
          node_total += node_w[q];
        }
        if (node_total > 0.0)
        {
          double r = uniform01(&motion_rng) * node_total;
          std::size_t q = 0;
          while (q + 1 < cands.size() && r >= node_w[q])
          {
            r -= node_w[q];
            ++q;
          }
          node = cands[q];
        }
      }
      const Node& g = nodes_[static_cast<std::size_t>(node)];
      std::vector<PathPoint> p;
      if (!planPath(pose.x, pose.y, g.x, g.y, &p))
      {
        ++stats_.goals_abandoned;
        continue;
      }
      path = p;
      goal_room = room;
      seg_len.assign(path.size(), 0.0);
      double total_len = 0.0;
      for (std::size_t k = 0; k + 1 < path.size(); ++k)
      {
        seg_len[k] = std::hypot(path[k + 1].x - path[k].x, path[k + 1].y - path[k].y);
        total_len += seg_len[k];
      }
      seg = 0;
      deadline = now + 3.0 * total_len / m.max_linear_speed + 30.0;
      return true;
    }
    return false;
  };

  for (int64_t t_ns = 0; t_ns < end_ns; t_ns += dt_ns)
  {
    const double now = static_cast<double>(t_ns) * 1e-9;
    // ---- controller: desired (v, w) for [now, now + dt)
    double v_des = 0.0;
    double w_des = 0.0;
    if (mode == Mode::PLAN)
    {
      if (chooseGoal(now))
      {
        mode = Mode::FOLLOW;
      }
      else
      {
        mode = Mode::STOP;  // nowhere to go: wait and try again
        mode_until = now + 5.0;
        ++stats_.stops;
      }
    }
    if (mode == Mode::FOLLOW)
    {
      const std::size_t n = path.size();
      while (seg + 2 < n)
      {
        const PathPoint& a = path[seg];
        const PathPoint& b = path[seg + 1];
        const double len2 = seg_len[seg] * seg_len[seg];
        const double u = len2 > 0.0 ? ((pose.x - a.x) * (b.x - a.x) + (pose.y - a.y) * (b.y - a.y)) / len2 : 1.0;
        if (u >= 1.0 || std::hypot(pose.x - b.x, pose.y - b.y) < vertex_tolerance)
        {
          ++seg;
        }
        else
        {
          break;
        }
      }
      const PathPoint& a = path[seg];
      const PathPoint& b = path[seg + 1];
      const double dv = std::hypot(b.x - pose.x, b.y - pose.y);
      if (seg + 2 == n && dv < m.goal_tolerance)
      {
        ++stats_.goals_reached;
        if (uniform01(&motion_rng) < m.stop_probability)
        {
          mode = Mode::STOP;
          mode_until = now + uniformIn(&motion_rng, m.stop_duration);
          ++stats_.stops;
        }
        else
        {
          mode = Mode::PLAN;
        }
        after_pause = uniform01(&motion_rng) < m.turn_probability ? Mode::TURN : Mode::PLAN;
        turn_target = wrapAngle(-PI + TWO_PI * uniform01(&motion_rng));
        if (mode == Mode::PLAN && after_pause == Mode::TURN)
        {
          mode = Mode::TURN;
        }
        // The survey comes first; the draws above are the same with or without it.
        if (m.look_around && goal_room > 0 && looked_around.insert(goal_room).second)
        {
          after_look = mode;
          look_hold = mode == Mode::STOP ? mode_until - now : 0.0;
          look_turned = 0.0;
          mode = Mode::LOOK;
          ++stats_.look_arounds;
        }
      }
      else if (now > deadline)
      {
        ++stats_.goals_abandoned;
        mode = Mode::PLAN;
      }
      else
      {
        // Carrot: lookahead along the route from the projection, not past a sharp vertex.
        const double len = seg_len[seg];
        double u = len > 0.0 ? ((pose.x - a.x) * (b.x - a.x) + (pose.y - a.y) * (b.y - a.y)) / (len * len) : 1.0;
        u = clampValue(u, 0.0, 1.0);
        double px = a.x + u * (b.x - a.x);
        double py = a.y + u * (b.y - a.y);
        double remaining = m.lookahead;
        std::size_t k = seg;
        while (true)
        {
          const double to_end = std::hypot(path[k + 1].x - px, path[k + 1].y - py);
          if (remaining <= to_end)
          {
            const double f = to_end > 0.0 ? remaining / to_end : 0.0;
            px += f * (path[k + 1].x - px);
            py += f * (path[k + 1].y - py);
            break;
          }
          remaining -= to_end;
          px = path[k + 1].x;
          py = path[k + 1].y;
          if (k + 2 >= n || turnAt(k + 1) >= 0.3)
          {
            break;
          }
          ++k;
        }
        const double alpha = wrapAngle(std::atan2(py - pose.y, px - pose.x) - pose.theta);
        // Speed: braking profile towards the next vertices and the goal.
        double v_lim = m.max_linear_speed;
        double dist = dv;
        for (std::size_t q = seg + 1; q < n; ++q)
        {
          const double vq = vertexSpeed(q);
          v_lim = std::min(v_lim, std::sqrt(vq * vq + 2.0 * m.linear_acceleration * dist));
          if (q < n - 1)
          {
            dist += seg_len[q];
          }
          if (dist > m.max_linear_speed * m.max_linear_speed / m.linear_acceleration + 1.0)
          {
            break;
          }
        }
        v_lim = std::max(0.03, v_lim);
        // Drive only roughly towards the carrot: full speed straight on, none beyond HEADING_GATE.
        v_des = v_lim * std::max(0.0, 1.0 - std::fabs(alpha) / HEADING_GATE);
        w_des = clampValue(2.0 * alpha, -m.max_angular_speed, m.max_angular_speed);
        const double w_brake = std::sqrt(2.0 * m.angular_acceleration * std::fabs(alpha));
        w_des = clampValue(w_des, -w_brake, w_brake);
        if (m.transit_stop_rate > 0.0 && uniform01(&motion_rng) < m.transit_stop_rate * dt)
        {
          mode = Mode::PAUSE;
          mode_until = now + uniformIn(&motion_rng, m.transit_stop_duration);
          deadline += mode_until - now;
          ++stats_.stops;
          v_des = 0.0;
          w_des = 0.0;
        }
      }
    }
    if (mode == Mode::PAUSE || mode == Mode::STOP)
    {
      if (now >= mode_until && v == 0.0 && w == 0.0)
      {
        mode = mode == Mode::PAUSE ? Mode::FOLLOW : after_pause;
        after_pause = Mode::PLAN;
      }
    }
    if (mode == Mode::TURN)
    {
      const double alpha = wrapAngle(turn_target - pose.theta);
      if (std::fabs(alpha) < 0.02 && std::fabs(w) < 0.05)
      {
        mode = Mode::PLAN;
      }
      else
      {
        w_des = clampValue(2.0 * alpha, -m.max_angular_speed, m.max_angular_speed);
        const double w_brake = std::sqrt(2.0 * m.angular_acceleration * std::fabs(alpha));
        w_des = clampValue(w_des, -w_brake, w_brake);
      }
    }
    if (mode == Mode::LOOK)
    {
      const double alpha = TWO_PI - look_turned;  // left to turn, counter-clockwise
      if (v > 0.0)
      {
        w_des = 0.0;  // come to a halt at the goal first: the circle is turned on the spot
      }
      else if (alpha < 0.02 && std::fabs(w) < 0.05)
      {
        mode = after_look;
        mode_until = now + look_hold;
      }
      else
      {
        w_des = std::min(m.max_angular_speed,
                         std::min(2.0 * alpha, std::sqrt(2.0 * m.angular_acceleration * std::max(0.0, alpha))));
      }
    }
    if (mode != Mode::FOLLOW && mode != Mode::TURN && mode != Mode::LOOK)
    {
      v_des = 0.0;
      w_des = 0.0;
    }
    // Acceleration limits; exact zeros when stopping so that stationary periods are exactly stationary.
    const double dv_max = m.linear_acceleration * dt;
    const double dw_max = m.angular_acceleration * dt;
    const double v_prev = v;
    v = std::fabs(v_des - v) <= dv_max ? v_des : v + (v_des > v ? dv_max : -dv_max);
    w = std::fabs(w_des - w) <= dw_max ? w_des : w + (w_des > w ? dw_max : -dw_max);
    if (mode == Mode::LOOK && v == 0.0)
    {
      look_turned += w * dt;  // on the spot only; signed, so a clockwise drift while halting is made up
    }
    // Safety: brake when the points ahead within the braking distance come closer to an obstacle than
    // robot_radius + SAFETY_MARGIN (and closer than the robot is now), so that tracking errors never make the
    // body touch anything.
    if (v > 0.0)
    {
      const double here = clearance(pose.x, pose.y);
      const double reach = v * v / (2.0 * m.linear_acceleration) + 2.0 * v * dt;
      bool unsafe = false;
      for (int q = 1; q <= 4 && !unsafe; ++q)
      {
        const double tq = reach / v * q / 4.0;
        const Pose2D ahead = integrateUnicycle(pose, v, w, tq);
        const double c = clearance(ahead.x, ahead.y);
        unsafe = c < m.robot_radius + SAFETY_MARGIN && c < here;
      }
      if (unsafe)
      {
        v = std::max(0.0, v_prev - dv_max);
        ++stats_.safety_brakes;
      }
    }

    // ---- samples in [now, now + dt), in time order (ties: odometry, scan, camera, depth)
    const int64_t step_end = std::min(t_ns + dt_ns, end_ns);
    while (true)
    {
      int which = -1;
      int64_t when = step_end;
      for (int s = 0; s < 4; ++s)
      {
        if (sched[s].enabled && sched[s].next() < when)
        {
          when = sched[s].next();
          which = s;
        }
      }
      if (which < 0)
      {
        break;
      }
      ++sched[which].k;
      const Pose2D p = integrateUnicycle(pose, v, w, static_cast<double>(when - t_ns) * 1e-9);
      const double stamp = config_.start_time + static_cast<double>(when) * 1e-9;
      bool ok = true;
      if (which == 0)
      {
        OdometrySample o;
        o.t = stamp;
        o.odom = odometry.advance(p, &odom_rng);
        o.linear_velocity = v * (1.0 + config_.odometry.translation_bias);
        o.angular_velocity = w * (1.0 + config_.odometry.rotation_bias);
        o.truth = p;
        ++stats_.odometry;
        ok = sink->onOdometry(o, err);
      }
      else if (which == 1)
      {
        ScanSample s;
        s.t = stamp;
        s.truth = p;
        s.odom = odometry.advance(p, &odom_rng);
        scan_sim_.simulate(p.x, p.y, p.theta, &laser_rng, &s.scan);
        int col = 0, row = 0;
        s.class_id = map_.worldToCell(p.x, p.y, &col, &row) ? map_.classId(col, row) : 0;
        s.label = map_.classNameOf(s.class_id);
        s.room_id = roomAt(p.x, p.y);
        ++stats_.scans;
        ok = sink->onScan(s, err);
      }
      else if (which == 2)
      {
        CameraSample c;
        c.t = stamp;
        c.truth = p;
        detectAt(p, &camera_rng, &c.detections);
        ++stats_.camera_frames;
        stats_.detections += c.detections.size();
        ok = sink->onCamera(c, err);
      }
      else
      {
        DepthSample d;
        d.t = stamp;
        d.truth = p;
        depthAt(p, &depth_rng, &d.image);
        ++stats_.depth_frames;
        ok = sink->onDepth(d, err);
      }
      if (!ok)
      {
        return false;
      }
    }

    // ---- motion over the step
    const Pose2D next = integrateUnicycle(pose, v, w, dt);
    stats_.distance += std::fabs(v) * dt;
    stats_.rotation += std::fabs(w) * dt;
    if (v == 0.0 && w == 0.0)
    {
      stats_.stationary_time += dt;
    }
    pose = next;
    stats_.min_clearance = std::min(stats_.min_clearance, clearance(pose.x, pose.y));
    const int room = roomAt(pose.x, pose.y);
    if (room >= 0)
    {
      if (last_room >= 0 && room != last_room)
      {
        ++stats_.room_changes;
      }
      last_room = room;
      stats_.rooms_visited.insert(room);
    }
    while (next_progress <= 10 && t_ns + dt_ns >= end_ns * next_progress / 10)
    {
      sink->onProgress(next_progress / 10.0);
      ++next_progress;
    }
  }
  return true;
}

}  // namespace semantic_places
