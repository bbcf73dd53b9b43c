// semantic_places/PlaceClassifier: `scan` (sensor_msgs/LaserScan, ~use_scan true) or `features`
// (semantic_places/LaserFeatures) -> `place` (semantic_places/PlaceClassification), with the HMM filter of Rottmann
// et al. 2005 (Eq. 4) when the model has an hmm section; MOVE/STAY from the odom_frame -> base_frame motion in tf.
// `place_markers` (visualization_msgs/MarkerArray, published only while subscribed): the filtered label and its
// probability as text above base_frame, and the robot's path in odom_frame coloured by the label at each point.
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/TransformStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <semantic_places/LaserFeatures.h>
#include <semantic_places/ObjectDetections.h>
#include <semantic_places/PlaceClassification.h>
#include <semantic_places/PlaceClassifierConfig.h>
#include <semantic_places/core/hmm_filter.h>
#include <semantic_places/core/panoramic_counts.h>
#include <semantic_places/core/place_classifier.h>
#include <semantic_places/core/time_jump_detector.h>
#include <semantic_places/ros/scan_conversion.h>
#include <semantic_places/ros/tf_wait.h>
#include <semantic_places/ros/time_jumps.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/ColorRGBA.h>
#include <std_srvs/Empty.h>
#include <tf2/exceptions.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <pluginlib/class_list_macros.hpp>
#include <string>
#include <vector>

namespace semantic_places
{
namespace
{
/// The fixed marker palette (documented in config/place_classifier.yaml): the colour of a class name, grey for
/// an unknown label or a name outside the palette.
std_msgs::ColorRGBA classColour(const std::string& name)
{
  struct Entry
  {
    const char* name;
    float r, g, b;
  };
  static const Entry kPalette[] = {
      {"corridor", 1.0f, 0.85f, 0.0f},  // yellow
      {"doorway", 1.0f, 0.0f, 1.0f},    // magenta
      {"room", 0.1f, 0.4f, 1.0f},       // blue
      {"office", 0.1f, 0.4f, 1.0f},     // blue, like room (the usual class map office=room)
      {"kitchen", 0.0f, 0.8f, 0.2f},    // green
      {"toilet", 0.0f, 0.8f, 0.8f},     // cyan
      {"lab", 0.55f, 0.25f, 0.85f},     // purple
      {"meeting", 0.6f, 0.4f, 0.2f},    // brown
      {"printer", 1.0f, 1.0f, 1.0f},    // white
  };
  std_msgs::ColorRGBA c;
  c.r = 0.5f;  // unknown: grey
  c.g = 0.5f;
  c.b = 0.5f;
  c.a = 1.0f;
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
}  // namespace

class PlaceClassifierNodelet : public nodelet::Nodelet
{
private:
  void onInit() override;
  void scanCb(const sensor_msgs::LaserScan::ConstPtr& msg);
  void featuresCb(const semantic_places::LaserFeatures::ConstPtr& msg);
  /// Laser + vision models (issue 7): per-frame detections on `objects` into the panorama accumulator.
  void objectsCb(const semantic_places::ObjectDetections::ConstPtr& msg);
  /// Classifies with the current panoramic counts; false (with the reason) before a full observation.
  bool classifyWithVision(const LaserScan& scan, PlaceEstimate* estimate, std::string* error);
  bool resetCb(std_srvs::Empty::Request& request, std_srvs::Empty::Response& response);
  /// Time checks of an input (time_jump_detector.h): false for a stamp too far in the future (skip it); after a
  /// jump back the HMM belief, the odometry, the path and the panorama are reset first (a new run).
  bool acceptStamp(const std_msgs::Header& header, const char* input);
  /// dynamic_reconfigure (cfg/PlaceClassifier.cfg): HMM soft/hard and the motion rule; negative = the model's.
  void reconfigureCb(semantic_places::PlaceClassifierConfig& config, uint32_t level);
  /// Filters the estimate (or copies it when there is no HMM) and publishes the message for header.
  void publish(const std_msgs::Header& header, const PlaceEstimate& estimate);
  /// The odom_frame -> base_frame pose (x, y, yaw) at stamp, else the latest one; false without tf.
  bool poseAt(const ros::Time& stamp, double* x, double* y, double* yaw);
  /// MOVE predictions for the update at pose (x, y, yaw) of base_frame in odom_frame (HmmFilter::movesFromMotion).
  std::size_t movesFrom(bool have_pose, double x, double y, double yaw);
  /// Appends the pose to the path (every ~path_spacing of travel) and, with subscribers, publishes the markers.
  void publishMarkers(const semantic_places::PlaceClassification& place, bool have_pose, double x, double y);
  /// Wall time spent on one input message, for the diagnostics.
  void recordProcessing(const ros::WallTime& start);
  /// Diagnostic task: processing time and skipped/refused inputs since the previous report.
  void processingDiagnostic(diagnostic_updater::DiagnosticStatusWrapper& stat);

