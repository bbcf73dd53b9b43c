// semantic_places/SemanticFusion: Dempster-Shafer room labelling (Siemiatkowska et al.) on the occupancy map.
// Subscribes `map` (nav_msgs/OccupancyGrid, segmented into rooms), `objects` (semantic_places/ObjectDetections),
// `doors` (semantic_places/DoorDetections: closed for the segmentation) and `place`
// (semantic_places/PlaceClassification), with tf to the map frame; publishes latched per-class layers
// `layers/<class>/{belief,plausibility,uncertainty}` (nav_msgs/OccupancyGrid, partial updates on `<topic>_updates`),
// `labels` (visualization_msgs/MarkerArray), `segmentation` and `semantic_grid` (semantic_places/SemanticGrid: per
// room the full-frame BetP, for the localizer's ~semantic_source fusion); services ~get_place, ~save_map, ~load_map.
// Thin glue over core/semantic_map.h and core/room_segmentation.h.
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PointStamped.h>
#include <map_msgs/OccupancyGridUpdate.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <semantic_places/DoorDetections.h>
#include <semantic_places/GetPlace.h>
#include <semantic_places/LoadMap.h>
#include <semantic_places/ObjectDetections.h>
#include <semantic_places/PlaceClassification.h>
#include <semantic_places/SaveMap.h>
#include <semantic_places/SemanticFusionConfig.h>
#include <semantic_places/SemanticGrid.h>
#include <semantic_places/core/room_segmentation.h>
#include <semantic_places/core/semantic_map.h>
#include <semantic_places/core/time_jump_detector.h>
#include <semantic_places/ros/tf_wait.h>
#include <semantic_places/ros/time_jumps.h>
#include <std_msgs/ColorRGBA.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/exceptions.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <unistd.h>
#include <visualization_msgs/MarkerArray.h>

#include <array>
#include <boost/thread/recursive_mutex.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <string>
#include <vector>

