// detect_doors: runs the door detector over the organized clouds of a bag or over one PCD file and prints the doors
// (state, width, centre in the cloud's frame, confidence) per frame, or one JSON object (--json).
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/door_detector.h"
#include "semantic_places/ros/door_conversions.h"
#include "tool_common.h"

using namespace semantic_places;
using tools::ArgParser;

namespace
{
/// The parameters of the nodelet that are not detector settings (config/door_detector.yaml holds both).
const std::vector<std::string> NODELET_KEYS = {"map_frame", "use_depth_image", "min_rate",       "max_rate",
                                               "max_delay", "tf_timeout",      "marker_lifetime"};

nlohmann::json doorJson(const DetectedDoor& d)
{
  nlohmann::json j;
  j["state"] = detectedDoorStateName(d.state);
  j["width"] = d.width;
  j["height"] = d.height;
  j["lintel_seen"] = d.lintel_seen;
  j["confidence"] = d.confidence;
  j["centre"] = {d.centre.x(), d.centre.y(), d.centre.z()};
  j["normal"] = {d.normal.x(), d.normal.y(), d.normal.z()};
  j["left_edge"] = {d.left_edge.x(), d.left_edge.y(), d.left_edge.z()};
  j["right_edge"] = {d.right_edge.x(), d.right_edge.y(), d.right_edge.z()};
  if (d.state == DetectedDoorState::HALF_OPEN)
  {
    j["leaf_angle"] = d.leaf_angle;
  }
  return j;
}

}  // namespace

