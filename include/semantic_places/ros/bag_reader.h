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
  /// Ground-truth place (semantic_places/PlaceClassification on the label topic, same stamp), or "unlabelled".
  std::string label = "unlabelled";
};

/**
 * Reads every sensor_msgs/LaserScan on @p topic (or on any topic of that type when @p topic is empty), in bag
 * order. When @p label_topic is not empty, each scan takes the ground-truth class of the
 * semantic_places/PlaceClassification on that topic with the same header stamp (as simulate_run records it on
 * /ground_truth/place; the class is class_names[raw_label]). Returns false with a message naming the file when the
 * bag cannot be opened or read, or holds no scan.
 */
bool readScansFromBag(const std::string& path, const std::string& topic, std::vector<StampedScan>* scans,
                      std::string* error, const std::string& label_topic = "");

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_ROS_BAG_READER_H
