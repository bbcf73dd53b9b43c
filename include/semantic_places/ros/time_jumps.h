/**
 * @file time_jumps.h
 * @brief ROS side of the time-jump handling shared by the nodelets (core/time_jump_detector.h): the two
 *        parameters and the tf2 buffer clean-up after time went back.
 */
#ifndef SEMANTIC_PLACES_ROS_TIME_JUMPS_H
#define SEMANTIC_PLACES_ROS_TIME_JUMPS_H

#include <geometry_msgs/TransformStamped.h>
#include <ros/node_handle.h>
#include <ros/time.h>
#include <semantic_places/core/time_jump_detector.h>
#include <tf2/exceptions.h>
#include <tf2_ros/buffer.h>

#include <string>

namespace semantic_places
{
/**
 * Reads ~time_jump_tolerance (s, default 1.0) and ~max_future (s, default 10.0) from the private handle into
 * *config; false with a message naming the parameter in *error when a value is not finite and > 0.
 */
inline bool readTimeJumpConfig(const ros::NodeHandle& pnh, TimeJumpConfig* config, std::string* error)
{
  pnh.param("time_jump_tolerance", config->jump_tolerance, config->jump_tolerance);
  pnh.param("max_future", config->max_future, config->max_future);
  return config->validate(error);
}

/// ros::Time::now() in seconds; 0 when the clock is not valid yet (sim time before the first /clock message).
inline double clockSeconds()
{
  return ros::Time::isValid() ? ros::Time::now().toSec() : 0.0;
}

/**
 * After time jumped back to stamp: clears *buffer (tf2_ros::Buffer::clear(), the static transforms too) when it
 * still holds target <- source data newer than stamp + tolerance, i.e. the old run's. Under /use_sim_time
 * tf2_ros::TransformListener has usually cleared it already when /clock went back (and may already hold the new
 * run's first transforms, which are kept); with wall time and looping stamps it never does, and the old data would
 * make tf2 refuse every new transform (TF_OLD_DATA) for most of the loop. @return true when cleared.
 */
inline bool clearStaleTf(tf2_ros::Buffer* buffer, const std::string& target, const std::string& source,
                         const ros::Time& stamp, double tolerance)
{
  if (buffer == nullptr)
  {
    return false;
  }
  try
  {
    const geometry_msgs::TransformStamped t = buffer->lookupTransform(target, source, ros::Time(0));
    if (t.header.stamp.toSec() > stamp.toSec() + tolerance)
    {
      buffer->clear();
      return true;
    }
  }
  catch (const tf2::TransformException&)
  {
    // no data for the pair: nothing of the old run to remove
  }
  return false;
}

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_ROS_TIME_JUMPS_H
