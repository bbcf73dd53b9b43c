/**
 * @file door_scene.h
 * @brief Synthetic depth frames of a wall with a doorway (closed, open or half-open leaf) for tests and benchmarks.
 *
 * Scene frame (m): floor z = 0, the wall's front face is the plane y = 0 facing the camera (y < 0), the wall is
 * wall_thickness thick, the opening spans |x| <= width / 2 up to door_height with the lintel above, and the room
 * behind ends at a back wall at y = wall_thickness + room_depth. A closed leaf is a plane at y = leaf_setback; an
 * open or half-open leaf is a rectangle hinged at the jamb x = hinge_side * width / 2 on the wall's back face
 * (y = wall_thickness), rotated by leaf_angle into the room behind, or on the front face into the camera's side
 * (swing_towards_camera). Optional extras: boxes standing on the floor (occluders, cabinets) and no opening at all.
 *
 * The camera is level at (camera_x, camera_y, camera_height); it looks along (-sin yaw, cos yaw, 0): yaw 0 faces the
 * wall (+y), positive yaw turns it counter-clockwise (towards -x). Kinect noise (optional, deterministic for the seed):
 * axial sigma_z = noise_coefficient z^2 (Khoshelham & Oude Elberink, Sensors 12(2), 2012: 1.425e-3 z^2), disparity
 * quantisation to 1/8 px of a 580 px, 7.5 cm baseline sensor (z = f b / d), random dropout, and no return beyond
 * max_depth or below min_depth.
 */
#ifndef SEMANTIC_PLACES_CORE_DOOR_SCENE_H
#define SEMANTIC_PLACES_CORE_DOOR_SCENE_H

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "semantic_places/core/door_detector.h"

namespace semantic_places
{
/// An axis-aligned box on the floor (scene frame).
struct SceneBox
{
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;  ///< footprint
  double height = 1.0;
};

/// The scene and the camera (see the file comment).
struct DoorScene
{
  bool has_door = true;
  double width = 0.9;
  double door_height = 2.05;
  double wall_height = 2.8;
  double wall_thickness = 0.15;
  double room_depth = 4.0;
  DetectedDoorState state = DetectedDoorState::CLOSED;
  double leaf_setback = 0.05;  ///< closed leaf
  double leaf_angle = 0.0;     ///< rad from closed (open: pi / 2)
  int hinge_side = 1;          ///< +1 hinge at x = +width / 2, -1 at -width / 2
  bool swing_towards_camera = false;
  double wall_length = 8.0;  ///< the wall spans |x| <= wall_length / 2 (beyond: open space, no return)
  std::vector<SceneBox> boxes;

  // Camera.
  double camera_x = 0.0;
  double camera_y = -3.0;
  double camera_height = 1.0;
  double yaw = 0.0;  ///< rad, rotation of the viewing direction about z (0 = looking along +y)
  int image_width = 320;
  int image_height = 240;
  double fx = 285.0, fy = 285.0, cx = 159.5, cy = 119.5;
  double min_depth = 0.5;
  double max_depth = 4.5;

  // Noise.
  double noise_coefficient = 0.0;  ///< 0: exact depth
  bool quantise = false;
  double dropout = 0.0;
  std::uint64_t seed = 1;
};

/// Rendered frame with the true door in the camera's optical frame.
struct DoorSceneFrame
{
  OrganizedCloud cloud;
  /// Middle of the opening (x = 0, y = wall_thickness / 2, like doors.yaml) at floor height, optical frame; the
  /// edges likewise at x = -+width / 2.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d left_edge = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_edge = Eigen::Vector3d::Zero();
};

/// Ray-casts the scene (deterministic for scene.seed).
DoorSceneFrame renderDoorScene(const DoorScene& scene);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_DOOR_SCENE_H
