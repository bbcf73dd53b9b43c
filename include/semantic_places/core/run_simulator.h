/**
 * @file run_simulator.h
 * @brief Simulated robot runs in a generated building (world_generator.h) with exact ground truth: collision-free
 *        routes between rooms, drifting odometry, laser scans, camera object detections and Kinect-like depth
 *        clouds. ROS-free; the `simulate_run` tool writes what this produces into a ROS bag.
 *
 * Motion. Goal rooms are drawn near the current room (weight exp(-distance / goal_locality)), a goal point inside
 * the room among the cells with the most clearance, and a route is planned by A* on a coarse 8-connected grid (every
 * planning_stride-th map cell, no corner cutting) over the cells whose clearance (distance to the nearest
 * occupied / unknown cell) is at least robot_radius + planning_margin. Closed doors are occupied in the map, so they
 * are walls; half-open leaves narrow their doorway and may close it. A step costs its length times
 * (1 + clearance_weight * max(0, preferred_clearance - c) / preferred_clearance), which keeps routes in the middle
 * of corridors and doorways. The route is then shortened by string pulling: a shortcut is kept when every point of
 * it has at least the clearance the A* route had there (capped at preferred_clearance, never below the inflation).
 * A unicycle controller follows the polyline: a carrot at `lookahead` along the path (stopping at sharp vertices),
 * speeds limited by max_linear_speed / max_angular_speed, accelerations by the limits, slowing down so that it
 * reaches sharp vertices and the goal almost stopped (v <= sqrt(v_vertex^2 + 2 a d)), driving slower the larger
 * the heading error and turning on the spot beyond 0.5 rad. A safety check brakes whenever the points within the
 * braking distance ahead come closer than robot_radius + 3 cm to an obstacle (and closer than the robot is), so the
 * body never touches anything even where a route squeezes through a half-open door. At a goal it stops with
 * stop_probability for stop_duration, and may turn to a random heading; it also pauses at random while driving
 * (transit_stop_rate). Exact unicycle integration at control_rate; sensor samples take the pose at their own stamp.
 *
 * Odometry. The odometry motion model of Thrun, Burgard and Fox, Probabilistic Robotics (2005), Table 5.6
 * (sample_motion_model_odometry: rot1, trans, rot2, alpha1..alpha4), applied to the true motion between successive
 * odometry updates, with one change: the variances are linear in the increments instead of quadratic
 * (var(rot1) = alpha1 |rot1| + alpha2 trans, ...), so the drift is a random walk whose spread depends on the
 * distance and rotation driven and not on how often the odometry is sampled (with the book's quadratic form the
 * drift of a 20 Hz odometry would vanish). Systematic scale errors (translation_bias, rotation_bias) model a wrong
 * wheel radius / wheel base. The odom frame starts at the robot's start pose (odometry (0, 0, 0)).
 *
 * Sensors. Laser scans are ScanSimulator::simulate() at the true pose (mounting in ScanSimulatorConfig). Camera
 * detections: every object of the world inside the camera's horizontal and vertical field of view and range whose
 * line of sight is free (ExtrudedWorld::lineOfSight(): walls, closed door leaves, furniture up to its height and
 * door lintels block it; open doorways do not), minus misses, plus Poisson false alarms of a random type.
 * Depth clouds: ExtrudedWorld::renderDepth(), an organized cloud in the optical frame (REP 103: z forward, x right,
 * y down) with Kinect-like noise sigma_z = noise_coefficient * z^2 (Khoshelham & Oude Elberink, Sensors 12(2),
 * 2012: 1.425e-3 z^2), missing returns (NaN) beyond max_depth, below min_depth, at grazing incidence and by random
 * dropout.
 *
 * Determinism: every random draw comes from std::mt19937_64 streams derived from the seed, one per purpose (motion,
 * odometry, laser, camera, depth), through scan_simulator.h's portable transforms; enabling the camera or the depth
 * camera therefore changes neither the route, the odometry nor the scans. The same world, config and seed give the
 * same samples.
 *
 * Units: SI (m, rad, s, Hz); poses are in the map frame of the world, headings in [-pi, pi).
 */
#ifndef SEMANTIC_PLACES_CORE_RUN_SIMULATOR_H
#define SEMANTIC_PLACES_CORE_RUN_SIMULATOR_H

