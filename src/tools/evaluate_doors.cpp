// evaluate_doors: the door detector on a simulated --kinect run of a generated world, scored against the world's
// doors.yaml: precision, recall, state accuracy, centre error (door_evaluation.h for the matching).
#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/door_detector.h"
#include "semantic_places/core/door_evaluation.h"
#include "semantic_places/core/run_simulator.h"
#include "semantic_places/ros/door_conversions.h"
#include "tool_common.h"

using namespace semantic_places;
using tools::ArgParser;

namespace
{
const std::vector<std::string> NODELET_KEYS = {"map_frame", "use_depth_image", "min_rate",       "max_rate",
                                               "max_delay", "tf_timeout",      "marker_lifetime"};

Eigen::Isometry3d toEigen(const geometry_msgs::Transform& t)
{
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  T.linear() =
      Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  return T;
}

struct TruthPose
{
  double t = 0.0;
  double x = 0.0, y = 0.0, yaw = 0.0;
};

DetectedDoorState stateOf(DoorState s)
{
  switch (s)
  {
    case DoorState::CLOSED:
      return DetectedDoorState::CLOSED;
    case DoorState::HALF_OPEN:
      return DetectedDoorState::HALF_OPEN;
    default:
      return DetectedDoorState::OPEN;
  }
}

/// Pinhole fx, cx (axis 0: x / z = (u - cx) / fx) or fy, cy (axis 1: y / z over v) of an organized cloud.
bool cloudIntrinsics(const CloudView& v, int axis, double* fx, double* cx)
{
  double n = 0, su = 0, sr = 0, suu = 0, sur = 0;
  for (int r = 0; r < v.height; r += 4)
  {
    for (int u = 0; u < v.width; u += 2)
    {
      const std::uint8_t* p = v.data + static_cast<std::size_t>(r) * v.row_step + u * v.point_step;
      float x = 0, z = 0;
      std::memcpy(&x, p + (axis == 0 ? v.x_offset : v.y_offset), 4);
      std::memcpy(&z, p + v.z_offset, 4);
      if (std::isfinite(x) && std::isfinite(z) && z > 0.1f)
      {
        const double ratio = x / z;
        const double w = axis == 0 ? u : r;
        n += 1;
        su += w;
        sr += ratio;
        suu += w * w;
        sur += w * ratio;
      }
    }
  }
  const double den = n * suu - su * su;
  if (n < 10 || std::fabs(den) < 1e-9)
  {
    return false;
  }
  const double a = (n * sur - su * sr) / den;
  const double b = (sr - a * su) / n;
  if (!(a > 0.0))
  {
    return false;
  }
  *fx = 1.0 / a;
  *cx = -b / a;
  return true;
}

}  // namespace

