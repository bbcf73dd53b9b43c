/**
 * @file door_scene.cpp
 * @brief Ray-cast synthetic doorway scenes (door_scene.h).
 */
#include "semantic_places/core/door_scene.h"

#include <cmath>
#include <limits>
#include <random>

namespace semantic_places
{
namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();

struct Ray
{
  Eigen::Vector3d o;
  Eigen::Vector3d d;  ///< optical z component along forward is 1, so t is the optical depth
};

/// Nearest t > 0 where the ray meets the plane coordinate axis == value, with the hit accepted by ok().
template <typename Ok>
void plane(const Ray& r, int axis, double value, Ok ok, double* best)
{
  if (std::fabs(r.d[axis]) < 1e-12)
  {
    return;
  }
  const double t = (value - r.o[axis]) / r.d[axis];
  if (t > 1e-6 && t < *best && ok(r.o + t * r.d))
  {
    *best = t;
  }
}

/// A vertical rectangle over the floor segment (a, b), heights [0, h].
void verticalRect(const Ray& r, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double h, double* best)
{
  const Eigen::Vector2d e = b - a;
  const double den = r.d.x() * e.y() - r.d.y() * e.x();
  if (std::fabs(den) < 1e-12)
  {
    return;
  }
  const Eigen::Vector2d w(a.x() - r.o.x(), a.y() - r.o.y());
  const double t = (w.x() * e.y() - w.y() * e.x()) / den;
  const double s = (w.x() * r.d.y() - w.y() * r.d.x()) / den;
  if (t > 1e-6 && t < *best && s >= 0.0 && s <= 1.0)
  {
    const double z = r.o.z() + t * r.d.z();
    if (z >= 0.0 && z <= h)
    {
      *best = t;
    }
  }
}

void box(const Ray& r, const SceneBox& b, double* best)
{
  double t0 = 0.0, t1 = INF;
  const double lo[3] = {b.x0, b.y0, 0.0};
  const double hi[3] = {b.x1, b.y1, b.height};
  for (int k = 0; k < 3; ++k)
  {
    if (std::fabs(r.d[k]) < 1e-12)
    {
      if (r.o[k] < lo[k] || r.o[k] > hi[k])
      {
        return;
      }
      continue;
    }
    double a = (lo[k] - r.o[k]) / r.d[k];
    double c = (hi[k] - r.o[k]) / r.d[k];
    if (a > c)
    {
      std::swap(a, c);
    }
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  if (t0 <= t1 && t0 > 1e-6 && t0 < *best)
  {
    *best = t0;
  }
}

}  // namespace

DoorSceneFrame renderDoorScene(const DoorScene& s)
{
  DoorSceneFrame out;
  out.cloud.width = s.image_width;
  out.cloud.height = s.image_height;
  out.cloud.xyz.assign(3 * static_cast<std::size_t>(s.image_width) * s.image_height,
                       std::numeric_limits<float>::quiet_NaN());
  const Eigen::Vector3d forward(-std::sin(s.yaw), std::cos(s.yaw), 0.0);
  const Eigen::Vector3d right(std::cos(s.yaw), std::sin(s.yaw), 0.0);
  const Eigen::Vector3d up(0.0, 0.0, 1.0);
  const Eigen::Vector3d cam(s.camera_x, s.camera_y, s.camera_height);
  auto optical = [&](const Eigen::Vector3d& p)
  {
    const Eigen::Vector3d rel = p - cam;
    return Eigen::Vector3d(rel.dot(right), -rel.dot(up), rel.dot(forward));
  };
  const double hw = 0.5 * s.width;
  const double half_len = 0.5 * s.wall_length;
  const double t_wall = s.wall_thickness;
  const double back = t_wall + s.room_depth;
  out.centre = optical(Eigen::Vector3d(0.0, 0.5 * t_wall, 0.0));
  const Eigen::Vector3d ja = optical(Eigen::Vector3d(-hw, 0.5 * t_wall, 0.0));
  const Eigen::Vector3d jb = optical(Eigen::Vector3d(hw, 0.5 * t_wall, 0.0));
  out.left_edge = ja.x() <= jb.x() ? ja : jb;
  out.right_edge = ja.x() <= jb.x() ? jb : ja;
  // Leaf rectangle for open / half-open doors.
  const bool swinging = s.has_door && s.state != DetectedDoorState::CLOSED;
  const double side = s.swing_towards_camera ? -1.0 : 1.0;
  const Eigen::Vector2d hinge(s.hinge_side * hw, s.swing_towards_camera ? 0.0 : t_wall);
  const Eigen::Vector2d tip =
      hinge + s.width * Eigen::Vector2d(-s.hinge_side * std::cos(s.leaf_angle), side * std::sin(s.leaf_angle));
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double fb = 580.0 * 0.075;  // disparity model: z = f b / d, d in 1/8 px steps
  for (int v = 0; v < s.image_height; ++v)
  {
    for (int u = 0; u < s.image_width; ++u)
    {
      const double dx = (u - s.cx) / s.fx;
      const double dy = (v - s.cy) / s.fy;
      Ray r{cam, right * dx - up * dy + forward};
      double best = INF;
      plane(
          r, 2, 0.0, [&](const Eigen::Vector3d&) { return true; }, &best);
      plane(
          r, 2, s.wall_height, [&](const Eigen::Vector3d&) { return true; }, &best);
      plane(
          r, 1, 0.0,
          [&](const Eigen::Vector3d& p)
          {
            if (std::fabs(p.x()) > half_len || p.z() < 0.0 || p.z() > s.wall_height)
              return false;
            return !(s.has_door && std::fabs(p.x()) < hw && p.z() < s.door_height);
          },
          &best);
      plane(
          r, 1, back, [&](const Eigen::Vector3d& p) { return std::fabs(p.x()) <= half_len; }, &best);
      if (s.has_door)
      {
        for (double jx : {-hw, hw})
        {
          plane(
              r, 0, jx,
              [&](const Eigen::Vector3d& p)
              { return p.y() >= 0.0 && p.y() <= t_wall && p.z() >= 0.0 && p.z() <= s.door_height; },
              &best);
        }
        plane(
            r, 2, s.door_height,
            [&](const Eigen::Vector3d& p) { return std::fabs(p.x()) <= hw && p.y() >= 0.0 && p.y() <= t_wall; }, &best);
        if (s.state == DetectedDoorState::CLOSED)
        {
          plane(
              r, 1, s.leaf_setback,
              [&](const Eigen::Vector3d& p)
              { return std::fabs(p.x()) <= hw && p.z() >= 0.0 && p.z() <= s.door_height; },
              &best);
        }
        else if (swinging)
        {
          verticalRect(r, hinge, tip, s.door_height, &best);
        }
      }
      for (const SceneBox& b : s.boxes)
      {
        box(r, b, &best);
      }
      if (!std::isfinite(best))
      {
        continue;
      }
      double z = best;
      if (s.noise_coefficient > 0.0)
      {
        z += s.noise_coefficient * z * z * gauss(rng);
      }
      if (s.quantise && z > 0.0)
      {
        const double d = std::round(8.0 * fb / z) / 8.0;
        z = d > 0.0 ? fb / d : z;
      }
      if (s.dropout > 0.0 && uni(rng) < s.dropout)
      {
        continue;
      }
      if (!(z >= s.min_depth && z <= s.max_depth))
      {
        continue;
      }
      out.cloud.set(u, v, static_cast<float>(dx * z), static_cast<float>(dy * z), static_cast<float>(z));
    }
  }
  return out;
}

}  // namespace semantic_places