#include <cstddef>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/laser_scan.h"
#include "semantic_places/core/scan_simulator.h"
#include "semantic_places/core/world_generator.h"

namespace semantic_places
{
/**
 * Reads a world folder as writeWorld() writes it: map.yaml (with map.png and labels.png), doors.yaml, rooms.yaml
 * (rooms and furniture) and objects.yaml. Only what the simulator needs is restored (the furniture and object
 * tables, door poses and states, room rectangles, the grids); the map origin yaw must be 0.
 * @return false with "<file>: <problem>" in *error; *world is then left unspecified.
 */
bool readWorld(const std::string& dir, World* world, std::string* error);

/// A planar pose: x, y (m), theta (rad).
struct Pose2D
{
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// A point of a planned route (m, map frame).
struct PathPoint
{
  double x = 0.0;
  double y = 0.0;
};

/// How the robot moves (see the file comment).
struct MotionConfig
{
  double robot_radius = 0.2;                   ///< m, footprint radius: the driven path keeps this clearance
  double planning_margin = 0.1;                ///< m, added to robot_radius for planning (allows for tracking error)
  double preferred_clearance = 0.6;            ///< m, routes are pulled towards this clearance where there is room
  double clearance_weight = 2.0;               ///< cost weight of clearance below preferred_clearance (0 = shortest)
  int planning_stride = 2;                     ///< planner node every N map cells (>= 1)
  double max_linear_speed = 0.5;               ///< m/s
  double max_angular_speed = 0.8;              ///< rad/s
  double linear_acceleration = 0.5;            ///< m/s^2, also the braking limit
  double angular_acceleration = 1.5;           ///< rad/s^2
  double lookahead = 0.5;                      ///< m, carrot distance along the route
  double goal_tolerance = 0.15;                ///< m, a goal is reached within this distance
  double control_rate = 50.0;                  ///< Hz, controller rate and integration step
  double goal_locality = 8.0;                  ///< m, goal rooms are drawn with weight exp(-distance / goal_locality)
  double corridor_goal_probability = 0.15;     ///< chance that the next goal is in the corridor (room 0)
  double stop_probability = 0.6;               ///< chance to stop at a reached goal
  WorldRange stop_duration{2.0, 6.0};          ///< s, uniform
  double turn_probability = 0.5;               ///< chance to turn on the spot to a random heading at a goal
  double transit_stop_rate = 0.01;             ///< 1/s, rate of short pauses while driving (Poisson)
  WorldRange transit_stop_duration{1.0, 3.0};  ///< s, uniform

