/**
 * @file simulate_run.cpp
 * @brief `simulate_run --world DIR --out run.bag [--duration s] [--seed N] [--camera] [--kinect] [--config F.yaml]`:
 *        a simulated robot run in a generated building (run_simulator.h), written as a ROS bag with exact ground
 *        truth, plus the side-car `run.scans.jsonl` (../shared/data/README.md "Scan sequence format").
 *
 * Bag topics (stamps = record times, from --start-time, monotonic):
 *  - /scan (sensor_msgs/LaserScan, frame laser), /odom (nav_msgs/Odometry odom -> base_link, pose and twist),
 *    /tf (odom -> base_link at every odometry stamp), /tf_static (latched: base_link -> laser, base_link ->
 *    camera_link, camera_link -> camera_optical and camera_link -> camera_depth_optical_frame);
 *  - /ground_truth/pose (geometry_msgs/PoseStamped, frame map) at every odometry and scan stamp;
 *  - /ground_truth/place (semantic_places/PlaceClassification, probability 1 on the true class) at every scan;
 *  - --camera: /camera/objects (semantic_places/ObjectDetections, frame camera_optical);
 *  - --kinect: /camera/depth/points (sensor_msgs/PointCloud2, organized, x y z float32, frame
 *    camera_depth_optical_frame);
 *  - --clock: /clock (rosgraph_msgs/Clock) at every odometry stamp (for `rosbag play` without --clock).
 * Everything is written to temporary names and renamed at the end; exit codes: 0 success, 2 bad arguments or bad
 * input (naming the file), 1 any other failure.
 */
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosgraph_msgs/Clock.h>
#include <semantic_places/ObjectDetections.h>
#include <semantic_places/PlaceClassification.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/PointField.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <boost/make_shared.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "semantic_places/core/run_simulator.h"
#include "semantic_places/core/scan_sequence.h"
#include "tool_common.h"

namespace sp = semantic_places;
namespace tools = semantic_places::tools;
namespace fs = std::filesystem;