namespace semantic_places
{
namespace
{
/// The class colours of the PlaceClassifier's place_markers (README), grey for unknown or unlisted classes.
std_msgs::ColorRGBA classColour(const std::string& name, float alpha)
{
  struct Entry
  {
    const char* name;
    float r, g, b;
  };
  static const Entry kPalette[] = {
      {"corridor", 1.0f, 0.85f, 0.0f}, {"doorway", 1.0f, 0.0f, 1.0f}, {"room", 0.1f, 0.4f, 1.0f},
      {"office", 0.1f, 0.4f, 1.0f},    {"kitchen", 0.0f, 0.8f, 0.2f}, {"toilet", 0.0f, 0.8f, 0.8f},
      {"lab", 0.55f, 0.25f, 0.85f},    {"meeting", 0.6f, 0.4f, 0.2f}, {"printer", 1.0f, 1.0f, 1.0f},
  };
  std_msgs::ColorRGBA c;
  c.r = c.g = c.b = 0.5f;
  c.a = alpha;
  for (const Entry& e : kPalette)
  {
    if (name == e.name)
    {
      c.r = e.r;
      c.g = e.g;
      c.b = e.b;
    }
  }
  return c;
}

const char* const KIND_NAMES[3] = {"belief", "plausibility", "uncertainty"};

double yawOf(const geometry_msgs::Quaternion& q)
{
  tf2::Quaternion t(q.x, q.y, q.z, q.w);
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  tf2::Matrix3x3(t).getRPY(roll, pitch, yaw);
  return yaw;
}
}  // namespace

class SemanticFusionNodelet : public nodelet::Nodelet
{
public:
  SemanticFusionNodelet() = default;

private:
  void onInit() override;
  bool readParameters(ros::NodeHandle& pnh);
  void mapCallback(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void objectsCallback(const ObjectDetections::ConstPtr& msg);
  void doorsCallback(const DoorDetections::ConstPtr& msg);
  void placeCallback(const PlaceClassification::ConstPtr& msg);
  bool getPlace(GetPlace::Request& req, GetPlace::Response& res);
  bool saveMap(SaveMap::Request& req, SaveMap::Response& res);
  bool loadMap(LoadMap::Request& req, LoadMap::Response& res);
  void timerCallback(const ros::WallTimerEvent& event);
  void diagnostics(diagnostic_updater::DiagnosticStatusWrapper& stat);

  void segment();  // with mutex_ held
  /// dynamic_reconfigure (cfg/SemanticFusion.cfg): rebuilds the map with the new settings and re-fuses its evidence.
  void reconfigureCb(semantic_places::SemanticFusionConfig& config, uint32_t level);
  void publishFull();
  void publishUpdate(const DirtyRect& rect);
  void publishSegmentation();
  /// The latched `semantic_grid`: rooms of the current segmentation and their full-frame BetP (issue 8, item 5).
  void publishSemanticGrid();
  void publishLabels();
  bool lookup(const std::string& frame, const ros::Time& stamp, geometry_msgs::TransformStamped* t);
  /// Time checks of input 0 objects, 1 doors, 2 place (one detector each: their stamps are only ordered per topic):
  /// false for a stamp too far in the future (skip it). A jump back keeps the map and its evidence (a bag loop
  /// replays the same objects, which associate with the instances already there) and clears tf of the old run.
  bool acceptStamp(std::size_t input, const std_msgs::Header& header);

  std::mutex mutex_;
  std::unique_ptr<SemanticMap> map_;
  MassTable mass_table_;  ///< as loaded (SemanticMap drops types below min_object_mass from its copy)
  using ReconfigureServer = dynamic_reconfigure::Server<semantic_places::SemanticFusionConfig>;
  std::unique_ptr<ReconfigureServer> reconfigure_server_;
  boost::recursive_mutex reconfigure_mutex_;
  SegmentationConfig seg_config_;
  std::string map_frame_ = "map";
  std::string base_frame_ = "base_link";
  std::string map_file_;
  double tf_timeout_ = 0.1;
  int free_threshold_ = 25;
  double min_door_confidence_ = 0.5;
  double door_merge_distance_ = 0.5;
  bool use_filtered_place_ = true;
  double full_period_ = 5.0;
  double resegment_period_ = 5.0;

  nav_msgs::OccupancyGrid::ConstPtr grid_msg_;
  OccupancyGridInput grid_;
  std::vector<DoorSegment> doors_;
  bool resegment_pending_ = false;
  ros::WallTime last_segmentation_;
  std::map<int, std::vector<geometry_msgs::Point>> outlines_;  ///< room id -> closed outline (map frame)
  std::vector<std::array<bool, 3>> full_dirty_;
  bool labels_dirty_ = false;
  ros::WallTime last_full_;

  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Subscriber map_sub_, objects_sub_, doors_sub_, place_sub_;
  std::vector<std::array<ros::Publisher, 3>> layer_pubs_, update_pubs_;
  ros::Publisher labels_pub_, segmentation_pub_, semantic_grid_pub_;
  uint32_t segmentation_id_ = 0;  ///< SemanticGrid.segmentation_id: counts segmentations
  std::size_t semantic_grids_ = 0;
  ros::ServiceServer get_place_srv_, save_srv_, load_srv_;
  ros::WallTimer timer_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  double update_ms_max_ = 0.0;
  double update_ms_sum_ = 0.0;
  std::size_t update_count_ = 0;
  std::size_t bad_input_ = 0;
  std::array<TimeJumpDetector, 3> time_jumps_;  ///< objects, doors, place
  std::size_t jumps_reported_ = 0;              ///< a loop makes every topic jump: counted and logged once
  bool jump_pending_report_ = false;            ///< force the next diagnostics report (see timerCallback)
  double segmentation_ms_ = 0.0;
};

bool SemanticFusionNodelet::readParameters(ros::NodeHandle& pnh)
{
  std::string masses_path;
  pnh.param<std::string>("masses", masses_path, "");
  MassTable masses;
  std::string error;
  if (masses_path.empty())
  {
    NODELET_FATAL("~masses (string) is required: the ds_masses.yaml of learn_masses; not starting");
    return false;
  }
  if (!loadMassTable(masses_path, &masses, &error))
  {
    NODELET_FATAL("~masses: %s; not starting", error.c_str());
    return false;
  }
  FusionConfig fc;
  std::string rule = "dempster", decision = "belief";
  pnh.param("rule", rule, rule);
  pnh.param("decision", decision, decision);
  if (!parseCombinationRule(rule, &fc.rule))
  {
    NODELET_FATAL("~rule must be dempster or yager (got '%s'); not starting", rule.c_str());
    return false;
  }
  if (!parseFusionDecision(decision, &fc.decision))
  {
    NODELET_FATAL("~decision must be belief, pignistic or full_frame (got '%s'); not starting", decision.c_str());
    return false;
  }
  pnh.param("min_belief", fc.min_belief, fc.min_belief);
  pnh.param("min_object_mass", fc.min_object_mass, fc.min_object_mass);
  pnh.param("min_score", fc.min_score, fc.min_score);
  pnh.param("association_radius", fc.association_radius, fc.association_radius);
  pnh.param("min_sightings", fc.min_sightings, fc.min_sightings);
  pnh.param("wall_margin", fc.wall_margin, fc.wall_margin);
  pnh.param("sight_line_search", fc.sight_line_search, fc.sight_line_search);
  pnh.param("snap_radius", fc.snap_radius, fc.snap_radius);
  pnh.param("use_place", fc.use_place, fc.use_place);
  pnh.param("place_weight", fc.place_weight, fc.place_weight);
  pnh.param("place_n0", fc.place_n0, fc.place_n0);
  pnh.param("place_ignore", fc.place_ignore, fc.place_ignore);
  std::string place_class_map;
  pnh.param<std::string>("place_class_map", place_class_map, place_class_map);
  if (!ClassMap::fromArgument(place_class_map, &fc.place_class_map, &error))
  {
    NODELET_FATAL("~place_class_map: %s; not starting", error.c_str());
    return false;
  }
  pnh.param("require_support", fc.require_support, fc.require_support);
  pnh.param("use_corridor_rules", fc.use_corridor_rules, fc.use_corridor_rules);
  pnh.param("corridor_mass", fc.corridor_mass, fc.corridor_mass);
  pnh.param("area_weight", fc.area_weight, fc.area_weight);
  if (!fc.validate(&error))
  {
    NODELET_FATAL("~%s; not starting", error.c_str());
    return false;
  }
  if (fc.area_weight > 0.0 && masses.area.empty())
  {
    NODELET_FATAL(
        "~area_weight %.3f needs room-area masses, but %s has no room_area section (learn_masses "
        "--area-edges); not starting",
        fc.area_weight, masses_path.c_str());
    return false;
  }
  std::string method = "doors";
  pnh.param("segmentation_method", method, method);
  if (!parseSegmentationMethod(method, &seg_config_.method))
  {
    NODELET_FATAL("~segmentation_method must be doors, morphological or distance (got '%s'); not starting",
                  method.c_str());
    return false;
  }
  pnh.param("room_area_min", seg_config_.room_area_min, seg_config_.room_area_min);
  pnh.param("room_area_max", seg_config_.room_area_max, seg_config_.room_area_max);
  pnh.param("door_width", seg_config_.door_width, seg_config_.door_width);
  pnh.param("furniture_area", seg_config_.furniture_area, seg_config_.furniture_area);
  if (!seg_config_.validate(&error))
  {
    NODELET_FATAL("segmentation parameters: %s; not starting", error.c_str());
    return false;
  }
  pnh.param<std::string>("map_frame", map_frame_, map_frame_);
  pnh.param<std::string>("base_frame", base_frame_, base_frame_);
  pnh.param<std::string>("map_file", map_file_, map_file_);
  pnh.param("tf_timeout", tf_timeout_, tf_timeout_);
  pnh.param("free_threshold", free_threshold_, free_threshold_);
  pnh.param("min_door_confidence", min_door_confidence_, min_door_confidence_);
  pnh.param("door_merge_distance", door_merge_distance_, door_merge_distance_);
  pnh.param("use_filtered_place", use_filtered_place_, use_filtered_place_);
  pnh.param("full_period", full_period_, full_period_);
  pnh.param("resegment_period", resegment_period_, resegment_period_);
  if (map_frame_.empty() || base_frame_.empty())
  {
    NODELET_FATAL("~map_frame and ~base_frame must not be empty; not starting");
    return false;
  }
  if (!(tf_timeout_ >= 0.0 && tf_timeout_ <= 5.0))
  {
    NODELET_FATAL("~tf_timeout (%g s) must be in [0, 5]; not starting", tf_timeout_);
    return false;
  }
  if (free_threshold_ < 0 || free_threshold_ > 100)
  {
    NODELET_FATAL("~free_threshold (%d) must be in [0, 100]; not starting", free_threshold_);
    return false;
  }
  if (!(full_period_ > 0.0) || !(resegment_period_ > 0.0) || !(door_merge_distance_ >= 0.0))
  {
    NODELET_FATAL("~full_period and ~resegment_period must be > 0 s, ~door_merge_distance >= 0 m; not starting");
    return false;
  }
  try
  {
    map_ = std::make_unique<SemanticMap>(masses, fc);
    mass_table_ = masses;
  }
  catch (const std::invalid_argument& e)
  {
    NODELET_FATAL("%s; not starting", e.what());
    return false;
  }
  if (!map_file_.empty() && std::ifstream(map_file_).good())
  {
    if (!map_->load(map_file_, &error))
    {
      NODELET_FATAL("~map_file: %s; not starting", error.c_str());
      return false;
    }
    NODELET_INFO("semantic map loaded from %s (%zu object instances)", map_file_.c_str(), map_->landmarks().size());
  }
  return true;
}

void SemanticFusionNodelet::onInit()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  if (!readParameters(pnh))
  {
    return;
  }
  TimeJumpConfig time_config;
  std::string time_error;
  if (!readTimeJumpConfig(pnh, &time_config, &time_error))
  {
    NODELET_FATAL("%s; not starting", time_error.c_str());
    return;
  }
  time_jumps_.fill(TimeJumpDetector(time_config));
  const auto& classes = map_->classes();
  layer_pubs_.resize(classes.size());
  update_pubs_.resize(classes.size());
  full_dirty_.assign(classes.size(), {false, false, false});
  for (std::size_t k = 0; k < classes.size(); ++k)
  {
    for (int kind = 0; kind < 3; ++kind)
    {
      const std::string topic = "layers/" + classes[k] + "/" + KIND_NAMES[kind];
      layer_pubs_[k][static_cast<std::size_t>(kind)] = nh.advertise<nav_msgs::OccupancyGrid>(topic, 1, true);
      update_pubs_[k][static_cast<std::size_t>(kind)] =
          nh.advertise<map_msgs::OccupancyGridUpdate>(topic + "_updates", 100);
    }
  }
  labels_pub_ = nh.advertise<visualization_msgs::MarkerArray>("labels", 1, true);
  segmentation_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("segmentation", 1, true);
  semantic_grid_pub_ = nh.advertise<SemanticGrid>("semantic_grid", 1, true);
  tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
  get_place_srv_ = pnh.advertiseService("get_place", &SemanticFusionNodelet::getPlace, this);
  save_srv_ = pnh.advertiseService("save_map", &SemanticFusionNodelet::saveMap, this);
  load_srv_ = pnh.advertiseService("load_map", &SemanticFusionNodelet::loadMap, this);
  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh);
  updater_->setHardwareID("none");
  updater_->add("semantic fusion", this, &SemanticFusionNodelet::diagnostics);
  map_sub_ = nh.subscribe("map", 1, &SemanticFusionNodelet::mapCallback, this);
  objects_sub_ = nh.subscribe("objects", 50, &SemanticFusionNodelet::objectsCallback, this);
  doors_sub_ = nh.subscribe("doors", 20, &SemanticFusionNodelet::doorsCallback, this);
  place_sub_ = nh.subscribe("place", 50, &SemanticFusionNodelet::placeCallback, this);
  timer_ = nh.createWallTimer(ros::WallDuration(0.5), &SemanticFusionNodelet::timerCallback, this);
  // The server reads the ~ parameters of cfg/SemanticFusion.cfg: set them to the values in use (validated above) so
  // that a parameter left at the code's default is not replaced by the .cfg's default.
  const FusionConfig& fc = map_->config();
  pnh.setParam("place_weight", fc.place_weight);
  pnh.setParam("place_n0", fc.place_n0);
  pnh.setParam("min_sightings", fc.min_sightings);
  pnh.setParam("min_object_mass", fc.min_object_mass);
  reconfigure_server_ = std::make_unique<ReconfigureServer>(reconfigure_mutex_, pnh);
  reconfigure_server_->setCallback([this](semantic_places::SemanticFusionConfig& config, uint32_t level)
                                   { reconfigureCb(config, level); });
  NODELET_INFO("SemanticFusion: %zu classes, %zu object types, waiting for the map", classes.size(),
               map_->masses().objects.size());
}

