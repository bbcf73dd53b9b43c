/**
 * @file bag_reader.h
 * @brief Reads sensor_msgs/LaserScan messages from a ROS 1 bag into core LaserScan values.
 */
#ifndef SEMANTIC_PLACES_ROS_BAG_READER_H
#define SEMANTIC_PLACES_ROS_BAG_READER_H

#include <semantic_places/core/laser_scan.h>

#include <string>
#include <vector>

namespace semantic_places
{
/// One scan read from a bag, with its header stamp (s) and frame.
struct StampedScan
{
  double stamp = 0.0;
  std::string frame_id;
  LaserScan scan;
};

/**
 * Reads every sensor_msgs/LaserScan on @p topic (or on any topic of that type when @p topic is empty), in bag
 * order. Returns false with a message naming the file when the bag cannot be opened or read, or holds no scan.
 */
bool readScansFromBag(const std::string& path, const std::string& topic, std::vector<StampedScan>* scans,
                      std::string* error);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_ROS_BAG_READER_H
