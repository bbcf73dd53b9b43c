/**
 * @file laser_scan.h
 * @brief ROS-free laser scan type and the documented rules for invalid and no-return beams.
 *
 * Beam rules (applied identically to real scans and to the ray-cast simulator used for training,
 * see ../shared/reference/laser_features.md "Max-range and invalid beams" and REP 117):
 *  - a return r is valid when it is finite and range_min <= r < range_max;
 *  - "no return" is +Inf, or r >= range_max (older drivers write range_max or more): l = L_max;
 *  - a valid return longer than L_max is clipped to L_max and also counts as a max-range beam
 *    (so a robot whose scanner reaches 80 m looks like the 'L_max' scanner the model was trained for);
 *  - invalid is NaN, -Inf, or r < range_min (Hokuyo error codes are 0..0.02 m), and also r <= 0
 *    when range_min is 0 (a zero-length beam is an error code, and every clean length is > 0): the
 *    beam is interpolated linearly (by index) between its nearest valid neighbours; cyclically on a
 *    full 360-degree scan, by copying the nearest valid beam at the ends of a partial scan.
 *    "Valid neighbour" means any beam that is not invalid, so no-return beams (L_max) take part; an
 *    interpolated beam is a max-range beam only when both its neighbours are (or, at the ends of a
 *    partial scan, when the copied beam is);
 *  - a scan with no valid beam (after the rules above: every beam invalid, so nothing to interpolate
 *    from) yields no feature vector (an error). A scan of only no-return beams is kept: it is a circle
 *    of radius L_max, exactly what the simulator produces in open space.
 * Geometry rules: angle_increment must be finite and non-zero; a negative increment is handled by
 * reversing the beam order so that angles always increase (counter-clockwise, REP 103).
 * The scan is a full circle (cyclic indices) when M * |angle_increment| >= 2 pi - |angle_increment| / 2
 * (e.g. 360 beams at 1 deg); it must not cover more than one turn: (M - 1) * |angle_increment| may
 * exceed 2 pi by at most half a step (so 361 beams at 1 deg, first and last beam equal, are accepted).
 * Limits: angle_min finite; range_min finite and >= 0; range_max > range_min (+Inf allowed when
 * ScanPolicy::max_range is set); L_max finite and > range_min. L_max above range_max is accepted
 * (no-return beams then read L_max, farther than the scanner can measure); the caller should warn.
 */
#ifndef SEMANTIC_PLACES_CORE_LASER_SCAN_H
#define SEMANTIC_PLACES_CORE_LASER_SCAN_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace semantic_places
{
/// A planar laser scan as recorded (metres, radians, beam i at angle_min + i * angle_increment).
struct LaserScan
{
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
  std::vector<float> ranges;

  std::size_t size() const
  {
    return ranges.size();
  }
  double angle(std::size_t i) const
  {
    return angle_min + static_cast<double>(i) * angle_increment;
  }
};

/// How raw beams are turned into the clean scan the features see.
struct ScanPolicy
{
  /// L_max in metres: no-return beams get this length and longer returns are clipped to it.
  /// 0 means "use the scan's range_max". Must match the simulator used for training.
  double max_range = 0.0;
};

/// A scan after the beam rules: every beam has a finite length in (0, max_range].
struct CleanScan
{
  std::vector<double> ranges;      ///< l_i, metres, all finite and > 0
  std::vector<double> angles;      ///< phi_i, radians, strictly increasing
  std::vector<uint8_t> max_range;  ///< 1 where the beam is a no-return / clipped beam (l_i == L_max)
  double max_range_value = 0.0;    ///< L_max used, metres
  double angle_increment = 0.0;    ///< > 0, radians
  bool full_circle = false;        ///< the beams cover 360 degrees, so indices are cyclic
  std::size_t n_interpolated = 0;  ///< how many invalid beams were interpolated

  std::size_t size() const
  {
    return ranges.size();
  }
};

/**
 * Applies the beam rules above.
 * @return false with a reason in *error when the scan geometry is unusable (zero/non-finite
 *         increment, no beams, bad limits) or no beam is valid; *out is then left unspecified.
 */
bool cleanScan(const LaserScan& scan, const ScanPolicy& policy, CleanScan* out, std::string* error);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_LASER_SCAN_H