  PlaceClassifier classifier_;
  std::string feature_set_id_;
  double trained_fov_ = 0.0;

  std::mutex filter_mutex_;  ///< guards the belief should the callbacks ever run on the multi-threaded handles
  bool use_hmm_ = false;
  bool hmm_use_probabilities_ = false;
  HmmFilter filter_;

  std::string odom_frame_;
  std::string base_frame_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  using ReconfigureServer = dynamic_reconfigure::Server<semantic_places::PlaceClassifierConfig>;
  std::unique_ptr<ReconfigureServer> reconfigure_server_;
  boost::recursive_mutex reconfigure_mutex_;
  bool have_last_pose_ = false;
  double last_x_ = 0.0;
  double last_y_ = 0.0;
  double last_yaw_ = 0.0;

  ros::Subscriber sub_;
  ros::Subscriber objects_sub_;  ///< laser + vision models only
  std::mutex panorama_mutex_;    ///< objectsCb and scanCb may run on different threads
  PanoramaAccumulator panorama_;
  ros::Publisher pub_;
  ros::Publisher markers_pub_;
  int path_max_points_ = 5000;
  double path_spacing_ = 0.1;
  std::deque<geometry_msgs::Point> path_points_;  ///< oldest first, at most path_max_points_
  std::deque<std_msgs::ColorRGBA> path_colours_;  ///< the class colour of the filtered label at each point
  ros::ServiceServer reset_srv_;
  std::size_t skipped_ = 0;
  std::size_t refused_ = 0;
  std::size_t fov_mismatch_ = 0;
  TimeJumpDetector time_jumps_;  ///< on the scan (or features) stamps; objects only get the future test
  std::size_t no_odom_tf_ = 0;   ///< updates without odom_frame -> base_frame (one MOVE, no path point)
  double tf_timeout_ = 0.1;      ///< s; the first update of a run waits this long for its odom tf
  double tf_max_age_ = 0.5;      ///< s; a newest odom tf older than this (tf stopped) counts as none
  bool first_of_run_ = true;     ///< the next poseAt() is the first after start or a jump back

  // Diagnostics on /diagnostics: rate and stamp delay of `place`, and the processing time per input.
  double min_rate_ = 1.0;
  double max_rate_ = 100.0;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::unique_ptr<diagnostic_updater::TopicDiagnostic> place_diagnostic_;
  ros::WallTimer diagnostic_timer_;
  double window_sum_ms_ = 0.0;  ///< since the previous report
  double window_max_ms_ = 0.0;
  std::size_t window_count_ = 0;
  std::size_t window_skipped_ = 0;  ///< skipped_ + refused_ at the previous report
};

void PlaceClassifierNodelet::onInit()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();

  std::string model_path;
  pnh.param<std::string>("model", model_path, "");
  bool use_scan = true;
  pnh.param("use_scan", use_scan, use_scan);
  pnh.param("hmm_use_probabilities", hmm_use_probabilities_, hmm_use_probabilities_);
  pnh.param<std::string>("odom_frame", odom_frame_, "odom");
  pnh.param<std::string>("base_frame", base_frame_, "base_link");
  pnh.param("min_rate", min_rate_, min_rate_);
  pnh.param("max_rate", max_rate_, max_rate_);
  double max_delay = 0.2;
  pnh.param("max_delay", max_delay, max_delay);
  pnh.param("path_max_points", path_max_points_, path_max_points_);
  pnh.param("path_spacing", path_spacing_, path_spacing_);
  if (path_max_points_ < 1 || !std::isfinite(path_spacing_) || path_spacing_ < 0.0)
  {
    NODELET_FATAL("~path_max_points (%d) must be >= 1 and ~path_spacing (%g m) finite and >= 0; not subscribing",
                  path_max_points_, path_spacing_);
    return;
  }

