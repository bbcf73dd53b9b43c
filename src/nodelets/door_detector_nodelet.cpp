// semantic_places/DoorDetector: doors in organized depth clouds (`points`) or depth images (`depth/image_raw` +
// `depth/camera_info`), published as semantic_places/DoorDetections on `doors` (in ~map_frame when tf has the
// transform at the frame's stamp, else in the sensor frame) and as RViz markers on `door_markers`. Thin glue over the
// ROS-free core/door_detector.h; subscribes only while `doors` or `door_markers` has subscribers; no MRPT, so it
// loads into a camera driver's nodelet manager (clouds arrive as shared pointers, read in place).
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <semantic_places/DoorDetections.h>
#include <semantic_places/DoorDetectorReconfigureConfig.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <boost/thread/recursive_mutex.hpp>
#include <cmath>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <string>

#include "semantic_places/core/door_detector.h"
#include "semantic_places/ros/door_conversions.h"
#include "semantic_places/ros/tf_wait.h"

namespace semantic_places
{
class DoorDetectorNodelet : public nodelet::Nodelet
{
public:
  DoorDetectorNodelet() = default;

private:
  void onInit() override;
  bool loadParameters(ros::NodeHandle& pnh);
  void connectCb();
  void cloudCb(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void depthCb(const sensor_msgs::Image::ConstPtr& image, const sensor_msgs::CameraInfo::ConstPtr& info);
  void process(const std_msgs::Header& header, const CloudView& view, const ros::WallTime& start);
  void processingDiagnostic(diagnostic_updater::DiagnosticStatusWrapper& stat);
  /// dynamic_reconfigure (cfg/DoorDetectorReconfigure.cfg): widths and thresholds; a failed cross check keeps the
  /// detector.
  void reconfigureCb(semantic_places::DoorDetectorReconfigureConfig& config, uint32_t level);

  std::mutex detector_mutex_;  ///< guards detector_ (replaced by reconfigureCb)
  std::shared_ptr<const DoorDetector> detector_;
  using ReconfigureServer = dynamic_reconfigure::Server<semantic_places::DoorDetectorReconfigureConfig>;
  std::unique_ptr<ReconfigureServer> reconfigure_server_;
  boost::recursive_mutex reconfigure_mutex_;
  std::string map_frame_;
  bool use_depth_image_ = false;
  double tf_timeout_ = 0.05;
  double marker_lifetime_ = 1.0;
  double min_rate_ = 0.5;
  double max_rate_ = 60.0;

  std::mutex connect_mutex_;
  ros::Subscriber cloud_sub_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::CameraSubscriber depth_sub_;
  ros::Publisher doors_pub_;
  ros::Publisher markers_pub_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;

  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::unique_ptr<diagnostic_updater::TopicDiagnostic> doors_diagnostic_;
  ros::WallTimer diagnostic_timer_;
  std::mutex stats_mutex_;
  std::size_t frames_ = 0, skipped_ = 0, sensor_frame_outputs_ = 0, doors_found_ = 0;
  double processing_ms_sum_ = 0.0, processing_ms_max_ = 0.0;
};

bool DoorDetectorNodelet::loadParameters(ros::NodeHandle& pnh)
{
  pnh.param<std::string>("map_frame", map_frame_, "map");
  pnh.param("use_depth_image", use_depth_image_, false);
  pnh.param("tf_timeout", tf_timeout_, 0.05);
  pnh.param("marker_lifetime", marker_lifetime_, 1.0);
  pnh.param("min_rate", min_rate_, 0.5);
  pnh.param("max_rate", max_rate_, 60.0);
  if (!(tf_timeout_ >= 0.0 && tf_timeout_ < 10.0))
  {
    NODELET_FATAL("parameter ~tf_timeout must lie in [0, 10) s, got %g; not subscribing", tf_timeout_);
    return false;
  }
  if (!(marker_lifetime_ >= 0.0 && std::isfinite(marker_lifetime_)))
  {
    NODELET_FATAL("parameter ~marker_lifetime must be a finite time >= 0 s, got %g; not subscribing", marker_lifetime_);
    return false;
  }
  if (!(min_rate_ > 0.0) || !(max_rate_ > min_rate_) || !std::isfinite(max_rate_))
  {
    NODELET_FATAL("parameters ~min_rate, ~max_rate need 0 < min_rate < max_rate, got %g, %g; not subscribing",
                  min_rate_, max_rate_);
    return false;
  }
  DoorDetectorConfig config;
  for (const std::string& key : doorDetectorConfigKeys())
  {
    XmlRpc::XmlRpcValue value;
    if (!pnh.getParam(key, value))
    {
      continue;
    }
    double number = 0.0;
    switch (value.getType())
    {
      case XmlRpc::XmlRpcValue::TypeDouble:
        number = static_cast<double>(value);
        break;
      case XmlRpc::XmlRpcValue::TypeInt:
        number = static_cast<int>(value);
        break;
      case XmlRpc::XmlRpcValue::TypeBoolean:
        number = static_cast<bool>(value) ? 1.0 : 0.0;
        break;
      default:
        NODELET_FATAL("parameter ~%s must be a number; not subscribing", key.c_str());
        return false;
    }
    if (!setDoorDetectorConfigValue(key, number, &config))
    {
      NODELET_FATAL("parameter ~%s must be an integer, got %g; not subscribing", key.c_str(), number);
      return false;
    }
  }
  std::string error;
  if (!config.validate(&error))
  {
    NODELET_FATAL("parameter ~%s; not subscribing", error.c_str());
    return false;
  }
  detector_ = std::make_shared<const DoorDetector>(config);
  return true;
}

void DoorDetectorNodelet::reconfigureCb(semantic_places::DoorDetectorReconfigureConfig& config, uint32_t /*level*/)
{
  std::lock_guard<std::mutex> lock(detector_mutex_);
  DoorDetectorConfig next = detector_->config();
  next.min_width = config.min_width;
  next.max_width = config.max_width;
  next.width_tolerance = config.width_tolerance;
  next.max_front_fraction = config.max_front_fraction;
  next.min_confidence = config.min_confidence;
  std::string error;
  if (!next.validate(&error))
  {
    NODELET_ERROR("reconfigure refused, detector unchanged: %s", error.c_str());
    const DoorDetectorConfig& now = detector_->config();
    config.min_width = now.min_width;  // the echo shows the settings in use
    config.max_width = now.max_width;
    config.width_tolerance = now.width_tolerance;
    config.max_front_fraction = now.max_front_fraction;
    config.min_confidence = now.min_confidence;
    return;
  }
  detector_ = std::make_shared<const DoorDetector>(next);
  NODELET_INFO("door detector: widths %.2f-%.2f m (tolerance %.2f m), max front fraction %.2f, min confidence %.2f",
               next.min_width, next.max_width, next.width_tolerance, next.max_front_fraction, next.min_confidence);
}

void DoorDetectorNodelet::onInit()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  if (!loadParameters(pnh))
  {
    return;
  }
  // The server reads the ~ parameters of cfg/DoorDetectorReconfigure.cfg (already validated above) and calls
  // reconfigureCb.
  reconfigure_server_ = std::make_unique<ReconfigureServer>(reconfigure_mutex_, pnh);
  reconfigure_server_->setCallback([this](semantic_places::DoorDetectorReconfigureConfig& config, uint32_t level)
                                   { reconfigureCb(config, level); });
  if (!map_frame_.empty())
  {
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
  }
  it_ = std::make_unique<image_transport::ImageTransport>(nh);
  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID("none");
  doors_diagnostic_ = std::make_unique<diagnostic_updater::TopicDiagnostic>(
      "doors", *updater_, diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.1, 10),
      diagnostic_updater::TimeStampStatusParam(-1.0, 1.0));
  updater_->add("processing", this, &DoorDetectorNodelet::processingDiagnostic);
  diagnostic_timer_ =
      nh.createWallTimer(ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) { updater_->update(); });
  // Lazy subscription: the input is subscribed while an output has subscribers.
  std::lock_guard<std::mutex> lock(connect_mutex_);
  const ros::SubscriberStatusCallback cb = std::bind(&DoorDetectorNodelet::connectCb, this);
  doors_pub_ = nh.advertise<semantic_places::DoorDetections>("doors", 10, cb, cb);
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("door_markers", 2, cb, cb);
  NODELET_INFO("door detector: input %s, widths %.2f-%.2f m, output in %s",
               use_depth_image_ ? "depth/image_raw + depth/camera_info" : "points", detector_->config().min_width,
               detector_->config().max_width, map_frame_.empty() ? "the sensor frame" : map_frame_.c_str());
}

