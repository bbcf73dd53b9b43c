#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <semantic_places/ros/bag_reader.h>
#include <sensor_msgs/LaserScan.h>

#include <exception>

namespace semantic_places
{
bool readScansFromBag(const std::string& path, const std::string& topic, std::vector<StampedScan>* scans,
                      std::string* error)
{
  scans->clear();
  try
  {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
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