  if (!std::isfinite(min_rate_) || !std::isfinite(max_rate_) || min_rate_ < 0.0 || max_rate_ <= min_rate_)
  {
    NODELET_FATAL(
        "~min_rate (%g Hz) and ~max_rate (%g Hz) must be finite with 0 <= min_rate < max_rate; not "
        "subscribing",
        min_rate_, max_rate_);
    return;
  }
  if (!std::isfinite(max_delay) || max_delay <= 0.0)
  {
    NODELET_FATAL("~max_delay must be a finite time > 0 s, got %g; not subscribing", max_delay);
    return;
  }
  TimeJumpConfig time_config;
  std::string time_error;
  if (!readTimeJumpConfig(pnh, &time_config, &time_error))
  {
    NODELET_FATAL("%s; not subscribing", time_error.c_str());
    return;
  }
  time_jumps_ = TimeJumpDetector(time_config);
  pnh.param("tf_timeout", tf_timeout_, tf_timeout_);
  pnh.param("tf_max_age", tf_max_age_, tf_max_age_);
  if (!std::isfinite(tf_timeout_) || tf_timeout_ < 0.0 || tf_timeout_ > 1.0 || !std::isfinite(tf_max_age_) ||
      tf_max_age_ <= 0.0)
  {
    NODELET_FATAL("~tf_timeout (%g s) must be in [0, 1] s and ~tf_max_age (%g s) finite and > 0; not subscribing",
                  tf_timeout_, tf_max_age_);
    return;
  }

  if (model_path.empty())
  {
    NODELET_FATAL(
        "parameter ~model is not set: give the path of a place model file, e.g. "
        "$(find semantic_places)/models/laser_360.yaml; not subscribing");
    return;
  }
  std::string error;
  if (!PlaceClassifier::load(model_path, &classifier_, &error))
  {
    NODELET_FATAL("parameter ~model: cannot load the place model: %s; not subscribing", error.c_str());
    return;
  }
  feature_set_id_ = classifier_.extractor().featureSetId();
  trained_fov_ = classifier_.scanner().fov;

  const std::optional<HmmModel>& hmm = classifier_.model().hmm;
  if (hmm)
  {
    if (!hmm->validate(&error) || hmm->classes != classifier_.classes())
    {
      NODELET_FATAL("parameter ~model: %s: the hmm section is unusable: %s; not subscribing", model_path.c_str(),
                    error.empty() ? "its classes differ from the classifier's" : error.c_str());
      return;
    }
    if (odom_frame_.empty() || base_frame_.empty() || odom_frame_ == base_frame_)
    {
      NODELET_FATAL(
          "~odom_frame ('%s') and ~base_frame ('%s') must be two different non-empty frames; not "
          "subscribing",
          odom_frame_.c_str(), base_frame_.c_str());
      return;
    }
    use_hmm_ = true;
    filter_ = HmmFilter(*hmm);
  }
  // tf for the HMM's MOVE/STAY and for the path marker; without valid frames (only possible without HMM) no path.
  if (!odom_frame_.empty() && !base_frame_.empty() && odom_frame_ != base_frame_)
  {
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
  }
  else
  {
    NODELET_WARN("~odom_frame ('%s') and ~base_frame ('%s') are not two frames: no path in place_markers",
                 odom_frame_.c_str(), base_frame_.c_str());
  }

