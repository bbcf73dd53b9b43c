// semantic_places/PlaceClassifier: `scan` (sensor_msgs/LaserScan, ~use_scan true) or `features`
// (semantic_places/LaserFeatures) -> `place` (semantic_places/PlaceClassification), with the HMM filter of Rottmann
// et al. 2005 (Eq. 4) when the model has an hmm section; MOVE/STAY from the odom_frame -> base_frame motion in tf.
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <geometry_msgs/TransformStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <semantic_places/LaserFeatures.h>
#include <semantic_places/PlaceClassification.h>
#include <semantic_places/core/hmm_filter.h>
#include <semantic_places/core/place_classifier.h>
#include <semantic_places/ros/scan_conversion.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Empty.h>
#include <tf2/exceptions.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <pluginlib/class_list_macros.hpp>
#include <string>
#include <vector>

namespace semantic_places
{
class PlaceClassifierNodelet : public nodelet::Nodelet
{
private:
  void onInit() override;
  void scanCb(const sensor_msgs::LaserScan::ConstPtr& msg);
  void featuresCb(const semantic_places::LaserFeatures::ConstPtr& msg);
  bool resetCb(std_srvs::Empty::Request& request, std_srvs::Empty::Response& response);
  /// Filters the estimate (or copies it when there is no HMM) and publishes the message for header.
  void publish(const std_msgs::Header& header, const PlaceEstimate& estimate);
  /// MOVE/STAY from the odom_frame -> base_frame displacement since the previous update; MOVE without tf.
  HmmAction actionAt(const ros::Time& stamp);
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
  bool have_last_pose_ = false;
  double last_x_ = 0.0;
  double last_y_ = 0.0;
  double last_yaw_ = 0.0;

  ros::Subscriber sub_;
  ros::Publisher pub_;
  ros::ServiceServer reset_srv_;
  std::size_t skipped_ = 0;
  std::size_t refused_ = 0;
  std::size_t fov_mismatch_ = 0;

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
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
  }

  pub_ = nh.advertise<semantic_places::PlaceClassification>("place", 10);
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
  LaserScan scan;
  fromRosScan(*msg, &scan);
  PlaceEstimate estimate;
  std::string error;
  if (!classifier_.classify(scan, &estimate, &error))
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

void PlaceClassifierNodelet::featuresCb(const semantic_places::LaserFeatures::ConstPtr& msg)
{
  const ros::WallTime start = ros::WallTime::now();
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
  window_sum_ms_ = 0.0;
  window_max_ms_ = 0.0;
  window_count_ = 0;
  window_skipped_ = bad;
}

bool PlaceClassifierNodelet::resetCb(std_srvs::Empty::Request& /*request*/, std_srvs::Empty::Response& /*response*/)
{
  std::lock_guard<std::mutex> lock(filter_mutex_);
  filter_.reset();
  have_last_pose_ = false;
  NODELET_INFO("belief reset to uniform");
  return true;
}

HmmAction PlaceClassifierNodelet::actionAt(const ros::Time& stamp)
{
  geometry_msgs::TransformStamped t;
  try
  {
    t = tf_buffer_->lookupTransform(odom_frame_, base_frame_, stamp);
  }
  catch (const tf2::TransformException&)
  {
    try
    {
      t = tf_buffer_->lookupTransform(odom_frame_, base_frame_, ros::Time(0));  // the latest one
    }
    catch (const tf2::TransformException& e)
    {
      NODELET_WARN_THROTTLE(10.0, "no transform %s -> %s (%s): assuming MOVE", odom_frame_.c_str(), base_frame_.c_str(),
                            e.what());
      have_last_pose_ = false;
      return HmmAction::MOVE;
    }
  }
  const geometry_msgs::Quaternion& q = t.transform.rotation;
  const double x = t.transform.translation.x;
  const double y = t.transform.translation.y;
  const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  HmmAction action = HmmAction::MOVE;  // no previous pose: the first update after start, reset or a tf gap
  if (have_last_pose_)
  {
    const double dtheta = std::remainder(yaw - last_yaw_, 2.0 * M_PI);
    action = actionFromMotion(x - last_x_, y - last_y_, dtheta, filter_.model());
  }
  have_last_pose_ = true;
  last_x_ = x;
  last_y_ = y;
  last_yaw_ = yaw;
  return action;
}

void PlaceClassifierNodelet::publish(const std_msgs::Header& header, const PlaceEstimate& estimate)
{
  auto out = boost::make_shared<semantic_places::PlaceClassification>();
  out->header = header;
  out->class_names = classifier_.classes();
  out->probabilities.assign(estimate.probabilities.begin(), estimate.probabilities.end());
  out->raw_label = estimate.label;
  if (use_hmm_)
  {
    std::lock_guard<std::mutex> lock(filter_mutex_);
    const HmmAction action = actionAt(header.stamp);
    if (hmm_use_probabilities_)
    {
      filter_.updateSoft(action, estimate.probabilities.data());
    }
    else
    {
      filter_.update(action, estimate.label);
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
}

}  // namespace semantic_places

PLUGINLIB_EXPORT_CLASS(semantic_places::PlaceClassifierNodelet, nodelet::Nodelet)