void SemanticFusionNodelet::mapCallback(const nav_msgs::OccupancyGrid::ConstPtr& msg)
{
  const int w = static_cast<int>(msg->info.width), h = static_cast<int>(msg->info.height);
  if (w <= 0 || h <= 0 || msg->data.size() != static_cast<std::size_t>(w) * h || !(msg->info.resolution > 0.0f))
  {
    ++bad_input_;
    NODELET_WARN_THROTTLE(10.0, "map: empty or inconsistent grid (%d x %d, %zu cells); ignored", w, h,
                          msg->data.size());
    return;
  }
  if (!msg->header.frame_id.empty() && msg->header.frame_id != map_frame_)
  {
    NODELET_WARN_THROTTLE(10.0, "map: frame '%s' is not ~map_frame '%s'; used as if it were",
                          msg->header.frame_id.c_str(), map_frame_.c_str());
  }
  std::lock_guard<std::mutex> lock(mutex_);
  grid_msg_ = msg;
  grid_.free = cv::Mat(h, w, CV_8UC1);
  for (int r = 0; r < h; ++r)
  {
    const int8_t* src = msg->data.data() + static_cast<std::size_t>(h - 1 - r) * w;  // image row 0 = top
    uint8_t* dst = grid_.free.ptr<uint8_t>(r);
    for (int c = 0; c < w; ++c)
    {
      dst[c] = (src[c] >= 0 && src[c] <= free_threshold_) ? 255 : 0;
    }
  }
  grid_.resolution = msg->info.resolution;
  grid_.origin_x = msg->info.origin.position.x;
  grid_.origin_y = msg->info.origin.position.y;
  grid_.origin_yaw = yawOf(msg->info.origin.orientation);
  segment();
}

