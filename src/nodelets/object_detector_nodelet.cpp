// semantic_places/ObjectDetector: `image` (image_transport) [+ `camera_info`, optional `depth`] -> `objects`
// (semantic_places/ObjectDetections: type, score, bearing, range, box; position in ~map_frame when tf allows) and,
// only while subscribed, `debug_image` with the boxes. Thin glue over core/object_detector.h.
//
// Never lags: the image subscription has a queue of one, so while a frame is processed only the newest frame waits
// (older ones are dropped by roscpp); frames older than ~max_age or closer than 1 / ~max_rate to the previous
// processed frame are dropped before detection. The image is subscribed only while `objects` or `debug_image` has
// subscribers (lazy).
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PointStamped.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <semantic_places/ObjectDetections.h>
#include <semantic_places/core/object_detector.h>
#include <semantic_places/ros/tf_wait.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2/exceptions.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <string>
#include <vector>

namespace semantic_places
{
class ObjectDetectorNodelet : public nodelet::Nodelet
{
private:
  void onInit() override;
  bool setupDetectors(ros::NodeHandle& pnh, std::string* error);
  void connectCb();
  void imageCb(const sensor_msgs::ImageConstPtr& msg);
  void depthCb(const sensor_msgs::ImageConstPtr& msg);
  void infoCb(const sensor_msgs::CameraInfoConstPtr& msg);
  void diagnostic(diagnostic_updater::DiagnosticStatusWrapper& stat);

  DetectorSet detectors_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::Subscriber image_sub_;
  image_transport::Subscriber depth_sub_;
  ros::Subscriber info_sub_;
  ros::Publisher objects_pub_;
  image_transport::Publisher debug_pub_;
  std::mutex connect_mutex_;
  std::mutex data_mutex_;
  sensor_msgs::CameraInfoConstPtr info_;
  sensor_msgs::ImageConstPtr depth_;

  bool use_depth_ = false;
  double max_rate_ = 5.0;
  double max_age_ = 0.5;
  std::string map_frame_;
  double tf_timeout_ = 0.05;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;

