// libFuzzer harness: cleanScan() and LaserFeatureExtractor::extract() on arbitrary scans (laser_scan.h,
// laser_features.h): NaN / Inf / negative ranges, zero, negative or non-finite increments, inconsistent limits,
// empty and very large beam counts, and CleanScans that break the documented invariants.
//
// Input: byte 0 = mode bits (bit 0-1 extractor, bit 2 feed a raw CleanScan, bit 3 repeat the ranges to a beam count,
// bit 4 full_circle of a raw CleanScan); then angle_min, angle_increment, range_min, range_max, ScanPolicy::max_range
// as raw doubles; in repeat mode a uint32 beam count (modulo MAX_BEAMS + 1); the rest is float32 ranges.
// Checked: no crash or sanitizer report, every success obeys the contract (CleanScan invariants, finite features),
// and a scan that passes the beam rules gives features unless one would not be finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_common.h"
#include "semantic_places/core/laser_features.h"
#include "semantic_places/core/laser_scan.h"

namespace
{
using semantic_places::CleanScan;
using semantic_places::FeatureConfig;
using semantic_places::LaserFeatureExtractor;
using semantic_places::LaserScan;
using semantic_places::ScanPolicy;
using semantic_places::fuzz::ByteReader;
using semantic_places::fuzz::invariantFailed;

/// Larger than any real scanner (simulate_run accepts up to 100000 beams).
constexpr uint32_t MAX_BEAMS = 131072;

const LaserFeatureExtractor& extractor(int which)
{
  static const LaserFeatureExtractor reference;
  static const LaserFeatureExtractor raw_counts = []
  {
    FeatureConfig c;
    c.normalise_counts = false;
    c.include_max_range_fraction = false;
    c.fourier_count = 3;
    c.fourier_samples = 8;
    c.cut_count = 2;
    c.gap_count = 1;
    c.rel_gap_count = 3;
    return LaserFeatureExtractor(c);
  }();
  return which == 1 ? raw_counts : reference;
}

void checkFeatures(const std::vector<float>& f)
{
  for (std::size_t i = 0; i < f.size(); ++i)
  {
    if (!std::isfinite(f[i]))
    {
      invariantFailed("feature " + std::to_string(i) + " is not finite");
    }
  }
}

void checkClean(const CleanScan& c)
{
  if (c.ranges.size() != c.angles.size() || c.ranges.size() != c.max_range.size() || c.ranges.empty())
  {
    invariantFailed("CleanScan sizes differ or are 0");
  }
  for (std::size_t i = 0; i < c.size(); ++i)
  {
    if (!std::isfinite(c.ranges[i]) || !(c.ranges[i] > 0.0) || c.ranges[i] > c.max_range_value)
    {
      invariantFailed("CleanScan range " + std::to_string(i) + " outside (0, L_max]");
    }
    if (!std::isfinite(c.angles[i]) || (i > 0 && !(c.angles[i] > c.angles[i - 1])))
    {
      invariantFailed("CleanScan angles not finite and increasing at " + std::to_string(i));
    }
  }
  if (!(c.angle_increment > 0.0) || !std::isfinite(c.angle_increment))
  {
    invariantFailed("CleanScan increment not > 0");
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size)
{
  ByteReader in(data, size);
  const uint8_t mode = in.take<uint8_t>();
  LaserScan scan;
  scan.angle_min = in.take<double>();
  scan.angle_increment = in.take<double>();
  scan.range_min = in.take<double>();
  scan.range_max = in.take<double>();
  ScanPolicy policy;
  policy.max_range = in.take<double>();
  uint32_t beams = 0;
  if ((mode & 8) != 0)
  {
    beams = in.take<uint32_t>() % (MAX_BEAMS + 1);
  }
  std::vector<float> ranges(in.remaining() / sizeof(float));
  for (float& r : ranges)
  {
    r = in.take<float>();
  }
  if ((mode & 8) != 0)
  {
    scan.ranges.resize(beams);
    for (uint32_t i = 0; i < beams; ++i)
    {
      scan.ranges[i] = ranges.empty() ? 1.0f : ranges[i % ranges.size()];
    }
  }
  else
  {
    scan.ranges = ranges;
  }

  const LaserFeatureExtractor& fx = extractor(mode & 3);
  std::vector<float> features(fx.size());
  std::string error;
  if ((mode & 4) != 0)
  {
    // A CleanScan straight from the input: extract() must check the invariants itself.
    CleanScan c;
    c.max_range_value = policy.max_range;
    c.angle_increment = scan.angle_increment;
    c.full_circle = (mode & 16) != 0;
    for (std::size_t i = 0; i < scan.ranges.size(); ++i)
    {
      c.ranges.push_back(static_cast<double>(scan.ranges[i]));
      c.angles.push_back(scan.angle(i));
      c.max_range.push_back(static_cast<uint8_t>(i % 3 == 0));
    }
    if (fx.extract(c, features.data(), &error))
    {
      checkFeatures(features);
    }
    return 0;
  }
  CleanScan clean;
  const bool cleaned = semantic_places::cleanScan(scan, policy, &clean, &error);
  if (cleaned)
  {
    checkClean(clean);
  }
  const bool ok = fx.extract(scan, policy, features.data(), &error);
  // extract() may refuse a scan that passed the beam rules only because a feature would not be finite as a float
  // (moments that underflow for ranges of 1e-30 m, squares that overflow for L_max = 1e306 m): the scan is then
  // skipped like a bad one. Any other disagreement is a bug.
  if ((ok && !cleaned) || (cleaned && !ok && error.find("is not finite") == std::string::npos))
  {
    invariantFailed("extract(LaserScan) and cleanScan() disagree: " + error);
  }
  if (ok)
  {
    checkFeatures(features);
  }
  return 0;
}