  /// At the first goal reached in each room (not the corridor), halt and turn one full circle on the spot before
  /// anything else: a robot surveying a room for its objects. Off by default (runs are then unchanged, draw for draw).
  bool look_around = false;
};

/// Odometry noise (Probabilistic Robotics Table 5.6 with variances linear in the increments, see the file comment).
struct OdometryNoiseConfig
{
  double alpha1 = 5.0e-4;         ///< rad^2 per rad: rotation noise from rotation (sigma 3.2 deg per full turn)
  double alpha2 = 2.0e-4;         ///< rad^2 per m: rotation noise from translation (heading sigma 3.6 deg per 10 m)
  double alpha3 = 4.0e-4;         ///< m^2 per m: translation noise from translation (sigma 6 cm per 10 m)
  double alpha4 = 5.0e-5;         ///< m^2 per rad: translation noise from rotation (sigma 1.8 cm per full turn)
  double translation_bias = 0.0;  ///< systematic relative error of measured translation (0.01: reads 1 % long)
  double rotation_bias = 0.0;     ///< systematic relative error of measured rotation
};

/// Where a camera sits on the robot: camera_link in base_link (x forward, y left, z up; optical axis along x).
struct CameraMount
{
  double x = 0.1;    ///< m
  double y = 0.0;    ///< m
  double z = 1.0;    ///< m, height above the floor
  double yaw = 0.0;  ///< rad; the camera is level (no pitch, no roll)
};

/// Simulated object detector.
struct CameraConfig
{
  double rate = 5.0;                         ///< Hz
  double fov = 1.0471975511965976;           ///< rad, horizontal field of view (60 deg)
  double vertical_fov = 0.7853981633974483;  ///< rad, vertical field of view (45 deg)
  double min_range = 0.3;                    ///< m, horizontal distance
  double max_range = 6.0;                    ///< m
  double miss_rate = 0.1;                    ///< probability that a visible object is not reported
  double false_alarm_rate = 0.05;            ///< expected false alarms per frame (Poisson)
  double bearing_noise = 0.02;               ///< rad, Gaussian sigma
  double range_noise = 0.05;                 ///< m, Gaussian sigma (plus range_noise_fraction * range)
  double range_noise_fraction = 0.02;
  double score_mean = 0.85;  ///< score of a true detection: Gaussian, clipped to [0.01, 1]
  double score_sigma = 0.1;
  double false_alarm_score_mean = 0.45;  ///< score of a false alarm
  double occlusion_tolerance =
      0.3;  ///< m, the last part of the line of sight (the object's own support) is not checked
  std::vector<std::string> false_alarm_types;  ///< types of false alarms; empty = the world's object types
};

/// Kinect-like depth camera, sharing the CameraMount (an RGB-D sensor: its optical frame is camera_link rotated to
/// z forward, x right, y down).
struct DepthCameraConfig
{
  double rate = 2.0;  ///< Hz
  int width = 320;    ///< pixels
  int height = 240;   ///< pixels
  double fx = 285.0;  ///< px (Kinect v1 at 320 x 240: ~58 deg horizontal field of view)
  double fy = 285.0;
  double cx = 159.5;  ///< px
  double cy = 119.5;
  double min_depth = 0.5;                     ///< m, optical z; closer returns are NaN
  double max_depth = 4.5;                     ///< m, optical z; farther returns are NaN
  double noise_coefficient = 1.5e-3;          ///< sigma_z = noise_coefficient * z^2 (m)
  double dropout = 0.01;                      ///< probability of a random missing return
  double max_incidence = 1.3089969389957472;  ///< rad (75 deg); returns at a more grazing incidence are NaN
};

/// Heights of the 2D world extruded to 3D (ExtrudedWorld).
struct ExtrusionConfig
{
  double wall_height = 2.8;           ///< m, walls, unknown cells and the ceiling
  double door_height = 2.05;          ///< m, door leaves and the underside of the lintel over a doorway
  double table_top_thickness = 0.04;  ///< m, tables are occupied in the map only at their legs
  /// Closed leaves as a vertical plane on the wall's centre line, set back wall_thickness / 2 from both wall faces
  /// (with the lintel above it), instead of their occupied cells (one cell row, flush with one face). Off by
  /// default (runs stay byte-identical); simulate_run --closed-leaf-centred.
  bool closed_leaf_centred = false;
};

/// Everything a run is made of. The defaults: 10 minutes, laser 10 Hz, odometry 20 Hz, a 360 deg / 360 beam /
/// 20 m scanner with 1 cm noise and +Inf for no return (REP 117; the default place model is trained for this
/// scanner), mounted at the robot centre 0.3 m above the floor; camera and depth camera off.
struct RunConfig
{
  RunConfig();

  double duration = 600.0;     ///< s of simulated time
  double start_time = 1000.0;  ///< s, stamp of the first sample (a fixed epoch, so bags are reproducible)
  uint64_t seed = 1;
  double scan_rate = 10.0;      ///< Hz
  double odom_rate = 20.0;      ///< Hz
  ScanSimulatorConfig scanner;  ///< laser geometry, noise, no-return encoding and mounting (x, y, yaw)
  double laser_z = 0.3;         ///< m, laser height (for the tf only; the scan plane is the 2D map)
  MotionConfig motion;
  OdometryNoiseConfig odometry;
  bool camera = false;  ///< produce object detections
  CameraMount camera_mount;
  CameraConfig camera_config;
  bool depth = false;  ///< produce depth clouds (--kinect)
  DepthCameraConfig depth_config;
  ExtrusionConfig extrusion;
  bool has_start_pose = false;  ///< start at start_pose instead of a random corridor pose
  Pose2D start_pose;

