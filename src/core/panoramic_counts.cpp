#include "semantic_places/core/panoramic_counts.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "semantic_places/core/scan_simulator.h"

namespace semantic_places
{
namespace
{
constexpr double TWO_PI = 6.283185307179586;

double wrap(double a)
{
  a = std::fmod(a + M_PI, TWO_PI);
  if (a < 0.0)
  {
    a += TWO_PI;
  }
  return a - M_PI;
}

/// Poisson count by Knuth's product of uniforms (portable: uniform01 draws only).
int poissonCount(std::mt19937_64* rng, double mean)
{
  if (!(mean > 0.0))
  {
    return 0;
  }
  const double limit = std::exp(-mean);
  int k = 0;
  double p = uniform01(rng);
  while (p > limit && k < 1000)
  {
    ++k;
    p *= uniform01(rng);
  }
  return k;
}

int indexOf(const std::vector<std::string>& types, const std::string& t)
{
  const auto it = std::find(types.begin(), types.end(), t);
  return it == types.end() ? -1 : static_cast<int>(it - types.begin());
}
}  // namespace

bool PanoramaConfig::validate(std::string* error) const
{
  if (images < 1)
  {
    *error = "images: must be >= 1";
    return false;
  }
  if (!(window > 0.0) || !std::isfinite(window))
  {
    *error = "window: must be finite and > 0 s";
    return false;
  }
  if (!(min_score >= 0.0 && min_score <= 1.0))
  {
    *error = "min_score: must be in [0, 1]";
    return false;
  }
  if (types.empty())
  {
    *error = "types: at least one object type is needed";
    return false;
  }
  std::set<std::string> seen;
  for (const auto& t : types)
  {
    if (t.empty() || !seen.insert(t).second)
    {
      *error = "types: empty or repeated type '" + t + "'";
      return false;
    }
  }
  return true;
}

const char* panoramaModeName(PanoramaConfig::Mode mode)
{
  return mode == PanoramaConfig::Mode::IMAGES ? "images" : "time_window";
}

bool parsePanoramaMode(const std::string& name, PanoramaConfig::Mode* mode)
{
  if (name == "images")
  {
    *mode = PanoramaConfig::Mode::IMAGES;
    return true;
  }
  if (name == "time_window")
  {
    *mode = PanoramaConfig::Mode::TIME_WINDOW;
    return true;
  }
  return false;
}

void PanoramaAccumulator::addFrame(double t, const std::vector<CountedDetection>& detections)
{
  if (!frames_.empty() && t < frames_.back().t)
  {
    frames_.clear();
    have_first_ = false;
  }
  if (!have_first_)
  {
    first_t_ = t;
    have_first_ = true;
  }
  Frame f;
  f.t = t;
  for (const CountedDetection& d : detections)
  {
    const int k = indexOf(config_.types, d.type);
    if (k >= 0 && d.score >= config_.min_score)
    {
      f.type_index.push_back(k);
    }
  }
  frames_.push_back(std::move(f));
  if (config_.mode == PanoramaConfig::Mode::IMAGES)
  {
    while (frames_.size() > static_cast<std::size_t>(config_.images))
    {
      frames_.pop_front();
    }
  }
  else
  {
    // Frames strictly older than t - window leave the window.
    while (!frames_.empty() && frames_.front().t < t - config_.window)
    {
      frames_.pop_front();
    }
  }
}

bool PanoramaAccumulator::ready() const
{
  if (frames_.empty())
  {
    return false;
  }
  if (config_.mode == PanoramaConfig::Mode::IMAGES)
  {
    return frames_.size() >= static_cast<std::size_t>(config_.images);
  }
  return frames_.back().t - first_t_ >= config_.window;
}

std::vector<float> PanoramaAccumulator::counts() const
{
  std::vector<float> c(config_.types.size(), 0.0f);
  for (const Frame& f : frames_)
  {
    for (const int k : f.type_index)
    {
      c[k] += 1.0f;
    }
  }
  return c;
}

std::vector<float> simulatePanorama(const World& world, const ExtrudedWorld& extruded, double x, double y, double theta,
                                    const PanoramaSimulation& sim, const std::vector<std::string>& types,
                                    std::mt19937_64* rng)
{
  std::vector<float> counts(types.size(), 0.0f);
  const CameraConfig& c = sim.camera;
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  const double cam_x = x + ct * sim.mount.x - st * sim.mount.y;
  const double cam_y = y + st * sim.mount.x + ct * sim.mount.y;
  std::vector<std::string> false_types = c.false_alarm_types;
  if (false_types.empty())
  {
    std::set<std::string> s;
    for (const WorldObject& o : world.objects)
    {
      s.insert(o.type);
    }
    false_types.assign(s.begin(), s.end());
  }
  // Visibility does not depend on the image; compute it once per object (range, elevation, line of sight).
  struct Visible
  {
    int type_index;
    double bearing;  // in the robot frame after the mount yaw
  };
  std::vector<Visible> visible;
  for (const WorldObject& o : world.objects)
  {
    const int k = indexOf(types, o.type);
    const double dx = o.x - cam_x;
    const double dy = o.y - cam_y;
    const double range = std::hypot(dx, dy);
    if (range < c.min_range || range > c.max_range)
    {
      continue;
    }
    const double elevation = std::atan2(o.z - sim.mount.z, range);
    if (std::fabs(elevation) > 0.5 * c.vertical_fov)
    {
      continue;
    }
    if (!extruded.lineOfSight(cam_x, cam_y, sim.mount.z, o.x, o.y, o.z, c.occlusion_tolerance))
    {
      continue;
    }
    visible.push_back({k, wrap(std::atan2(dy, dx) - theta - sim.mount.yaw)});
  }
  for (int img = 0; img < sim.images; ++img)
  {
    const double dir = wrap(img * TWO_PI / sim.images);
    for (const Visible& v : visible)
    {
      if (std::fabs(wrap(v.bearing - dir)) > 0.5 * c.fov)
      {
        continue;
      }
      const bool missed = rng != nullptr && uniform01(rng) < c.miss_rate;
      if (!missed && v.type_index >= 0)
      {
        counts[v.type_index] += 1.0f;
      }
    }
    if (rng == nullptr || false_types.empty())
    {
      continue;
    }
    const int n_false = poissonCount(rng, c.false_alarm_rate);
    for (int i = 0; i < n_false; ++i)
    {
      const int k = indexOf(types, false_types[static_cast<std::size_t>(uniform01(rng) * false_types.size())]);
      if (k >= 0)
      {
        counts[k] += 1.0f;
      }
    }
  }
  return counts;
}

}  // namespace semantic_places