  if (classifier_.usesVision())
  {
    PanoramaConfig pc;
    std::string mode = "images";
    pnh.param("vision_mode", mode, mode);
    pnh.param("vision_images", pc.images, pc.images);
    pnh.param("vision_window", pc.window, pc.window);
    pnh.param("vision_min_score", pc.min_score, pc.min_score);
    pc.types = classifier_.model().vision_types;
    if (!parsePanoramaMode(mode, &pc.mode) || !pc.validate(&error) || !use_scan)
    {
      NODELET_FATAL(
          "laser + vision model %s: ~vision_mode must be images or time_window, ~vision_images >= 1, "
          "~vision_window > 0 s, ~vision_min_score in [0, 1] and ~use_scan true (%s); not subscribing",
          model_path.c_str(), error.c_str());
      return;
    }
    panorama_ = PanoramaAccumulator(pc);
    objects_sub_ = nh.subscribe("objects", 10, &PlaceClassifierNodelet::objectsCb, this);
  }
  pub_ = nh.advertise<semantic_places::PlaceClassification>("place", 10);
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("place_markers", 2);
  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID("none");
  place_diagnostic_ = std::make_unique<diagnostic_updater::TopicDiagnostic>(
      "place", *updater_, diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.1, 10),
      diagnostic_updater::TimeStampStatusParam(-1.0, max_delay));
  updater_->add("processing", this, &PlaceClassifierNodelet::processingDiagnostic);
  // A wall timer runs before /clock starts; the updater itself reports once per ~diagnostic_period (1 s, ROS time).
  diagnostic_timer_ =
      nh.createWallTimer(ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) { updater_->update(); });
  reset_srv_ = pnh.advertiseService("reset", &PlaceClassifierNodelet::resetCb, this);
  if (use_hmm_)
  {
    // Reads ~hmm_use_probabilities, ~move_step, ~move_threshold(_rad) (clamped to the .cfg ranges) and calls
    // reconfigureCb once now.
    reconfigure_server_ = std::make_unique<ReconfigureServer>(reconfigure_mutex_, pnh);
    reconfigure_server_->setCallback([this](semantic_places::PlaceClassifierConfig& config, uint32_t level)
                                     { reconfigureCb(config, level); });
  }
  if (use_scan)
  {
    sub_ = nh.subscribe("scan", 10, &PlaceClassifierNodelet::scanCb, this);
  }
  else
  {
    sub_ = nh.subscribe("features", 10, &PlaceClassifierNodelet::featuresCb, this);
  }
  NODELET_INFO(
      "model %s: %zu classes, feature set %s, L_max %.2f m; input %s; HMM filter %s", model_path.c_str(),
      classifier_.classes().size(), feature_set_id_.c_str(), classifier_.policy().max_range,
      use_scan ? "scan" : "features",
      use_hmm_ ? (hmm_use_probabilities_ ? "on (probabilities)" : "on (hard labels)") : "off (no hmm section)");
}

void PlaceClassifierNodelet::scanCb(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  const ros::WallTime start = ros::WallTime::now();
  if (!acceptStamp(msg->header, "scan"))
  {
    return;
  }
  LaserScan scan;
  fromRosScan(*msg, &scan);
  PlaceEstimate estimate;
  std::string error;
  if (!(classifier_.usesVision() ? classifyWithVision(scan, &estimate, &error)
                                 : classifier_.classify(scan, &estimate, &error)))
  {
    ++skipped_;
    NODELET_WARN_THROTTLE(5.0, "skipping scan (frame '%s', %zu beams): %s (%zu skipped so far)",
                          msg->header.frame_id.c_str(), msg->ranges.size(), error.c_str(), skipped_);
    return;
  }
  // The same check as `evaluate`: a field of view far from the trained one still classifies, with a warning.
  const double fov = std::abs(scan.angle_increment) * static_cast<double>(scan.size());
  if (std::abs(fov - trained_fov_) > 0.1 * trained_fov_)
  {
    ++fov_mismatch_;
    NODELET_WARN_THROTTLE(10.0, "scan covers %.3f rad, the model was trained on %.3f rad (%zu such scans)", fov,
                          trained_fov_, fov_mismatch_);
  }
  publish(msg->header, estimate);
  recordProcessing(start);
}

void PlaceClassifierNodelet::objectsCb(const semantic_places::ObjectDetections::ConstPtr& msg)
{
  if (time_jumps_.isFuture(msg->header.stamp.toSec(), clockSeconds()))
  {
    NODELET_WARN_THROTTLE(5.0, "objects stamped %.3f s, more than ~max_future (%g s) ahead of ROS time: skipped",
                          msg->header.stamp.toSec(), time_jumps_.config().max_future);
    return;
  }
  std::vector<CountedDetection> detections;
  for (const auto& d : msg->detections)
  {
    detections.push_back({d.type, d.score});
  }
  std::lock_guard<std::mutex> lock(panorama_mutex_);
  panorama_.addFrame(msg->header.stamp.toSec(), detections);
}

bool PlaceClassifierNodelet::classifyWithVision(const LaserScan& scan, PlaceEstimate* estimate, std::string* error)
{
  std::vector<float> counts;
  {
    std::lock_guard<std::mutex> lock(panorama_mutex_);
    if (!panorama_.ready())
    {
      *error = "waiting for a full vision observation on `objects` (" + std::to_string(panorama_.frames()) +
               " frames so far)";
      return false;
    }
    counts = panorama_.counts();
  }
  return classifier_.classify(scan, counts, estimate, error);
}