  /// Checks ranges and consistency; false with "<key>: <problem>" in *error.
  bool validate(std::string* error) const;
};

/**
 * Reads a run config YAML: top-level keys duration, start_time, seed, scan_rate, odom_rate, laser_z, camera,
 * depth, start_pose ([x, y, theta]) and the sections scanner {fov, beams, angle_min, range_min, max_range,
 * range_noise_sigma, no_return, x, y, yaw}, motion {...}, odometry {...}, camera_mount {...}, camera_config {...},
 * depth_config {...}, extrusion {...} with the field names of the structs (ranges as [min, max]). Keys not given
 * keep their values in *config; unknown keys are errors. Does not validate().
 * @return false with "<path>: <problem>" in *error; *config is then unchanged.
 */
bool loadRunConfig(const std::string& path, RunConfig* config, std::string* error);
/// As loadRunConfig(), from YAML text (messages start with "<yaml>").
bool parseRunConfig(const std::string& yaml_text, RunConfig* config, std::string* error);
/// The config as YAML that parseRunConfig() reads back (every key, with units in comments).
std::string runConfigYaml(const RunConfig& config);

/// Odometry that drifts (see the file comment). Deterministic for its rng.
class OdometrySimulator
{
public:
  OdometrySimulator() = default;
  explicit OdometrySimulator(const OdometryNoiseConfig& config) : config_(config)
  {
  }
  /// Starts at true pose truth with the odometry reading odom.
  void reset(const Pose2D& truth, const Pose2D& odom = Pose2D());
  /// Moves the odometry by the true motion since the last call (or reset()), with noise from *rng (three
  /// standard normals: rot1, trans, rot2; none when the robot did not move). Returns the new odometry pose.
  const Pose2D& advance(const Pose2D& truth, std::mt19937_64* rng);
  const Pose2D& pose() const
  {
    return odom_;
  }

private:
  OdometryNoiseConfig config_;
  Pose2D last_truth_;
  Pose2D odom_;
};

/// One odometry sample (at odom_rate).
struct OdometrySample
{
  double t = 0.0;                 ///< s, absolute stamp (start_time + k / odom_rate)
  Pose2D odom;                    ///< odometry pose in the odom frame
  double linear_velocity = 0.0;   ///< m/s, measured (with the translation bias), base_link x
  double angular_velocity = 0.0;  ///< rad/s, measured (with the rotation bias)
  Pose2D truth;                   ///< true pose in the map frame
};

/// One laser scan (at scan_rate) with its ground truth.
struct ScanSample
{
  double t = 0.0;
  LaserScan scan;
  Pose2D truth;       ///< true robot pose (map frame)
  Pose2D odom;        ///< odometry at the same instant
  int class_id = 0;   ///< class of the labels cell under the robot centre (0 = unlabelled)
  std::string label;  ///< its name, "unlabelled" for 0
  int room_id = -1;   ///< room whose interior contains the robot (0 = corridor), -1 in a doorway
};

/// One simulated detection.
struct SimulatedDetection
{
  std::string type;
  double bearing = 0.0;  ///< rad, in camera_link projected to the horizontal plane, counter-clockwise, 0 ahead
  double range = 0.0;    ///< m, horizontal distance from the camera
  double score = 0.0;    ///< [0, 1]
  int object_id = -1;    ///< World::objects index; -1 for a false alarm
};

/// One camera frame (at camera rate).
struct CameraSample
{
  double t = 0.0;
  std::vector<SimulatedDetection> detections;
  Pose2D truth;
};

/// An organized point cloud in the depth camera's optical frame.
struct DepthImage
{
  int width = 0;
  int height = 0;
  std::vector<float> xyz;  ///< 3 floats per pixel, row-major (v * width + u); NaN for no return