void SemanticFusionNodelet::reconfigureCb(semantic_places::SemanticFusionConfig& config, uint32_t /*level*/)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const FusionConfig& now = map_->config();
  FusionConfig next = now;
  next.place_weight = config.place_weight;
  next.place_n0 = config.place_n0;
  next.min_sightings = config.min_sightings;
  next.min_object_mass = config.min_object_mass;
  const auto keep = [&]()
  {
    config.place_weight = now.place_weight;  // the echo shows the settings in use
    config.place_n0 = now.place_n0;
    config.min_sightings = now.min_sightings;
    config.min_object_mass = now.min_object_mass;
  };
  if (next.place_weight == now.place_weight && next.place_n0 == now.place_n0 &&
      next.min_sightings == now.min_sightings && next.min_object_mass == now.min_object_mass)
  {
    return;  // the server's first call at start, or nothing changed
  }
  std::string error;
  std::unique_ptr<SemanticMap> rebuilt;
  try
  {
    rebuilt = std::make_unique<SemanticMap>(mass_table_, next);  // validates next
  }
  catch (const std::invalid_argument& e)
  {
    NODELET_ERROR("reconfigure refused, fusion unchanged: %s", e.what());
    keep();
    return;
  }
  // SemanticMap has no setter for its settings: carry the evidence over through save() / load(), which re-fuses it
  // under the new settings.
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / ("semantic_fusion_reconfigure_" + std::to_string(::getpid()) + ".yaml");
  const bool carried = map_->save(tmp.string(), &error) && rebuilt->load(tmp.string(), &error);
  std::error_code ignored;
  std::filesystem::remove(tmp, ignored);
  if (!carried)
  {
    NODELET_ERROR("reconfigure refused, fusion unchanged: carrying the evidence over failed: %s", error.c_str());
    keep();
    return;
  }
  map_ = std::move(rebuilt);
  NODELET_INFO(
      "fusion: place_weight %g, place_n0 %g, min_sightings %d, min_object_mass %g (%zu object types); "
      "evidence re-fused",
      next.place_weight, next.place_n0, next.min_sightings, next.min_object_mass, map_->masses().objects.size());
  if (grid_msg_ != nullptr)
  {
    segment();  // sets the rooms of the new map (re-fusing) and publishes the layers
    publishLabels();
  }
}