void PlaceClassifierNodelet::featuresCb(const semantic_places::LaserFeatures::ConstPtr& msg)
{
  const ros::WallTime start = ros::WallTime::now();
  if (!acceptStamp(msg->header, "features"))
  {
    return;
  }
  if (msg->feature_set_id != feature_set_id_ || msg->values.size() != classifier_.extractor().size())
  {
    ++refused_;
    NODELET_ERROR_THROTTLE(5.0,
                           "refusing features of set '%s' (%zu values): the model needs set '%s' (%zu values) "
                           "(%zu refused so far)",
                           msg->feature_set_id.c_str(), msg->values.size(), feature_set_id_.c_str(),
                           classifier_.extractor().size(), refused_);
    return;
  }
  PlaceEstimate estimate;
  classifier_.classifyFeatures(msg->values.data(), &estimate);
  publish(msg->header, estimate);
  recordProcessing(start);
}

void PlaceClassifierNodelet::recordProcessing(const ros::WallTime& start)
{
  const double ms = (ros::WallTime::now() - start).toSec() * 1000.0;
  window_sum_ms_ += ms;
  window_max_ms_ = std::max(window_max_ms_, ms);
  ++window_count_;
}

void PlaceClassifierNodelet::processingDiagnostic(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  const std::size_t bad = skipped_ + refused_;
  const std::size_t new_bad = bad - window_skipped_;
  if (new_bad > 0)
  {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%zu unusable inputs skipped since the last report",
                  new_bad);
  }
  else
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "every input classified");
  }
  stat.add("inputs since last report", window_count_);
  stat.add("mean processing time (ms)", window_count_ > 0 ? window_sum_ms_ / static_cast<double>(window_count_) : 0.0);
  stat.add("max processing time (ms)", window_max_ms_);
  stat.add("skipped scans (total)", skipped_);
  stat.add("refused feature messages (total)", refused_);
  stat.add("scans with another field of view (total)", fov_mismatch_);
  stat.add("HMM filter", use_hmm_);
  stat.add("time jumps back (total)", time_jumps_.jumps());
  stat.add("future stamps skipped (total)", time_jumps_.future());
  stat.add("late stamps (total)", time_jumps_.late());
  stat.add("updates without odom tf (total)", no_odom_tf_);
  window_sum_ms_ = 0.0;
  window_max_ms_ = 0.0;
  window_count_ = 0;
  window_skipped_ = bad;
}

void PlaceClassifierNodelet::reconfigureCb(semantic_places::PlaceClassifierConfig& config, uint32_t /*level*/)
{
  std::lock_guard<std::mutex> lock(filter_mutex_);
  const HmmModel& own = *classifier_.model().hmm;  // use_hmm_ guarantees it
  const double threshold = config.move_threshold < 0.0 ? own.move_threshold_m : config.move_threshold;
  const double threshold_rad = config.move_threshold_rad < 0.0 ? own.move_threshold_rad : config.move_threshold_rad;
  const double step = config.move_step < 0.0 ? own.move_step_m : config.move_step;
  if (!filter_.setMotion(threshold, threshold_rad, step))
  {
    NODELET_ERROR("reconfigure: motion settings %g m, %g rad, step %g m refused", threshold, threshold_rad, step);
    return;
  }
  hmm_use_probabilities_ = config.hmm_use_probabilities;
  const std::string rule = step > 0.0 ? "one MOVE per " + std::to_string(step) + " m travelled"
                                      : "one MOVE per update above " + std::to_string(threshold) + " m or " +
                                            std::to_string(threshold_rad) + " rad";
  NODELET_INFO("HMM: %s labels; %s", hmm_use_probabilities_ ? "soft (probabilities)" : "hard", rule.c_str());
}

bool PlaceClassifierNodelet::resetCb(std_srvs::Empty::Request& /*request*/, std_srvs::Empty::Response& /*response*/)
{
  std::lock_guard<std::mutex> lock(filter_mutex_);
  filter_.reset();
  have_last_pose_ = false;
  NODELET_INFO("belief reset to uniform");
  return true;
}