namespace
{
constexpr double PI = 3.14159265358979323846;

const char* const MAP_FRAME = "map";
const char* const ODOM_FRAME = "odom";
const char* const BASE_FRAME = "base_link";
const char* const LASER_FRAME = "laser";
const char* const CAMERA_FRAME = "camera_link";
const char* const CAMERA_OPTICAL_FRAME = "camera_optical";
const char* const DEPTH_OPTICAL_FRAME = "camera_depth_optical_frame";

geometry_msgs::Quaternion yawQuaternion(double yaw)
{
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

geometry_msgs::TransformStamped transform(const ros::Time& stamp, const std::string& parent, const std::string& child,
                                          double x, double y, double z, const geometry_msgs::Quaternion& q)
{
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = x;
  t.transform.translation.y = y;
  t.transform.translation.z = z;
  t.transform.rotation = q;
  return t;
}

/// camera_link (x forward, y left, z up) -> optical frame (z forward, x right, y down), REP 103.
geometry_msgs::Quaternion opticalRotation()
{
  geometry_msgs::Quaternion q;
  q.x = -0.5;
  q.y = 0.5;
  q.z = -0.5;
  q.w = 0.5;
  return q;
}

/// The side-car name: "run.bag" -> "run.scans.jsonl".
std::string sidecarPath(const std::string& bag_path)
{
  std::string base = bag_path;
  if (base.size() > 4 && base.compare(base.size() - 4, 4, ".bag") == 0)
  {
    base.resize(base.size() - 4);
  }
  return base + ".scans.jsonl";
}

/// Writes the samples of a run into the bag and the side-car file.
class BagSink : public sp::RunSink
{
public:
  BagSink(rosbag::Bag* bag, std::ofstream* jsonl, const sp::RunConfig& config,
          const std::map<int, std::string>& classes, bool clock, bool quiet)
      : bag_(bag), jsonl_(jsonl), config_(config), clock_(clock), quiet_(quiet)
  {
    for (const auto& kv : classes)
    {
      class_index_[kv.first] = static_cast<int>(class_names_.size());
      class_names_.push_back(kv.second);
    }
    wall_start_ = std::chrono::steady_clock::now();
  }

  bool onOdometry(const sp::OdometrySample& s, std::string* error) override
  {
    return guarded(error,
                   [&]
                   {
                     const ros::Time stamp(s.t);
                     nav_msgs::Odometry odom;
                     odom.header.stamp = stamp;
                     odom.header.seq = seq_odom_++;
                     odom.header.frame_id = ODOM_FRAME;
                     odom.child_frame_id = BASE_FRAME;
                     odom.pose.pose.position.x = s.odom.x;
                     odom.pose.pose.position.y = s.odom.y;
                     odom.pose.pose.orientation = yawQuaternion(s.odom.theta);
                     odom.twist.twist.linear.x = s.linear_velocity;
                     odom.twist.twist.angular.z = s.angular_velocity;
                     bag_->write("/odom", stamp, odom);
                     tf2_msgs::TFMessage tf;
                     tf.transforms.push_back(transform(stamp, ODOM_FRAME, BASE_FRAME, s.odom.x, s.odom.y, 0.0,
                                                       yawQuaternion(s.odom.theta)));
                     bag_->write("/tf", stamp, tf);
                     writeTruth(stamp, s.truth);
                     if (clock_)
                     {
                       rosgraph_msgs::Clock c;
                       c.clock = stamp;
                       bag_->write("/clock", stamp, c);
                     }
                   });
  }

  bool onScan(const sp::ScanSample& s, std::string* error) override
  {
    return guarded(error,
                   [&]
                   {
                     const ros::Time stamp(s.t);
                     sensor_msgs::LaserScan scan;
                     scan.header.stamp = stamp;
                     scan.header.seq = seq_scan_++;
                     scan.header.frame_id = LASER_FRAME;
                     scan.angle_min = static_cast<float>(s.scan.angle_min);
                     scan.angle_increment = static_cast<float>(s.scan.angle_increment);
                     scan.angle_max = static_cast<float>(
                         s.scan.angle_min + static_cast<double>(s.scan.ranges.size() - 1) * s.scan.angle_increment);
                     scan.time_increment = 0.0f;
                     scan.scan_time = static_cast<float>(1.0 / config_.scan_rate);
                     scan.range_min = static_cast<float>(s.scan.range_min);
                     scan.range_max = static_cast<float>(s.scan.range_max);
                     scan.ranges = s.scan.ranges;
                     bag_->write("/scan", stamp, scan);
                     writeTruth(stamp, s.truth);
                     semantic_places::PlaceClassification place;
                     place.header.stamp = stamp;
                     place.header.frame_id = BASE_FRAME;
                     place.class_names = class_names_;
                     place.probabilities.assign(class_names_.size(), 0.0f);
                     const auto it = class_index_.find(s.class_id);
                     const int label = it == class_index_.end() ? -1 : it->second;
                     if (label >= 0)
                     {
                       place.probabilities[static_cast<std::size_t>(label)] = 1.0f;
                     }
                     place.filtered_probabilities = place.probabilities;
                     place.raw_label = label;
                     place.filtered_label = label;
                     place.confidence = label >= 0 ? 1.0f : 0.0f;
                     bag_->write("/ground_truth/place", stamp, place);
                     sp::ScanEntry entry;
                     entry.t = s.t;
                     // The side-car carries exactly what the bag does: LaserScan fields are float32.
                     entry.scan = s.scan;
                     entry.scan.angle_min = scan.angle_min;
                     entry.scan.angle_increment = scan.angle_increment;
                     entry.scan.range_min = scan.range_min;
                     entry.scan.range_max = scan.range_max;
                     entry.label = s.label;
                     entry.pose = sp::PoseArray{s.truth.x, s.truth.y, s.truth.theta};
                     entry.odom = sp::PoseArray{s.odom.x, s.odom.y, s.odom.theta};
                     *jsonl_ << sp::formatScanEntry(entry) << '\n';
                     if (!*jsonl_)
                     {
                       throw std::runtime_error("cannot write the side-car file");
                     }
                   });
  }

  bool onCamera(const sp::CameraSample& s, std::string* error) override
  {
    return guarded(error,
                   [&]
                   {
                     const ros::Time stamp(s.t);
                     semantic_places::ObjectDetections msg;
                     msg.header.stamp = stamp;
                     msg.header.seq = seq_camera_++;
                     msg.header.frame_id = CAMERA_OPTICAL_FRAME;
                     for (const auto& d : s.detections)
                     {
                       semantic_places::ObjectDetection o;
                       o.type = d.type;
                       o.score = static_cast<float>(d.score);
                       o.bearing = static_cast<float>(d.bearing);
                       o.range = static_cast<float>(d.range);
                       o.position_valid = false;
                       msg.detections.push_back(o);
                     }
                     bag_->write("/camera/objects", stamp, msg);
                   });
  }

  bool onDepth(const sp::DepthSample& s, std::string* error) override
  {
    return guarded(error,
                   [&]
                   {
                     const ros::Time stamp(s.t);
                     sensor_msgs::PointCloud2 cloud;
                     cloud.header.stamp = stamp;
                     cloud.header.seq = seq_depth_++;
                     cloud.header.frame_id = DEPTH_OPTICAL_FRAME;
                     cloud.height = static_cast<uint32_t>(s.image.height);
                     cloud.width = static_cast<uint32_t>(s.image.width);
                     const char* names[3] = {"x", "y", "z"};
                     for (uint32_t k = 0; k < 3; ++k)
                     {
                       sensor_msgs::PointField f;
                       f.name = names[k];
                       f.offset = 4 * k;
                       f.datatype = sensor_msgs::PointField::FLOAT32;
                       f.count = 1;
                       cloud.fields.push_back(f);
                     }
                     cloud.is_bigendian = false;
                     cloud.point_step = 12;
                     cloud.row_step = cloud.point_step * cloud.width;
                     cloud.is_dense = false;
                     cloud.data.resize(s.image.xyz.size() * sizeof(float));
                     std::memcpy(cloud.data.data(), s.image.xyz.data(), cloud.data.size());
                     bag_->write("/camera/depth/points", stamp, cloud);
                   });
  }

  void onProgress(double fraction) override
  {
    if (quiet_)
    {
      return;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    std::cout << "simulate_run: " << std::setw(3) << static_cast<int>(std::lround(fraction * 100.0)) << " % ("
              << std::fixed << std::setprecision(1) << fraction * config_.duration << " of " << config_.duration
              << " s simulated, " << wall << " s elapsed)" << std::endl;
  }

private:
  rosbag::Bag* bag_;
  std::ofstream* jsonl_;
  const sp::RunConfig& config_;
  bool clock_;
  bool quiet_;
  std::vector<std::string> class_names_;
  std::map<int, int> class_index_;
  double last_truth_stamp_ = -1.0;
  uint32_t seq_odom_ = 0;
  uint32_t seq_scan_ = 0;
  uint32_t seq_camera_ = 0;
  uint32_t seq_depth_ = 0;
  uint32_t seq_truth_ = 0;
  std::chrono::steady_clock::time_point wall_start_;

  template <typename F>
  bool guarded(std::string* error, F&& body)
  {
    try
    {
      body();
    }
    catch (const std::exception& e)
    {
      *error = std::string("writing the bag failed: ") + e.what();
      return false;
    }
    return true;
  }

  void writeTruth(const ros::Time& stamp, const sp::Pose2D& p)
  {
    if (stamp.toSec() == last_truth_stamp_)
    {
      return;  // odometry and scan at the same instant: one ground-truth pose
    }
    last_truth_stamp_ = stamp.toSec();
    geometry_msgs::PoseStamped pose;
    pose.header.stamp = stamp;
    pose.header.seq = seq_truth_++;
    pose.header.frame_id = MAP_FRAME;
    pose.pose.position.x = p.x;
    pose.pose.position.y = p.y;
    pose.pose.orientation = yawQuaternion(p.theta);
    bag_->write("/ground_truth/pose", stamp, pose);
  }
};

void writeStaticTransforms(rosbag::Bag* bag, const sp::RunConfig& config)
{
  const ros::Time stamp(config.start_time);
  tf2_msgs::TFMessage tf;
  const sp::ScanSimulatorConfig& s = config.scanner;
  tf.transforms.push_back(
      transform(stamp, BASE_FRAME, LASER_FRAME, s.sensor_x, s.sensor_y, config.laser_z, yawQuaternion(s.sensor_yaw)));
  const sp::CameraMount& m = config.camera_mount;
  tf.transforms.push_back(transform(stamp, BASE_FRAME, CAMERA_FRAME, m.x, m.y, m.z, yawQuaternion(m.yaw)));
  tf.transforms.push_back(transform(stamp, CAMERA_FRAME, CAMERA_OPTICAL_FRAME, 0.0, 0.0, 0.0, opticalRotation()));
  tf.transforms.push_back(transform(stamp, CAMERA_FRAME, DEPTH_OPTICAL_FRAME, 0.0, 0.0, 0.0, opticalRotation()));
  // Latched, as tf2's static_transform_publisher advertises it, so that `rosbag play` latches it too.
  auto header = boost::make_shared<ros::M_string>();
  (*header)["callerid"] = "/simulate_run";
  (*header)["topic"] = "/tf_static";
  (*header)["type"] = ros::message_traits::datatype(tf);
  (*header)["md5sum"] = ros::message_traits::md5sum(tf);
  (*header)["message_definition"] = ros::message_traits::definition(tf);
  (*header)["latching"] = "1";
  bag->write("/tf_static", stamp, tf, header);
}

std::string humanBytes(uintmax_t bytes)
{
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f MB", static_cast<double>(bytes) / 1e6);
  return buf;
}

}  // namespace

int main(int argc, char** argv)
{
  tools::ArgParser args(
      "simulate_run",
      "Simulates a robot run in a generated building (generate_world output) and writes a ROS bag with /scan, /odom,\n"
      "/tf, /tf_static, /ground_truth/pose and /ground_truth/place (plus /camera/objects with --camera and\n"
      "/camera/depth/points with --kinect), and the side-car OUT.scans.jsonl (true label, true pose, odometry per\n"
      "scan). Deterministic: the same world, config and seed give the same run. Options override --config.");
  args.option("world", "DIR", "world folder (map.yaml, doors.yaml, rooms.yaml, objects.yaml)", "", false, true);
  args.option("out", "RUN.bag", "bag to write; the side-car is RUN.scans.jsonl", "", false, true);
  args.option("config", "F.yaml", "run config (keys as printed by --print-config)");
  args.option("duration", "S", "simulated seconds (default 600)");
  args.option("seed", "N", "random seed (default 1)");
  args.flag("camera", "simulate object detections (/camera/objects)");
  args.flag("kinect", "simulate organized depth clouds (/camera/depth/points)");
  args.option("furniture-objects", "a,b",
              "with --camera, also report these furniture kinds as objects (bench, counter, desk, table; ours)");
  args.flag("look-around", "turn a full circle at the first goal in each room (motion.look_around)");
  args.flag("closed-leaf-centred",
            "render closed door leaves on the wall's centre line, set back from both wall faces (default: their "
            "occupied cells, flush with one face)");
  args.option("scan-rate", "HZ", "laser rate (default 10)");
  args.option("odom-rate", "HZ", "odometry and tf rate (default 20)");
  args.option("fov", "DEG", "laser field of view, degrees (default 360)");
  args.option("beams", "N", "laser beam count (default 360)");
  args.option("max-range", "M", "laser max range (default 20)");
  args.option("range-noise", "M", "laser Gaussian range noise sigma (default 0.01)");
  args.option("no-return", "ENC", "no-return beams: inf | range_max+1.83 | range_max (default inf, REP 117)");
  args.option("odom-noise", "K", "scale alpha1..alpha4 of the odometry noise by K (0 = perfect odometry)");
  args.option("speed", "M/S", "maximum linear speed (default 0.5)");
  args.option("camera-rate", "HZ", "object detection rate (default 5)");
  args.option("kinect-rate", "HZ", "depth cloud rate (default 2)");
  args.option("start-time", "S", "stamp of the first message (default 1000)");
  args.option("compression", "C", "bag chunk compression: none | lz4 | bz2", "none");
  args.flag("clock", "also write /clock at every odometry stamp");
  args.flag("print-config", "print the effective run config as YAML and exit");
  args.flag("quiet", "no progress output");
  int exit_code = tools::EXIT_OK;
  if (!args.parse(argc, argv, &exit_code))
  {
    return exit_code;
  }
  auto bad = [](const std::string& message)
  {
    std::cerr << "simulate_run: error: " << message << "\n";
    return tools::EXIT_BAD_INPUT;
  };

  sp::RunConfig config;
  std::string error;
  if (args.has("config") && !sp::loadRunConfig(args.get("config"), &config, &error))
  {
    return bad(error);
  }
  {
    double d = 0.0;
    long long i = 0;
    auto num = [&](const char* name, double* target, double scale = 1.0)
    {
      if (!args.has(name))
      {
        return true;
      }
      if (!args.getDouble(name, &d))
      {
        return false;
      }
      *target = d * scale;
      return true;
    };
    if (!num("duration", &config.duration) || !num("scan-rate", &config.scan_rate) ||
        !num("odom-rate", &config.odom_rate) || !num("fov", &config.scanner.fov, PI / 180.0) ||
        !num("max-range", &config.scanner.max_range) || !num("range-noise", &config.scanner.range_noise_sigma) ||
        !num("speed", &config.motion.max_linear_speed) || !num("camera-rate", &config.camera_config.rate) ||
        !num("kinect-rate", &config.depth_config.rate) || !num("start-time", &config.start_time))
    {
      return tools::EXIT_BAD_INPUT;
    }
    if (args.has("beams"))
    {
      if (!args.getInt("beams", &i))
      {
        return tools::EXIT_BAD_INPUT;
      }
      if (i < 1 || i > 100000)
      {
        return bad("--beams must be in [1, 100000]");
      }
      config.scanner.beams = static_cast<int>(i);
    }
    if (args.has("seed"))
    {
      const std::string text = args.get("seed");
      char* end = nullptr;
      errno = 0;
      const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
      if (text.empty() || text[0] == '-' || errno != 0 || *end != '\0')
      {
        return bad("--seed expects an unsigned integer, got '" + text + "'");
      }
      config.seed = v;
    }
    if (args.has("no-return") && !sp::parseNoReturnEncoding(args.get("no-return"), &config.scanner.no_return))
    {
      return bad("--no-return expects inf, range_max+1.83 or range_max, got '" + args.get("no-return") + "'");
    }
    if (args.has("odom-noise"))
    {
      if (!args.getDouble("odom-noise", &d))
      {
        return tools::EXIT_BAD_INPUT;
      }
      if (!(d >= 0.0))
      {
        return bad("--odom-noise must be >= 0");
      }
      config.odometry.alpha1 *= d;
      config.odometry.alpha2 *= d;
      config.odometry.alpha3 *= d;
      config.odometry.alpha4 *= d;
    }
  }
  if (args.has("camera"))
  {
    config.camera = true;
  }
  if (args.has("kinect"))
  {
    config.depth = true;
  }
  if (args.has("closed-leaf-centred"))
  {
    config.extrusion.closed_leaf_centred = true;
  }
  if (args.has("look-around"))
  {
    config.motion.look_around = true;
  }
  if (!config.validate(&error))
  {
    return bad((args.has("config") ? args.get("config") + ": " : std::string("run config: ")) + error);
  }
  if (args.has("print-config"))
  {
    std::cout << sp::runConfigYaml(config);
    return tools::EXIT_OK;
  }
  const std::string compression = args.get("compression");
  if (compression != "none" && compression != "lz4" && compression != "bz2")
  {
    return bad("--compression expects none, lz4 or bz2, got '" + compression + "'");
  }
  const std::string out = args.get("out");
  if (out.empty() || fs::is_directory(out))
  {
    return bad("--out must name a bag file, got '" + out + "'");
  }
  const std::string sidecar = sidecarPath(out);

  const auto t0 = std::chrono::steady_clock::now();
  sp::World world;
  if (!sp::readWorld(args.get("world"), &world, &error))
  {
    return bad(error);
  }
  if (args.has("furniture-objects") && !args.has("camera"))
  {
    return bad("--furniture-objects needs --camera");
  }
  if (!sp::addFurnitureObjects(tools::splitList(args.get("furniture-objects")), &world, nullptr, &error))
  {
    return bad("--" + error);
  }
  sp::RunSimulator sim;
  if (!sim.setup(world, config, &error))
  {
    return bad(args.get("world") + ": " + error);
  }
  const bool quiet = args.has("quiet");
  if (!quiet)
  {
    const sp::Pose2D s = sim.startPose();
    std::cout << "simulate_run: world " << args.get("world") << " (" << world.rooms.size() - 1 << " rooms), "
              << config.duration << " s, seed " << config.seed << ", laser " << config.scanner.beams << " beams / "
              << config.scanner.fov * 180.0 / PI << " deg / " << config.scanner.max_range << " m at "
              << config.scan_rate << " Hz" << (config.camera ? ", camera" : "") << (config.depth ? ", kinect" : "")
              << "; start (" << std::fixed << std::setprecision(2) << s.x << ", " << s.y << ", " << s.theta << ")"
              << std::defaultfloat << std::endl;
  }

  // Temporary names next to the targets; renamed only when everything succeeded.
  std::error_code ec;
  const fs::path out_dir = fs::path(out).parent_path();
  if (!out_dir.empty())
  {
    fs::create_directories(out_dir, ec);
  }
  const std::string suffix = ".tmp." + std::to_string(::getpid());
  const std::string tmp_bag = out + suffix;
  const std::string tmp_jsonl = sidecar + suffix;
  auto cleanup = [&]
  {
    fs::remove(tmp_bag, ec);
    fs::remove(tmp_jsonl, ec);
  };
  std::ofstream jsonl(tmp_jsonl, std::ios::binary | std::ios::trunc);
  if (!jsonl)
  {
    std::cerr << "simulate_run: error: " << sidecar << ": cannot create\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  try
  {
    rosbag::Bag bag(tmp_bag, rosbag::bagmode::Write);
    bag.setCompression(compression == "lz4"   ? rosbag::compression::LZ4
                       : compression == "bz2" ? rosbag::compression::BZ2
                                              : rosbag::compression::Uncompressed);
    writeStaticTransforms(&bag, config);
    BagSink sink(&bag, &jsonl, config, world.classes, args.has("clock"), quiet);
    if (!sim.run(&sink, &error))
    {
      bag.close();
      cleanup();
      std::cerr << "simulate_run: error: " << out << ": " << error << "\n";
      return tools::EXIT_FAILURE_OTHER;
    }
    bag.close();
  }
  catch (const std::exception& e)
  {
    cleanup();
    std::cerr << "simulate_run: error: " << out << ": " << e.what() << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  jsonl.close();
  if (!jsonl)
  {
    cleanup();
    std::cerr << "simulate_run: error: " << sidecar << ": write failed\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  fs::rename(tmp_jsonl, sidecar, ec);
  if (ec)
  {
    cleanup();
    std::cerr << "simulate_run: error: " << sidecar << ": cannot move into place (" << ec.message() << ")\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  fs::rename(tmp_bag, out, ec);
  if (ec)
  {
    cleanup();
    fs::remove(sidecar, ec);
    std::cerr << "simulate_run: error: " << out << ": cannot move into place (" << ec.message() << ")\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const sp::RunStatistics& st = sim.statistics();
  std::cout << "simulate_run: " << st.scans << " scans, " << st.odometry << " odometry, " << st.camera_frames
            << " camera frames (" << st.detections << " detections), " << st.depth_frames << " depth frames; "
            << std::fixed << std::setprecision(1) << st.distance << " m driven, " << st.rooms_visited.size()
            << " rooms visited, " << st.room_changes << " room changes, " << st.goals_reached << " goals ("
            << st.goals_abandoned << " abandoned), " << st.stops << " stops, " << st.stationary_time
            << " s stationary, min clearance " << std::setprecision(3) << st.min_clearance << " m\n"
            << "simulate_run: wrote " << out << " (" << humanBytes(fs::file_size(out, ec)) << ") and " << sidecar
            << " (" << humanBytes(fs::file_size(sidecar, ec)) << ") in " << std::setprecision(2) << wall << " s\n";
  return tools::EXIT_OK;
}