  /// Optical-frame depth (z) of pixel (u, v); NaN when missing.
  float depth(int u, int v) const
  {
    return xyz[3 * (static_cast<std::size_t>(v) * width + u) + 2];
  }
};

/// One depth frame.
struct DepthSample
{
  double t = 0.0;
  DepthImage image;
  Pose2D truth;
};

/// Receives the samples of a run in time order (ties: odometry, scan, camera, depth). A method returning false
/// stops the run (RunSimulator::run() then fails with the sink's reason).
class RunSink
{
public:
  virtual ~RunSink() = default;
  virtual bool onOdometry(const OdometrySample& sample, std::string* error) = 0;
  virtual bool onScan(const ScanSample& sample, std::string* error) = 0;
  virtual bool onCamera(const CameraSample& /*sample*/, std::string* /*error*/)
  {
    return true;
  }
  virtual bool onDepth(const DepthSample& /*sample*/, std::string* /*error*/)
  {
    return true;
  }
  /// Called each time another tenth of the run is simulated (fraction 0.1, 0.2, ..., 1).
  virtual void onProgress(double /*fraction*/)
  {
  }
};

/**
 * The world extruded to 3D: every occupied or unknown cell is a wall from the floor to wall_height, except
 * furniture (occupied cells under a furniture footprint: up to the piece's height; tables also have a top over
 * their whole rectangle) and open / half-open door leaves (a vertical rectangle from the floor to door_height on the
 * leaf's centre line, rotated about the hinge by the opening angle, instead of the leaf cells). Free cells of a
 * doorway opening carry the lintel from door_height to wall_height. Floor at z = 0, ceiling at wall_height.
 */
class ExtrudedWorld
{
public:
  bool setup(const World& world, const ExtrusionConfig& config, std::string* error);
  bool ready() const
  {
    return width_ > 0;
  }

  /**
   * True when the straight segment from (x0, y0, z0) to (x1, y1, z1) is unobstructed. Its last skip_end metres
   * (horizontal) are the object's own support or footprint and are ignored, except for full-height wall columns and
   * door leaves there: a wall object is not seen from the room behind its wall.
   */
  bool lineOfSight(double x0, double y0, double z0, double x1, double y1, double z1, double skip_end) const;

  /**
   * Renders the organized cloud of a level depth camera whose optical centre is at (x, y, z) looking along
   * yaw (map frame). Per pixel, row-major, draws: one uniform (dropout) and one standard normal (two draws) when
   * rng is not null; with rng == nullptr there is no noise and no dropout.
   */
  void renderDepth(double x, double y, double z, double yaw, const DepthCameraConfig& config, std::mt19937_64* rng,
                   DepthImage* image) const;

private:
  struct Spans
  {
    float lo[2] = {0.0f, 0.0f};
    float hi[2] = {0.0f, 0.0f};
    uint8_t n = 0;
  };
  struct Leaf
  {
    double x0 = 0.0;  ///< hinge
    double y0 = 0.0;
    double x1 = 0.0;  ///< tip
    double y1 = 0.0;
    double nx = 0.0;  ///< unit normal
    double ny = 0.0;
  };
  struct Event
  {
    double t0 = 0.0;               ///< horizontal distance where the ray enters the cell (a leaf: the hit)
    double t1 = 0.0;               ///< where it leaves it (a leaf: t0)
    const Spans* spans = nullptr;  ///< null for a leaf
    double cos_h = 1.0;            ///< |cos| between the horizontal ray direction and the normal of the entry face
  };

  ExtrusionConfig config_;
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.0;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  std::vector<Spans> spans_;  ///< index j * width_ + i, j counted upwards from the bottom row
  std::vector<Leaf> leaves_;
  Spans outside_;  ///< what lies outside the grid: an unbounded wall

  void marchColumn(double x, double y, double dx, double dy, double t_max, std::vector<Event>* events) const;
};

/**
 * The leaf of an open or half-open door as a segment from its hinge to its tip: the centre line of the leaf that
 * generateWorld() rasterises (one cell thick, starting half a cell beyond the hinge jamb and half a cell into
 * room_b from room_b's interior face), rotated by opening_angle from the closed position into room_b. Without
 * room_b's interior rectangle, the face is taken at wall_thickness / 2 from the door centre.
 */
void doorLeafSegment(const World& world, const WorldDoor& door, PathPoint* hinge, PathPoint* tip);

/// Totals of a run (RunSimulator::statistics()).
struct RunStatistics
{
  double distance = 0.0;         ///< m driven (true)
  double rotation = 0.0;         ///< rad turned (true, absolute)
  double stationary_time = 0.0;  ///< s with zero velocity
  int stops = 0;                 ///< stops at goals and pauses in transit
  int goals_reached = 0;
  int goals_abandoned = 0;      ///< no route, or not reached in time
  int look_arounds = 0;         ///< full circles turned at a room's first goal (MotionConfig::look_around)
  int room_changes = 0;         ///< transitions between room interiors (through doorways)
  int safety_brakes = 0;        ///< control steps in which the safety check braked
  std::set<int> rooms_visited;  ///< room ids whose interior the robot entered (0 = corridor)
  double min_clearance = 0.0;   ///< m, smallest clearance of the robot centre over the run
  std::size_t scans = 0;
  std::size_t odometry = 0;
  std::size_t camera_frames = 0;
  std::size_t detections = 0;
  std::size_t depth_frames = 0;
};

/// A simulated run in one world.
class RunSimulator
{
public:
  RunSimulator() = default;

