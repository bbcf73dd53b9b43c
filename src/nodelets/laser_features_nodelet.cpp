// semantic_places/LaserFeatures: sensor_msgs/LaserScan `scan` -> semantic_places/LaserFeatures `features`.
// Lazy: the scan subscription exists only while `features` has subscribers (image_proc's connect-callback idiom).
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <semantic_places/LaserFeatures.h>
#include <semantic_places/core/laser_features.h>
#include <semantic_places/core/laser_scan.h>
#include <semantic_places/ros/scan_conversion.h>
#include <sensor_msgs/LaserScan.h>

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

  std::unique_ptr<LaserFeatureExtractor> extractor_;
  ScanPolicy policy_;
  std::string feature_set_id_;

  std::mutex connect_mutex_;  ///< guards sub_ and names_sent_ against the connect callbacks
  ros::Subscriber sub_;
  ros::Publisher pub_;
  bool names_sent_ = false;

  std::size_t skipped_ = 0;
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

void LaserFeaturesNodelet::scanCb(const sensor_msgs::LaserScan::ConstPtr& msg)
{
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
  pub_.publish(out);
}

}  // namespace semantic_places

PLUGINLIB_EXPORT_CLASS(semantic_places::LaserFeaturesNodelet, nodelet::Nodelet)
