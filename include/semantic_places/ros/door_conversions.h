/**
 * @file door_conversions.h
 * @brief Header-only glue between ROS messages and the door detector: a zero-copy CloudView of a PointCloud2, and
 *        detected doors as semantic_places/DoorDetection messages.
 */
#ifndef SEMANTIC_PLACES_ROS_DOOR_CONVERSIONS_H
#define SEMANTIC_PLACES_ROS_DOOR_CONVERSIONS_H

#include <semantic_places/DoorDetection.h>
#include <semantic_places/core/door_detector.h>
#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

namespace semantic_places
{
/**
 * A view of an organized PointCloud2 with float32 fields x, y, z (no copy; valid while the message lives).
 * @return false with the problem in *error (unorganized, a field missing or not float32, sizes inconsistent).
 */
inline bool cloudViewOf(const sensor_msgs::PointCloud2& msg, CloudView* view, std::string* error)
{
  if (msg.height <= 1)
  {
    *error = "cloud is not organized (height " + std::to_string(msg.height) + ")";
    return false;
  }
  std::size_t offsets[3] = {0, 0, 0};
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
  {
    bool found = false;
    for (const sensor_msgs::PointField& f : msg.fields)
    {
      if (f.name == names[k])
      {
        if (f.datatype != sensor_msgs::PointField::FLOAT32 || f.count != 1)
        {
          *error = std::string("field ") + names[k] + " is not one float32";
          return false;
        }
        offsets[k] = f.offset;
        found = true;
      }
    }
    if (!found)
    {
      *error = std::string("no field ") + names[k];
      return false;
    }
  }
  CloudView v;
  v.data = msg.data.data();
  v.width = static_cast<int>(msg.width);
  v.height = static_cast<int>(msg.height);
  v.point_step = msg.point_step;
  v.row_step = msg.row_step;
  v.x_offset = offsets[0];
  v.y_offset = offsets[1];
  v.z_offset = offsets[2];
  v.big_endian = msg.is_bigendian != 0;
  if (!v.valid(msg.data.size(), error))
  {
    return false;
  }
  *view = v;
  return true;
}

/**
 * A detected door (optical frame) as a DoorDetection message in a frame T (target <- optical): the pose's x axis is
 * the wall normal towards the sensor, z up (the target's z when T keeps gravity along z, as for map / odom /
 * base_link; the optical frame's -y otherwise), origin the centre at floor height.
 */
inline DoorDetection toDoorDetectionMsg(const DetectedDoor& d, const Eigen::Isometry3d& T, bool target_is_optical)
{
  DoorDetection m;
  const Eigen::Vector3d c = T * d.centre;
  Eigen::Vector3d up = target_is_optical ? Eigen::Vector3d(0.0, -1.0, 0.0) : Eigen::Vector3d(0.0, 0.0, 1.0);
  Eigen::Vector3d x = T.linear() * d.normal;
  x -= x.dot(up) * up;
  if (x.norm() < 1e-9)
  {
    x = T.linear() * d.normal;
  }
  x.normalize();
  const Eigen::Vector3d y = up.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = up;
  const Eigen::Quaterniond q(R);
  m.pose.position.x = c.x();
  m.pose.position.y = c.y();
  m.pose.position.z = c.z();
  m.pose.orientation.x = q.x();
  m.pose.orientation.y = q.y();
  m.pose.orientation.z = q.z();
  m.pose.orientation.w = q.w();
  m.width = static_cast<float>(d.width);
  m.height = static_cast<float>(d.height);
  m.state = static_cast<std::uint8_t>(d.state);
  m.confidence = static_cast<float>(d.confidence);
  const Eigen::Vector3d l = T * d.left_edge;
  const Eigen::Vector3d r = T * d.right_edge;
  m.left_edge.x = l.x();
  m.left_edge.y = l.y();
  m.left_edge.z = l.z();
  m.right_edge.x = r.x();
  m.right_edge.y = r.y();
  m.right_edge.z = r.z();
  return m;
}

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_ROS_DOOR_CONVERSIONS_H