void SemanticFusionNodelet::segment()
{
  const auto t0 = std::chrono::steady_clock::now();
  RoomSegmentation seg;
  std::string error;
  cv::Mat labels;
  if (segmentRooms(grid_, seg_config_, doors_, cv::Mat(), &seg, &error))
  {
    labels = seg.labels();
  }
  else
  {
    // Degraded fallback: one room per connected part of the free space (no corridor flags).
    ++bad_input_;
    NODELET_WARN_THROTTLE(10.0, "map: segmentation failed (%s); using the connected parts of the free space",
                          error.c_str());
    cv::connectedComponents(grid_.free, labels, 4, CV_32S);
  }
  std::vector<int> corridors;
  for (const auto& r : seg.rooms())
  {
    if (r.is_corridor)
    {
      corridors.push_back(r.id);
    }
  }
  if (!map_->setRooms(labels, corridors, grid_.resolution, grid_.origin_x, grid_.origin_y, grid_.origin_yaw, &error))
  {
    ++bad_input_;
    NODELET_WARN_THROTTLE(10.0, "map: %s", error.c_str());
    return;
  }
  // Room outlines (map frame) for the labels: the outer contour of each room, simplified by one cell.
  outlines_.clear();
  const double c = std::cos(grid_.origin_yaw), s = std::sin(grid_.origin_yaw);
  const int h = labels.rows;
  for (const auto& room : map_->rooms())
  {
    const cv::Rect b = room.second.bbox;  // layer cells
    const cv::Rect img(b.x, h - b.y - b.height, b.width, b.height);
    cv::Mat mask = labels(img) == room.first;
    cv::Mat padded;
    cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(padded, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    if (contours.empty())
    {
      continue;
    }
    std::size_t best = 0;
    for (std::size_t i = 1; i < contours.size(); ++i)
    {
      if (contours[i].size() > contours[best].size())
      {
        best = i;
      }
    }
    std::vector<cv::Point> poly;
    cv::approxPolyDP(contours[best], poly, 1.0, true);
    std::vector<geometry_msgs::Point> out;
    for (const cv::Point& p : poly)
    {
      const int col = p.x - 1 + img.x, row = p.y - 1 + img.y;
      const double gx = (col + 0.5) * grid_.resolution, gy = (h - row - 0.5) * grid_.resolution;
      geometry_msgs::Point q;
      q.x = grid_.origin_x + c * gx - s * gy;
      q.y = grid_.origin_y + s * gx + c * gy;
      q.z = 0.02;
      out.push_back(q);
    }
    if (!out.empty())
    {
      out.push_back(out.front());
    }
    outlines_[room.first] = out;
  }
  segmentation_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  last_segmentation_ = ros::WallTime::now();
  resegment_pending_ = false;
  ++segmentation_id_;
  NODELET_INFO("map %d x %d segmented into %zu rooms (%zu corridors, %zu doors) in %.0f ms", grid_.free.cols,
               grid_.free.rows, map_->rooms().size(), corridors.size(), doors_.size(), segmentation_ms_);
  publishFull();
  publishSegmentation();
  publishLabels();
}

bool SemanticFusionNodelet::lookup(const std::string& frame, const ros::Time& stamp, geometry_msgs::TransformStamped* t)
{
  try
  {
    // Bounded in wall time too: a stopped simulated clock must not block this nodelet's queue (tf_wait.h).
    *t = lookupTransformBounded(*tf_buffer_, map_frame_, frame, stamp, tf_timeout_);
    return true;
  }
  catch (const tf2::TransformException& e)
  {
    ++bad_input_;
    NODELET_WARN_THROTTLE(10.0, "no transform %s -> %s at %.3f: %s; input skipped", map_frame_.c_str(), frame.c_str(),
                          stamp.toSec(), e.what());
    return false;
  }
}

bool SemanticFusionNodelet::acceptStamp(std::size_t input, const std_msgs::Header& header)
{
  static const char* const names[3] = {"objects", "doors", "place"};
  TimeJumpDetector& d = time_jumps_[input];
  const double now = clockSeconds();
  const StampVerdict verdict = d.check(header.stamp.toSec(), now);
  if (verdict == StampVerdict::FUTURE)
  {
    NODELET_WARN_THROTTLE(10.0, "%s stamped %.3f s, more than ~max_future (%g s) ahead of ROS time %.3f s: skipped",
                          names[input], header.stamp.toSec(), d.config().max_future, now);
    return false;
  }
  if (verdict == StampVerdict::JUMP_BACK && d.jumps() > jumps_reported_)
  {
    jumps_reported_ = d.jumps();
    jump_pending_report_ = true;
    const bool cleared =
        clearStaleTf(tf_buffer_.get(), map_frame_, base_frame_, header.stamp, d.config().jump_tolerance);
    NODELET_WARN(
        "%s: time jumped back on '%s': stamp %.3f s after %.3f s (ROS time %.3f s): semantic map and its evidence "
        "kept%s (%zu time jumps so far)",
        getName().c_str(), names[input], header.stamp.toSec(), d.jumpedFrom(), now,
        cleared ? ", tf buffer cleared" : "", jumps_reported_);
  }
  return true;
}

void SemanticFusionNodelet::objectsCallback(const ObjectDetections::ConstPtr& msg)
{
  if (!acceptStamp(0, msg->header))
  {
    return;
  }
  if (msg->detections.empty())
  {
    return;
  }
  const std::string frame = msg->header.frame_id;
  geometry_msgs::TransformStamped cam;
  if (!lookup(frame, msg->header.stamp, &cam))
  {
    return;
  }
  geometry_msgs::TransformStamped pos_tf = cam;
  const bool other_position_frame = !msg->position_frame.empty() && msg->position_frame != frame;
  bool have_pos_tf = !other_position_frame;
  const bool optical = frame.find("optical") != std::string::npos;
  const auto t0 = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  DirtyRect dirty;
  for (const auto& d : msg->detections)
  {
    geometry_msgs::PointStamped in, out;
    in.header = msg->header;
    if (d.position_valid)
    {
      if (other_position_frame && !have_pos_tf)
      {
        have_pos_tf = lookup(msg->position_frame, msg->header.stamp, &pos_tf);
        if (!have_pos_tf)
        {
          return;
        }
      }
      in.point = d.position;
      tf2::doTransform(in, out, pos_tf);
    }
    else
    {
      if (!std::isfinite(d.range) || !std::isfinite(d.bearing) || d.range <= 0.0f)
      {
        ++bad_input_;
        NODELET_WARN_THROTTLE(10.0, "objects: detection '%s' without position or range; skipped", d.type.c_str());
        continue;
      }
      // Bearing counter-clockwise about the up axis, 0 ahead: optical frames look along z with x right.
      const double r = d.range, b = d.bearing;
      in.point.x = optical ? -r * std::sin(b) : r * std::cos(b);
      in.point.y = optical ? 0.0 : r * std::sin(b);
      in.point.z = optical ? r * std::cos(b) : 0.0;
      tf2::doTransform(in, out, cam);
    }
    ObjectObservation o;
    o.type = d.type;
    o.score = d.score;
    o.x = out.point.x;
    o.y = out.point.y;
    o.has_sensor = true;
    o.sensor_x = cam.transform.translation.x;
    o.sensor_y = cam.transform.translation.y;
    dirty = dirty.unite(map_->addObject(o));
  }
  publishUpdate(dirty);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  update_ms_max_ = std::max(update_ms_max_, ms);
  update_ms_sum_ += ms;
  ++update_count_;
}

void SemanticFusionNodelet::doorsCallback(const DoorDetections::ConstPtr& msg)
{
  if (!acceptStamp(1, msg->header))
  {
    return;
  }
  if (msg->doors.empty())
  {
    return;
  }
  geometry_msgs::TransformStamped t;
  if (!lookup(msg->header.frame_id, msg->header.stamp, &t))
  {
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& d : msg->doors)
  {
    if (d.confidence < min_door_confidence_)
    {
      continue;
    }
    geometry_msgs::PointStamped a, b, ma, mb;
    a.point = d.left_edge;
    b.point = d.right_edge;
    tf2::doTransform(a, ma, t);
    tf2::doTransform(b, mb, t);
    const double cx = 0.5 * (ma.point.x + mb.point.x), cy = 0.5 * (ma.point.y + mb.point.y);
    bool known = false;
    for (const auto& k : doors_)
    {
      known = known || std::hypot(0.5 * (k.x1 + k.x2) - cx, 0.5 * (k.y1 + k.y2) - cy) < door_merge_distance_;
    }
    if (!known)
    {
      doors_.push_back(DoorSegment{ma.point.x, ma.point.y, mb.point.x, mb.point.y});
      resegment_pending_ = true;
    }
  }
}

void SemanticFusionNodelet::placeCallback(const PlaceClassification::ConstPtr& msg)
{
  if (!acceptStamp(2, msg->header))
  {
    return;
  }
  const auto& p = use_filtered_place_ ? msg->filtered_probabilities : msg->probabilities;
  if (p.size() != msg->class_names.size() || p.empty())
  {
    ++bad_input_;
    NODELET_WARN_THROTTLE(10.0, "place: %zu probabilities for %zu classes; skipped", p.size(), msg->class_names.size());
    return;
  }
  geometry_msgs::TransformStamped t;
  if (!lookup(base_frame_, msg->header.stamp, &t))
  {
    return;
  }
  PlaceEvidence o;
  o.x = t.transform.translation.x;
  o.y = t.transform.translation.y;
  o.classes = msg->class_names;
  o.probabilities.assign(p.begin(), p.end());
  std::lock_guard<std::mutex> lock(mutex_);
  publishUpdate(map_->addPlace(o));
}

void SemanticFusionNodelet::publishUpdate(const DirtyRect& rect)
{
  if (rect.empty() || grid_msg_ == nullptr)
  {
    return;
  }
  labels_dirty_ = true;
  for (std::size_t k = 0; k < layer_pubs_.size(); ++k)
  {
    for (int kind = 0; kind < 3; ++kind)
    {
      full_dirty_[k][static_cast<std::size_t>(kind)] = true;
      map_msgs::OccupancyGridUpdate u;
      u.header.stamp = ros::Time::now();
      u.header.frame_id = map_frame_;
      u.x = rect.x;
      u.y = rect.y;
      u.width = static_cast<uint32_t>(rect.width);
      u.height = static_cast<uint32_t>(rect.height);
      std::vector<int8_t> data;
      map_->copyRect(static_cast<int>(k), static_cast<LayerKind>(kind), rect, &data);
      u.data.assign(data.begin(), data.end());
      update_pubs_[k][static_cast<std::size_t>(kind)].publish(u);
    }
  }
}

void SemanticFusionNodelet::publishFull()
{
  if (grid_msg_ == nullptr || !map_->hasRooms())
  {
    return;
  }
  for (std::size_t k = 0; k < layer_pubs_.size(); ++k)
  {
    for (int kind = 0; kind < 3; ++kind)
    {
      nav_msgs::OccupancyGrid g;
      g.header.stamp = ros::Time::now();
      g.header.frame_id = map_frame_;
      g.info = grid_msg_->info;
      g.info.map_load_time = g.header.stamp;
      const auto& l = map_->layer(static_cast<int>(k), static_cast<LayerKind>(kind));
      g.data.assign(l.begin(), l.end());
      layer_pubs_[k][static_cast<std::size_t>(kind)].publish(g);
      full_dirty_[k][static_cast<std::size_t>(kind)] = false;
    }
  }
  publishSemanticGrid();
  last_full_ = ros::WallTime::now();
}

void SemanticFusionNodelet::publishSemanticGrid()
{
  auto g = boost::make_shared<SemanticGrid>();
  g->header.stamp = ros::Time::now();
  g->header.frame_id = map_frame_;
  g->resolution = grid_msg_->info.resolution;
  g->width = grid_msg_->info.width;
  g->height = grid_msg_->info.height;
  g->origin_x = grid_msg_->info.origin.position.x;
  g->origin_y = grid_msg_->info.origin.position.y;
  g->classes = map_->classes();
  g->segmentation_id = segmentation_id_;
  g->room_ids.assign(static_cast<std::size_t>(g->width) * g->height, 0);
  const std::size_t k = g->classes.size();
  uint16_t row = 0;
  for (const auto& [id, room] : map_->rooms())
  {
    if (row == UINT16_MAX)
    {
      NODELET_WARN_THROTTLE(60.0, "semantic_grid: more than %u rooms, the rest are left out", UINT16_MAX - 1u);
      break;
    }
    ++row;
    // Full-frame BetP of the room's per-class states (FrameMass::fromBinary(), the decision `full_frame`).
    const std::vector<double> betp = room.total.empty() ? std::vector<double>(k, 1.0 / static_cast<double>(k))
                                                        : FrameMass::fromBinary(room.total).pignistic();
    for (std::size_t c = 0; c < k; ++c)
    {
      g->probabilities.push_back(c < betp.size() ? static_cast<float>(betp[c]) : 0.0f);
    }
    g->observed.push_back(room.observed() ? 1 : 0);
    for (const cv::Rect& r : map_->roomRects(id))
    {
      for (int j = r.y; j < r.y + r.height; ++j)
      {
        std::fill(g->room_ids.begin() + static_cast<std::ptrdiff_t>(j) * g->width + r.x,
                  g->room_ids.begin() + static_cast<std::ptrdiff_t>(j) * g->width + r.x + r.width, row);
      }
    }
  }
  semantic_grid_pub_.publish(g);
  ++semantic_grids_;
}

void SemanticFusionNodelet::publishSegmentation()
{
  if (grid_msg_ == nullptr)
  {
    return;
  }
  nav_msgs::OccupancyGrid g;
  g.header.stamp = ros::Time::now();
  g.header.frame_id = map_frame_;
  g.info = grid_msg_->info;
  g.data.assign(g.info.width * g.info.height, -1);
  for (const auto& room : map_->rooms())
  {
    const int8_t v = static_cast<int8_t>((room.first - 1) % 99 + 1);  // 1..99 repeating
    for (const cv::Rect& r : map_->roomRects(room.first))
    {
      for (int j = r.y; j < r.y + r.height; ++j)
      {
        std::fill(g.data.begin() + static_cast<std::ptrdiff_t>(j) * g.info.width + r.x,
                  g.data.begin() + static_cast<std::ptrdiff_t>(j) * g.info.width + r.x + r.width, v);
      }
    }
  }
  segmentation_pub_.publish(g);
}

void SemanticFusionNodelet::publishLabels()
{
  labels_dirty_ = false;
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);
  const auto& classes = map_->classes();
  const double res = map_->resolution();
  const double c = std::cos(map_->originYaw()), s = std::sin(map_->originYaw());
  auto toMap = [&](double gx, double gy)
  {
    geometry_msgs::Point p;
    p.x = map_->originX() + c * gx - s * gy;
    p.y = map_->originY() + s * gx + c * gy;
    p.z = 0.0;
    return p;
  };
  for (const auto& room : map_->rooms())
  {
    const RoomState& st = room.second;
    const std::string name = st.label >= 0 ? classes[static_cast<std::size_t>(st.label)] : "unknown";
    visualization_msgs::Marker fill;
    fill.header.frame_id = map_frame_;
    fill.header.stamp = ros::Time::now();
    fill.ns = "fill";
    fill.id = room.first;
    fill.type = visualization_msgs::Marker::TRIANGLE_LIST;
    fill.pose.orientation.w = 1.0;
    fill.scale.x = fill.scale.y = fill.scale.z = 1.0;
    fill.color = classColour(name, st.label >= 0 ? 0.6f : 0.15f);
    for (const cv::Rect& r : map_->roomRects(room.first))
    {
      const geometry_msgs::Point a = toMap(r.x * res, r.y * res), b = toMap((r.x + r.width) * res, r.y * res),
                                 cc = toMap((r.x + r.width) * res, (r.y + r.height) * res),
                                 d = toMap(r.x * res, (r.y + r.height) * res);
      fill.points.insert(fill.points.end(), {a, b, cc, a, cc, d});
    }
    array.markers.push_back(fill);
    const auto outline = outlines_.find(room.first);
    if (outline != outlines_.end() && outline->second.size() > 2)
    {
      visualization_msgs::Marker line = fill;
      line.ns = "outline";
      line.type = visualization_msgs::Marker::LINE_STRIP;
      line.points = outline->second;
      line.scale.x = 0.08;
      line.color = classColour(name, 1.0f);
      array.markers.push_back(line);
    }
    visualization_msgs::Marker text = fill;
    text.ns = "text";
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.points.clear();
    text.pose.position.x = st.centroid_x;
    text.pose.position.y = st.centroid_y;
    text.pose.position.z = 0.5;
    text.scale.x = text.scale.y = 0.0;
    text.scale.z = 0.5;
    text.color = classColour(name, 1.0f);
    char buf[64];
    if (st.label >= 0)
    {
      std::snprintf(buf, sizeof(buf), "%s %.0f%%", name.c_str(),
                    100.0 * st.total[static_cast<std::size_t>(st.label)].h);
    }
    else
    {
      std::snprintf(buf, sizeof(buf), "unknown");
    }
    text.text = buf;
    array.markers.push_back(text);
  }
  labels_pub_.publish(array);
}