int main(int argc, char** argv)
{
  ArgParser args("detect_doors",
                 "Finds doors (pairs of vertical edges of door width, closed / open / half-open) in the organized "
                 "clouds of a bag (--bag) or in one organized PCD file (--pcd). Centres, edges and normals are in the "
                 "cloud's optical frame (x right, y down, z forward), at floor height.");
  args.option("bag", "B.bag", "bag with sensor_msgs/PointCloud2 (organized, float32 x y z)");
  args.option("topic", "TOPIC", "cloud topic in the bag", "/camera/depth/points");
  args.option("pcd", "F.pcd", "one organized PCD file (x y z)");
  args.option("config", "F.yaml",
              "detector parameters (the keys of config/door_detector.yaml; the nodelet-only keys are ignored)");
  args.flag("json", "print one JSON object (frames, doors, totals) instead of the text lines");
  args.option("json-out", "FILE", "also write that JSON object to FILE (atomically)");
  args.flag("quiet", "no progress on stderr");
  int code = 0;
  if (!args.parse(argc, argv, &code))
  {
    return code;
  }
  if (args.has("bag") == args.has("pcd"))
  {
    std::cerr << "detect_doors: error: give exactly one of --bag and --pcd\n";
    args.printUsage(std::cerr);
    return tools::EXIT_BAD_INPUT;
  }
  DoorDetectorConfig config;
  if (args.has("config"))
  {
    std::string error;
    if (!loadDoorDetectorConfig(args.get("config"), NODELET_KEYS, &config, &error))
    {
      std::cerr << "detect_doors: error: " << error << "\n";
      return tools::EXIT_BAD_INPUT;
    }
  }
  const DoorDetector detector(config);
  const bool json = args.has("json") || args.has("json-out");
  const bool quiet = args.has("quiet");
  nlohmann::json out;
  out["frames"] = nlohmann::json::array();
  std::map<std::string, std::size_t> per_state;
  std::size_t frames = 0, doors_total = 0, skipped = 0;
  double total_ms = 0.0;
  auto handle = [&](double stamp, const std::string& frame_id, const CloudView& view)
  {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<DetectedDoor> doors = detector.detect(view);
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++frames;
    doors_total += doors.size();
    nlohmann::json f;
    f["stamp"] = stamp;
    f["frame_id"] = frame_id;
    f["doors"] = nlohmann::json::array();
    for (const DetectedDoor& d : doors)
    {
      ++per_state[detectedDoorStateName(d.state)];
      f["doors"].push_back(doorJson(d));
    }
    if (json)
    {
      out["frames"].push_back(f);
    }
    else if (!doors.empty())
    {
      std::printf("t=%.3f %s: %zu door%s\n", stamp, frame_id.c_str(), doors.size(), doors.size() == 1 ? "" : "s");
      for (const DetectedDoor& d : doors)
      {
        std::printf("  %-9s width %.3f m  centre (%.3f, %.3f, %.3f) m  confidence %.2f\n",
                    detectedDoorStateName(d.state), d.width, d.centre.x(), d.centre.y(), d.centre.z(), d.confidence);
      }
    }
  };
  if (args.has("pcd"))
  {
    const std::string path = args.get("pcd");
    pcl::PointCloud<pcl::PointXYZ> cloud;
    if (pcl::io::loadPCDFile(path, cloud) != 0)
    {
      std::cerr << "detect_doors: error: " << path << ": cannot read the PCD file\n";
      return tools::EXIT_BAD_INPUT;
    }
    if (cloud.height <= 1)
    {
      std::cerr << "detect_doors: error: " << path << ": cloud is not organized (height " << cloud.height << ")\n";
      return tools::EXIT_BAD_INPUT;
    }
    CloudView view;
    view.data = reinterpret_cast<const std::uint8_t*>(cloud.points.data());
    view.width = static_cast<int>(cloud.width);
    view.height = static_cast<int>(cloud.height);
    view.point_step = sizeof(pcl::PointXYZ);
    view.row_step = sizeof(pcl::PointXYZ) * cloud.width;
    view.big_endian = false;
    handle(1e-6 * static_cast<double>(cloud.header.stamp), cloud.header.frame_id, view);  // PCL stamps: us
  }
  else
  {
    const std::string path = args.get("bag");
    const std::string topic = args.get("topic");
    try
    {
      rosbag::Bag bag;
      bag.open(path, rosbag::bagmode::Read);
      rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{topic}));
      const std::size_t n = view.size();
      if (n == 0)
      {
        std::cerr << "detect_doors: error: " << path << ": no message on " << topic << "\n";
        return tools::EXIT_BAD_INPUT;
      }
      std::size_t seen = 0, next_report = 1;
      for (const rosbag::MessageInstance& m : view)
      {
        ++seen;
        sensor_msgs::PointCloud2::ConstPtr msg = m.instantiate<sensor_msgs::PointCloud2>();
        if (!msg)
        {
          std::cerr << "detect_doors: error: " << path << ": " << topic << " is not sensor_msgs/PointCloud2\n";
          return tools::EXIT_BAD_INPUT;
        }
        CloudView cv;
        std::string error;
        if (!cloudViewOf(*msg, &cv, &error))
        {
          ++skipped;
          std::cerr << "detect_doors: warning: " << path << ": cloud at " << msg->header.stamp.toSec()
                    << " skipped: " << error << "\n";
          continue;
        }
        handle(msg->header.stamp.toSec(), msg->header.frame_id, cv);
        if (!quiet && seen * 10 >= next_report * n)
        {
          std::cerr << "detect_doors: " << 10 * next_report << " % (" << seen << " of " << n << " clouds)\n";
          ++next_report;
        }
      }
    }
    catch (const rosbag::BagException& e)
    {
      std::cerr << "detect_doors: error: " << path << ": " << e.what() << "\n";
      return tools::EXIT_BAD_INPUT;
    }
    if (frames == 0)
    {
      std::cerr << "detect_doors: error: " << path << ": no usable organized cloud on " << topic << "\n";
      return tools::EXIT_BAD_INPUT;
    }
  }
  out["frames_total"] = frames;
  out["skipped"] = skipped;
  out["doors_total"] = doors_total;
  out["doors_per_state"] = per_state;
  out["ms_per_frame"] = frames > 0 ? total_ms / frames : 0.0;
  if (args.has("json-out"))
  {
    std::string error;
    if (!writeFileAtomic(args.get("json-out"), out.dump(1) + "\n", &error))
    {
      std::cerr << "detect_doors: error: " << error << "\n";
      return tools::EXIT_FAILURE_OTHER;
    }
  }
  if (args.has("json"))
  {
    std::cout << out.dump(1) << "\n";
  }
  else
  {
    std::printf("%zu frames, %zu doors (", frames, doors_total);
    bool first = true;
    for (const auto& kv : per_state)
    {
      std::printf("%s%s %zu", first ? "" : ", ", kv.first.c_str(), kv.second);
      first = false;
    }
    std::printf("), %.2f ms per frame\n", frames > 0 ? total_ms / frames : 0.0);
  }
  return tools::EXIT_OK;
}