void DoorDetectorNodelet::connectCb()
{
  std::lock_guard<std::mutex> lock(connect_mutex_);
  const bool wanted = doors_pub_.getNumSubscribers() > 0 || markers_pub_.getNumSubscribers() > 0;
  ros::NodeHandle& nh = getNodeHandle();
  if (!wanted)
  {
    cloud_sub_.shutdown();
    depth_sub_.shutdown();
    return;
  }
  if (use_depth_image_ && !depth_sub_)
  {
    depth_sub_ = it_->subscribeCamera("depth/image_raw", 2, &DoorDetectorNodelet::depthCb, this);
  }
  else if (!use_depth_image_ && !cloud_sub_)
  {
    cloud_sub_ = nh.subscribe("points", 2, &DoorDetectorNodelet::cloudCb, this);
  }
}

void DoorDetectorNodelet::cloudCb(const sensor_msgs::PointCloud2::ConstPtr& msg)
{
  const ros::WallTime start = ros::WallTime::now();
  CloudView view;
  std::string error;
  if (!cloudViewOf(*msg, &view, &error))
  {
    NODELET_WARN_THROTTLE(5.0, "points: cloud skipped: %s", error.c_str());
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++skipped_;
    return;
  }
  process(msg->header, view, start);
}

void DoorDetectorNodelet::depthCb(const sensor_msgs::Image::ConstPtr& image,
                                  const sensor_msgs::CameraInfo::ConstPtr& info)
{
  const ros::WallTime start = ros::WallTime::now();
  DepthIntrinsics k;
  k.fx = info->K[0];
  k.fy = info->K[4];
  k.cx = info->K[2];
  k.cy = info->K[5];
  std::string error;
  OrganizedCloud cloud;
  try
  {
    cv_bridge::CvImageConstPtr cv = cv_bridge::toCvShare(image);
    if (image->encoding != sensor_msgs::image_encodings::TYPE_16UC1 &&
        image->encoding != sensor_msgs::image_encodings::TYPE_32FC1 &&
        image->encoding != sensor_msgs::image_encodings::MONO16)
    {
      error = "encoding " + image->encoding + " is not 16UC1 (mm) or 32FC1 (m)";
    }
    else if (!depthImageToCloud(cv->image, k, &cloud, &error))
    {
      error = "depth image: " + error;
    }
  }
  catch (const cv_bridge::Exception& e)
  {
    error = e.what();
  }
  if (!error.empty())
  {
    NODELET_WARN_THROTTLE(5.0, "depth/image_raw: image skipped: %s", error.c_str());
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++skipped_;
    return;
  }
  process(image->header, cloud.view(), start);
}