void SemanticFusionNodelet::timerCallback(const ros::WallTimerEvent& /*event*/)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (jump_pending_report_)
  {
    jump_pending_report_ = false;
    updater_->force_update();  // update() would wait until ROS time passes the old run's next report time
  }
  else
  {
    updater_->update();
  }
  if (resegment_pending_ && grid_msg_ != nullptr &&
      (ros::WallTime::now() - last_segmentation_).toSec() >= resegment_period_)
  {
    segment();
    return;
  }
  if (labels_dirty_)
  {
    publishLabels();
  }
  bool any = false;
  for (const auto& d : full_dirty_)
  {
    any = any || d[0] || d[1] || d[2];
  }
  if (any && (ros::WallTime::now() - last_full_).toSec() >= full_period_)
  {
    publishFull();  // late subscribers of the latched topics get the current layers
  }
}

bool SemanticFusionNodelet::getPlace(GetPlace::Request& req, GetPlace::Response& res)
{
  geometry_msgs::Point p = req.point.point;
  if (!req.point.header.frame_id.empty() && req.point.header.frame_id != map_frame_)
  {
    geometry_msgs::TransformStamped t;
    if (!lookup(req.point.header.frame_id, req.point.header.stamp, &t))
    {
      res.success = false;
      res.message = "no transform from " + req.point.header.frame_id + " to " + map_frame_;
      return true;
    }
    geometry_msgs::PointStamped out;
    tf2::doTransform(req.point, out, t);
    p = out.point;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!map_->hasRooms())
  {
    res.success = false;
    res.message = "no map received yet";
    return true;
  }
  res.success = true;
  res.message = "ok";
  res.class_names = map_->classes();
  res.room_id = map_->roomAt(p.x, p.y);
  const RoomState* st = map_->room(res.room_id);
  res.label = "unknown";
  if (st == nullptr)
  {
    return true;
  }
  if (st->label >= 0)
  {
    res.label = map_->classes()[static_cast<std::size_t>(st->label)];
    res.score = static_cast<float>(st->label_score);
  }
  for (std::size_t k = 0; k < st->total.size(); ++k)
  {
    res.belief.push_back(static_cast<float>(st->total[k].h));
    res.disbelief.push_back(static_cast<float>(st->total[k].nh));
    res.uncertainty.push_back(static_cast<float>(st->total[k].uh));
    res.plausibility.push_back(static_cast<float>(plausibility(st->total[k])));
    res.conflict.push_back(static_cast<float>(st->conflict[k]));
  }
  res.instances = st->instances;
  res.place_samples = st->place_samples;
  return true;
}

