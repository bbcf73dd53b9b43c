#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <semantic_places/PlaceClassification.h>
#include <semantic_places/ros/bag_reader.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <exception>
#include <map>

namespace semantic_places
{
bool readScansFromBag(const std::string& path, const std::string& topic, std::vector<StampedScan>* scans,
                      std::string* error, const std::string& label_topic)
{
  scans->clear();
  try
  {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    std::map<ros::Time, std::string> labels;
    if (!label_topic.empty())
    {
      rosbag::View label_view(bag, rosbag::TopicQuery(label_topic));
      for (const rosbag::MessageInstance& m : label_view)
      {
        const auto msg = m.instantiate<semantic_places::PlaceClassification>();
        if (msg && msg->raw_label >= 0 && static_cast<std::size_t>(msg->raw_label) < msg->class_names.size())
        {
          labels[msg->header.stamp] = msg->class_names[static_cast<std::size_t>(msg->raw_label)];
        }
      }
    }
    std::unique_ptr<rosbag::View> view;
    if (topic.empty())
    {
      view = std::make_unique<rosbag::View>(bag, rosbag::TypeQuery("sensor_msgs/LaserScan"));
    }
    else
    {
      view = std::make_unique<rosbag::View>(bag, rosbag::TopicQuery(topic));
    }
    for (const rosbag::MessageInstance& m : *view)
    {
      sensor_msgs::LaserScan::ConstPtr msg = m.instantiate<sensor_msgs::LaserScan>();
      if (!msg)
      {
        continue;  // another type on the same topic name
      }
      StampedScan s;
      s.stamp = msg->header.stamp.toSec();
      s.frame_id = msg->header.frame_id;
      s.scan.angle_min = msg->angle_min;
      s.scan.angle_increment = msg->angle_increment;
      s.scan.range_min = msg->range_min;
      s.scan.range_max = msg->range_max;
      s.scan.ranges = msg->ranges;
      const auto label = labels.find(msg->header.stamp);
      if (label != labels.end())
      {
        s.label = label->second;
      }
      scans->push_back(std::move(s));
    }
  }
  catch (const std::exception& e)
  {
    *error = path + ": cannot read bag: " + e.what();
    return false;
  }
  if (scans->empty())
  {
    *error = path + ": no sensor_msgs/LaserScan " + (topic.empty() ? std::string("in the bag") : "on topic " + topic);
    return false;
  }
  return true;
}

long readOdometryFromBag(const std::string& path, const std::string& odom_frame, const std::string& base_frame,
                         std::vector<StampedScan>* scans, std::string* error)
{
  // stamp (s) -> (x, y, yaw) of base_frame in odom_frame
  std::map<double, std::array<double, 3>> poses;
  const auto strip = [](const std::string& f) { return !f.empty() && f[0] == '/' ? f.substr(1) : f; };
  try
  {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery("/tf"));
    for (const rosbag::MessageInstance& m : view)
    {
      const auto msg = m.instantiate<tf2_msgs::TFMessage>();
      if (!msg)
      {
        continue;
      }
      for (const auto& t : msg->transforms)
      {
        if (strip(t.header.frame_id) != strip(odom_frame) || strip(t.child_frame_id) != strip(base_frame))
        {
          continue;
        }
        const auto& q = t.transform.rotation;
        const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
        poses[t.header.stamp.toSec()] = {t.transform.translation.x, t.transform.translation.y, yaw};
      }
    }
  }
  catch (const std::exception& e)
  {
    *error = path + ": cannot read bag: " + e.what();
    return -1;
  }
  long found = 0;
  for (StampedScan& s : *scans)
  {
    s.odom.reset();
    const auto after = poses.lower_bound(s.stamp);
    if (after == poses.end())
    {
      continue;
    }
    if (after->first == s.stamp || after == poses.begin())
    {
      if (after->first == s.stamp)
      {
        s.odom = after->second;
        ++found;
      }
      continue;
    }
    const auto before = std::prev(after);
    const double f = (s.stamp - before->first) / (after->first - before->first);
    const auto& a = before->second;
    const auto& b = after->second;
    s.odom = std::array<double, 3>{a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]),
                                   std::remainder(a[2] + f * std::remainder(b[2] - a[2], 2.0 * M_PI), 2.0 * M_PI)};
    ++found;
  }
  return found;
}

}  // namespace semantic_places
