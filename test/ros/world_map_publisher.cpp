// Test helper of the fusion rostests: regenerates a generated world from its seed (~seed, default 1: the world of
// test/data/sim_run.bag) and publishes its occupancy grid on `map` (latched, frame map; free 0, occupied 100,
// unknown -1), and map -> odom (static) from the first `ground_truth/pose`: a simulated run's odom frame starts at
// the robot's start pose.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <semantic_places/core/world_generator.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <string>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "world_map_publisher");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  int seed = 1;
  pnh.param("seed", seed, seed);
  semantic_places::World w;
  std::string error;
  if (seed < 0 ||
      !semantic_places::generateWorld(semantic_places::WorldConfig(), static_cast<uint64_t>(seed), &w, &error))
  {
    ROS_FATAL("world_map_publisher: ~seed %d: %s", seed, error.c_str());
    return 1;
  }
  nav_msgs::OccupancyGrid g;
  g.header.frame_id = "map";
  g.info.resolution = static_cast<float>(w.resolution);
  g.info.width = static_cast<uint32_t>(w.occupancy.cols);
  g.info.height = static_cast<uint32_t>(w.occupancy.rows);
  g.info.origin.position.x = w.origin_x;
  g.info.origin.position.y = w.origin_y;
  g.info.origin.orientation.w = 1.0;
  g.data.resize(static_cast<std::size_t>(g.info.width) * g.info.height);
  for (int r = 0; r < w.occupancy.rows; ++r)
  {
    for (int c = 0; c < w.occupancy.cols; ++c)
    {
      const uint8_t v = w.occupancy.at<uint8_t>(r, c);
      g.data[static_cast<std::size_t>(w.occupancy.rows - 1 - r) * g.info.width + static_cast<std::size_t>(c)] =
          v == semantic_places::OCCUPANCY_FREE ? 0 : (v == semantic_places::OCCUPANCY_OCCUPIED ? 100 : -1);
    }
  }
  ros::Publisher map_pub = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  g.header.stamp = ros::Time::now();
  map_pub.publish(g);
  tf2_ros::StaticTransformBroadcaster static_tf;
  bool sent = false;
  ros::Subscriber sub = nh.subscribe<geometry_msgs::PoseStamped>("ground_truth/pose", 10,
                                                                 [&](const geometry_msgs::PoseStamped::ConstPtr& p)
                                                                 {
                                                                   if (sent)
                                                                   {
                                                                     return;
                                                                   }
                                                                   sent = true;
                                                                   geometry_msgs::TransformStamped t;
                                                                   t.header.stamp = p->header.stamp;
                                                                   t.header.frame_id = "map";
                                                                   t.child_frame_id = "odom";
                                                                   t.transform.translation.x = p->pose.position.x;
                                                                   t.transform.translation.y = p->pose.position.y;
                                                                   t.transform.rotation = p->pose.orientation;
                                                                   static_tf.sendTransform(t);
                                                                 });
  ros::spin();
  return 0;
}
