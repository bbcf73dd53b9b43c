// The semantic_localization node: loads the semantic_places/SemanticLocalization nodelet in-process (as
// place_classifier_node does), so the node and the nodelet are the same class with the same topics and parameters.
// A drop-in for amcl: `rosrun semantic_places semantic_localization_node scan:=/base_scan _map_file:=map.yaml`.
#include <nodelet/loader.h>
#include <ros/ros.h>

#include <string>

int main(int argc, char** argv)
{
  ros::init(argc, argv, "semantic_localization");
  nodelet::Loader loader;
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string nodelet_argv(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), "semantic_places/SemanticLocalization", remappings, nodelet_argv))
  {
    ROS_FATAL(
        "cannot load the semantic_places/SemanticLocalization nodelet (is the package's devel or install space "
        "sourced?)");
    return 1;
  }
  ros::spin();
  return 0;
}