  /// Validates the config and precomputes the scan simulator, the planning grid and (when needed) the extrusion.
  /// The world is copied. False with a reason when the config is invalid or the world has no drivable space.
  bool setup(const World& world, const RunConfig& config, std::string* error);

  /// Simulates the whole run into *sink. Can be called again (it restarts from the same seed).
  bool run(RunSink* sink, std::string* error);

  const RunConfig& config() const
  {
    return config_;
  }
  const World& world() const
  {
    return world_;
  }
  const ScanSimulator& scanSimulator() const
  {
    return scan_sim_;
  }
  const ExtrudedWorld& extrusion() const
  {
    return extruded_;
  }
  /// Statistics of the last run().
  const RunStatistics& statistics() const
  {
    return stats_;
  }
  /// The start pose of run() (random in the corridor from the seed unless RunConfig::has_start_pose).
  Pose2D startPose() const
  {
    return start_;
  }

  /// Clearance (m) of the point (x, y): its Euclidean distance to the nearest occupied or unknown cell (as a
  /// square; the nearest of the ones found for its cell and the 8 neighbours by the distance transform); 0 inside a
  /// blocked cell and outside the map. Continuous in (x, y), unlike the per-cell ScanSimulator::clearance().
  double clearance(double x, double y) const;
  /// True when the robot centre may be at (x, y) by the planner's rule (clearance >= robot_radius + margin).
  bool traversable(double x, double y) const;
  /**
   * Plans a smoothed route from (x0, y0) to (x1, y1) (both snapped to the nearest planner node within 0.5 m);
   * the route starts at (x0, y0) and ends at the goal node. False when there is no route.
   */
  bool planPath(double x0, double y0, double x1, double y1, std::vector<PathPoint>* path) const;

  /// The scan at a pose (ScanSimulator::simulate()).
  void scanAt(const Pose2D& pose, std::mt19937_64* rng, LaserScan* scan) const;
  /// Detections of the camera with the robot at pose. rng == nullptr: no misses, no false alarms, no noise.
  void detectAt(const Pose2D& pose, std::mt19937_64* rng, std::vector<SimulatedDetection>* detections) const;
  /// The depth cloud with the robot at pose (ExtrudedWorld::renderDepth()).
  void depthAt(const Pose2D& pose, std::mt19937_64* rng, DepthImage* image) const;
  /// Room whose interior contains (x, y) (0 = corridor), -1 when none.
  int roomAt(double x, double y) const;

private:
  struct Node
  {
    double x = 0.0;
    double y = 0.0;
    float clearance = 0.0f;
    int component = -1;  ///< connected component of traversable nodes, -1 when blocked
    int room = -1;
  };

  RunConfig config_;
  World world_;
  LabelledMap map_;
  ScanSimulator scan_sim_;
  ExtrudedWorld extruded_;
  RunStatistics stats_;
  Pose2D start_;
  int component_ = -1;  ///< the component the robot drives in
  // Planner grid.
  int node_cols_ = 0;
  int node_rows_ = 0;
  std::vector<Node> nodes_;
  std::vector<std::vector<int>> room_goal_nodes_;  ///< per room id: candidate goal nodes in component_
  std::vector<PathPoint> room_centres_;
  std::vector<std::string> false_alarm_types_;
  std::vector<int16_t> room_grid_;    ///< room id per map cell (row-major, as World::labels), -1 outside interiors
  std::vector<int> nearest_blocked_;  ///< per map cell (row-major): index of the nearest blocked cell, -1 if none

  int nearestNode(double x, double y, double radius) const;
  bool segmentClear(double x0, double y0, double x1, double y1, double min_clearance) const;
  bool chooseStart(std::mt19937_64* rng, std::string* error);
};

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_RUN_SIMULATOR_H