void DoorDetectorNodelet::process(const std_msgs::Header& header, const CloudView& view, const ros::WallTime& start)
{
  std::shared_ptr<const DoorDetector> detector;
  {
    std::lock_guard<std::mutex> lock(detector_mutex_);
    detector = detector_;
  }
  const std::vector<DetectedDoor> doors = detector->detect(view);
  // Output frame: the map frame when tf has the transform at the frame's stamp, else the sensor's.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::string frame = header.frame_id;
  bool in_sensor_frame = true;
  if (tf_buffer_)
  {
    try
    {
      const geometry_msgs::TransformStamped t =
          lookupTransformBounded(*tf_buffer_, map_frame_, header.frame_id, header.stamp, tf_timeout_);
      T.translation() =
          Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
      T.linear() = Eigen::Quaterniond(t.transform.rotation.w, t.transform.rotation.x, t.transform.rotation.y,
                                      t.transform.rotation.z)
                       .normalized()
                       .toRotationMatrix();
      frame = map_frame_;
      in_sensor_frame = false;
    }
    catch (const tf2::TransformException& e)
    {
      NODELET_WARN_THROTTLE(10.0, "no transform %s <- %s at the cloud's stamp (%s): doors in the sensor frame",
                            map_frame_.c_str(), header.frame_id.c_str(), e.what());
    }
  }
  semantic_places::DoorDetections out;
  out.header.stamp = header.stamp;
  out.header.frame_id = frame;
  for (const DetectedDoor& d : doors)
  {
    out.doors.push_back(toDoorDetectionMsg(d, T, in_sensor_frame));
  }
  doors_pub_.publish(out);
  doors_diagnostic_->tick(header.stamp);
  if (markers_pub_.getNumSubscribers() > 0)
  {
    visualization_msgs::MarkerArray markers;
    visualization_msgs::Marker clear;
    clear.header = out.header;
    clear.ns = "doors";
    clear.action = visualization_msgs::Marker::DELETEALL;
    markers.markers.push_back(clear);
    const Eigen::Vector3d up = in_sensor_frame ? Eigen::Vector3d(0.0, -1.0, 0.0) : Eigen::Vector3d(0.0, 0.0, 1.0);
    for (std::size_t i = 0; i < out.doors.size(); ++i)
    {
      const DoorDetection& d = out.doors[i];
      visualization_msgs::Marker m;
      m.header = out.header;
      m.ns = "doors";
      m.id = static_cast<int>(2 * i);
      m.type = visualization_msgs::Marker::LINE_STRIP;
      m.action = visualization_msgs::Marker::ADD;
      m.pose.orientation.w = 1.0;
      m.scale.x = 0.05;
      m.lifetime = ros::Duration(marker_lifetime_);
      // Closed red, open green, half-open yellow.
      m.color.a = 1.0;
      m.color.r = d.state == DoorDetection::STATE_OPEN ? 0.1f : 1.0f;
      m.color.g = d.state == DoorDetection::STATE_CLOSED ? 0.1f : 1.0f;
      m.color.b = 0.1f;
      const Eigen::Vector3d l(d.left_edge.x, d.left_edge.y, d.left_edge.z);
      const Eigen::Vector3d r(d.right_edge.x, d.right_edge.y, d.right_edge.z);
      for (const Eigen::Vector3d& p : {l, Eigen::Vector3d(l + d.height * up), Eigen::Vector3d(r + d.height * up), r})
      {
        geometry_msgs::Point q;
        q.x = p.x();
        q.y = p.y();
        q.z = p.z();
        m.points.push_back(q);
      }
      markers.markers.push_back(m);
      visualization_msgs::Marker text = m;
      text.id = static_cast<int>(2 * i + 1);
      text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      text.points.clear();
      text.scale.z = 0.2;
      const Eigen::Vector3d top = 0.5 * (l + r) + (d.height + 0.2) * up;
      text.pose.position.x = top.x();
      text.pose.position.y = top.y();
      text.pose.position.z = top.z();
      const char* names[] = {"closed", "open", "half-open", "unknown"};
      text.text = std::string(names[std::min<int>(d.state, 3)]) + " " +
                  std::to_string(static_cast<int>(std::lround(100.0 * d.confidence))) + " %";
      markers.markers.push_back(text);
    }
    markers_pub_.publish(markers);
  }
  const double ms = 1e3 * (ros::WallTime::now() - start).toSec();
  std::lock_guard<std::mutex> lock(stats_mutex_);
  ++frames_;
  doors_found_ += doors.size();
  sensor_frame_outputs_ += (in_sensor_frame && tf_buffer_) ? 1 : 0;
  processing_ms_sum_ += ms;
  processing_ms_max_ = std::max(processing_ms_max_, ms);
}

void DoorDetectorNodelet::processingDiagnostic(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(stats_mutex_);
  if (skipped_ > 0)
  {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%zu unusable inputs skipped since the last report",
                  skipped_);
  }
  else if (sensor_frame_outputs_ > 0)
  {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%zu outputs in the sensor frame (no %s transform)",
                  sensor_frame_outputs_, map_frame_.c_str());
  }
  else
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "every input processed");
  }
  stat.add("frames", frames_);
  stat.add("doors", doors_found_);
  stat.add("skipped", skipped_);
  stat.add("outputs in the sensor frame", sensor_frame_outputs_);
  stat.add("mean processing (ms)", frames_ > 0 ? processing_ms_sum_ / frames_ : 0.0);
  stat.add("max processing (ms)", processing_ms_max_);
  frames_ = skipped_ = sensor_frame_outputs_ = doors_found_ = 0;
  processing_ms_sum_ = processing_ms_max_ = 0.0;
}

}  // namespace semantic_places

PLUGINLIB_EXPORT_CLASS(semantic_places::DoorDetectorNodelet, nodelet::Nodelet)
