/**
 * @file laser_scan.cpp
 * @brief cleanScan(): the beam rules documented in laser_scan.h (laser_features.md "Max-range and invalid beams").
 */
#include "semantic_places/core/laser_scan.h"

#include <cmath>
#include <limits>

namespace semantic_places
{
namespace
{
constexpr double TWO_PI = 6.283185307179586476925286766559;

enum BeamState : uint8_t
{
  kReturn = 0,    // valid return (possibly clipped to L_max)
  kNoReturn = 1,  // +Inf or >= range_max: l = L_max
  kInvalid = 2    // NaN, -Inf, < range_min, <= 0: interpolated
};

bool fail(std::string* error, const std::string& message)
{
  if (error != nullptr)
  {
    *error = "cleanScan: " + message;
  }
  return false;
}

}  // namespace

bool cleanScan(const LaserScan& scan, const ScanPolicy& policy, CleanScan* out, std::string* error)
{
  if (out == nullptr)
  {
    return fail(error, "out is null");
  }
  const std::size_t n = scan.ranges.size();
  if (n == 0)
  {
    return fail(error, "the scan has no beams");
  }
  if (!std::isfinite(scan.angle_increment) || scan.angle_increment == 0.0)
  {
    return fail(error, "angle_increment must be finite and non-zero");
  }
  if (!std::isfinite(scan.angle_min))
  {
    return fail(error, "angle_min must be finite");
  }
  const double inc = std::fabs(scan.angle_increment);
  if (static_cast<double>(n - 1) * inc > TWO_PI + 0.5 * inc)
  {
    return fail(error, "the beams cover more than one turn");
  }
  if (!std::isfinite(scan.range_min) || scan.range_min < 0.0)
  {
    return fail(error, "range_min must be finite and >= 0");
  }
  if (std::isnan(scan.range_max) || !(scan.range_max > scan.range_min))
  {
    return fail(error, "range_max must be > range_min");
  }
  if (!std::isfinite(policy.max_range) || policy.max_range < 0.0)
  {
    return fail(error, "ScanPolicy::max_range must be finite and >= 0");
  }
  const double l_max = policy.max_range > 0.0 ? policy.max_range : scan.range_max;
  if (!std::isfinite(l_max) || !(l_max > scan.range_min) || !(l_max > 0.0))
  {
    return fail(error, "L_max must be finite and > range_min (set ScanPolicy::max_range when range_max is +Inf)");
  }

  out->ranges.resize(n);
  out->angles.resize(n);
  out->max_range.resize(n);
  out->max_range_value = l_max;
  out->angle_increment = inc;
  out->full_circle = static_cast<double>(n) * inc >= TWO_PI - 0.5 * inc;
  out->n_interpolated = 0;

  // Classify every beam in counter-clockwise order. The max_range buffer holds the BeamState first and is turned
  // into the 0/1 flags at the end.
  const bool reversed = scan.angle_increment < 0.0;
  std::size_t n_invalid = 0;
  for (std::size_t j = 0; j < n; ++j)
  {
    const std::size_t src = reversed ? n - 1 - j : j;
    out->angles[j] = scan.angle(src);
    if (j > 0 && !(out->angles[j] > out->angles[j - 1]))
    {
      return fail(error, "angle_increment is too small to give increasing angles");
    }
    const double r = static_cast<double>(scan.ranges[src]);
    uint8_t state = kReturn;
    double length = 0.0;
    if (std::isnan(r) || r == -std::numeric_limits<double>::infinity())
    {
      state = kInvalid;  // REP 117: NaN = invalid, -Inf = too close
    }
    else if (r >= scan.range_max)
    {
      state = kNoReturn;  // +Inf, or an older driver's range_max (or more)
      length = l_max;
    }
    else if (r < scan.range_min || r <= 0.0)
    {
      state = kInvalid;
    }
    else
    {
      length = r < l_max ? r : l_max;
      state = r < l_max ? kReturn : kNoReturn;  // a clipped return counts as a max-range beam
    }
    if (state == kInvalid)
    {
      ++n_invalid;
    }
    out->ranges[j] = length;
    out->max_range[j] = state;
  }
  if (n_invalid == n)
  {
    return fail(error, "no valid beam");
  }

  // Interpolate the invalid runs between their nearest non-invalid neighbours (by index).
  std::vector<uint8_t>& st = out->max_range;
  const auto fill = [&](std::size_t k, std::size_t left, std::size_t right, double t)
  {
    out->ranges[k] = out->ranges[left] + t * (out->ranges[right] - out->ranges[left]);
    st[k] = (st[left] == kNoReturn && st[right] == kNoReturn) ? kNoReturn : kReturn;
    if (st[k] == kNoReturn)
    {
      out->ranges[k] = l_max;
    }
  };
  if (n_invalid > 0)
  {
    if (out->full_circle)
    {
      std::size_t anchor = 0;
      while (st[anchor] == kInvalid)
      {
        ++anchor;
      }
      // Walk one turn from the anchor; a run of invalid beams always ends at a non-invalid beam.
      std::size_t q = 1;
      while (q < n)
      {
        const std::size_t i = (anchor + q) % n;
        if (st[i] != kInvalid)
        {
          ++q;
          continue;
        }
        std::size_t e = q;
        while (st[(anchor + e) % n] == kInvalid)
        {
          ++e;
        }
        const std::size_t left = (anchor + q - 1) % n;
        const std::size_t right = (anchor + e) % n;
        const double span = static_cast<double>(e - q + 1);
        for (std::size_t k = q; k < e; ++k)
        {
          fill((anchor + k) % n, left, right, static_cast<double>(k - q + 1) / span);
        }
        q = e;
      }
    }
    else
    {
      std::size_t i = 0;
      while (i < n)
      {
        if (st[i] != kInvalid)
        {
          ++i;
          continue;
        }
        std::size_t e = i;
        while (e < n && st[e] == kInvalid)
        {
          ++e;
        }
        const bool has_left = i > 0;
        const bool has_right = e < n;
        for (std::size_t k = i; k < e; ++k)
        {
          if (has_left && has_right)
          {
            fill(k, i - 1, e, static_cast<double>(k - i + 1) / static_cast<double>(e - i + 1));
          }
          else
          {
            const std::size_t src = has_left ? i - 1 : e;  // copy the nearest valid beam at the ends
            out->ranges[k] = out->ranges[src];
            st[k] = st[src];
          }
        }
        i = e;
      }
    }
  }
  for (std::size_t j = 0; j < n; ++j)
  {
    st[j] = st[j] == kNoReturn ? 1 : 0;
  }
  out->n_interpolated = n_invalid;
  return true;
}

}  // namespace semantic_places
