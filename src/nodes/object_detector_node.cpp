// The object_detector node: loads the semantic_places/ObjectDetector nodelet in-process (as pointcloud_to_laserscan's
// node does), so the node and the nodelet are the same class with the same topics and parameters.
#include <nodelet/loader.h>
#include <ros/ros.h>

#include <string>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "object_detector");
  nodelet::Loader loader;
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string nodelet_argv(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), "semantic_places/ObjectDetector", remappings, nodelet_argv))
  {
    ROS_FATAL(
        "cannot load the semantic_places/ObjectDetector nodelet (is the package's devel or install space sourced?)");
    return 1;
  }
  ros::spin();
  return 0;
}