  ros::Time last_processed_;
  std::size_t processed_ = 0;
  std::size_t dropped_rate_ = 0;
  std::size_t dropped_stale_ = 0;
  std::size_t bad_images_ = 0;
  double sum_ms_ = 0.0;
  double max_ms_ = 0.0;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diagnostic_timer_;
};

bool ObjectDetectorNodelet::setupDetectors(ros::NodeHandle& pnh, std::string* error)
{
  bool use_cascades = true;
  bool use_hog = false;
  std::string cascade_dir = "/usr/share/opencv4/haarcascades";
  double scale_factor = 1.1;
  int min_neighbors = 3;
  int min_size = 24;
  double max_width = 640.0;
  pnh.param("use_cascades", use_cascades, use_cascades);
  pnh.param("use_hog", use_hog, use_hog);
  pnh.param("cascade_dir", cascade_dir, cascade_dir);
  pnh.param("cascade_scale_factor", scale_factor, scale_factor);
  pnh.param("cascade_min_neighbors", min_neighbors, min_neighbors);
  pnh.param("cascade_min_size", min_size, min_size);
  pnh.param("max_image_width", max_width, max_width);
  if (!(max_width >= 0.0))
  {
    *error = "parameter ~max_image_width: must be >= 0 px";
    return false;
  }
  if (use_cascades)
  {
    std::vector<CascadeSettings> list;
    XmlRpc::XmlRpcValue cascades;
    if (pnh.getParam("cascades", cascades))
    {
      if (cascades.getType() != XmlRpc::XmlRpcValue::TypeArray)
      {
        *error = "parameter ~cascades: must be a list of {file, class}";
        return false;
      }
      for (int i = 0; i < cascades.size(); ++i)
      {
        XmlRpc::XmlRpcValue& e = cascades[i];
        if (e.getType() != XmlRpc::XmlRpcValue::TypeStruct || !e.hasMember("file") || !e.hasMember("class") ||
            e["file"].getType() != XmlRpc::XmlRpcValue::TypeString ||
            e["class"].getType() != XmlRpc::XmlRpcValue::TypeString)
        {
          *error = "parameter ~cascades[" + std::to_string(i) + "]: needs string keys file and class";
          return false;
        }
        CascadeSettings s;
        s.file = static_cast<std::string>(e["file"]);
        s.detector_class = static_cast<std::string>(e["class"]);
        list.push_back(s);
      }
    }
    else
    {
      list = defaultCascades(cascade_dir);
    }
    for (CascadeSettings& s : list)
    {
      if (!s.file.empty() && s.file[0] != '/')
      {
        s.file = cascade_dir + "/" + s.file;
      }
      s.scale_factor = scale_factor;
      s.min_neighbors = min_neighbors;
      s.min_size = min_size;
      s.max_image_width = max_width;
      std::unique_ptr<ObjectDetector> d;
      if (!CascadeDetector::create(s, &d, error))
      {
        *error = "parameter ~cascades: " + *error;
        return false;
      }
      detectors_.add(std::move(d));
    }
  }
  if (use_hog)
  {
    HogSettings h;
    pnh.param("hog_hit_threshold", h.hit_threshold, h.hit_threshold);
    pnh.param("hog_max_image_width", h.max_image_width, h.max_image_width);
    std::unique_ptr<ObjectDetector> d;
    if (!HogPeopleDetector::create(h, &d, error))
    {
      *error = "parameter ~hog_hit_threshold: " + *error;
      return false;
    }
    detectors_.add(std::move(d));
  }
  DnnSettings dnn;
  pnh.param("dnn_model", dnn.model, dnn.model);
  pnh.param("dnn_config", dnn.config, dnn.config);
  pnh.param("dnn_classes", dnn.class_names, dnn.class_names);
  int input = 416;
  pnh.param("dnn_input_size", input, input);
  dnn.input_width = input;
  dnn.input_height = input;
  pnh.param("dnn_confidence", dnn.confidence_threshold, dnn.confidence_threshold);
  pnh.param("dnn_nms", dnn.nms_threshold, dnn.nms_threshold);
  if (!dnn.model.empty())
  {
    std::unique_ptr<ObjectDetector> d;
    if (!DnnDetector::create(dnn, &d, error))
    {
      *error = "parameter ~dnn_model: " + *error;
      return false;
    }
    detectors_.add(std::move(d));
  }
  if (detectors_.size() == 0)
  {
    *error = "parameters ~use_cascades, ~use_hog, ~dnn_model: no detector enabled";
    return false;
  }
  std::string object_map;
  pnh.param("object_map", object_map, object_map);
  ObjectTypeMap map;
  if (object_map.empty())
  {
    map.setKeepUnmapped(true);
  }
  else if (!ObjectTypeMap::load(object_map, &map, error))
  {
    *error = "parameter ~object_map: " + *error;
    return false;
  }
  detectors_.setTypeMap(map);
  return true;
}

void ObjectDetectorNodelet::onInit()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  pnh.param("use_depth", use_depth_, use_depth_);
  pnh.param("max_rate", max_rate_, max_rate_);
  pnh.param("max_age", max_age_, max_age_);
  pnh.param("map_frame", map_frame_, std::string("map"));
  pnh.param("tf_timeout", tf_timeout_, tf_timeout_);
  if (!(max_rate_ >= 0.0) || !std::isfinite(max_rate_) || !(max_age_ >= 0.0) || !std::isfinite(max_age_) ||
      !(tf_timeout_ >= 0.0) || !std::isfinite(tf_timeout_))
  {
    NODELET_FATAL(
        "parameters ~max_rate (%g Hz), ~max_age (%g s), ~tf_timeout (%g s) must be finite and >= 0; "
        "not subscribing",
        max_rate_, max_age_, tf_timeout_);
    return;
  }
  std::string error;
  if (!setupDetectors(pnh, &error))
  {
    NODELET_FATAL("%s; not subscribing", error.c_str());
    return;
  }
  for (std::size_t i = 0; i < detectors_.size(); ++i)
  {
    NODELET_INFO("detector %zu: %s", i, detectors_.detector(i).describe().c_str());
  }
  if (!map_frame_.empty())
  {
    tf_buffer_.reset(new tf2_ros::Buffer());
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_buffer_, nh));
  }
  it_.reset(new image_transport::ImageTransport(nh));
  std::lock_guard<std::mutex> lock(connect_mutex_);
  const ros::SubscriberStatusCallback cb = boost::bind(&ObjectDetectorNodelet::connectCb, this);
  const image_transport::SubscriberStatusCallback icb = boost::bind(&ObjectDetectorNodelet::connectCb, this);
  objects_pub_ = nh.advertise<semantic_places::ObjectDetections>("objects", 10, cb, cb);
  debug_pub_ = it_->advertise("debug_image", 1, icb, icb);

  updater_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
  updater_->setHardwareID("none");
  updater_->add("object detector", this, &ObjectDetectorNodelet::diagnostic);
  diagnostic_timer_ =
      nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { updater_->update(); });
}

