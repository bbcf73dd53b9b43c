/**
 * @file scan_conversion.h
 * @brief sensor_msgs/LaserScan to the core LaserScan, copied field by field exactly as bag_reader.cpp does, so a
 *        nodelet sees the same numbers as the offline `evaluate --bag`.
 */
#ifndef SEMANTIC_PLACES_ROS_SCAN_CONVERSION_H
#define SEMANTIC_PLACES_ROS_SCAN_CONVERSION_H

#include <semantic_places/core/laser_scan.h>
#include <sensor_msgs/LaserScan.h>

namespace semantic_places
{
/// Copies the geometry and the ranges of @p msg into @p out (intensities and timing fields are not used).
inline void fromRosScan(const sensor_msgs::LaserScan& msg, LaserScan* out)
{
  out->angle_min = msg.angle_min;
  out->angle_increment = msg.angle_increment;
  out->range_min = msg.range_min;
  out->range_max = msg.range_max;
  out->ranges = msg.ranges;
}

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_ROS_SCAN_CONVERSION_H
