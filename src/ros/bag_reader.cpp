#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <semantic_places/PlaceClassification.h>
#include <semantic_places/ros/bag_reader.h>
#include <sensor_msgs/LaserScan.h>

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

}  // namespace semantic_places
