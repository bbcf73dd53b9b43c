#include "semantic_places/core/scan_simulator.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace semantic_places
{
namespace
{
constexpr double PI = 3.14159265358979323846;
constexpr double TWO_PI = 2.0 * PI;
constexpr double INF = std::numeric_limits<double>::infinity();
/// Every point of a cell is within sqrt(2)/2 of its centre, so D - sqrt(2) is a safe step from anywhere in it.
constexpr double SQRT2 = 1.4142135623730951;
/// Below this safe step (cells) the exact traversal is cheaper than another distance look-up.
constexpr double SPHERE_MIN_STEP = 1.0;
/// Cells walked exactly before the distance transform is consulted again.
constexpr int DDA_CELLS = 3;

bool clipSlab(double p, double d, double size, double* t_enter, double* t_exit)
{
  if (d == 0.0)
  {
    return p >= 0.0 && p < size;
  }
  double a = (0.0 - p) / d;
  double b = (size - p) / d;
  if (a > b)
  {
    std::swap(a, b);
  }
  *t_enter = std::max(*t_enter, a);
  *t_exit = std::min(*t_exit, b);
  return *t_enter < *t_exit;
}
}  // namespace

double uniform01(std::mt19937_64* rng)
{
  return static_cast<double>((*rng)() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}

uint64_t uniformIndex(std::mt19937_64* rng, uint64_t n)
{
  // Reject the top partial block so every residue is equally likely.
  const uint64_t limit = std::numeric_limits<uint64_t>::max() - std::numeric_limits<uint64_t>::max() % n;
  uint64_t x = (*rng)();
  while (x >= limit)
  {
    x = (*rng)();
  }
  return x % n;
}

void standardNormalPair(std::mt19937_64* rng, double* z0, double* z1)
{
  // Box-Muller; u1 in (0, 1] keeps the logarithm finite.
  const double u1 = 1.0 - uniform01(rng);
  const double u2 = uniform01(rng);
  const double radius = std::sqrt(-2.0 * std::log(u1));
  *z0 = radius * std::cos(TWO_PI * u2);
  *z1 = radius * std::sin(TWO_PI * u2);
}

double standardNormal(std::mt19937_64* rng)
{
  double z0 = 0.0;
  double z1 = 0.0;
  standardNormalPair(rng, &z0, &z1);
  return z0;
}

bool parseNoReturnEncoding(const std::string& text, NoReturnEncoding* encoding)
{
  if (text == "inf" || text == "+inf" || text == "infinity")
  {
    *encoding = NoReturnEncoding::POSITIVE_INFINITY;
  }
  else if (text == "range_max+1.83")
  {
    *encoding = NoReturnEncoding::RANGE_MAX_PLUS_1_83;
  }
  else if (text == "range_max")
  {
    *encoding = NoReturnEncoding::RANGE_MAX;
  }
  else
  {
    return false;
  }
  return true;
}

std::string toString(NoReturnEncoding encoding)
{
  switch (encoding)
  {
    case NoReturnEncoding::RANGE_MAX_PLUS_1_83:
      return "range_max+1.83";
    case NoReturnEncoding::RANGE_MAX:
      return "range_max";
    default:
      return "inf";
  }
}

double ScanSimulatorConfig::effectiveAngleMin() const
{
  return std::isnan(angle_min) ? -0.5 * fov : angle_min;
}

double ScanSimulatorConfig::effectiveAngleIncrement() const
{
  if (angle_increment != 0.0)
  {
    return angle_increment;
  }
  if (beams <= 1)
  {
    return fov;
  }
  const bool full_circle = fov >= TWO_PI - 1e-9;
  return full_circle ? fov / beams : fov / (beams - 1);
}

bool ScanSimulatorConfig::validate(std::string* error) const
{
  std::string local_error;
  std::string* err = error != nullptr ? error : &local_error;
  if (!(fov > 0.0 && fov <= TWO_PI + 1e-9))
  {
    *err = "simulator: fov must lie in (0, 2 pi] rad";
    return false;
  }
  if (beams < 1 || beams > 100000)
  {
    *err = "simulator: beams must be between 1 and 100000";
    return false;
  }
  if (!std::isnan(angle_min) && !std::isfinite(angle_min))
  {
    *err = "simulator: angle_min must be finite (or NaN for centred)";
    return false;
  }
  if (!std::isfinite(angle_increment))
  {
    *err = "simulator: angle_increment must be finite (0 = derived from fov and beams)";
    return false;
  }
  if (!(max_range > 0.0) || !std::isfinite(max_range))
  {
    *err = "simulator: max_range must be a positive number of metres";
    return false;
  }
  if (!(range_min >= 0.0 && range_min < max_range))
  {
    *err = "simulator: range_min must lie in [0, max_range)";
    return false;
  }
  if (!(range_noise_sigma >= 0.0) || !std::isfinite(range_noise_sigma))
  {
    *err = "simulator: range_noise_sigma must be >= 0";
    return false;
  }
  if (!std::isfinite(sensor_x) || !std::isfinite(sensor_y) || !std::isfinite(sensor_yaw))
  {
    *err = "simulator: the sensor mounting must be finite";
    return false;
  }
  return true;
}

ScanSimulatorConfig ScanSimulatorConfig::matching(const LaserScan& real_scan, double max_range)
{
  ScanSimulatorConfig c;
  c.beams = static_cast<int>(real_scan.size());
  c.angle_min = real_scan.angle_min;
  c.angle_increment = real_scan.angle_increment;
  const double span = std::fabs(real_scan.angle_increment) * static_cast<double>(real_scan.size());
  c.fov = span >= TWO_PI - 1e-6 ? TWO_PI : std::max(1e-9, span - std::fabs(real_scan.angle_increment));
  if (c.beams == 1)
  {
    c.fov = std::max(1e-9, std::fabs(real_scan.angle_increment));
  }
  c.range_min = real_scan.range_min;
  c.max_range = max_range > 0.0 ? max_range : real_scan.range_max;
  return c;
}

bool ScanSimulator::setup(const LabelledMap& map, const ScanSimulatorConfig& config, std::string* error)
{
  std::string local_error;
  std::string* err = error != nullptr ? error : &local_error;
  if (!config.validate(err))
  {
    return false;
  }
  if (map.empty())
  {
    *err = "simulator: the map is empty";
    return false;
  }
  config_ = config;
  resolution_ = map.resolution();
  origin_x_ = map.originX();
  origin_y_ = map.originY();
  origin_yaw_ = map.originYaw();
  cos_yaw_ = std::cos(origin_yaw_);
  sin_yaw_ = std::sin(origin_yaw_);
  classes_ = map.classes();

  // Bounding box of known cells, in (column, rows-from-bottom) coordinates.
  const int map_w = map.width();
  const int map_h = map.height();
  const cv::Mat& states = map.states();
  int c_lo = map_w;
  int c_hi = -1;
  int u_lo = map_h;
  int u_hi = -1;
  for (int r = 0; r < map_h; ++r)
  {
    const uint8_t* row = states.ptr<uint8_t>(r);
    for (int c = 0; c < map_w; ++c)
    {
      if (row[c] != static_cast<uint8_t>(CellState::UNKNOWN))
      {
        const int u = map_h - 1 - r;
        c_lo = std::min(c_lo, c);
        c_hi = std::max(c_hi, c);
        u_lo = std::min(u_lo, u);
        u_hi = std::max(u_hi, u);
      }
    }
  }
  if (c_hi < 0)
  {
    // Nothing known: only the border remains.
    c_lo = 0;
    c_hi = -1;
    u_lo = 0;
    u_hi = -1;
  }
  col0_ = c_lo;
  up0_ = u_lo;
  width_ = c_hi - c_lo + 3;
  height_ = u_hi - u_lo + 3;
  const std::size_t n_cells = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);

  // Distance-transform input: 0 on blocked cells. Mat row j is grid row j (counted upwards).
  cv::Mat src(height_, width_, CV_8UC1, cv::Scalar(config_.unknown_is_occupied ? 0 : 255));
  labels_.assign(n_cells, 0);
  free_.assign(n_cells, 0);
  const cv::Mat& labels = map.labels();
  for (int j = 1; j < height_ - 1; ++j)
  {
    const int r = map_h - 1 - (up0_ + j - 1);
    const uint8_t* st = states.ptr<uint8_t>(r);
    const uint8_t* lab = labels.ptr<uint8_t>(r);
    uint8_t* dst = src.ptr<uint8_t>(j);
    for (int i = 1; i < width_ - 1; ++i)
    {
      const int c = col0_ + i - 1;
      const CellState s = static_cast<CellState>(st[c]);
      const bool blocked = s == CellState::OCCUPIED || (s == CellState::UNKNOWN && config_.unknown_is_occupied);
      dst[i] = blocked ? 0 : 255;
      const std::size_t idx = static_cast<std::size_t>(j) * static_cast<std::size_t>(width_) + i;
      labels_[idx] = lab[c];
      free_[idx] = s == CellState::FREE ? 1 : 0;
    }
  }
  const float far = static_cast<float>(width_ + height_);
  dist_.assign(n_cells, far);
  if (cv::countNonZero(src) < static_cast<int>(n_cells))
  {
    cv::Mat dist;
    cv::distanceTransform(src, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    for (int j = 0; j < height_; ++j)
    {
      const float* d = dist.ptr<float>(j);
      for (int i = 0; i < width_; ++i)
      {
        dist_[static_cast<std::size_t>(j) * static_cast<std::size_t>(width_) + i] = std::min(d[i], far);
      }
    }
  }

  const double a0 = config_.effectiveAngleMin();
  const double inc = config_.effectiveAngleIncrement();
  beam_cos_.resize(static_cast<std::size_t>(config_.beams));
  beam_sin_.resize(static_cast<std::size_t>(config_.beams));
  for (int b = 0; b < config_.beams; ++b)
  {
    const double a = config_.sensor_yaw + a0 + b * inc;
    beam_cos_[static_cast<std::size_t>(b)] = std::cos(a);
    beam_sin_[static_cast<std::size_t>(b)] = std::sin(a);
  }
  return true;
}

void ScanSimulator::toGrid(double x, double y, double* px, double* py) const
{
  const double dx = x - origin_x_;
  const double dy = y - origin_y_;
  *px = (cos_yaw_ * dx + sin_yaw_ * dy) / resolution_ - col0_ + 1;
  *py = (-sin_yaw_ * dx + cos_yaw_ * dy) / resolution_ - up0_ + 1;
}

double ScanSimulator::castGrid(double px, double py, double dx, double dy, double t_max) const
{
  const double w = width_;
  const double h = height_;
  double t = 0.0;
  if (!(px >= 0.0 && py >= 0.0 && px < w && py < h))
  {
    if (config_.unknown_is_occupied)
    {
      return 0.0;  // the origin lies in the unknown area outside the map
    }
    double t_enter = 0.0;
    double t_exit = t_max;
    if (!clipSlab(px, dx, w, &t_enter, &t_exit) || !clipSlab(py, dy, h, &t_enter, &t_exit))
    {
      return INF;
    }
    t = t_enter;
  }
  int ix = std::min(width_ - 1, std::max(0, static_cast<int>(std::floor(px + t * dx))));
  int iy = std::min(height_ - 1, std::max(0, static_cast<int>(std::floor(py + t * dy))));
  const int step_x = dx > 0.0 ? 1 : -1;
  const int step_y = dy > 0.0 ? 1 : -1;
  const double t_delta_x = dx != 0.0 ? 1.0 / std::fabs(dx) : INF;
  const double t_delta_y = dy != 0.0 ? 1.0 / std::fabs(dy) : INF;
  const float* dist = dist_.data();
  const int guard = 4 * (width_ + height_) + 16;
  for (int iteration = 0; iteration < guard; ++iteration)
  {
    const float d = dist[static_cast<std::size_t>(iy) * width_ + ix];
    if (d == 0.0f)
    {
      return t;
    }
    const double safe = static_cast<double>(d) - SQRT2;
    if (safe >= SPHERE_MIN_STEP)
    {
      // Sphere-tracing step: no blocked cell within `safe` of the current point.
      t += safe;
      if (t >= t_max)
      {
        return INF;
      }
      const double fx = px + t * dx;
      const double fy = py + t * dy;
      if (!(fx >= 0.0 && fy >= 0.0 && fx < w && fy < h))
      {
        return INF;  // left the grid through a free border: nothing more to hit
      }
      ix = static_cast<int>(fx);
      iy = static_cast<int>(fy);
      continue;
    }
    // Exact traversal (Amanatides & Woo) of the next few cells; boundaries are measured from the ray origin so
    // that no error accumulates.
    double t_next_x = dx > 0.0 ? (ix + 1 - px) * t_delta_x : (dx < 0.0 ? (px - ix) * t_delta_x : INF);
    double t_next_y = dy > 0.0 ? (iy + 1 - py) * t_delta_y : (dy < 0.0 ? (py - iy) * t_delta_y : INF);
    for (int k = 0; k < DDA_CELLS; ++k)
    {
      if (t_next_x < t_next_y)
      {
        ix += step_x;
        t = t_next_x;
        t_next_x += t_delta_x;
      }
      else
      {
        iy += step_y;
        t = t_next_y;
        t_next_y += t_delta_y;
      }
      if (t >= t_max || ix < 0 || iy < 0 || ix >= width_ || iy >= height_)
      {
        return INF;
      }
      if (dist[static_cast<std::size_t>(iy) * width_ + ix] == 0.0f)
      {
        return std::max(t, 0.0);
      }
    }
  }
  return INF;
}

double ScanSimulator::castRay(double x, double y, double angle, double max_range) const
{
  if (!ready() || !(max_range > 0.0))
  {
    return INF;
  }
  double px = 0.0;
  double py = 0.0;
  toGrid(x, y, &px, &py);
  const double a = angle - origin_yaw_;
  const double t = castGrid(px, py, std::cos(a), std::sin(a), max_range / resolution_);
  if (!std::isfinite(t))
  {
    return INF;
  }
  const double d = t * resolution_;
  return d < max_range ? d : INF;
}

void ScanSimulator::simulate(double x, double y, double theta, std::mt19937_64* rng, LaserScan* scan) const
{
  const std::size_t n_beams = beam_cos_.size();
  scan->angle_min = config_.effectiveAngleMin();
  scan->angle_increment = config_.effectiveAngleIncrement();
  scan->range_min = config_.range_min;
  scan->range_max = config_.max_range;
  scan->ranges.assign(n_beams, 0.0f);

  float no_return = std::numeric_limits<float>::infinity();
  if (config_.no_return == NoReturnEncoding::RANGE_MAX_PLUS_1_83)
  {
    no_return = static_cast<float>(config_.max_range + 1.83);
  }
  else if (config_.no_return == NoReturnEncoding::RANGE_MAX)
  {
    no_return = static_cast<float>(config_.max_range);
  }
  // Largest float below max_range: a noisy hit stays a hit (cleanScan treats r >= range_max as no return).
  float below_max = std::nextafter(static_cast<float>(config_.max_range), 0.0f);
  while (static_cast<double>(below_max) >= config_.max_range)
  {
    below_max = std::nextafter(below_max, 0.0f);
  }
  const bool noisy = config_.range_noise_sigma > 0.0 && rng != nullptr;

  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  const double sx = x + ct * config_.sensor_x - st * config_.sensor_y;
  const double sy = y + st * config_.sensor_x + ct * config_.sensor_y;
  double px = 0.0;
  double py = 0.0;
  toGrid(sx, sy, &px, &py);
  // Heading in the grid frame; beam directions by rotating the precomputed sensor-frame directions.
  const double cg = std::cos(theta - origin_yaw_);
  const double sg = std::sin(theta - origin_yaw_);
  const double t_max = config_.max_range / resolution_;
  // Box-Muller gives normals in pairs: beams 2k and 2k + 1 share one pair of uniform draws.
  double spare_normal = 0.0;
  bool have_spare = false;
  for (std::size_t b = 0; b < n_beams; ++b)
  {
    const double dx = cg * beam_cos_[b] - sg * beam_sin_[b];
    const double dy = sg * beam_cos_[b] + cg * beam_sin_[b];
    const double t = castGrid(px, py, dx, dy, t_max);
    double noise = 0.0;
    if (noisy)
    {
      if (have_spare)
      {
        noise = config_.range_noise_sigma * spare_normal;
        have_spare = false;
      }
      else
      {
        double z0 = 0.0;
        standardNormalPair(rng, &z0, &spare_normal);
        noise = config_.range_noise_sigma * z0;
        have_spare = true;
      }
    }
    const double d = t * resolution_;
    if (!std::isfinite(t) || d >= config_.max_range)
    {
      scan->ranges[b] = no_return;
      continue;
    }
    if (d < config_.range_min)
    {
      scan->ranges[b] = static_cast<float>(d);  // too close: reported as recorded, invalid for cleanScan
      continue;
    }
    const double r = std::min(static_cast<double>(below_max), std::max(config_.range_min, d + noise));
    scan->ranges[b] = std::min(below_max, std::max(static_cast<float>(config_.range_min), static_cast<float>(r)));
  }
}

double ScanSimulator::clearance(double x, double y) const
{
  if (!ready())
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double px = 0.0;
  double py = 0.0;
  toGrid(x, y, &px, &py);
  if (!(px >= 0.0 && py >= 0.0 && px < width_ && py < height_))
  {
    return config_.unknown_is_occupied ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  }
  const float d = dist_[static_cast<std::size_t>(py) * width_ + static_cast<std::size_t>(px)];
  return d == 0.0f ? 0.0 : (static_cast<double>(d) - 0.5) * resolution_;
}

std::map<int, std::size_t> ScanSimulator::candidateCounts(const SamplingOptions& options) const
{
  std::map<int, std::size_t> counts;
  std::vector<uint8_t> allowed(256, 0);
  for (const auto& entry : classes_)
  {
    const bool listed = options.class_ids.empty() || std::find(options.class_ids.begin(), options.class_ids.end(),
                                                               entry.first) != options.class_ids.end();
    allowed[static_cast<std::size_t>(entry.first)] = listed ? 1 : 0;
  }
  // clearance >= r  <=>  (D - 0.5) * res >= r
  const double d_min = options.robot_radius / resolution_ + 0.5;
  for (std::size_t idx = 0; idx < dist_.size(); ++idx)
  {
    if (free_[idx] != 0 && labels_[idx] != 0 && allowed[labels_[idx]] != 0 && dist_[idx] > 0.0f &&
        static_cast<double>(dist_[idx]) >= d_min)
    {
      ++counts[labels_[idx]];
    }
  }
  return counts;
}

bool ScanSimulator::sampleLabelled(std::size_t n, const SamplingOptions& options, std::mt19937_64* rng,
                                   std::vector<SimulatedSample>* samples, std::string* error) const
{
  std::string local_error;
  std::string* err = error != nullptr ? error : &local_error;
  if (!ready())
  {
    *err = "simulator: setup() was not called";
    return false;
  }
  if (rng == nullptr)
  {
    *err = "simulator: sampleLabelled needs a random number generator";
    return false;
  }
  if (!(options.robot_radius >= 0.0) || !std::isfinite(options.robot_radius))
  {
    *err = "simulator: robot_radius must be >= 0";
    return false;
  }
  for (const int id : options.class_ids)
  {
    if (classes_.count(id) == 0)
    {
      *err = "simulator: class id " + std::to_string(id) + " is not listed in the map";
      return false;
    }
  }
  samples->clear();
  if (n == 0)
  {
    return true;
  }

  // Candidate cells per class, in index order (deterministic).
  std::vector<uint8_t> allowed(256, 0);
  for (const auto& entry : classes_)
  {
    allowed[static_cast<std::size_t>(entry.first)] =
        (options.class_ids.empty() ||
         std::find(options.class_ids.begin(), options.class_ids.end(), entry.first) != options.class_ids.end())
            ? 1
            : 0;
  }
  const double d_min = options.robot_radius / resolution_ + 0.5;
  std::map<int, std::vector<uint32_t>> by_class;
  std::vector<uint32_t> all_cells;
  for (std::size_t idx = 0; idx < dist_.size(); ++idx)
  {
    if (free_[idx] != 0 && labels_[idx] != 0 && allowed[labels_[idx]] != 0 && dist_[idx] > 0.0f &&
        static_cast<double>(dist_[idx]) >= d_min)
    {
      if (options.balance_classes)
      {
        by_class[labels_[idx]].push_back(static_cast<uint32_t>(idx));
      }
      else
      {
        all_cells.push_back(static_cast<uint32_t>(idx));
      }
    }
  }
  if ((options.balance_classes && by_class.empty()) || (!options.balance_classes && all_cells.empty()))
  {
    *err = "simulator: no free labelled cell has a clearance of " + std::to_string(options.robot_radius) +
           " m (check the robot radius, the class ids and unknown_is_occupied)";
    return false;
  }

  // Per-sample class lists for balancing: n / K each, the first n mod K classes (by id) one more, shuffled.
  std::vector<const std::vector<uint32_t>*> pools;
  if (options.balance_classes)
  {
    const std::size_t k = by_class.size();
    std::size_t c = 0;
    for (const auto& entry : by_class)
    {
      const std::size_t count = n / k + (c < n % k ? 1 : 0);
      pools.insert(pools.end(), count, &entry.second);
      ++c;
    }
    for (std::size_t i = pools.size() - 1; i > 0; --i)
    {
      std::swap(pools[i], pools[uniformIndex(rng, i + 1)]);
    }
  }

  samples->reserve(n);
  const std::size_t max_attempts = 100 * n + 100;
  std::size_t attempts = 0;
  while (samples->size() < n)
  {
    if (++attempts > max_attempts)
    {
      *err = "simulator: gave up after " + std::to_string(max_attempts) +
             " draws: the sensor origin keeps landing in blocked cells (check sensor_x / sensor_y)";
      samples->clear();
      return false;
    }
    const std::vector<uint32_t>& pool = options.balance_classes ? *pools[samples->size()] : all_cells;
    const uint32_t idx = pool[uniformIndex(rng, pool.size())];
    const int i = static_cast<int>(idx % static_cast<uint32_t>(width_));
    const int j = static_cast<int>(idx / static_cast<uint32_t>(width_));
    const double gx = (col0_ + i - 1) + uniform01(rng);
    const double gy = (up0_ + j - 1) + uniform01(rng);
    const double theta = -PI + TWO_PI * uniform01(rng);
    SimulatedSample s;
    s.x = origin_x_ + resolution_ * (cos_yaw_ * gx - sin_yaw_ * gy);
    s.y = origin_y_ + resolution_ * (sin_yaw_ * gx + cos_yaw_ * gy);
    s.theta = theta;
    // The laser may be mounted off-centre: it must not sit inside a wall.
    const double sx = s.x + std::cos(theta) * config_.sensor_x - std::sin(theta) * config_.sensor_y;
    const double sy = s.y + std::sin(theta) * config_.sensor_x + std::cos(theta) * config_.sensor_y;
    double px = 0.0;
    double py = 0.0;
    toGrid(sx, sy, &px, &py);
    const bool inside = px >= 0.0 && py >= 0.0 && px < width_ && py < height_;
    if ((inside && dist_[static_cast<std::size_t>(py) * width_ + static_cast<std::size_t>(px)] == 0.0f) ||
        (!inside && config_.unknown_is_occupied))
    {
      continue;
    }
    s.class_id = labels_[idx];
    s.class_name = classes_.at(s.class_id);
    simulate(s.x, s.y, s.theta, rng, &s.scan);
    samples->push_back(std::move(s));
  }
  return true;
}

std::vector<SimulatedSample> sampleLabelled(const LabelledMap& map, std::size_t n, const SamplingConfig& config,
                                            std::mt19937_64* rng, std::string* error)
{
  std::vector<SimulatedSample> samples;
  ScanSimulator simulator;
  if (!simulator.setup(map, config.sensor, error))
  {
    return samples;
  }
  if (!simulator.sampleLabelled(n, config.sampling, rng, &samples, error))
  {
    samples.clear();
  }
  return samples;
}

std::vector<SimulatedSample> sampleLabelled(const LabelledMap& map, std::size_t n, const SamplingConfig& config,
                                            std::string* error)
{
  std::mt19937_64 rng(config.sensor.seed);
  return sampleLabelled(map, n, config, &rng, error);
}

}  // namespace semantic_places
