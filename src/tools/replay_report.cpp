// replay_report: replays any bag with sensor_msgs/LaserScan (+ /tf odometry) offline through the place classifier
// and its HMM filter, and writes a report folder: timeline.png (raw / filtered / ground-truth label bands),
// path.png (the odom -> base_link path coloured by the filtered label, over the map when given; with --map also the
// SemanticLocalizer's map-frame path and the ground truth when the bag has it), semantic_map.png (with --map: the
// map's rooms coloured by the Dempster-Shafer fusion (SemanticMap) of the classifier's place output and the bag's
// object detections), report.json and report.md (counts per class, accuracy against /ground_truth/place when the bag
// has it, localization error and convergence, scan rate, duration).
#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <semantic_places/ObjectDetections.h>
#include <sys/stat.h>
#include <tf2/utils.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

#include "replay_localization.h"
#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/class_map.h"
#include "semantic_places/core/ds_fusion.h"
#include "semantic_places/core/hmm_filter.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/place_classifier.h"
#include "semantic_places/core/room_segmentation.h"
#include "semantic_places/core/semantic_map.h"
#include "semantic_places/ros/bag_reader.h"
#include "tool_common.h"

using namespace semantic_places;
using tools::ArgParser;

namespace
{
/// The PlaceClassifier's place_markers palette (src/nodelets/place_classifier_nodelet.cpp) as OpenCV BGR.
cv::Scalar classColour(const std::string& name)
{
  struct Entry
  {
    const char* name;
    double r, g, b;
  };
  static const Entry kPalette[] = {
      {"corridor", 1.0, 0.85, 0.0}, {"doorway", 1.0, 0.0, 1.0}, {"room", 0.1, 0.4, 1.0},   {"office", 0.1, 0.4, 1.0},
      {"kitchen", 0.0, 0.8, 0.2},   {"toilet", 0.0, 0.8, 0.8},  {"lab", 0.55, 0.25, 0.85}, {"meeting", 0.6, 0.4, 0.2},
      {"printer", 1.0, 0.5, 0.5},   {"stairs", 0.4, 0.7, 1.0},
  };
  for (const Entry& e : kPalette)
  {
    if (name == e.name)
    {
      return cv::Scalar(255.0 * e.b, 255.0 * e.g, 255.0 * e.r);
    }
  }
  return cv::Scalar(128, 128, 128);  // unknown / unlabelled: grey
}

/// One classified scan.
struct Step
{
  double t = 0.0;  ///< s since the first scan
  std::string raw = "unknown", filtered = "unknown", truth = "unlabelled";
  std::optional<std::array<double, 3>> odom;
  int raw_label = -1;                 ///< the classifier's class index, -1 invalid scan
  std::vector<double> probabilities;  ///< the classifier's class probabilities (empty for an invalid scan)
};

bool writePng(const std::string& path, const cv::Mat& image, std::string* error)
{
  std::vector<uchar> buf;
  if (!cv::imencode(".png", image, buf))
  {
    *error = path + ": PNG encoding failed";
    return false;
  }
  return writeFileAtomic(path, buf.data(), buf.size(), error);
}

/// A stamped planar pose (s; m, m, rad).
struct StampedPose
{
  double stamp = 0.0;
  std::array<double, 3> pose{0.0, 0.0, 0.0};
};

/// Every pose on a geometry_msgs/PoseStamped topic (simulate_run's /ground_truth/pose, frame map), by stamp.
std::vector<StampedPose> readPoses(const std::string& bag_path, const std::string& topic)
{
  std::vector<StampedPose> poses;
  try
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view)
    {
      const auto p = m.instantiate<geometry_msgs::PoseStamped>();
      if (p)
      {
        poses.push_back(
            {p->header.stamp.toSec(), {p->pose.position.x, p->pose.position.y, tf2::getYaw(p->pose.orientation)}});
      }
    }
  }
  catch (const std::exception&)
  {
  }
  std::stable_sort(poses.begin(), poses.end(),
                   [](const StampedPose& a, const StampedPose& b) { return a.stamp < b.stamp; });
  return poses;
}

/// The pose of *poses nearest in time to t, if one lies within max_dt s.
std::optional<std::array<double, 3>> poseAt(const std::vector<StampedPose>& poses, double t, double max_dt)
{
  const auto it =
      std::lower_bound(poses.begin(), poses.end(), t, [](const StampedPose& p, double v) { return p.stamp < v; });
  const StampedPose* best = nullptr;
  if (it != poses.end())
  {
    best = &*it;
  }
  if (it != poses.begin() && (best == nullptr || t - std::prev(it)->stamp < best->stamp - t))
  {
    best = &*std::prev(it);
  }
  if (best == nullptr || std::abs(best->stamp - t) > max_dt)
  {
    return std::nullopt;
  }
  return best->pose;
}

std::string stripSlash(const std::string& frame)
{
  return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame;
}

/// The planar pose (x, y, yaw) of a direct parent -> child transform on /tf_static (or /tf), if the bag has one.
std::optional<std::array<double, 3>> staticTransform(const std::string& bag_path, const std::string& parent,
                                                     const std::string& child)
{
  try
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf_static", "/tf"}));
    for (const rosbag::MessageInstance& m : view)
    {
      const auto msg = m.instantiate<tf2_msgs::TFMessage>();
      if (!msg)
      {
        continue;
      }
      for (const auto& t : msg->transforms)
      {
        if (stripSlash(t.header.frame_id) == stripSlash(parent) && stripSlash(t.child_frame_id) == stripSlash(child))
        {
          return std::array<double, 3>{t.transform.translation.x, t.transform.translation.y,
                                       tf2::getYaw(t.transform.rotation)};
        }
      }
    }
  }
  catch (const std::exception&)
  {
  }
  return std::nullopt;
}

/// Pose composition a (+) b of planar poses.
std::array<double, 3> compose(const std::array<double, 3>& a, const std::array<double, 3>& b)
{
  const double c = std::cos(a[2]), s = std::sin(a[2]);
  return {a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], std::remainder(a[2] + b[2], 2.0 * M_PI)};
}