int main(int argc, char** argv)
{
  ArgParser args("evaluate_doors",
                 "Scores the door detector on a simulated run (simulate_run --kinect) of a generated world against "
                 "the world's doors.yaml. A door is expected in a frame when both jambs and 0.2 m of wall beyond each "
                 "are in the image, in range and in line of sight, and the view is at most --max-view-angle off the "
                 "wall normal, and its whole height (floor to lintel) is in the image (doors cut off at the top or "
                 "bottom are scored separately); a detection counts when its centre is within --match-distance of a "
                 "door, and a detection of a door not expected in that frame is ignored.");
  args.option("world", "DIR", "world folder written by generate_world", "", false, true);
  args.option("bag", "B.bag", "its run, recorded by simulate_run --kinect", "", false, true);
  args.option("topic", "TOPIC", "cloud topic", "/camera/depth/points");
  args.option("config", "F.yaml", "detector parameters (keys of config/door_detector.yaml)");
  args.option("match-distance", "M", "max centre distance of a match (m)", "0.3");
  args.option("min-range", "M", "expected doors: nearest jamb depth (m)", "0.8");
  args.option("max-range", "M", "expected doors: farthest jamb depth (m)", "4.0");
  args.option("max-view-angle", "DEG", "expected doors: max angle of the view to the wall normal (degrees)", "60");
  args.flag("json", "print one JSON object instead of the table");
  args.option("json-out", "FILE", "also write the JSON object to FILE (atomically)");
  args.flag("verbose", "list every false positive and false negative");
  args.flag("quiet", "no progress on stderr");
  int code = 0;
  if (!args.parse(argc, argv, &code))
  {
    return code;
  }
  double match = 0, min_range = 0, max_range = 0, max_view_deg = 0;
  if (!args.getDouble("match-distance", &match) || !args.getDouble("min-range", &min_range) ||
      !args.getDouble("max-range", &max_range) || !args.getDouble("max-view-angle", &max_view_deg) || !(match > 0) ||
      !(max_range > min_range))
  {
    std::cerr << "evaluate_doors: error: bad --match-distance, --min-range, --max-range or --max-view-angle\n";
    return tools::EXIT_BAD_INPUT;
  }
  const double max_view = max_view_deg * M_PI / 180.0;
  DoorDetectorConfig config;
  std::string error;
  if (args.has("config") && !loadDoorDetectorConfig(args.get("config"), NODELET_KEYS, &config, &error))
  {
    std::cerr << "evaluate_doors: error: " << error << "\n";
    return tools::EXIT_BAD_INPUT;
  }
  World world;
  if (!readWorld(args.get("world"), &world, &error))
  {
    std::cerr << "evaluate_doors: error: " << error << "\n";
    return tools::EXIT_BAD_INPUT;
  }
  ExtrudedWorld extruded;
  if (!extruded.setup(world, ExtrusionConfig(), &error))
  {
    std::cerr << "evaluate_doors: error: " << args.get("world") << ": " << error << "\n";
    return tools::EXIT_BAD_INPUT;
  }
  const DoorDetector detector(config);
  const std::string path = args.get("bag");
  const std::string topic = args.get("topic");
  const bool verbose = args.has("verbose");
  DoorScores scores, loose;  // expected: whole door in view / also doors seen only from floor or lintel cut off
  std::size_t frames = 0, expected_total = 0, partial_total = 0, no_pose = 0;
  std::vector<double> width_errors;
  double total_ms = 0.0;
  try
  {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Read);
    // Static transforms and the true poses first.
    std::map<std::string, geometry_msgs::TransformStamped> parent_of;
    std::vector<TruthPose> poses;
    for (const rosbag::MessageInstance& m :
         rosbag::View(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf_static", "/ground_truth/pose"})))
    {
      if (auto tf = m.instantiate<tf2_msgs::TFMessage>())
      {
        for (const auto& t : tf->transforms)
        {
          parent_of[t.child_frame_id] = t;
        }
      }
      else if (auto p = m.instantiate<geometry_msgs::PoseStamped>())
      {
        const auto& q = p->pose.orientation;
        poses.push_back({p->header.stamp.toSec(), p->pose.position.x, p->pose.position.y,
                         std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))});
      }
    }
    std::sort(poses.begin(), poses.end(), [](const TruthPose& a, const TruthPose& b) { return a.t < b.t; });
    if (poses.empty())
    {
      std::cerr << "evaluate_doors: error: " << path << ": no /ground_truth/pose (not a simulate_run bag?)\n";
      return tools::EXIT_BAD_INPUT;
    }
    rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{topic}));
    const std::size_t n = view.size();
    if (n == 0)
    {
      std::cerr << "evaluate_doors: error: " << path << ": no message on " << topic << " (run simulate_run --kinect)\n";
      return tools::EXIT_BAD_INPUT;
    }
    std::size_t seen = 0, next_report = 1;
    for (const rosbag::MessageInstance& m : view)
    {
      ++seen;
      if (!args.has("quiet") && seen * 10 >= next_report * n)
      {
        std::cerr << "evaluate_doors: " << 10 * next_report << " % (" << seen << " of " << n << " clouds)\n";
        ++next_report;
      }
      auto msg = m.instantiate<sensor_msgs::PointCloud2>();
      CloudView cv;
      if (!msg || !cloudViewOf(*msg, &cv, &error))
      {
        std::cerr << "evaluate_doors: error: " << path << ": bad cloud on " << topic << ": " << error << "\n";
        return tools::EXIT_BAD_INPUT;
      }
      // map <- base (true pose nearest in time) <- ... <- cloud frame (static).
      const double t = msg->header.stamp.toSec();
      auto it = std::lower_bound(poses.begin(), poses.end(), t, [](const TruthPose& p, double tt) { return p.t < tt; });
      if (it == poses.end() || (it != poses.begin() && std::fabs((it - 1)->t - t) < std::fabs(it->t - t)))
      {
        --it;
      }
      if (std::fabs(it->t - t) > 0.06)
      {
        ++no_pose;
        continue;
      }
      Eigen::Isometry3d base_from_cloud = Eigen::Isometry3d::Identity();
      std::string frame = msg->header.frame_id;
      int guard = 0;
      while (frame != "base_link" && guard++ < 10)
      {
        const auto p = parent_of.find(frame);
        if (p == parent_of.end())
        {
          std::cerr << "evaluate_doors: error: " << path << ": no static transform from " << frame
                    << " towards base_link\n";
          return tools::EXIT_BAD_INPUT;
        }
        base_from_cloud = toEigen(p->second.transform) * base_from_cloud;
        frame = p->second.header.frame_id;
      }
      Eigen::Isometry3d map_from_base = Eigen::Isometry3d::Identity();
      map_from_base.translation() = Eigen::Vector3d(it->x, it->y, 0.0);
      map_from_base.linear() = Eigen::AngleAxisd(it->yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Isometry3d map_from_cloud = map_from_base * base_from_cloud;
      const Eigen::Isometry3d cloud_from_map = map_from_cloud.inverse();
      const Eigen::Vector3d cam = map_from_cloud.translation();
      double fx = 0, cx = 0, fy = 0, cy = 0;
      const bool intrinsics = cloudIntrinsics(cv, 0, &fx, &cx) && cloudIntrinsics(cv, 1, &fy, &cy);
      // Expected doors.
      std::vector<DoorPoint> truth, truth_partial;
      for (const WorldDoor& d : world.doors)
      {
        DoorPoint tp;
        tp.x = d.x;
        tp.y = d.y;
        tp.state = stateOf(d.state);
        const Eigen::Vector2d c(d.x, d.y), nrm(std::cos(d.yaw), std::sin(d.yaw)),
            along(-std::sin(d.yaw), std::cos(d.yaw));
        const Eigen::Vector2d to_cam = cam.head<2>() - c;
        const double side = to_cam.dot(nrm) >= 0.0 ? 1.0 : -1.0;
        bool ok = intrinsics && to_cam.norm() > 1e-6 &&
                  std::acos(std::min(1.0, std::fabs(to_cam.dot(nrm)) / to_cam.norm())) <= max_view;
        const Eigen::Vector2d face = c + side * (0.5 * world.wall_thickness + 0.03) * nrm;
        for (double s :
             {-(0.5 * d.width + 0.2), -(0.5 * d.width - 0.05), 0.0, 0.5 * d.width - 0.05, 0.5 * d.width + 0.2})
        {
          if (!ok)
          {
            break;
          }
          const Eigen::Vector2d p = face + s * along;
          const Eigen::Vector3d q = cloud_from_map * Eigen::Vector3d(p.x(), p.y(), cam.z());
          const double u = fx * q.x() / q.z() + cx;
          ok = q.z() >= min_range && q.z() <= max_range && u >= 3.0 && u <= cv.width - 4.0 &&
               extruded.lineOfSight(cam.x(), cam.y(), cam.z(), p.x(), p.y(), cam.z(), 0.0);
        }
        // Whole in view: the floor and the lintel above the opening's centre are in the image too.
        bool whole = ok;
        for (double h : {0.05, ExtrusionConfig().door_height + 0.05})
        {
          const Eigen::Vector3d q = cloud_from_map * Eigen::Vector3d(face.x(), face.y(), h);
          const double v = fy * q.y() / q.z() + cy;
          whole = whole && v >= 2.0 && v <= cv.height - 3.0;
        }
        // A half-open leaf hidden behind the jamb (seen from its hinge side) or seen edge-on looks open: its state is
        // not observable.
        if (d.state == DoorState::HALF_OPEN && ok)
        {
          PathPoint hinge, tip;
          doorLeafSegment(world, d, &hinge, &tip);
          // In line of sight and not at a grazing incidence (the depth camera returns nothing beyond
          // DepthCameraConfig::max_incidence).
          const Eigen::Vector2d leaf(tip.x - hinge.x, tip.y - hinge.y);
          const Eigen::Vector2d leaf_normal = Eigen::Vector2d(-leaf.y(), leaf.x()).normalized();
          const double max_incidence = DepthCameraConfig().max_incidence;
          bool seen = false;
          for (double f : {0.3, 0.5, 0.7})
          {
            const Eigen::Vector2d p(hinge.x + f * leaf.x(), hinge.y + f * leaf.y());
            const Eigen::Vector2d ray = (p - cam.head<2>()).normalized();
            seen = seen || (std::acos(std::min(1.0, std::fabs(ray.dot(leaf_normal)))) <= max_incidence &&
                            extruded.lineOfSight(cam.x(), cam.y(), cam.z(), p.x(), p.y(), cam.z(), 0.05));
          }
          tp.state_observable = seen;
        }
        tp.expected = whole;
        expected_total += whole ? 1 : 0;
        truth.push_back(tp);
        tp.expected = ok;
        partial_total += ok ? 1 : 0;
        truth_partial.push_back(tp);
      }
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<DetectedDoor> doors = detector.detect(cv);
      total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      ++frames;
      std::vector<DoorPoint> det;
      for (const DetectedDoor& d : doors)
      {
        const Eigen::Vector3d c = map_from_cloud * d.centre;
        det.push_back({c.x(), c.y(), d.state, true});
      }
      const DoorScores before = scores;
      scoreDoorFrame(det, truth, match, &scores);
      scoreDoorFrame(det, truth_partial, match, &loose);
      // Width errors of this frame's true positives (nearest expected door of each detection).
      for (std::size_t i = 0; i < det.size(); ++i)
      {
        double best = match;
        int best_j = -1;
        for (std::size_t j = 0; j < truth.size(); ++j)
        {
          const double dist = std::hypot(det[i].x - truth[j].x, det[i].y - truth[j].y);
          if (truth[j].expected && dist <= best)
          {
            best = dist;
            best_j = static_cast<int>(j);
          }
        }
        if (best_j >= 0)
        {
          width_errors.push_back(std::fabs(doors[i].width - world.doors[static_cast<std::size_t>(best_j)].width));
        }
      }
      if (verbose &&
          (scores.false_positives != before.false_positives || scores.false_negatives != before.false_negatives ||
           scores.true_positives - before.true_positives != scores.state_correct - before.state_correct))
      {
        std::printf("t=%.2f cam (%.2f, %.2f, yaw %.2f):", t, it->x, it->y, it->yaw);
        for (std::size_t j = 0; j < truth.size(); ++j)
        {
          if (truth[j].expected)
          {
            std::printf(" expected door %zu (%s, %.2f m, %.2f m away)", j, detectedDoorStateName(truth[j].state),
                        world.doors[j].width, std::hypot(truth[j].x - cam.x(), truth[j].y - cam.y()));
          }
        }
        for (std::size_t i = 0; i < det.size(); ++i)
        {
          std::printf(" | detected %s w %.2f at (%.2f, %.2f) conf %.2f", detectedDoorStateName(det[i].state),
                      doors[i].width, det[i].x, det[i].y, doors[i].confidence);
        }
        std::printf("\n");
      }
    }
  }
  catch (const rosbag::BagException& e)
  {
    std::cerr << "evaluate_doors: error: " << path << ": " << e.what() << "\n";
    return tools::EXIT_BAD_INPUT;
  }
  std::sort(width_errors.begin(), width_errors.end());
  nlohmann::json out;
  out["frames"] = frames;
  out["frames_without_pose"] = no_pose;
  out["expected"] = expected_total;
  out["true_positives"] = scores.true_positives;
  out["false_positives"] = scores.false_positives;
  out["false_negatives"] = scores.false_negatives;
  out["ignored"] = scores.ignored;
  out["precision"] = scores.precision();
  out["recall"] = scores.recall();
  out["state_accuracy"] = scores.stateAccuracy();
  out["state_accuracy_leaf_in_view"] = scores.observableStateAccuracy();
  out["state_observable"] = scores.observable;
  out["centre_error_median"] = scores.centre_errors.empty() ? 0.0 : scores.centreErrorQuantile(0.5);
  out["centre_error_p90"] = scores.centre_errors.empty() ? 0.0 : scores.centreErrorQuantile(0.9);
  out["width_error_median"] = width_errors.empty() ? 0.0 : width_errors[width_errors.size() / 2];
  out["ms_per_frame"] = frames > 0 ? total_ms / frames : 0.0;
  nlohmann::json confusion = nlohmann::json::object();
  for (int ts = 0; ts < 3; ++ts)
  {
    nlohmann::json row = nlohmann::json::object();
    for (int ds = 0; ds < 3; ++ds)
    {
      row[detectedDoorStateName(static_cast<DetectedDoorState>(ds))] = scores.confusion[ts][ds];
    }
    confusion[detectedDoorStateName(static_cast<DetectedDoorState>(ts))] = row;
  }
  out["confusion"] = confusion;
  out["match_distance"] = match;
  nlohmann::json lj;
  lj["expected"] = partial_total;
  lj["true_positives"] = loose.true_positives;
  lj["false_positives"] = loose.false_positives;
  lj["false_negatives"] = loose.false_negatives;
  lj["precision"] = loose.precision();
  lj["recall"] = loose.recall();
  lj["state_accuracy"] = loose.stateAccuracy();
  lj["centre_error_median"] = loose.centre_errors.empty() ? 0.0 : loose.centreErrorQuantile(0.5);
  out["with_cut_off_doors"] = lj;
  if (args.has("json-out") && !writeFileAtomic(args.get("json-out"), out.dump(1) + "\n", &error))
  {
    std::cerr << "evaluate_doors: error: " << error << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  if (args.has("json"))
  {
    std::cout << out.dump(1) << "\n";
    return tools::EXIT_OK;
  }
  std::printf("frames %zu (%zu without a true pose), expected door sightings %zu\n", frames, no_pose, expected_total);
  std::printf("TP %zu  FP %zu  FN %zu  ignored %zu (detections of doors not expected in that frame)\n",
              scores.true_positives, scores.false_positives, scores.false_negatives, scores.ignored);
  std::printf("precision %.4f  recall %.4f  state accuracy %.4f (%.4f over the %zu whose half-open leaf is in view)\n",
              scores.precision(), scores.recall(), scores.stateAccuracy(), scores.observableStateAccuracy(),
              scores.observable);
  std::printf("centre error median %.3f m, p90 %.3f m; width error median %.3f m; %.2f ms per frame\n",
              out["centre_error_median"].get<double>(), out["centre_error_p90"].get<double>(),
              out["width_error_median"].get<double>(), out["ms_per_frame"].get<double>());
  std::printf(
      "counting doors cut off at the top or bottom of the image too (%zu sightings): precision %.4f  recall "
      "%.4f  state accuracy %.4f  centre error median %.3f m\n",
      partial_total, loose.precision(), loose.recall(), loose.stateAccuracy(),
      loose.centre_errors.empty() ? 0.0 : loose.centreErrorQuantile(0.5));
  std::printf("state confusion (rows true, columns detected: closed open half_open):\n");
  for (int ts = 0; ts < 3; ++ts)
  {
    std::printf("  %-9s %6zu %6zu %6zu\n", detectedDoorStateName(static_cast<DetectedDoorState>(ts)),
                scores.confusion[ts][0], scores.confusion[ts][1], scores.confusion[ts][2]);
  }
  return tools::EXIT_OK;
}
