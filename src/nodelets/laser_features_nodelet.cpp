// semantic_places/LaserFeatures: sensor_msgs/LaserScan `scan` -> semantic_places/LaserFeatures `features`.
// Lazy: the scan subscription exists only while `features` has subscribers (image_proc's connect-callback idiom).
// Diagnostics (/diagnostics, once a second): features published and scans skipped since the last report, their
// rate, and the mean and maximum extraction time.
#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <semantic_places/LaserFeatures.h>
#include <semantic_places/core/laser_features.h>
#include <semantic_places/core/laser_scan.h>
#include <semantic_places/ros/scan_conversion.h>
#include <sensor_msgs/LaserScan.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <string>
#include <vector>

namespace semantic_places
{
class LaserFeaturesNodelet : public nodelet::Nodelet
{
private:
  void onInit() override;
  void connectCb();
  void scanCb(const sensor_msgs::LaserScan::ConstPtr& msg);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  std::unique_ptr<LaserFeatureExtractor> extractor_;
  ScanPolicy policy_;
  std::string feature_set_id_;

  std::mutex connect_mutex_;  ///< guards sub_ and names_sent_ against the connect callbacks
  ros::Subscriber sub_;
  ros::Publisher pub_;
  bool names_sent_ = false;

  std::size_t skipped_ = 0;

  // Diagnostics: counts and extraction times since the last report, under stats_mutex_ (never held while
  // publishing or while the updater runs other tasks).
  std::mutex stats_mutex_;
  std::size_t window_published_ = 0;
  std::size_t window_skipped_ = 0;
  double window_time_sum_ = 0.0;
  double window_time_max_ = 0.0;
  ros::WallTime window_start_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diagnostic_timer_;
};

void LaserFeaturesNodelet::onInit()
{
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  // ~max_range: L_max of the beam rules (laser_scan.h), m. It must match the scanner the model was trained for.
  double max_range = 20.0;
  pnh.param("max_range", max_range, max_range);
  if (!std::isfinite(max_range) || max_range <= 0.0)
  {
    NODELET_FATAL("~max_range must be a finite length > 0 m (L_max of the beam rules), got %g; not subscribing",
                  max_range);
    return;
  }
  policy_.max_range = max_range;
  try
  {
    extractor_ = std::make_unique<LaserFeatureExtractor>(FeatureConfig());
  }
  catch (const std::exception& e)
  {
    NODELET_FATAL("cannot build the feature extractor: %s; not subscribing", e.what());
    return;
  }
  feature_set_id_ = extractor_->featureSetId();

  window_start_ = ros::WallTime::now();
  updater_ = std::make_unique<diagnostic_updater::Updater>(getNodeHandle(), pnh, getName());
  updater_->setHardwareID("none");
  updater_->add("laser features", this, &LaserFeaturesNodelet::diagnose);
  // A wall timer: it runs before /clock starts (bag playback) and while the subscription is idle.
  diagnostic_timer_ = getNodeHandle().createWallTimer(ros::WallDuration(1.0),
                                                      [this](const ros::WallTimerEvent&) { updater_->update(); });

  std::lock_guard<std::mutex> lock(connect_mutex_);
  ros::SubscriberStatusCallback cb = std::bind(&LaserFeaturesNodelet::connectCb, this);
  pub_ = getNodeHandle().advertise<semantic_places::LaserFeatures>("features", 10, cb, cb);
  NODELET_INFO("feature set %s (%zu features), L_max %.2f m; subscribing to scan when features has subscribers",
               feature_set_id_.c_str(), extractor_->size(), max_range);
}

void LaserFeaturesNodelet::connectCb()
{
  std::lock_guard<std::mutex> lock(connect_mutex_);
  if (pub_.getNumSubscribers() == 0)
  {
    sub_.shutdown();
  }
  else if (!sub_)
  {
    names_sent_ = false;  // a new session of subscribers gets the names again on its first message
    sub_ = getNodeHandle().subscribe("scan", 10, &LaserFeaturesNodelet::scanCb, this);
  }
}

void LaserFeaturesNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::size_t published = 0, skipped = 0;
  double sum = 0.0, worst = 0.0, span = 0.0;
  {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    const ros::WallTime now = ros::WallTime::now();
    span = std::max((now - window_start_).toSec(), 1e-9);
    published = window_published_;
    skipped = window_skipped_;
    sum = window_time_sum_;
    worst = window_time_max_;
    window_published_ = window_skipped_ = 0;
    window_time_sum_ = window_time_max_ = 0.0;
    window_start_ = now;
  }
  const bool lazy_idle = pub_.getNumSubscribers() == 0;
  if (lazy_idle)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "idle: no subscriber on features");
  }
  else if (skipped > 0)
  {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%zu of %zu scans skipped (bad scans)", skipped,
                  skipped + published);
  }
  else if (published == 0)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no scan received");
  }
  else
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
  }
  stat.add("features published", published);
  stat.add("scans skipped", skipped);
  stat.add("scans skipped since start", skipped_);
  stat.add("rate (Hz)", static_cast<double>(published) / span);
  stat.add("mean extraction time (ms)",
           published + skipped > 0 ? 1e3 * sum / static_cast<double>(published + skipped) : 0.0);
  stat.add("max extraction time (ms)", 1e3 * worst);
}

void LaserFeaturesNodelet::scanCb(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  const auto t0 = std::chrono::steady_clock::now();
  const auto account = [this, t0](bool published)
  {
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++(published ? window_published_ : window_skipped_);
    window_time_sum_ += dt;
    window_time_max_ = std::max(window_time_max_, dt);
  };
  LaserScan scan;
  fromRosScan(*msg, &scan);
  if (std::isfinite(scan.range_max) && policy_.max_range > scan.range_max)
  {
    NODELET_WARN_ONCE(
        "~max_range %.2f m exceeds the scanner's range_max %.2f m: no-return beams read L_max, farther "
        "than the scanner can measure",
        policy_.max_range, scan.range_max);
  }
  auto out = boost::make_shared<semantic_places::LaserFeatures>();
  out->values.resize(extractor_->size());
  std::string error;
  if (!extractor_->extract(scan, policy_, out->values.data(), &error))
  {
    ++skipped_;
    NODELET_WARN_THROTTLE(5.0, "skipping scan (frame '%s', %zu beams): %s (%zu skipped so far)",
                          msg->header.frame_id.c_str(), msg->ranges.size(), error.c_str(), skipped_);
    account(false);
    return;
  }
  out->header = msg->header;
  out->feature_set_id = feature_set_id_;
  {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    if (!names_sent_)
    {
      out->names = extractor_->names();
      names_sent_ = true;
    }
  }
  account(true);
  pub_.publish(out);
}

}  // namespace semantic_places

PLUGINLIB_EXPORT_CLASS(semantic_places::LaserFeaturesNodelet, nodelet::Nodelet)
