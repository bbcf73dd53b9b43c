// replay_report: replays any bag with sensor_msgs/LaserScan (+ /tf odometry) offline through the place classifier
// and its HMM filter, and writes a report folder: timeline.png (raw / filtered / ground-truth label bands),
// path.png (the odom -> base_link path coloured by the filtered label, over the map when given), semantic_map.png
// (with --map: the map's rooms coloured by the majority filtered label of the scans taken in them), report.json and
// report.md (counts per class, accuracy against /ground_truth/place when the bag has it, scan rate, duration).
#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sys/stat.h>
#include <tf2/utils.h>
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
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/class_map.h"
#include "semantic_places/core/hmm_filter.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/place_classifier.h"
#include "semantic_places/core/room_segmentation.h"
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
      {"corridor", 1.0, 0.85, 0.0}, {"doorway", 1.0, 0.0, 1.0}, {"room", 0.1, 0.4, 1.0},
      {"office", 0.1, 0.4, 1.0},    {"kitchen", 0.0, 0.8, 0.2}, {"toilet", 0.0, 0.8, 0.8},
      {"lab", 0.55, 0.25, 0.85},    {"meeting", 0.6, 0.4, 0.2}, {"printer", 1.0, 1.0, 1.0},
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

/// The first pose on a geometry_msgs/PoseStamped topic, if any (simulate_run's /ground_truth/pose, frame map).
std::optional<std::array<double, 3>> firstPose(const std::string& bag_path, const std::string& topic)
{
  try
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view)
    {
      const auto p = m.instantiate<geometry_msgs::PoseStamped>();
      if (p)
      {
        return std::array<double, 3>{p->pose.position.x, p->pose.position.y, tf2::getYaw(p->pose.orientation)};
      }
    }
  }
  catch (const std::exception&)
  {
  }
  return std::nullopt;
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

/// Map-frame position of an odometry pose, given the map pose of the odom origin.
std::array<double, 2> toMap(const std::array<double, 3>& odom, const std::array<double, 3>& origin)
{
  const double c = std::cos(origin[2]), s = std::sin(origin[2]);
  return {origin[0] + c * odom[0] - s * odom[1], origin[1] + s * odom[0] + c * odom[1]};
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

  // The odom origin on the map: the first ground-truth pose, when the bag has one (simulate_run's odometry starts
  // at the robot's start pose), else the map origin (the path is then only roughly placed).
  std::string path_note;
  std::array<double, 3> origin{0.0, 0.0, 0.0};
  if (map)
  {
    const auto p = firstPose(bag_path, args.get("pose-topic"));
    if (p)
    {
      origin = *p;
      path_note = "odom origin placed at the first pose on " + args.get("pose-topic");
    }
    else
    {
      path_note = "no pose on " + args.get("pose-topic") + ": odom frame drawn as the map frame";
    }
  }
  if (n_odom == 0)
  {
    path_note = "the bag has no " + args.get("odom-frame") + " -> " + args.get("base-frame") +
                " transform on /tf: no path drawn";
  }
  else
  {
    cv::Mat img;
    std::function<cv::Point(const std::array<double, 3>&)> pixel;
    if (map)
    {
      img = mapPicture(*map);
      pixel = [&](const std::array<double, 3>& o)
      {
        const auto m = toMap(o, origin);
        int c = 0, r = 0;
        map->worldToCell(m[0], m[1], &c, &r);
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
      pixel = [=](const std::array<double, 3>& o)
      {
        return cv::Point(margin + static_cast<int>((o[0] - x0) * scale),
                         size - margin - static_cast<int>((o[1] - y0) * scale));
      };
    }
    for (const Step& s : steps)
    {
      if (s.odom)
      {
        cv::circle(img, pixel(*s.odom), 2, classColour(s.filtered), cv::FILLED);
      }
    }
    if (!save("path.png", img))
    {
      return tools::EXIT_FAILURE_OTHER;
    }
  }

  // semantic_map.png: the map's rooms, each coloured by the majority filtered label of the scans taken in it.
  nlohmann::json rooms_json = nlohmann::json::array();
  if (map)
  {
    OccupancyGridInput grid;
    grid.free = map->states() == static_cast<int>(CellState::FREE);
    grid.resolution = map->resolution();
    grid.origin_x = map->originX();
    grid.origin_y = map->originY();
    grid.origin_yaw = map->originYaw();
    RoomSegmentation seg;
    if (!segmentRooms(grid, SegmentationConfig(), {}, cv::Mat(), &seg, &error))
    {
      std::cerr << "replay_report: " << args.get("map") << ": room segmentation failed: " << error << "\n";
    }
    else
    {
      std::map<int, std::map<std::string, std::size_t>> votes;
      for (const Step& s : steps)
      {
        if (s.odom && n_odom > 0)
        {
          const auto m = toMap(*s.odom, origin);
          const int id = seg.roomAt(m[0], m[1]);
          if (id > 0)
          {
            ++votes[id][s.filtered];
          }
        }
      }
      cv::Mat img = mapPicture(*map);
      for (const Room& room : seg.rooms())
      {
        std::string label = "unknown";
        std::size_t best = 0, total = 0;
        for (const auto& [name, n] : votes[room.id])
        {
          total += n;
          if (n > best)
          {
            best = n;
            label = name;
          }
        }
        if (total > 0)  // rooms without a scan stay white
        {
          img.setTo(classColour(label), seg.labels() == room.id);
          int c = 0, r = 0;
          seg.worldToCell(room.centroid_x, room.centroid_y, &c, &r);
          cv::putText(img, label, cv::Point(c - 20, r), cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1);
        }
        rooms_json.push_back(
            {{"id", room.id}, {"area_m2", room.area}, {"label", label}, {"scans", total}, {"votes", votes[room.id]}});
      }
      if (!save("semantic_map.png", img))
      {
        return tools::EXIT_FAILURE_OTHER;
      }
    }
  }

  // report.json / report.md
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