bool SemanticFusionNodelet::saveMap(SaveMap::Request& req, SaveMap::Response& res)
{
  const std::string path = req.path.empty() ? map_file_ : req.path;
  if (path.empty())
  {
    res.success = false;
    res.message = "no path given and ~map_file is empty";
    return true;
  }
  std::string error;
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = map_->save(path, &error);
  res.message = res.success ? "saved " + path : error;
  return true;
}

bool SemanticFusionNodelet::loadMap(LoadMap::Request& req, LoadMap::Response& res)
{
  const std::string path = req.path.empty() ? map_file_ : req.path;
  if (path.empty())
  {
    res.success = false;
    res.message = "no path given and ~map_file is empty";
    return true;
  }
  std::string error;
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = map_->load(path, &error);
  res.message = res.success ? "loaded " + path : error;
  if (res.success)
  {
    publishFull();
    publishLabels();
  }
  return true;
}

void SemanticFusionNodelet::diagnostics(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  const FusionCounters& c = map_->counters();
  if (!map_->hasRooms())
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no map yet");
  }
  else
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "fusing");
  }
  std::size_t labelled = 0;
  for (const auto& r : map_->rooms())
  {
    labelled += r.second.label >= 0 ? 1u : 0u;
  }
  stat.add("rooms", map_->rooms().size());
  stat.add("rooms labelled", labelled);
  stat.add("detections", c.detections);
  stat.add("object instances", c.instances);
  stat.add("instances fused", c.fused);
  stat.add("detections below min_score", c.low_score);
  stat.add("detections of unknown type", c.unknown_type);
  stat.add("place samples", c.place_samples);
  stat.add("bad input / missing tf", bad_input_);
  stat.add("time jumps back (total)", jumps_reported_);
  stat.add("future stamps skipped (total)",
           time_jumps_[0].future() + time_jumps_[1].future() + time_jumps_[2].future());
  stat.add("segmentation time (ms)", segmentation_ms_);
  stat.add("semantic grids published", semantic_grids_);
  stat.add("objects update mean (ms)", update_count_ > 0 ? update_ms_sum_ / update_count_ : 0.0);
  stat.add("objects update max (ms)", update_ms_max_);
}

}  // namespace semantic_places

PLUGINLIB_EXPORT_CLASS(semantic_places::SemanticFusionNodelet, nodelet::Nodelet)
