/**
 * @file bag_reader.h
 * @brief Reads sensor_msgs/LaserScan messages from a ROS 1 bag into core LaserScan values.
 */
#ifndef SEMANTIC_PLACES_ROS_BAG_READER_H
#define SEMANTIC_PLACES_ROS_BAG_READER_H

#include <semantic_places/core/laser_scan.h>

#include <array>
#include <optional>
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
  /// The odom_frame -> base_frame pose (x, y, yaw) at the scan stamp, linearly interpolated between the two
  /// neighbouring /tf transforms (as tf2 does); empty when the bag has no such transform around the stamp.
  std::optional<std::array<double, 3>> odom;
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

/**
 * Fills StampedScan::odom of each scan from the bag's /tf transforms with parent @p odom_frame and child
 * @p base_frame (a direct transform, as simulate_run and most robot drivers publish it). Scans outside the span of
 * those transforms keep no odom. Returns the number of scans that got one, or -1 with a message naming the file.
 */
long readOdometryFromBag(const std::string& path, const std::string& odom_frame, const std::string& base_frame,
                         std::vector<StampedScan>* scans, std::string* error);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_ROS_BAG_READER_H