bool PlaceClassifierNodelet::acceptStamp(const std_msgs::Header& header, const char* input)
{
  const double now = clockSeconds();
  const StampVerdict verdict = time_jumps_.check(header.stamp.toSec(), now);
  if (verdict == StampVerdict::FUTURE)
  {
    NODELET_WARN_THROTTLE(5.0,
                          "%s stamped %.3f s is more than ~max_future (%g s) ahead of ROS time %.3f s: skipped (%zu "
                          "so far)",
                          input, header.stamp.toSec(), time_jumps_.config().max_future, now, time_jumps_.future());
    return false;
  }
  if (verdict == StampVerdict::JUMP_BACK)
  {
    {
      std::lock_guard<std::mutex> lock(filter_mutex_);
      filter_.reset();
      have_last_pose_ = false;
    }
    first_of_run_ = true;
    path_points_.clear();
    path_colours_.clear();
    {
      std::lock_guard<std::mutex> lock(panorama_mutex_);
      panorama_.reset();
    }
    const bool cleared =
        clearStaleTf(tf_buffer_.get(), odom_frame_, base_frame_, header.stamp, time_jumps_.config().jump_tolerance);
    NODELET_WARN(
        "%s: time jumped back on '%s': stamp %.3f s after %.3f s (ROS time %.3f s): HMM belief reset to its prior, "
        "odometry and path cleared%s (%zu time jumps so far)",
        getName().c_str(), input, header.stamp.toSec(), time_jumps_.jumpedFrom(), now,
        cleared ? ", tf buffer cleared" : "", time_jumps_.jumps());
    // diagnostic_updater waits for ROS time to pass its next report time, which is in the old run now: report
    // at once, which also schedules the next report in the new run.
    updater_->force_update();
  }
  return true;
}

bool PlaceClassifierNodelet::poseAt(const ros::Time& stamp, double* x, double* y, double* yaw)
{
  if (!tf_buffer_)
  {
    return false;
  }
  geometry_msgs::TransformStamped t;
  const bool first_of_run = first_of_run_;
  first_of_run_ = false;
  try
  {
    t = tf_buffer_->lookupTransform(odom_frame_, base_frame_, stamp);
  }
  catch (const tf2::TransformException&)
  {
    try
    {
      // The first update after start or a jump back waits for its tf (the buffer is empty or was just cleared), so
      // that every run starts alike; later ones never wait for a tf that is missing altogether.
      // Bounded in wall time too (tf_wait.h): a paused simulated clock must not block this nodelet's queue.
      bool waited = false;
      if (first_of_run && tf_timeout_ > 0.0)
      {
        try
        {
          t = lookupTransformBounded(*tf_buffer_, odom_frame_, base_frame_, stamp, tf_timeout_);
          waited = true;
        }
        catch (const tf2::TransformException&)
        {
        }
      }
      if (!waited)
      {
        t = tf_buffer_->lookupTransform(odom_frame_, base_frame_, ros::Time(0));  // the latest one
      }
    }
    catch (const tf2::TransformException& e)
    {
      ++no_odom_tf_;
      NODELET_WARN_THROTTLE(10.0, "no transform %s -> %s (%s): MOVE for the HMM, no path point", odom_frame_.c_str(),
                            base_frame_.c_str(), e.what());
      return false;
    }
    const double age = (stamp - t.header.stamp).toSec();
    if (age > tf_max_age_)
    {
      // tf stopped: the latest pose would make the HMM believe the robot stands still.
      ++no_odom_tf_;
      NODELET_WARN_THROTTLE(10.0,
                            "newest transform %s -> %s is %.2f s older than the input (~tf_max_age %g s): MOVE "
                            "for the HMM, no path point (%zu such updates)",
                            odom_frame_.c_str(), base_frame_.c_str(), age, tf_max_age_, no_odom_tf_);
      return false;
    }
  }
  const geometry_msgs::Quaternion& q = t.transform.rotation;
  *x = t.transform.translation.x;
  *y = t.transform.translation.y;
  *yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  return true;
}

std::size_t PlaceClassifierNodelet::movesFrom(bool have_pose, double x, double y, double yaw)
{
  if (!have_pose)
  {
    have_last_pose_ = false;
    return 1;  // unknown motion: one MOVE
  }
  std::size_t moves = 1;  // no previous pose: the first update after start, reset or a tf gap
  if (have_last_pose_)
  {
    const double dtheta = std::remainder(yaw - last_yaw_, 2.0 * M_PI);
    moves = filter_.movesFromMotion(x - last_x_, y - last_y_, dtheta);
  }
  have_last_pose_ = true;
  last_x_ = x;
  last_y_ = y;
  last_yaw_ = yaw;
  return moves;
}