/// Inverse of a planar pose.
std::array<double, 3> inverse(const std::array<double, 3>& a)
{
  const double c = std::cos(a[2]), s = std::sin(a[2]);
  return {-c * a[0] - s * a[1], s * a[0] - c * a[1], std::remainder(-a[2], 2.0 * M_PI)};
}

/// Parses "x,y,a" (three finite numbers).
bool parsePose(const std::string& text, std::array<double, 3>* pose)
{
  const std::vector<std::string> parts = tools::splitList(text);
  if (parts.size() != 3)
  {
    return false;
  }
  for (std::size_t i = 0; i < 3; ++i)
  {
    char* end = nullptr;
    (*pose)[i] = std::strtod(parts[i].c_str(), &end);
    if (end == parts[i].c_str() || *end != '\0' || !std::isfinite((*pose)[i]))
    {
      return false;
    }
  }
  return true;
}

/// One detection message: stamp and the detections' (type, score, bearing, range, map position if valid).
struct StampedDetections
{
  double stamp = 0.0;
  semantic_places::ObjectDetections::ConstPtr msg;
};

std::vector<StampedDetections> readDetections(const std::string& bag_path, const std::string& topic)
{
  std::vector<StampedDetections> out;
  if (topic.empty())
  {
    return out;
  }
  try
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view)
    {
      const auto d = m.instantiate<semantic_places::ObjectDetections>();
      if (d)
      {
        out.push_back({d->header.stamp.toSec(), d});
      }
    }
  }
  catch (const std::exception&)
  {
  }
  return out;
}

/// The first sensor_msgs/LaserScan topic of the bag in time order, or "" (also when the bag cannot be read).
std::string firstScanTopic(const std::string& bag_path)
{
  try
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    rosbag::View view(bag);
    for (const rosbag::MessageInstance& m : view)
    {
      if (m.getDataType() == "sensor_msgs/LaserScan")
      {
        return m.getTopic();
      }
    }
  }
  catch (const std::exception&)
  {
  }
  return "";
}

/// timeline.png: one band per row (raw, filtered, ground truth), x = time.
cv::Mat drawTimeline(const std::vector<Step>& steps, bool has_truth, const std::vector<std::string>& classes,
                     double duration)
{
  const int width = 1200, left = 90, band = 40, gap = 10, top = 10;
  const int rows = has_truth ? 3 : 2;
  const int legend_y = top + rows * (band + gap) + 20;
  cv::Mat img(legend_y + 40, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int right = width - 10;
  const double span = std::max(duration, 1e-6);
  const char* names[] = {"raw", "filtered", "truth"};
  for (int r = 0; r < rows; ++r)
  {
    const int y0 = top + r * (band + gap);
    cv::putText(img, names[r], cv::Point(5, y0 + band / 2 + 5), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1);
    for (std::size_t i = 0; i < steps.size(); ++i)
    {
      const double t1 = i + 1 < steps.size() ? steps[i + 1].t : duration;
      const int x0 = left + static_cast<int>((right - left) * steps[i].t / span);
      const int x1 = std::max(x0 + 1, left + static_cast<int>((right - left) * t1 / span));
      const std::string& name = r == 0 ? steps[i].raw : r == 1 ? steps[i].filtered : steps[i].truth;
      cv::rectangle(img, cv::Point(x0, y0), cv::Point(x1, y0 + band), classColour(name), cv::FILLED);
    }
    cv::rectangle(img, cv::Point(left, y0), cv::Point(right, y0 + band), cv::Scalar(0, 0, 0), 1);
  }
  std::ostringstream dur;
  dur << "0 s .. " << std::lround(duration) << " s";
  int x = left;
  cv::putText(img, dur.str(), cv::Point(x, legend_y), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1);
  x += 140;
  for (const std::string& c : classes)
  {
    cv::rectangle(img, cv::Point(x, legend_y - 12), cv::Point(x + 14, legend_y + 2), classColour(c), cv::FILLED);
    cv::putText(img, c, cv::Point(x + 18, legend_y), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1);
    x += 30 + 9 * static_cast<int>(c.size());
  }
  return img;
}

/// The map as a BGR picture (occupied black, unknown grey, free white).
cv::Mat mapPicture(const LabelledMap& map)
{
  cv::Mat img(map.height(), map.width(), CV_8UC3, cv::Scalar(205, 205, 205));
  img.setTo(cv::Scalar(255, 255, 255), map.states() == static_cast<int>(CellState::FREE));
  img.setTo(cv::Scalar(0, 0, 0), map.states() == static_cast<int>(CellState::OCCUPIED));
  return img;
}

/**
 * The mass table in the classifier's classes: the table's classes renamed by class_map (office=room, ...) and merged,
 * the masses relearned (Eq. 10-13, learnMasses) from the incidence counts the table stores (a_i^k * places_k);
 * the frame is the classifier classes that have training places after the renaming (e.g. corridor, room).
 */
bool massesInClasses(const MassTable& table, const ClassMap& class_map, const std::vector<std::string>& classes,
                     MassTable* out, std::string* error)
{
  IncidenceCounts counts;
  for (const auto& [name, n] : table.places)
  {
    counts.places[class_map.apply(name)] += n;
  }
  for (const auto& [object, a] : table.incidence)
  {
    for (std::size_t k = 0; k < a.size() && k < table.classes.size(); ++k)
    {
      const auto places = table.places.find(table.classes[k]);
      if (places != table.places.end())
      {
        counts.seen_in[object][class_map.apply(table.classes[k])] +=
            static_cast<int>(std::lround(a[k] * places->second));
      }
    }
  }
  std::vector<std::string> frame;
  for (const std::string& c : classes)
  {
    if (counts.places.count(c) > 0 && counts.places[c] > 0)
    {
      frame.push_back(c);
    }
  }
  if (frame.size() < 2)
  {
    *error = "fewer than two of the classifier's classes have training places in the mass table after --class-map";
    return false;
  }
  if (!learnMasses(counts, frame, table.discount_n0, out, error))
  {
    return false;
  }
  out->source = table.source + "; renamed by the class map and merged into the classifier's classes";
  return true;
}

}  // namespace

