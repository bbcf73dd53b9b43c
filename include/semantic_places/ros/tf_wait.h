/**
 * @file tf_wait.h
 * @brief A tf2 lookup that waits for its transform at most a timeout in ROS time AND in wall time.
 *
 * tf2_ros::Buffer::lookupTransform(target, source, stamp, timeout) waits in ROS time only: once a simulated clock
 * stops (bag paused or ended) it never returns, and the blocked callback holds the nodelet's queue (its services,
 * and an unload, with it). Found by test/rostest/soak.test in the SemanticFusion nodelet; shared by every nodelet
 * that waits for tf in a callback.
 */
#ifndef SEMANTIC_PLACES_ROS_TF_WAIT_H
#define SEMANTIC_PLACES_ROS_TF_WAIT_H

#include <geometry_msgs/TransformStamped.h>
#include <ros/duration.h>
#include <ros/time.h>
#include <tf2/exceptions.h>
#include <tf2_ros/buffer.h>

#include <string>

namespace semantic_places
{
/**
 * Looks up target <- source at stamp, polling every millisecond for at most timeout_s seconds of ROS time and of
 * wall time, whichever ends first, then tries once more. Throws tf2::TransformException like lookupTransform().
 */
inline geometry_msgs::TransformStamped lookupTransformBounded(const tf2_ros::Buffer& buffer, const std::string& target,
                                                              const std::string& source, const ros::Time& stamp,
                                                              double timeout_s)
{
  const ros::Time until = ros::Time::now() + ros::Duration(timeout_s);
  const ros::WallTime wall_until = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (!buffer.canTransform(target, source, stamp) && ros::Time::now() < until && ros::WallTime::now() < wall_until)
  {
    ros::WallDuration(0.001).sleep();
  }
  return buffer.lookupTransform(target, source, stamp);
}

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_ROS_TF_WAIT_H