void PlaceClassifierNodelet::publish(const std_msgs::Header& header, const PlaceEstimate& estimate)
{
  auto out = boost::make_shared<semantic_places::PlaceClassification>();
  out->header = header;
  out->class_names = classifier_.classes();
  out->probabilities.assign(estimate.probabilities.begin(), estimate.probabilities.end());
  out->raw_label = estimate.label;
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  const bool have_pose = poseAt(header.stamp, &x, &y, &yaw);
  if (use_hmm_)
  {
    std::lock_guard<std::mutex> lock(filter_mutex_);
    const std::size_t moves = movesFrom(have_pose, x, y, yaw);
    if (hmm_use_probabilities_)
    {
      filter_.updateSoftSteps(moves, estimate.probabilities.data());
    }
    else
    {
      filter_.updateSteps(moves, estimate.label);
    }
    out->filtered_probabilities.assign(filter_.belief().begin(), filter_.belief().end());
    out->filtered_label = filter_.mostLikely();
  }
  else
  {
    out->filtered_probabilities = out->probabilities;
    out->filtered_label = estimate.label;
  }
  out->confidence =
      out->filtered_label >= 0 ? out->filtered_probabilities[static_cast<std::size_t>(out->filtered_label)] : 0.0f;
  pub_.publish(out);
  place_diagnostic_->tick(header.stamp);
  publishMarkers(*out, have_pose, x, y);
}

void PlaceClassifierNodelet::publishMarkers(const semantic_places::PlaceClassification& place, bool have_pose, double x,
                                            double y)
{
  const std::string name =
      place.filtered_label >= 0 && static_cast<std::size_t>(place.filtered_label) < place.class_names.size()
          ? place.class_names[static_cast<std::size_t>(place.filtered_label)]
          : std::string("unknown");
  const std_msgs::ColorRGBA colour = classColour(name);
  // The path grows whether or not anyone listens, so an rviz started late still shows the whole run.
  if (have_pose)
  {
    const bool far_enough =
        path_points_.empty() || std::hypot(x - path_points_.back().x, y - path_points_.back().y) >= path_spacing_;
    if (far_enough)
    {
      geometry_msgs::Point p;
      p.x = x;
      p.y = y;
      p.z = 0.0;
      path_points_.push_back(p);
      path_colours_.push_back(colour);
      while (path_points_.size() > static_cast<std::size_t>(path_max_points_))
      {
        path_points_.pop_front();
        path_colours_.pop_front();
      }
    }
  }
  if (markers_pub_.getNumSubscribers() == 0)
  {
    return;  // lazy: no message built without subscribers
  }
  auto markers = boost::make_shared<visualization_msgs::MarkerArray>();
  visualization_msgs::Marker text;
  text.header.stamp = place.header.stamp;
  text.header.frame_id = base_frame_;
  text.ns = "place_label";
  text.id = 0;
  text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
  text.action = visualization_msgs::Marker::ADD;
  text.pose.position.z = 1.0;  // above the robot
  text.pose.orientation.w = 1.0;
  text.scale.z = 0.5;  // letter height, m
  text.color = colour;
  char label[96];
  std::snprintf(label, sizeof(label), "%s %.0f%%", name.c_str(), 100.0 * static_cast<double>(place.confidence));
  text.text = label;
  markers->markers.push_back(text);
  if (!path_points_.empty())
  {
    visualization_msgs::Marker path;
    path.header.stamp = place.header.stamp;
    path.header.frame_id = odom_frame_;
    path.ns = "place_path";
    path.id = 0;
    path.type = visualization_msgs::Marker::POINTS;  // flat squares: the colours render unshaded
    path.action = visualization_msgs::Marker::ADD;
    path.pose.orientation.w = 1.0;
    path.scale.x = 0.15;  // point width and height, m
    path.scale.y = 0.15;
    path.color.a = 1.0f;
    path.points.assign(path_points_.begin(), path_points_.end());
    path.colors.assign(path_colours_.begin(), path_colours_.end());
    markers->markers.push_back(path);
  }
  markers_pub_.publish(markers);
}

}  // namespace semantic_places

PLUGINLIB_EXPORT_CLASS(semantic_places::PlaceClassifierNodelet, nodelet::Nodelet)