int main(int argc, char** argv)
{
  ArgParser args("replay_report",
                 "Replays a bag with sensor_msgs/LaserScan (and odom -> base_link on /tf) offline through the place "
                 "classifier and its HMM filter; writes timeline.png, path.png, semantic_map.png (with --map), "
                 "report.json and report.md into --out.");
  args.option("bag", "B.bag", "the bag to replay", "", false, true);
  args.option("model", "MODEL.yaml",
              "model written by train (default: the package's models/laser_180.yaml for a field of view <= 200 deg, "
              "else models/laser_360.yaml)");
  args.option("map", "MAP.yaml", "labelled map (map_server YAML) to draw the path on and to segment into rooms");
  args.option("out", "DIR", "output folder (created)", "replay_out");
  args.option("topic", "TOPIC", "scan topic (default: the first sensor_msgs/LaserScan topic of the bag)");
  args.option("label-topic", "TOPIC", "ground-truth semantic_places/PlaceClassification topic ('' for none)",
              "/ground_truth/place");
  args.option("pose-topic", "TOPIC",
              "geometry_msgs/PoseStamped topic (map frame) whose first pose places the odom origin on --map",
              "/ground_truth/pose");
  args.option("class-map", "A=B,...", "renaming of the ground-truth classes into the model's",
              "office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room");
  args.option("odom-frame", "FRAME", "odometry parent frame on /tf", "odom");
  args.option("base-frame", "FRAME", "odometry child frame on /tf", "base_link");
  args.option("map-odom", "X,Y,YAW",
              "static map -> odom transform (m, m, rad) that places the odometry on --map (instead of the first pose "
              "on --pose-topic), e.g. 19.93,6.5035,3.09771 for the Intel bag on maps/ipa_vrf_intel");
  args.flag("truth-from-odom",
            "the bag's odometry is a SLAM-corrected path (the Intel bag): its map-frame path through --map-odom is "
            "the ground truth of the localization error");
  args.flag("no-localization", "do not run the SemanticLocalizer (with --map it runs by default)");
  args.option("initial-pose", "X,Y,A",
              "localizer start in the map frame (m, m, rad; Gaussian 0.3 m / 10 deg); default: global localization "
              "(uniform over the free space)");
  args.option("loc-mode", "MODE", "localizer observation terms: semantic, laser, semantic_laser, odometry",
              "semantic_laser");
  args.option("particles", "N", "localizer particles", "3000");
  args.option("laser-pose", "X,Y,YAW",
              "laser in the base frame (m, m, rad); default: the bag's base -> scan frame transform on /tf_static, "
              "else 0,0,0");
  args.option("masses", "F.yaml", "Dempster-Shafer masses of the object types (default: config/ds_masses.yaml)");
  args.option(
      "fusion-classes", "WHICH",
      "classes of the semantic map: 'model' (the mass table renamed by --class-map and merged into the "
      "classifier's classes, so that place output and objects vote in one frame) or 'masses' (the table's "
      "own classes, e.g. office, kitchen: the classifier's coarse classes vote through --class-map, so its 'room' "
      "speaks only against corridor)",
      "model");
  args.option("objects-topic", "TOPIC",
              "semantic_places/ObjectDetections topic fused with the place output ('' for none)", "/camera/objects");
  args.option("camera-frame", "FRAME", "frame of the detections' bearing/range (child of --base-frame on /tf_static)",
              "camera_link");
  int exit_code = 0;
  if (!args.parse(argc, argv, &exit_code))
  {
    return exit_code;
  }
  auto bad = [](const std::string& msg)
  {
    std::cerr << "replay_report: " << msg << "\n";
    return tools::EXIT_BAD_INPUT;
  };
  const std::string bag_path = args.get("bag");
  const std::string out_dir = args.get("out");
  std::string error;
  ClassMap class_map;
  if (!ClassMap::parse(args.get("class-map"), &class_map, &error))
  {
    return bad("--class-map: " + error);
  }

  std::cerr << "reading scans from " << bag_path << " ...\n";
  std::vector<StampedScan> scans;
  const std::string topic = args.has("topic") ? args.get("topic") : firstScanTopic(bag_path);
  if (!readScansFromBag(bag_path, topic, &scans, &error, args.get("label-topic")))
  {
    return bad(error);
  }
  std::sort(scans.begin(), scans.end(), [](const StampedScan& a, const StampedScan& b) { return a.stamp < b.stamp; });
  const long n_odom = readOdometryFromBag(bag_path, args.get("odom-frame"), args.get("base-frame"), &scans, &error);
  if (n_odom < 0)
  {
    return bad(error);
  }

  const LaserScan& first = scans.front().scan;
  const double fov_deg = std::abs(first.angle_increment) * static_cast<double>(first.ranges.size()) * 180.0 / M_PI;
  std::string model_path = args.get("model");
  if (model_path.empty())
  {
    const std::string name = fov_deg <= 200.0 ? "/laser_180.yaml" : "/laser_360.yaml";
    model_path = std::string(SEMANTIC_PLACES_SOURCE_MODELS_DIR) + name;
    if (access(model_path.c_str(), R_OK) != 0)
    {
      model_path = std::string(SEMANTIC_PLACES_INSTALL_MODELS_DIR) + name;
    }
  }
  PlaceClassifier clf;
  if (!PlaceClassifier::load(model_path, &clf, &error))
  {
    return bad(error);
  }
  std::optional<LabelledMap> map;
  if (args.has("map"))
  {
    map.emplace();
    if (!LabelledMap::load(args.get("map"), &*map, &error))
    {
      return bad(error);
    }
  }
  const std::vector<std::string>& classes = clf.classes();
  std::cerr << scans.size() << " scans (" << std::lround(fov_deg) << " deg), " << n_odom << " with odometry; model "
            << model_path << "\n";

  // Classify and filter (Eq. 4 of the HMM, hard labels, as the PlaceClassifier nodelet's default).
  const bool has_hmm = clf.model().hmm.has_value();
  HmmFilter filter = has_hmm ? HmmFilter(*clf.model().hmm) : HmmFilter();
  std::vector<Step> steps;
  std::map<std::string, std::size_t> raw_counts, filtered_counts, truth_counts;
  std::size_t n_truth = 0, raw_correct = 0, filtered_correct = 0, invalid = 0;
  for (std::size_t i = 0; i < scans.size(); ++i)
  {
    Step st;
    st.t = scans[i].stamp - scans.front().stamp;
    st.odom = scans[i].odom;
    st.truth = class_map.apply(scans[i].label);
    PlaceEstimate est;
    if (!clf.classify(scans[i].scan, &est, &error))
    {
      est.label = -1;
      ++invalid;
    }
    if (est.label >= 0)
    {
      st.raw = classes[static_cast<std::size_t>(est.label)];
      st.raw_label = est.label;
      st.probabilities = est.probabilities;
    }
    if (has_hmm)
    {
      std::size_t moves = 0;
      if (i > 0 && scans[i].odom && scans[i - 1].odom)
      {
        const auto& a = *scans[i - 1].odom;
        const auto& b = *scans[i].odom;
        moves = filter.movesFromMotion(b[0] - a[0], b[1] - a[1], std::remainder(b[2] - a[2], 2.0 * M_PI));
      }
      else if (i > 0 && !scans[i].odom)
      {
        moves = 1;  // no odometry: assume the robot moved (MOVE), as a robot without odometry usually does
      }
      filter.updateSteps(moves, est.label);
      const int k = filter.mostLikely();
      st.filtered = k >= 0 ? classes[static_cast<std::size_t>(k)] : "unknown";
    }
    else
    {
      st.filtered = st.raw;
    }
    ++raw_counts[st.raw];
    ++filtered_counts[st.filtered];
    if (st.truth != UNLABELLED_CLASS)
    {
      ++truth_counts[st.truth];
      ++n_truth;
      raw_correct += st.raw == st.truth ? 1 : 0;
      filtered_correct += st.filtered == st.truth ? 1 : 0;
    }
    steps.push_back(st);
    if ((i + 1) % 2000 == 0)
    {
      std::cerr << "  " << i + 1 << " / " << scans.size() << " scans\n";
    }
  }
  const double duration = scans.back().stamp - scans.front().stamp;
  const bool has_truth = n_truth > 0;

  // ---- Where the odometry lies on the map: --map-odom, else the first ground-truth pose (simulate_run's odometry
  // starts at the robot's start pose), else the map origin (the path is then only roughly placed).
  std::string path_note;
  std::array<double, 3> origin{0.0, 0.0, 0.0};
  const std::vector<StampedPose> truth_poses = readPoses(bag_path, args.get("pose-topic"));
  if (args.has("map-odom"))
  {
    if (!parsePose(args.get("map-odom"), &origin))
    {
      return bad("--map-odom: expected X,Y,YAW (three numbers), got '" + args.get("map-odom") + "'");
    }
    path_note = "odom placed on the map by --map-odom " + args.get("map-odom");
  }
  else if (map && !truth_poses.empty())
  {
    // The first ground-truth pose is the map pose of the first scan's odometry.
    const auto first_odom = std::find_if(steps.begin(), steps.end(), [](const Step& s) { return s.odom.has_value(); });
    const auto truth0 = first_odom != steps.end() ? poseAt(truth_poses, scans.front().stamp + first_odom->t, 0.1)
                                                  : std::optional<std::array<double, 3>>();
    origin = truth0 ? compose(*truth0, inverse(*first_odom->odom)) : truth_poses.front().pose;
    path_note = "odom origin placed at the ground truth on " + args.get("pose-topic");
  }
  else if (map)
  {
    path_note = "no pose on " + args.get("pose-topic") + ": odom frame drawn as the map frame";
  }
  // Ground truth per scan (map frame): the pose topic, or the odometry through --map-odom with --truth-from-odom.
  const bool truth_from_odom = args.has("truth-from-odom");
  if (truth_from_odom && !args.has("map-odom"))
  {
    return bad("--truth-from-odom needs --map-odom");
  }
  std::vector<std::optional<std::array<double, 3>>> truth_at(scans.size());
  for (std::size_t i = 0; i < scans.size(); ++i)
  {
    if (truth_from_odom)
    {
      if (scans[i].odom)
      {
        truth_at[i] = compose(origin, *scans[i].odom);
      }
    }
    else
    {
      truth_at[i] = poseAt(truth_poses, scans[i].stamp, 0.05);
    }
  }
  const bool has_truth_pose =
      std::any_of(truth_at.begin(), truth_at.end(), [](const auto& p) { return p.has_value(); });

  // ---- The SemanticLocalizer over the scans (with --map, unless --no-localization).
  std::vector<tools::ReplayLocalizationStep> loc_steps;
  nlohmann::json loc_json = nullptr;
  std::string loc_note;
  const bool run_localizer = map && !args.has("no-localization");
  tools::ReplayLocalizationOptions loc_options;
  if (run_localizer)
  {
    long long particles = 0;
    if (!args.getInt("particles", &particles) || particles < 10)
    {
      return bad("--particles: expected an integer >= 10");
    }
    loc_options.particles = static_cast<std::size_t>(particles);
    loc_options.mode = args.get("loc-mode");
    loc_options.class_map = class_map.mapping();
    std::array<double, 3> pose{};
    if (args.has("initial-pose"))
    {
      if (!parsePose(args.get("initial-pose"), &pose))
      {
        return bad("--initial-pose: expected X,Y,A (three numbers), got '" + args.get("initial-pose") + "'");
      }
      loc_options.initial_pose = pose;
    }
    if (args.has("laser-pose"))
    {
      if (!parsePose(args.get("laser-pose"), &loc_options.laser_pose))
      {
        return bad("--laser-pose: expected X,Y,YAW (three numbers), got '" + args.get("laser-pose") + "'");
      }
    }
    else if (const auto lp = staticTransform(bag_path, args.get("base-frame"), scans.front().frame_id))
    {
      loc_options.laser_pose = *lp;
    }
    std::vector<tools::ReplayScan> in(scans.size());
    for (std::size_t i = 0; i < scans.size(); ++i)
    {
      in[i].stamp = scans[i].stamp;
      in[i].scan = &scans[i].scan;
      in[i].odom = scans[i].odom;
      in[i].label = steps[i].raw_label;
    }
    std::cerr << "localizing (" << loc_options.mode << ", " << loc_options.particles << " particles, "
              << (loc_options.initial_pose ? "from --initial-pose" : "global") << ") ...\n";
    if (!tools::runReplayLocalization(*map, clf, in, loc_options, &loc_steps, &error))
    {
      return bad(args.get("map") + ": localizer: " + error);
    }
  }
  // Map-frame robot pose per scan for the rooms: the localizer's (its last update composed with the odometry since,
  // from its first convergence on), else the odometry placed on the map.
  std::vector<std::optional<std::array<double, 3>>> map_pose(scans.size());
  if (run_localizer)
  {
    std::size_t k = 0;
    bool localized = false;
    std::optional<std::size_t> last;
    for (std::size_t i = 0; i < scans.size(); ++i)
    {
      while (k < loc_steps.size() && loc_steps[k].scan_index == i)
      {
        localized = localized || loc_steps[k].converged;
        last = k;
        ++k;
      }
      if (!localized || !last)
      {
        continue;
      }
      const auto& l = loc_steps[*last];
      const std::array<double, 3> at{l.x, l.y, l.theta};
      const auto& o0 = scans[l.scan_index].odom;
      map_pose[i] = o0 && scans[i].odom ? compose(at, compose(inverse(*o0), *scans[i].odom)) : at;
    }
  }
  else if (map && n_odom > 0)
  {
    for (std::size_t i = 0; i < scans.size(); ++i)
    {
      if (scans[i].odom)
      {
        map_pose[i] = compose(origin, *scans[i].odom);
      }
    }
  }
  if (run_localizer)
  {
    nlohmann::json updates = nlohmann::json::array();
    std::vector<double> errors, errors_converged, heading_errors;
    std::optional<double> first_converged_s, settled_s;
    double seconds = 0.0;
    for (const auto& l : loc_steps)
    {
      nlohmann::json u = {{"t", l.stamp - scans.front().stamp},
                          {"x", l.x},
                          {"y", l.y},
                          {"theta", l.theta},
                          {"std_xy", l.std_xy},
                          {"std_theta", l.std_theta},
                          {"converged", l.converged},
                          {"particles", l.particles}};
      seconds += l.seconds;
      if (l.converged && !first_converged_s)
      {
        first_converged_s = l.stamp - scans.front().stamp;
      }
      const auto& t = truth_at[l.scan_index];
      if (t)
      {
        const double e = std::hypot(l.x - (*t)[0], l.y - (*t)[1]);
        const double eh = std::abs(std::remainder(l.theta - (*t)[2], 2.0 * M_PI));
        u["error_xy"] = e;
        u["error_theta"] = eh;
        errors.push_back(e);
        heading_errors.push_back(eh);
        if (l.converged)
        {
          errors_converged.push_back(e);
        }
      }
      updates.push_back(u);
    }
    // Settled: the first update from which every later error stays below 0.5 m (with ground truth).
    if (!errors.empty())
    {
      std::size_t first_ok = errors.size();
      for (std::size_t u = errors.size(); u-- > 0;)
      {
        if (errors[u] >= 0.5)
        {
          break;
        }
        first_ok = u;
      }
      if (first_ok < errors.size())
      {
        settled_s = updates[first_ok]["t"].get<double>();
      }
    }
    const auto mean = [](const std::vector<double>& v) {
      return v.empty() ? nlohmann::json(nullptr) : nlohmann::json(std::accumulate(v.begin(), v.end(), 0.0) / v.size());
    };
    const auto median = [](std::vector<double> v)
    {
      if (v.empty())
      {
        return nlohmann::json(nullptr);
      }
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      return nlohmann::json(v[v.size() / 2]);
    };
    loc_json = {
        {"mode", loc_options.mode},
        {"particles", loc_options.particles},
        {"start", loc_options.initial_pose ? "initial pose " + args.get("initial-pose") : "global"},
        {"laser_pose", loc_options.laser_pose},
        {"updates", loc_steps.size()},
        {"mean_update_ms", loc_steps.empty() ? 0.0 : 1000.0 * seconds / loc_steps.size()},
        {"first_converged_s", first_converged_s ? nlohmann::json(*first_converged_s) : nlohmann::json(nullptr)},
        {"converged_at_end", !loc_steps.empty() && loc_steps.back().converged},
        {"ground_truth", !has_truth_pose   ? "none"
                         : truth_from_odom ? "odometry through --map-odom"
                                           : args.get("pose-topic")},
        {"settled_below_0_5m_s", settled_s ? nlohmann::json(*settled_s) : nlohmann::json(nullptr)},
        {"final_error_xy", errors.empty() ? nlohmann::json(nullptr) : nlohmann::json(errors.back())},
        {"final_error_theta", heading_errors.empty() ? nlohmann::json(nullptr) : nlohmann::json(heading_errors.back())},
        {"mean_error_xy", mean(errors)},
        {"median_error_xy", median(errors)},
        {"mean_error_xy_converged", mean(errors_converged)},
        {"per_update", updates}};
  }

  if (mkdir(out_dir.c_str(), 0755) != 0 && errno != EEXIST)
  {
    std::cerr << "replay_report: " << out_dir << ": cannot create the folder\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  std::vector<std::string> written;
  auto save = [&](const std::string& name, const cv::Mat& img)
  {
    if (!writePng(out_dir + "/" + name, img, &error))
    {
      std::cerr << "replay_report: " << error << "\n";
      return false;
    }
    written.push_back(name);
    return true;
  };
  if (!save("timeline.png", drawTimeline(steps, has_truth, classes, duration)))
  {
    return tools::EXIT_FAILURE_OTHER;
  }

  // ---- path.png: odometry dots coloured by the filtered label; with --map the localizer's path (red) and the
  // ground truth (green) when known.
  if (n_odom == 0 && loc_steps.empty())
  {
    path_note = "the bag has no " + args.get("odom-frame") + " -> " + args.get("base-frame") +
                " transform on /tf: no path drawn";
  }
  else
  {
    cv::Mat img;
    std::function<cv::Point(double, double)> pixel;
    if (map)
    {
      img = mapPicture(*map);
      pixel = [&](double x, double y)
      {
        int c = 0, r = 0;
        map->worldToCell(x, y, &c, &r);
        return cv::Point(c, r);
      };
    }
    else
    {
      double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (const Step& s : steps)
      {
        if (s.odom)
        {
          x0 = std::min(x0, (*s.odom)[0]), x1 = std::max(x1, (*s.odom)[0]);
          y0 = std::min(y0, (*s.odom)[1]), y1 = std::max(y1, (*s.odom)[1]);
        }
      }
      const int size = 800, margin = 20;
      const double scale = (size - 2 * margin) / std::max({x1 - x0, y1 - y0, 1.0});
      img = cv::Mat(size, size, CV_8UC3, cv::Scalar(255, 255, 255));
      pixel = [=](double x, double y) {
        return cv::Point(margin + static_cast<int>((x - x0) * scale),
                         size - margin - static_cast<int>((y - y0) * scale));
      };
    }
    const int thick = map ? std::max(1, std::min(img.cols, img.rows) / 400) : 1;
    if (map && has_truth_pose)
    {
      std::vector<cv::Point> line;
      for (const auto& t : truth_at)
      {
        if (t)
        {
          line.push_back(pixel((*t)[0], (*t)[1]));
        }
      }
      cv::polylines(img, line, false, cv::Scalar(0, 150, 0), thick, cv::LINE_AA);
    }
    for (const Step& s : steps)
    {
      if (s.odom)
      {
        const auto m = map ? compose(origin, *s.odom) : *s.odom;
        cv::circle(img, pixel(m[0], m[1]), 2 * thick, classColour(s.filtered), cv::FILLED);
      }
    }
    if (!loc_steps.empty())
    {
      std::vector<cv::Point> line;
      for (const auto& l : loc_steps)
      {
        line.push_back(pixel(l.x, l.y));
      }
      cv::polylines(img, line, false, cv::Scalar(0, 0, 230), thick, cv::LINE_AA);
      cv::drawMarker(img, line.back(), cv::Scalar(0, 0, 230), cv::MARKER_CROSS, 8 * thick, thick);
    }
    // Legend, on a white box in the top-left corner.
    int ly = 16 * thick;
    const double fs = 0.4 * thick;
    cv::rectangle(img, cv::Point(0, 0), cv::Point(std::min(img.cols - 1, 300 * thick), 16 * thick * 3 + 4 * thick),
                  cv::Scalar(255, 255, 255), cv::FILLED);
    auto legend = [&](const cv::Scalar& colour, const std::string& text)
    {
      cv::rectangle(img, cv::Point(6, ly - 10 * thick), cv::Point(6 + 12 * thick, ly), colour, cv::FILLED);
      cv::putText(img, text, cv::Point(10 + 14 * thick, ly), cv::FONT_HERSHEY_SIMPLEX, fs, cv::Scalar(0, 0, 0), thick);
      ly += 16 * thick;
    };
    legend(cv::Scalar(128, 128, 128), map ? "odometry on the map (dots: filtered label)" : "odometry (dots: label)");
    if (!loc_steps.empty())
    {
      legend(cv::Scalar(0, 0, 230), "localizer mean pose (" + loc_options.mode + ")");
    }
    if (map && has_truth_pose)
    {
      legend(cv::Scalar(0, 150, 0), "ground truth");
    }
    if (!save("path.png", img))
    {
      return tools::EXIT_FAILURE_OTHER;
    }
  }

  // ---- semantic_map.png: the map's rooms coloured by the fused decision (SemanticMap, ds_fusion.h) of the place
  // classifier's output (and the bag's object detections) at the robot's map poses; unknown rooms grey.
  nlohmann::json rooms_json = nlohmann::json::array();
  nlohmann::json fusion_json = nullptr;
  if (map)
  {
    OccupancyGridInput grid;
    grid.free = map->states() == static_cast<int>(CellState::FREE);
    grid.resolution = map->resolution();
    grid.origin_x = map->originX();
    grid.origin_y = map->originY();
    grid.origin_yaw = map->originYaw();
    RoomSegmentation seg;
    MassTable masses;
    const std::string masses_path =
        args.has("masses") ? args.get("masses") : tools::packageConfigFile("ds_masses.yaml");
    if (!loadMassTable(masses_path, &masses, &error))
    {
      return bad(error);
    }
    const std::string fusion_classes = args.get("fusion-classes");
    if (fusion_classes == "model")
    {
      MassTable merged;
      if (!massesInClasses(masses, class_map, classes, &merged, &error))
      {
        return bad(masses_path + ": " + error);
      }
      masses = merged;
    }
    else if (fusion_classes != "masses")
    {
      return bad("--fusion-classes: expected model or masses, got '" + fusion_classes + "'");
    }
    if (!segmentRooms(grid, SegmentationConfig(), {}, cv::Mat(), &seg, &error))
    {
      std::cerr << "replay_report: " << args.get("map") << ": room segmentation failed: " << error << "\n";
    }
    else
    {
      std::vector<int> corridors;
      for (const Room& r : seg.rooms())
      {
        if (r.is_corridor)
        {
          corridors.push_back(r.id);
        }
      }
      FusionConfig fusion_config;
      fusion_config.place_class_map = class_map;  // 'masses': the classifier's coarse classes vote through it
      SemanticMap fusion(masses, fusion_config);
      if (!fusion.setRooms(seg.labels(), corridors, map->resolution(), map->originX(), map->originY(), map->originYaw(),
                           &error))
      {
        return bad(args.get("map") + ": " + error);
      }
      std::map<int, std::map<std::string, std::size_t>> votes;
      std::size_t places = 0, detections = 0, detections_used = 0;
      for (std::size_t i = 0; i < scans.size(); ++i)
      {
        if (!map_pose[i] || steps[i].probabilities.empty())
        {
          continue;
        }
        const int id = seg.roomAt((*map_pose[i])[0], (*map_pose[i])[1]);
        if (id > 0)
        {
          ++votes[id][steps[i].filtered];
        }
        semantic_places::PlaceEvidence p;
        p.x = (*map_pose[i])[0];
        p.y = (*map_pose[i])[1];
        p.classes = classes;
        p.probabilities = steps[i].probabilities;
        fusion.addPlace(p);
        ++places;
      }
      // Object detections: bearing / range in the camera frame (mounted at --camera-frame on the base), placed with
      // the robot's map pose at the nearest scan (within 0.2 s).
      const auto mount = staticTransform(bag_path, args.get("base-frame"), args.get("camera-frame"))
                             .value_or(std::array<double, 3>{0.0, 0.0, 0.0});
      std::vector<StampedPose> robot;
      for (std::size_t i = 0; i < scans.size(); ++i)
      {
        if (map_pose[i])
        {
          robot.push_back({scans[i].stamp, *map_pose[i]});
        }
      }
      for (const StampedDetections& d : readDetections(bag_path, args.get("objects-topic")))
      {
        const auto pose = poseAt(robot, d.stamp, 0.2);
        for (const auto& det : d.msg->detections)
        {
          ++detections;
          if (!pose || !std::isfinite(det.range) || !std::isfinite(det.bearing))
          {
            continue;
          }
          const auto cam = compose(*pose, mount);
          const double a = cam[2] + det.bearing;
          ObjectObservation o;
          o.type = det.type;
          o.score = det.score;
          o.x = cam[0] + det.range * std::cos(a);
          o.y = cam[1] + det.range * std::sin(a);
          o.has_sensor = true;
          o.sensor_x = cam[0];
          o.sensor_y = cam[1];
          fusion.addObject(o);
          ++detections_used;
        }
      }
      cv::Mat img = mapPicture(*map);
      const std::vector<std::string>& fused_classes = fusion.classes();
      std::map<std::string, std::size_t> decided;
      // The map's own label per room (majority of its labelled cells, renamed by --class-map in the model's classes),
      // to score the decisions.
      std::map<int, std::map<std::string, std::size_t>> truth_cells;
      for (int r = 0; r < map->height(); ++r)
      {
        for (int c = 0; c < map->width(); ++c)
        {
          const int id = seg.labels().at<int>(r, c);
          if (id > 0 && map->classId(c, r) != 0)
          {
            const std::string& name = map->className(c, r);
            ++truth_cells[id][fusion_classes == "model" ? class_map.apply(name) : name];
          }
        }
      }
      std::size_t scored = 0, correct = 0;
      for (const Room& room : seg.rooms())
      {
        const RoomState* state = fusion.room(room.id);
        const int k = state != nullptr ? state->label : -1;
        const std::string label = k >= 0 ? fused_classes[static_cast<std::size_t>(k)] : "unknown";
        std::string majority = "unknown";
        std::size_t best = 0, total = 0;
        for (const auto& [name, n] : votes[room.id])
        {
          total += n;
          if (n > best)
          {
            best = n;
            majority = name;
          }
        }
        img.setTo(k >= 0 ? classColour(label) : cv::Scalar(150, 150, 150), seg.labels() == room.id);
        if (k >= 0)
        {
          ++decided[label];
          int c = 0, r = 0;
          seg.worldToCell(room.centroid_x, room.centroid_y, &c, &r);
          cv::putText(img, label, cv::Point(c - 20, r), cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1);
        }
        std::string truth = UNLABELLED_CLASS;
        std::size_t truth_n = 0;
        for (const auto& [name, n] : truth_cells[room.id])
        {
          if (n > truth_n)
          {
            truth_n = n;
            truth = name;
          }
        }
        if (k >= 0 && truth != UNLABELLED_CLASS)
        {
          ++scored;
          correct += truth == label ? 1 : 0;
        }
        rooms_json.push_back({{"id", room.id},
                              {"map_label", truth},
                              {"area_m2", room.area},
                              {"is_corridor", room.is_corridor},
                              {"label", label},
                              {"label_score", state != nullptr ? state->label_score : 0.0},
                              {"majority_label", majority},
                              {"scans", total},
                              {"place_samples", state != nullptr ? state->place_samples : 0},
                              {"object_instances", state != nullptr ? state->instances : 0},
                              {"votes", votes[room.id]}});
      }
      // Legend: the fused classes, and grey for unknown.
      int lx = 6;
      const int ly = img.rows - 8;
      auto legend = [&](const cv::Scalar& colour, const std::string& text)
      {
        cv::rectangle(img, cv::Point(lx, ly - 10), cv::Point(lx + 12, ly), colour, cv::FILLED);
        cv::rectangle(img, cv::Point(lx, ly - 10), cv::Point(lx + 12, ly), cv::Scalar(0, 0, 0), 1);
        cv::putText(img, text, cv::Point(lx + 15, ly), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1);
        lx += 24 + 8 * static_cast<int>(text.size());
      };
      for (const std::string& c : fused_classes)
      {
        legend(classColour(c), c);
      }
      legend(cv::Scalar(150, 150, 150), "unknown");
      fusion_json = {{"engine", "SemanticMap (Dempster-Shafer, ds_fusion.h), FusionConfig defaults"},
                     {"masses", masses_path},
                     {"classes", fusion.classes()},
                     {"fusion_classes", args.get("fusion-classes")},
                     {"rule", combinationRuleName(fusion.config().rule)},
                     {"decision", fusionDecisionName(fusion.config().decision)},
                     {"room_poses", run_localizer ? "localizer (after its first convergence)" : "odometry on the map"},
                     {"place_observations", places},
                     {"detections", detections},
                     {"detections_used", detections_used},
                     {"object_instances", fusion.landmarks().size()},
                     {"rooms", seg.rooms().size()},
                     {"rooms_decided", decided},
                     {"rooms_scored", scored},
                     {"rooms_correct", correct},
                     {"room_accuracy",
                      scored > 0 ? nlohmann::json(static_cast<double>(correct) / scored) : nlohmann::json(nullptr)}};
      if (!save("semantic_map.png", img))
      {
        return tools::EXIT_FAILURE_OTHER;
      }
    }
  }

  // ---- report.json / report.md
  nlohmann::json j;
  j["bag"] = bag_path;
  j["model"] = model_path;
  j["map"] = map ? nlohmann::json(args.get("map")) : nlohmann::json(nullptr);
  j["scan_topic"] = topic;
  j["scan_frame"] = scans.front().frame_id;
  j["fov_deg"] = fov_deg;
  j["scans"] = scans.size();
  j["invalid_scans"] = invalid;
  j["scans_with_odometry"] = n_odom;
  j["duration_s"] = duration;
  j["scan_rate_hz"] = duration > 0.0 ? static_cast<double>(scans.size() - 1) / duration : 0.0;
  j["hmm"] = has_hmm;
  j["counts_raw"] = raw_counts;
  j["counts_filtered"] = filtered_counts;
  j["counts_truth"] = truth_counts;
  j["scans_with_truth"] = n_truth;
  j["accuracy_raw"] = has_truth ? nlohmann::json(static_cast<double>(raw_correct) / n_truth) : nlohmann::json(nullptr);
  j["accuracy_filtered"] =
      has_truth ? nlohmann::json(static_cast<double>(filtered_correct) / n_truth) : nlohmann::json(nullptr);
  j["path_note"] = path_note;
  j["localization"] = loc_json;
  j["fusion"] = fusion_json;
  j["rooms"] = rooms_json;
  written.push_back("report.json");
  written.push_back("report.md");
  j["files"] = written;
  std::ostringstream md;
  md << "# Replay report: " << bag_path << "\n\n"
     << "- model: " << model_path << " (HMM filter: " << (has_hmm ? "yes" : "no, filtered = raw") << ")\n"
     << "- scans: " << scans.size() << " on " << topic << " (" << invalid << " invalid), frame "
     << scans.front().frame_id << ", " << std::lround(fov_deg) << " deg\n"
     << "- duration: " << duration << " s, scan rate " << j["scan_rate_hz"].get<double>() << " Hz\n"
     << "- odometry: " << n_odom << " scans" << (path_note.empty() ? "" : " (" + path_note + ")") << "\n";
  if (has_truth)
  {
    md << "- accuracy against " << args.get("label-topic") << " (" << n_truth << " scans): raw "
       << j["accuracy_raw"].get<double>() << ", filtered " << j["accuracy_filtered"].get<double>() << "\n";
  }
  else
  {
    md << "- no ground truth in the bag: no accuracy\n";
  }
  if (!loc_json.is_null())
  {
    const auto num = [](const nlohmann::json& v, const char* unit)
    {
      std::ostringstream o;
      if (v.is_null())
      {
        o << "n/a";
      }
      else
      {
        o << v.get<double>() << unit;
      }
      return o.str();
    };
    md << "- localization (" << loc_json["mode"].get<std::string>() << ", " << loc_options.particles
       << " particles, start " << loc_json["start"].get<std::string>() << "): " << loc_steps.size()
       << " updates, first converged at " << num(loc_json["first_converged_s"], " s")
       << ", converged at the end: " << (loc_json["converged_at_end"].get<bool>() ? "yes" : "no") << ", "
       << num(loc_json["mean_update_ms"], " ms") << " per update\n";
    if (has_truth_pose)
    {
      md << "- localization error against " << loc_json["ground_truth"].get<std::string>() << ": final "
         << num(loc_json["final_error_xy"], " m") << ", median " << num(loc_json["median_error_xy"], " m")
         << ", mean after convergence " << num(loc_json["mean_error_xy_converged"], " m")
         << ", below 0.5 m for good from " << num(loc_json["settled_below_0_5m_s"], " s") << "\n";
    }
  }
  if (!fusion_json.is_null())
  {
    md << "- semantic map: " << fusion_json["engine"].get<std::string>() << " of " << fusion_json["place_observations"]
       << " place outputs and " << fusion_json["detections_used"] << " object detections at the "
       << fusion_json["room_poses"].get<std::string>() << " poses; " << fusion_json["rooms"] << " rooms, decided:";
    for (const auto& [name, n] : fusion_json["rooms_decided"].items())
    {
      md << " " << name << " " << n;
    }
    if (fusion_json["rooms_scored"].get<std::size_t>() > 0)
    {
      md << "; " << fusion_json["rooms_correct"] << " of " << fusion_json["rooms_scored"]
         << " decided rooms agree with the map's labels";
    }
    md << "\n";
  }
  md << "\n| class | raw | filtered | truth |\n|---|---|---|---|\n";
  for (const std::string& c : classes)
  {
    md << "| " << c << " | " << raw_counts[c] << " | " << filtered_counts[c] << " | " << truth_counts[c] << " |\n";
  }
  if (raw_counts.count("unknown") > 0)
  {
    md << "| unknown (invalid scan) | " << raw_counts["unknown"] << " | " << filtered_counts["unknown"] << " | |\n";
  }
  if (!writeFileAtomic(out_dir + "/report.json", j.dump(2) + "\n", &error) ||
      !writeFileAtomic(out_dir + "/report.md", md.str(), &error))
  {
    std::cerr << "replay_report: " << error << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  std::cout << md.str();
  std::cerr << "wrote " << out_dir << "/{";
  for (std::size_t i = 0; i < written.size(); ++i)
  {
    std::cerr << (i ? "," : "") << written[i];
  }
  std::cerr << "}\n";
  return tools::EXIT_OK;
}