void ObjectDetectorNodelet::connectCb()
{
  std::lock_guard<std::mutex> lock(connect_mutex_);
  const bool wanted = objects_pub_.getNumSubscribers() > 0 || debug_pub_.getNumSubscribers() > 0;
  if (!wanted && image_sub_)
  {
    image_sub_.shutdown();
    depth_sub_.shutdown();
    info_sub_.shutdown();
  }
  else if (wanted && !image_sub_)
  {
    ros::NodeHandle& nh = getNodeHandle();
    // Queue of one: a slow detector only ever sees the newest frame.
    image_sub_ = it_->subscribe("image", 1, &ObjectDetectorNodelet::imageCb, this);
    info_sub_ = nh.subscribe("camera_info", 1, &ObjectDetectorNodelet::infoCb, this);
    if (use_depth_)
    {
      depth_sub_ = it_->subscribe("depth", 1, &ObjectDetectorNodelet::depthCb, this);
    }
  }
}

void ObjectDetectorNodelet::infoCb(const sensor_msgs::CameraInfoConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(data_mutex_);
  info_ = msg;
}

void ObjectDetectorNodelet::depthCb(const sensor_msgs::ImageConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(data_mutex_);
  depth_ = msg;
}

void ObjectDetectorNodelet::imageCb(const sensor_msgs::ImageConstPtr& msg)
{
  const ros::Time now = ros::Time::now();
  if (max_age_ > 0.0 && !msg->header.stamp.isZero() && (now - msg->header.stamp).toSec() > max_age_)
  {
    ++dropped_stale_;
    NODELET_WARN_THROTTLE(5.0, "dropping frames older than ~max_age (%.3f s): this one is %.3f s old", max_age_,
                          (now - msg->header.stamp).toSec());
    return;
  }
  if (max_rate_ > 0.0 && !last_processed_.isZero() && msg->header.stamp >= last_processed_ &&
      (msg->header.stamp - last_processed_).toSec() < 1.0 / max_rate_ - 1e-6)
  {
    ++dropped_rate_;
    return;
  }
  const ros::WallTime start = ros::WallTime::now();
  cv_bridge::CvImageConstPtr cv;
  try
  {
    cv = cv_bridge::toCvShare(msg, sensor_msgs::image_encodings::BGR8);
  }
  catch (const cv_bridge::Exception& e)
  {
    ++bad_images_;
    NODELET_WARN_THROTTLE(5.0, "image with encoding '%s' cannot be converted to bgr8: %s", msg->encoding.c_str(),
                          e.what());
    return;
  }
  CameraIntrinsics camera;
  cv::Mat depth;
  {
    std::lock_guard<std::mutex> lock(data_mutex_);
    if (info_ && info_->K[0] > 0.0 && static_cast<int>(info_->width) == cv->image.cols &&
        static_cast<int>(info_->height) == cv->image.rows)
    {
      camera.fx = info_->K[0];
      camera.cx = info_->K[2];
      camera.fy = info_->K[4];
      camera.cy = info_->K[5];
    }
    if (use_depth_ && depth_ && static_cast<int>(depth_->width) == cv->image.cols &&
        static_cast<int>(depth_->height) == cv->image.rows)
    {
      try
      {
        depth = cv_bridge::toCvShare(depth_)->image;
      }
      catch (const cv_bridge::Exception&)
      {
        depth = cv::Mat();
      }
    }
  }
  if (!camera.valid())
  {
    NODELET_WARN_THROTTLE(10.0, "no matching camera_info: bearings assume a 60 deg horizontal field of view");
  }
  std::vector<VisualDetection> found;
  std::string error;
  if (!detectors_.detect(cv->image, camera, depth, &found, &error))
  {
    ++bad_images_;
    NODELET_WARN_THROTTLE(5.0, "detection failed: %s", error.c_str());
    return;
  }
  last_processed_ = msg->header.stamp;
  semantic_places::ObjectDetections out;
  out.header = msg->header;
  geometry_msgs::TransformStamped to_map;
  bool have_tf = false;
  if (tf_buffer_)
  {
    try
    {
      to_map = lookupTransformBounded(*tf_buffer_, map_frame_, msg->header.frame_id, msg->header.stamp, tf_timeout_);
      have_tf = true;
      out.position_frame = map_frame_;
    }
    catch (const tf2::TransformException& e)
    {
      NODELET_DEBUG_THROTTLE(10.0, "no position in %s: %s", map_frame_.c_str(), e.what());
    }
  }
  for (const VisualDetection& d : found)
  {
    semantic_places::ObjectDetection o;
    o.type = d.type;
    o.score = static_cast<float>(d.score);
    o.bearing = static_cast<float>(d.bearing);
    o.range = static_cast<float>(d.range);
    o.box.x_offset = static_cast<uint32_t>(std::max(0, d.box.x));
    o.box.y_offset = static_cast<uint32_t>(std::max(0, d.box.y));
    o.box.width = static_cast<uint32_t>(std::max(0, d.box.width));
    o.box.height = static_cast<uint32_t>(std::max(0, d.box.height));
    if (have_tf && std::isfinite(d.range))
    {
      // The box centre at the measured horizontal range, in the optical frame (z forward, x right, y down).
      geometry_msgs::PointStamped p;
      p.header = msg->header;
      p.point.z = d.range * std::cos(d.bearing);
      p.point.x = -d.range * std::sin(d.bearing);
      p.point.y = camera.valid() ? p.point.z * (d.box.y + 0.5 * d.box.height - camera.cy) / camera.fy : 0.0;
      geometry_msgs::PointStamped q;
      tf2::doTransform(p, q, to_map);
      o.position = q.point;
      o.position_valid = true;
    }
    out.detections.push_back(o);
  }
  objects_pub_.publish(out);
  if (debug_pub_.getNumSubscribers() > 0)
  {
    cv_bridge::CvImage dbg(msg->header, sensor_msgs::image_encodings::BGR8, drawDetections(cv->image, found));
    debug_pub_.publish(dbg.toImageMsg());
  }
  const double ms = (ros::WallTime::now() - start).toSec() * 1e3;
  ++processed_;
  sum_ms_ += ms;
  max_ms_ = std::max(max_ms_, ms);
}

void ObjectDetectorNodelet::diagnostic(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  if (processed_ == 0)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "no frame processed yet (lazy: waiting for subscribers)");
  }
  else
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "detecting");
  }
  stat.add("frames processed", processed_);
  stat.add("dropped by ~max_rate", dropped_rate_);
  stat.add("dropped as stale (~max_age)", dropped_stale_);
  stat.add("bad images", bad_images_);
  stat.add("mean processing ms", processed_ > 0 ? sum_ms_ / processed_ : 0.0);
  stat.add("max processing ms", max_ms_);
}

}  // namespace semantic_places

PLUGINLIB_EXPORT_CLASS(semantic_places::ObjectDetectorNodelet, nodelet::Nodelet)
