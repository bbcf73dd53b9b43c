/**
 * @file door_detector.cpp
 * @brief DoorDetector: column profile, straight segments, collinear wall pairs, opening state (door_detector.h).
 */
#include "semantic_places/core/door_detector.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace semantic_places
{
namespace
{
constexpr float NAN_F = std::numeric_limits<float>::quiet_NaN();

float readFloat(const std::uint8_t* p, bool swap)
{
  std::uint8_t b[4];
  std::memcpy(b, p, 4);
  if (swap)
  {
    std::swap(b[0], b[3]);
    std::swap(b[1], b[2]);
  }
  float f = 0.0f;
  std::memcpy(&f, b, 4);
  return f;
}

bool hostIsBigEndian()
{
  const std::uint16_t one = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

/// A 2D point of the level frame: X right, F forward (m).
struct P2
{
  double x = 0.0;
  double f = 0.0;
};

/// Incremental total least squares line of 2D points.
struct LineFit
{
  double n = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0;

  void add(const P2& p)
  {
    n += 1.0;
    sx += p.x;
    sy += p.f;
    sxx += p.x * p.x;
    sxy += p.x * p.f;
    syy += p.f * p.f;
  }
  void add(const LineFit& o)
  {
    n += o.n;
    sx += o.sx;
    sy += o.sy;
    sxx += o.sxx;
    sxy += o.sxy;
    syy += o.syy;
  }
  /// Centroid and unit direction (principal axis).
  void line(P2* c, P2* d) const
  {
    c->x = sx / n;
    c->f = sy / n;
    const double cxx = sxx / n - c->x * c->x;
    const double cxy = sxy / n - c->x * c->f;
    const double cyy = syy / n - c->f * c->f;
    const double th = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
    d->x = std::cos(th);
    d->f = std::sin(th);
  }
  double distance(const P2& p) const
  {
    P2 c, d;
    line(&c, &d);
    return std::fabs(-(p.x - c.x) * d.f + (p.f - c.f) * d.x);
  }
};

/// A straight run of profile columns.
struct Segment
{
  int col0 = 0;  ///< first and last column
  int col1 = 0;
  LineFit fit;
  P2 c, d;  ///< centroid, unit direction towards increasing columns
  double length = 0.0;
};

double dot(const P2& a, const P2& b)
{
  return a.x * b.x + a.f * b.f;
}
P2 sub(const P2& a, const P2& b)
{
  return P2{a.x - b.x, a.f - b.f};
}

/// Median of the first n values (reorders them); NaN for none.
float median(float* v, int n)
{
  if (n <= 0)
  {
    return NAN_F;
  }
  std::nth_element(v, v + n / 2, v + n);
  return v[n / 2];
}

/// The per-column profile of one height band.
struct Profile
{
  std::vector<float> f;  ///< median forward distance, NaN for none
  std::vector<int> n;    ///< points used
};

/// Everything detect() derives from the cloud once.
struct Frame
{
  int width = 0;
  int height = 0;
  double ratio_a = 0.0, ratio_b = 0.0;  ///< x/z = ratio_a u + ratio_b
  double row_a = 0.0, row_b = 0.0;      ///< y/z = row_a v + row_b
  bool rays = false;                    ///< the two fits are usable
  Profile full, lower, upper;
};

bool linearFit(double n, double s_u, double s_r, double s_uu, double s_ur, double* a, double* b)
{
  const double den = n * s_uu - s_u * s_u;
  if (n < 2.0 || !(std::fabs(den) > 1e-9))
  {
    return false;
  }
  *a = (n * s_ur - s_u * s_r) / den;
  *b = (s_r - *a * s_u) / n;
  return std::isfinite(*a) && std::isfinite(*b) && std::fabs(*a) > 1e-9;
}

}  // namespace

const char* detectedDoorStateName(DetectedDoorState state)
{
  switch (state)
  {
    case DetectedDoorState::CLOSED:
      return "closed";
    case DetectedDoorState::OPEN:
      return "open";
    case DetectedDoorState::HALF_OPEN:
      return "half_open";
    default:
      return "unknown";
  }
}

bool CloudView::valid(std::size_t data_size, std::string* error) const
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  if (data == nullptr || width <= 0 || height <= 0)
  {
    *err = "empty cloud";
    return false;
  }
  const std::size_t need = std::max(x_offset, std::max(y_offset, z_offset)) + 4;
  if (point_step < need)
  {
    *err = "point_step " + std::to_string(point_step) + " too small for the x, y, z fields";
    return false;
  }
  if (row_step < point_step * static_cast<std::size_t>(width))
  {
    *err = "row_step " + std::to_string(row_step) + " smaller than width * point_step";
    return false;
  }
  if (data_size < row_step * static_cast<std::size_t>(height - 1) + point_step * static_cast<std::size_t>(width))
  {
    *err = "data of " + std::to_string(data_size) + " bytes too short for " + std::to_string(width) + " x " +
           std::to_string(height) + " points";
    return false;
  }
  return true;
}

CloudView OrganizedCloud::view() const
{
  CloudView v;
  v.data = reinterpret_cast<const std::uint8_t*>(xyz.data());
  v.width = width;
  v.height = height;
  v.point_step = 12;
  v.row_step = 12 * static_cast<std::size_t>(width);
  v.big_endian = hostIsBigEndian();
  return v;
}

bool depthImageToCloud(const cv::Mat& depth, const DepthIntrinsics& k, OrganizedCloud* cloud, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  if (depth.empty() || (depth.type() != CV_16UC1 && depth.type() != CV_32FC1))
  {
    *err = "depth image must be non-empty CV_16UC1 (mm) or CV_32FC1 (m)";
    return false;
  }
  if (!(k.fx > 0.0) || !(k.fy > 0.0) || !std::isfinite(k.cx) || !std::isfinite(k.cy))
  {
    *err = "intrinsics need fx > 0, fy > 0 and finite cx, cy";
    return false;
  }
  cloud->width = depth.cols;
  cloud->height = depth.rows;
  cloud->xyz.assign(3 * static_cast<std::size_t>(depth.cols) * static_cast<std::size_t>(depth.rows), NAN_F);
  for (int v = 0; v < depth.rows; ++v)
  {
    for (int u = 0; u < depth.cols; ++u)
    {
      double z = depth.type() == CV_16UC1 ? 1e-3 * depth.at<std::uint16_t>(v, u) : depth.at<float>(v, u);
      if (!(z > 0.0) || !std::isfinite(z))
      {
        continue;
      }
      cloud->set(u, v, static_cast<float>((u - k.cx) * z / k.fx), static_cast<float>((v - k.cy) * z / k.fy),
                 static_cast<float>(z));
    }
  }
  return true;
}

bool DoorDetectorConfig::validate(std::string* error) const
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  auto fail = [&](const std::string& m)
  {
    *err = m;
    return false;
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(min_width) || !(max_width > min_width) || !std::isfinite(max_width))
    return fail("min_width, max_width: need 0 < min_width < max_width");
  if (!(width_tolerance >= 0.0) || !(width_tolerance < min_width))
    return fail("width_tolerance: need 0 <= width_tolerance < min_width");
  if (!positive(min_height) || !(max_height > min_height) || !std::isfinite(max_height))
    return fail("min_height, max_height: need 0 < min_height < max_height");
  if (!positive(camera_height))
    return fail("camera_height: must be > 0");
  if (!(std::fabs(camera_pitch) < 0.5))
    return fail("camera_pitch: must lie in (-0.5, 0.5) rad (columns are taken as vertical)");
  if (!(band_low >= 0.0) || !(band_high > band_low + 0.2) || !std::isfinite(band_high))
    return fail("band_low, band_high: need 0 <= band_low and band_high >= band_low + 0.2");
  if (!(min_range >= 0.0) || !(max_range > min_range) || !std::isfinite(max_range))
    return fail("min_range, max_range: need 0 <= min_range < max_range");
  if (!(noise_coefficient >= 0.0) || !std::isfinite(noise_coefficient))
    return fail("noise_coefficient: must be >= 0");
  if (!(quantisation_coefficient >= 0.0) || !std::isfinite(quantisation_coefficient))
    return fail("quantisation_coefficient: must be >= 0");
  if (!positive(line_tolerance))
    return fail("line_tolerance: must be > 0");
  if (min_column_points < 1)
    return fail("min_column_points: must be >= 1");
  if (!positive(min_wall_length))
    return fail("min_wall_length: must be > 0");
  if (!positive(collinear_angle) || !(collinear_angle < 0.8))
    return fail("collinear_angle: must lie in (0, 0.8) rad");
  if (!positive(collinear_offset))
    return fail("collinear_offset: must be > 0");
  if (!positive(closed_max_recess) || !(through_depth > closed_max_recess))
    return fail("closed_max_recess, through_depth: need 0 < closed_max_recess < through_depth");
  if (!positive(closed_max_angle))
    return fail("closed_max_angle: must be > 0");
  for (double f : {closed_min_fraction, open_min_fraction, half_open_min_fraction})
  {
    if (!(f > 0.0 && f <= 1.0))
      return fail("closed_min_fraction, open_min_fraction, half_open_min_fraction: must lie in (0, 1]");
  }
  if (!(max_front_fraction >= 0.0 && max_front_fraction < 1.0))
    return fail("max_front_fraction: must lie in [0, 1)");
  if (!positive(half_open_min_angle) || !(half_open_max_angle > half_open_min_angle) ||
      !(half_open_max_angle < 1.5707963267948966))
    return fail("half_open_min_angle, half_open_max_angle: need 0 < min < max < pi/2");
  if (!(min_confidence >= 0.0 && min_confidence <= 1.0))
    return fail("min_confidence: must lie in [0, 1]");
  if (row_step < 1)
    return fail("row_step: must be >= 1");
  if (!(min_wall_top >= 0.0) || !(min_wall_top < max_height))
    return fail("min_wall_top: must lie in [0, max_height)");
  if (!(centre_depth >= 0.0 && centre_depth < 0.5))
    return fail("centre_depth: must lie in [0, 0.5)");
  return true;
}

namespace
{
/// A field of DoorDetectorConfig by name.
struct Field
{
  const char* name;
  double DoorDetectorConfig::*real;
  int DoorDetectorConfig::*integer;
  bool DoorDetectorConfig::*flag;
};

const std::vector<Field>& fields()
{
  using C = DoorDetectorConfig;
  static const std::vector<Field> f = {
      {"min_width", &C::min_width, nullptr, nullptr},
      {"max_width", &C::max_width, nullptr, nullptr},
      {"width_tolerance", &C::width_tolerance, nullptr, nullptr},
      {"min_height", &C::min_height, nullptr, nullptr},
      {"max_height", &C::max_height, nullptr, nullptr},
      {"camera_height", &C::camera_height, nullptr, nullptr},
      {"camera_pitch", &C::camera_pitch, nullptr, nullptr},
      {"band_low", &C::band_low, nullptr, nullptr},
      {"band_high", &C::band_high, nullptr, nullptr},
      {"min_range", &C::min_range, nullptr, nullptr},
      {"max_range", &C::max_range, nullptr, nullptr},
      {"noise_coefficient", &C::noise_coefficient, nullptr, nullptr},
      {"quantisation_coefficient", &C::quantisation_coefficient, nullptr, nullptr},
      {"line_tolerance", &C::line_tolerance, nullptr, nullptr},
      {"min_column_points", nullptr, &C::min_column_points, nullptr},
      {"min_wall_length", &C::min_wall_length, nullptr, nullptr},
      {"collinear_angle", &C::collinear_angle, nullptr, nullptr},
      {"collinear_offset", &C::collinear_offset, nullptr, nullptr},
      {"closed_max_recess", &C::closed_max_recess, nullptr, nullptr},
      {"closed_min_fraction", &C::closed_min_fraction, nullptr, nullptr},
      {"closed_max_angle", &C::closed_max_angle, nullptr, nullptr},
      {"through_depth", &C::through_depth, nullptr, nullptr},
      {"open_min_fraction", &C::open_min_fraction, nullptr, nullptr},
      {"half_open_min_angle", &C::half_open_min_angle, nullptr, nullptr},
      {"half_open_max_angle", &C::half_open_max_angle, nullptr, nullptr},
      {"half_open_min_fraction", &C::half_open_min_fraction, nullptr, nullptr},
      {"max_front_fraction", &C::max_front_fraction, nullptr, nullptr},
      {"vertical_check", nullptr, nullptr, &C::vertical_check},
      {"closed_requires_lintel", nullptr, nullptr, &C::closed_requires_lintel},
      {"min_wall_top", &C::min_wall_top, nullptr, nullptr},
      {"centre_depth", &C::centre_depth, nullptr, nullptr},
      {"min_confidence", &C::min_confidence, nullptr, nullptr},
      {"row_step", nullptr, &C::row_step, nullptr},
  };
  return f;
}
}  // namespace

const std::vector<std::string>& doorDetectorConfigKeys()
{
  static const std::vector<std::string> keys = []()
  {
    std::vector<std::string> k;
    for (const Field& f : fields())
    {
      k.push_back(f.name);
    }
    return k;
  }();
  return keys;
}

bool setDoorDetectorConfigValue(const std::string& key, double value, DoorDetectorConfig* config)
{
  for (const Field& f : fields())
  {
    if (key != f.name)
    {
      continue;
    }
    if (f.real != nullptr)
    {
      config->*f.real = value;
      return true;
    }
    if (!(std::fabs(value) < 1e9) || value != std::floor(value))
    {
      return false;
    }
    if (f.integer != nullptr)
    {
      config->*f.integer = static_cast<int>(value);
    }
    else
    {
      config->*f.flag = value != 0.0;
    }
    return true;
  }
  return false;
}

bool loadDoorDetectorConfig(const std::string& path, const std::vector<std::string>& ignore_keys,
                            DoorDetectorConfig* config, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  DoorDetectorConfig c = *config;
  try
  {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap())
    {
      *err = path + ": expected a map of parameters";
      return false;
    }
    for (const auto& kv : root)
    {
      const std::string key = kv.first.as<std::string>();
      if (std::find(ignore_keys.begin(), ignore_keys.end(), key) != ignore_keys.end())
      {
        continue;
      }
      const std::vector<std::string>& keys = doorDetectorConfigKeys();
      if (std::find(keys.begin(), keys.end(), key) == keys.end())
      {
        *err = path + ": unknown key '" + key + "'";
        return false;
      }
      double value = 0.0;
      if (!kv.second.IsScalar())
      {
        *err = path + ": '" + key + "' must be a number";
        return false;
      }
      if (kv.second.IsScalar() && (kv.second.Scalar() == "true" || kv.second.Scalar() == "false"))
      {
        value = kv.second.Scalar() == "true" ? 1.0 : 0.0;
      }
      else if (!YAML::convert<double>::decode(kv.second, value))
      {
        *err = path + ": '" + key + "' must be a number";
        return false;
      }
      if (!setDoorDetectorConfigValue(key, value, &c))
      {
        *err = path + ": '" + key + "' must be an integer";
        return false;
      }
    }
  }
  catch (const YAML::Exception& e)
  {
    *err = path + ": " + e.what();
    return false;
  }
  std::string problem;
  if (!c.validate(&problem))
  {
    *err = path + ": " + problem;
    return false;
  }
  *config = c;
  return true;
}

DoorDetector::DoorDetector(const DoorDetectorConfig& config) : config_(config)
{
  std::string error;
  if (!config_.validate(&error))
  {
    throw std::invalid_argument("DoorDetectorConfig: " + error);
  }
}

namespace
{
/// Per-column classification of an opening (see detect()).
struct OpeningEvidence
{
  double total = 0.0;          ///< summed crossing widths of the opening's columns
  double front = 0.0;          ///< in front of the wall line
  double coplanar = 0.0;       ///< on the wall line
  double recess = 0.0;         ///< behind the line, up to closed_max_recess
  double through = 0.0;        ///< beyond through_depth or no return
  double mid = 0.0;            ///< between closed_max_recess and through_depth behind the line
  double leaf = 0.0;           ///< on the half-open leaf line
  double wide_leaf = 0.0;      ///< on a leaf line at >= half_open_max_angle (an open leaf)
  double recess_offset = 0.0;  ///< mean offset of the recess points
  double recess_angle = 0.0;   ///< angle of their line to the wall
  int hinge = 0;               ///< 0: left edge, 1: right edge
  double leaf_angle = 0.0;     ///< signed (< 0: in front of the wall)
  double leaf_weight = 0.0;    ///< crossing width of the leaf's inliers
  double leaf_extent = 0.0;    ///< length of leaf seen from the hinge, in door widths
  int leaf_count = 0;          ///< inlier columns
  LineFit leaf_fit;            ///< the inliers
  double leaf_rho_max = 0.0;   ///< distance of the farthest inlier from the hinge
  double mode_angle = 0.0;     ///< the histogram mode (hinge-relative angle) that selected the inliers
};

class Detection
{
public:
  Detection(const DoorDetectorConfig& c, const Frame& fr)
      : c_(c), fr_(fr), cp_(std::cos(c.camera_pitch)), sp_(std::sin(c.camera_pitch))
  {
  }

  /// Column ratio x/z of column u from the fit.
  double ratio(int u) const
  {
    return fr_.ratio_a * u + fr_.ratio_b;
  }
  /// Level-frame point of column u of a profile; false when none.
  bool point(const Profile& p, int u, P2* q) const
  {
    const float f = p.f[static_cast<std::size_t>(u)];
    if (!std::isfinite(f))
    {
      return false;
    }
    q->f = f;
    q->x = levelX(u, f);
    return true;
  }
  /// X of a point of column u at forward distance F: x = r z and F = z cos p - y sin p; with y ~ 0 near the
  /// horizon row, z ~ F / cos p.
  double levelX(int u, double f) const
  {
    return ratio(u) * f / cp_;
  }
  /// Median-profile tolerance of column u at forward distance f.
  double tolerance(const Profile& p, int u, double f) const
  {
    const int n = std::max(1, p.n[static_cast<std::size_t>(u)]);
    return c_.line_tolerance + 3.0 * 1.2533 * c_.noise_coefficient * f * f / std::sqrt(static_cast<double>(n)) +
           0.5 * c_.quantisation_coefficient * f * f;
  }

  std::vector<Segment> segments(const Profile& p) const
  {
    std::vector<Segment> out;
    Segment cur;
    bool open = false;
    P2 last;
    auto close = [&]()
    {
      if (open)
      {
        out.push_back(cur);
      }
      open = false;
    };
    for (int u = 0; u < fr_.width; ++u)
    {
      P2 q;
      if (!point(p, u, &q))
      {
        close();
        continue;
      }
      if (open)
      {
        const double gap = std::hypot(q.x - last.x, q.f - last.f);
        bool join = false;
        if (cur.fit.n < 2.0)
        {
          join = gap < 0.15;
        }
        else
        {
          join = gap < 0.5 && cur.fit.distance(q) <= tolerance(p, u, q.f);
        }
        if (!join)
        {
          close();
        }
      }
      if (!open)
      {
        cur = Segment();
        cur.col0 = u;
        open = true;
      }
      cur.col1 = u;
      cur.fit.add(q);
      last = q;
    }
    close();
    // Merge contiguous collinear neighbours (a wall broken by noise).
    std::vector<Segment> merged;
    for (Segment& s : out)
    {
      finish(p, &s);
      if (!merged.empty())
      {
        Segment& m = merged.back();
        P2 a0, a1;
        if (m.col1 + 1 == s.col0 && m.fit.n >= 3.0 && s.fit.n >= 3.0 && point(p, s.col0, &a0) && point(p, s.col1, &a1))
        {
          LineFit joint = m.fit;
          joint.add(s.fit);
          P2 b0, b1;
          point(p, m.col0, &b0);
          point(p, m.col1, &b1);
          if (joint.distance(a0) <= tolerance(p, s.col0, a0.f) && joint.distance(a1) <= tolerance(p, s.col1, a1.f) &&
              joint.distance(b0) <= tolerance(p, m.col0, b0.f) && joint.distance(b1) <= tolerance(p, m.col1, b1.f))
          {
            m.col1 = s.col1;
            m.fit = joint;
            finish(p, &m);
            continue;
          }
        }
      }
      merged.push_back(s);
    }
    return merged;
  }

  void finish(const Profile& p, Segment* s) const
  {
    s->fit.line(&s->c, &s->d);
    P2 a, b;
    point(p, s->col0, &a);
    point(p, s->col1, &b);
    if (dot(sub(b, a), s->d) < 0.0)
    {
      s->d.x = -s->d.x;
      s->d.f = -s->d.f;
    }
    s->length = dot(sub(b, a), s->d);
  }

  /// Crossing of the ray of column u (level frame) with the line (c, normal n): the point.
  bool crossing(int u, const P2& c, const P2& n, P2* q) const
  {
    const P2 ray{levelX(u, 1.0), 1.0};
    const double den = dot(n, ray);
    if (std::fabs(den) < 1e-9)
    {
      return false;
    }
    const double t = dot(n, c) / den;
    if (!(t > 0.0))
    {
      return false;
    }
    q->x = t * ray.x;
    q->f = t * ray.f;
    return true;
  }

  /// Evidence of the opening between columns col_a < u < col_b of profile p for the wall line (c, d, n) with edges
  /// a (s = 0) and b (s = w). hinge >= 0 and leaf_angle given: measure that leaf only.
  OpeningEvidence evidence(const Profile& p, int col_a, int col_b, const P2& c, const P2& d, const P2& n, const P2& a,
                           double w, int fixed_hinge, double fixed_angle) const
  {
    OpeningEvidence e;
    struct Col
    {
      bool valid;
      double weight;
      P2 q;
      double off;
    };
    std::vector<Col> cols;
    LineFit recess_fit;
    double recess_sum = 0.0;
    for (int u = col_a + 1; u < col_b; ++u)
    {
      P2 x0, x1;
      if (!crossing(u, c, n, &x0) || !crossing(u + 1, c, n, &x1))
      {
        continue;
      }
      P2 xm;
      if (!crossing(u - 1, c, n, &xm))
      {
        continue;
      }
      const double weight = 0.5 * std::fabs(dot(sub(x1, xm), d));
      Col col{false, weight, P2(), 0.0};
      P2 q;
      if (point(p, u, &q))
      {
        col.valid = true;
        col.q = q;
        col.off = -dot(sub(q, c), n);  // > 0 behind the wall line
      }
      e.total += weight;
      if (!col.valid)
      {
        e.through += weight;
      }
      else
      {
        const double tol = tolerance(p, u, q.f);
        if (col.off < -std::max(0.03, 2.0 * tol))
        {
          e.front += weight;
        }
        else if (std::fabs(col.off) <= tol)
        {
          e.coplanar += weight;
        }
        else if (col.off <= c_.closed_max_recess)
        {
          if (col.off > 0.0)
          {
            e.recess += weight;
            recess_fit.add(q);
            recess_sum += col.off;
          }
        }
        else if (col.off >= c_.through_depth)
        {
          e.through += weight;
        }
        else
        {
          e.mid += weight;
        }
      }
      cols.push_back(col);
    }
    if (recess_fit.n >= 1.0)
    {
      e.recess_offset = recess_sum / recess_fit.n;
    }
    if (recess_fit.n >= 3.0)
    {
      P2 rc, rd;
      recess_fit.line(&rc, &rd);
      e.recess_angle = std::asin(std::min(1.0, std::fabs(rd.x * d.f - rd.f * d.x)));
    }
    // The leaf line from either edge: histogram (column counts) of the signed angles of the points seen from the
    // hinge; the leaf is the mode's inliers, measured by the length of leaf they show.
    const double bin = 0.0349;  // 2 deg
    const int nbins = 91;       // -90..90 deg
    int best = -1;
    for (int hinge = 0; hinge < 2; ++hinge)
    {
      if (fixed_hinge >= 0 && hinge != fixed_hinge)
      {
        continue;
      }
      std::vector<int> hist(nbins, 0);
      std::vector<double> angles(cols.size(), std::numeric_limits<double>::quiet_NaN());
      std::vector<double> rhos(cols.size(), 0.0);
      for (std::size_t k = 0; k < cols.size(); ++k)
      {
        if (!cols[k].valid)
        {
          continue;
        }
        const double s = dot(sub(cols[k].q, a), d);
        const double along = hinge == 0 ? s : w - s;
        const double rho = std::hypot(along, cols[k].off);
        if (rho < 0.15 || rho > w + 0.1 || along < -0.05)
        {
          continue;
        }
        const double ang = std::atan2(cols[k].off, along);
        angles[k] = ang;
        rhos[k] = rho;
        const int b = static_cast<int>(std::lround(ang / bin)) + nbins / 2;
        if (b >= 0 && b < nbins)
        {
          ++hist[static_cast<std::size_t>(b)];
        }
      }
      double mode = fixed_angle;
      if (fixed_hinge < 0)
      {
        int top = -1;
        for (int b = 2; b + 2 < nbins; ++b)
        {
          const int sum = hist[b - 2] + hist[b - 1] + hist[b] + hist[b + 1] + hist[b + 2];
          if (sum > top)
          {
            top = sum;
            mode = (b - nbins / 2) * bin;
          }
        }
      }
      double in = 0.0, sum_a = 0.0, rho_min = 1e9, rho_max = 0.0;
      int count = 0;
      LineFit leaf_fit;
      for (std::size_t k = 0; k < cols.size(); ++k)
      {
        if (std::isfinite(angles[k]) && std::fabs(angles[k] - mode) <= 0.07)
        {
          in += cols[k].weight;
          sum_a += angles[k];
          ++count;
          leaf_fit.add(cols[k].q);
          rho_min = std::min(rho_min, rhos[k]);
          rho_max = std::max(rho_max, rhos[k]);
        }
      }
      if (count > best)
      {
        best = count;
        e.hinge = hinge;
        e.mode_angle = mode;
        e.leaf_angle = count > 0 ? sum_a / count : mode;
        e.leaf_count = count;
        e.leaf_fit = leaf_fit;
        e.leaf_rho_max = rho_max;
        e.leaf_weight = in;
        e.leaf_extent = count > 0 ? (rho_max - std::min(rho_min, 0.15)) / w : 0.0;
      }
    }
    // The leaf's angle to the wall from the line through its points (the hinge-relative angles are biased when
    // the hinge lies behind the wall face): refit with the points within 3 cm of the first line.
    if (e.leaf_count >= 3)
    {
      P2 fc, fd;
      e.leaf_fit.line(&fc, &fd);
      LineFit refit;
      double off_sum = 0.0;
      for (const Col& col : cols)
      {
        if (col.valid && std::fabs(-(col.q.x - fc.x) * fd.f + (col.q.f - fc.f) * fd.x) <= 0.03)
        {
          refit.add(col.q);
          off_sum += col.off;
        }
      }
      if (refit.n >= 3.0)
      {
        refit.line(&fc, &fd);
        const double mag = std::acos(std::min(1.0, std::fabs(dot(fd, d))));
        e.leaf_angle = off_sum >= 0.0 ? mag : -mag;
      }
    }
    const double abs_angle = std::fabs(e.leaf_angle);
    if (abs_angle >= c_.half_open_min_angle && abs_angle <= c_.half_open_max_angle)
    {
      e.leaf = e.leaf_weight;
    }
    else if (abs_angle > c_.half_open_max_angle)
    {
      e.wide_leaf = e.leaf_weight;
    }
    return e;
  }

  const DoorDetectorConfig& c_;
  const Frame& fr_;
  double cp_, sp_;
};

}  // namespace

std::vector<DetectedDoor> DoorDetector::detect(const CloudView& cloud, DoorDetectorStats* stats) const
{
  DoorDetectorStats local_stats;
  DoorDetectorStats& st = stats != nullptr ? *stats : local_stats;
  st = DoorDetectorStats();
  std::vector<DetectedDoor> doors;
  if (cloud.data == nullptr || cloud.width < 8 || cloud.height < 8 || cloud.point_step < 12 ||
      cloud.row_step < cloud.point_step * static_cast<std::size_t>(cloud.width))
  {
    return doors;
  }
  const DoorDetectorConfig& c = config_;
  const bool swap = cloud.big_endian != hostIsBigEndian();
  const double cp = std::cos(c.camera_pitch);
  const double sp = std::sin(c.camera_pitch);
  const int W = cloud.width;
  const int H = cloud.height;
  const int rows = (H + c.row_step - 1) / c.row_step;
  const double mid = 0.5 * (c.band_low + c.band_high);
  // Pass 1: level-frame points binned per column and band; sums for the ray fits.
  std::vector<float> buf_lo(static_cast<std::size_t>(W) * rows), buf_hi(static_cast<std::size_t>(W) * rows);
  std::vector<int> n_lo(W, 0), n_hi(W, 0);
  double su = 0, sr = 0, suu = 0, sur = 0, sn = 0;
  double sv = 0, sq = 0, svv = 0, svq = 0, snv = 0;
  for (int v = 0; v < H; v += c.row_step)
  {
    const std::uint8_t* row = cloud.data + static_cast<std::size_t>(v) * cloud.row_step;
    double row_su = 0, row_sr = 0, row_suu = 0, row_sur = 0, row_n = 0, row_sq = 0;
    for (int u = 0; u < W; ++u)
    {
      const std::uint8_t* pt = row + static_cast<std::size_t>(u) * cloud.point_step;
      const float z = readFloat(pt + cloud.z_offset, swap);
      if (!(z >= c.min_range && z <= c.max_range))
      {
        continue;
      }
      const float x = readFloat(pt + cloud.x_offset, swap);
      const float y = readFloat(pt + cloud.y_offset, swap);
      if (!std::isfinite(x) || !std::isfinite(y))
      {
        continue;
      }
      ++st.valid_points;
      const double r = x / z;
      row_su += u;
      row_sr += r;
      row_suu += static_cast<double>(u) * u;
      row_sur += u * r;
      row_n += 1.0;
      row_sq += y / z;
      const double f = z * cp - y * sp;  // level frame (file comment)
      const double h = c.camera_height - y * cp - z * sp;
      if (h < c.band_low || h > c.band_high)
      {
        continue;
      }
      const std::size_t slot = static_cast<std::size_t>(u) * rows;
      if (h < mid)
      {
        buf_lo[slot + n_lo[u]++] = static_cast<float>(f);
      }
      else
      {
        buf_hi[slot + n_hi[u]++] = static_cast<float>(f);
      }
    }
    su += row_su;
    sr += row_sr;
    suu += row_suu;
    sur += row_sur;
    sn += row_n;
    if (row_n > 0)
    {
      const double q = row_sq / row_n;
      sv += v;
      sq += q;
      svv += static_cast<double>(v) * v;
      svq += v * q;
      snv += 1.0;
    }
  }
  Frame fr;
  fr.width = W;
  fr.height = H;
  fr.rays = linearFit(sn, su, sr, suu, sur, &fr.ratio_a, &fr.ratio_b) &&
            linearFit(snv, sv, sq, svv, svq, &fr.row_a, &fr.row_b);
  if (!fr.rays)
  {
    return doors;
  }
  // Column medians: full band, lower and upper halves.
  const int min_pts = std::max(1, c.min_column_points / c.row_step);
  for (Profile* p : {&fr.full, &fr.lower, &fr.upper})
  {
    p->f.assign(W, NAN_F);
    p->n.assign(W, 0);
  }
  std::vector<float> tmp(static_cast<std::size_t>(2 * rows));
  for (int u = 0; u < W; ++u)
  {
    const std::size_t slot = static_cast<std::size_t>(u) * rows;
    const int a = n_lo[u], b = n_hi[u];
    std::copy(buf_lo.begin() + slot, buf_lo.begin() + slot + a, tmp.begin());
    std::copy(buf_hi.begin() + slot, buf_hi.begin() + slot + b, tmp.begin() + a);
    if (a + b >= min_pts)
    {
      fr.full.f[u] = median(tmp.data(), a + b);
      fr.full.n[u] = (a + b) * c.row_step;
      ++st.profile_columns;
    }
    if (a >= std::max(1, min_pts / 2))
    {
      fr.lower.f[u] = median(buf_lo.data() + slot, a);
      fr.lower.n[u] = a * c.row_step;
    }
    if (b >= std::max(1, min_pts / 2))
    {
      fr.upper.f[u] = median(buf_hi.data() + slot, b);
      fr.upper.n[u] = b * c.row_step;
    }
  }
  Detection det(c, fr);
  const std::vector<Segment> segs = det.segments(fr.full);
  st.segments = segs.size();

  std::vector<DetectedDoor> candidates;
  for (std::size_t i = 0; i < segs.size(); ++i)
  {
    const Segment& si = segs[i];
    if (si.length < c.min_wall_length)
    {
      continue;
    }
    for (std::size_t j = i + 1; j < segs.size() && j <= i + 10; ++j)
    {
      const Segment& sj = segs[j];
      if (sj.length < c.min_wall_length)
      {
        continue;
      }
      const double cosang = dot(si.d, sj.d);
      const double sinang = std::fabs(si.d.x * sj.d.f - si.d.f * sj.d.x);
      if (cosang <= 0.0 || std::atan2(sinang, cosang) > c.collinear_angle)
      {
        continue;
      }
      P2 ai, bj;
      det.point(fr.full, si.col1, &ai);
      det.point(fr.full, sj.col0, &bj);
      if (si.fit.distance(bj) > c.collinear_offset || sj.fit.distance(ai) > c.collinear_offset)
      {
        continue;
      }
      LineFit joint = si.fit;
      joint.add(sj.fit);
      P2 lc, ld;
      joint.line(&lc, &ld);
      if (dot(sub(bj, ai), ld) < 0.0)
      {
        ld.x = -ld.x;
        ld.f = -ld.f;
      }
      P2 ln{-ld.f, ld.x};
      if (dot(ln, lc) > 0.0)  // towards the sensor (the origin)
      {
        ln.x = -ln.x;
        ln.f = -ln.f;
      }
      const P2 a{lc.x + dot(sub(ai, lc), ld) * ld.x, lc.f + dot(sub(ai, lc), ld) * ld.f};
      const P2 b{lc.x + dot(sub(bj, lc), ld) * ld.x, lc.f + dot(sub(bj, lc), ld) * ld.f};
      const double w = dot(sub(b, a), ld);
      if (w < c.min_width - c.width_tolerance || w > c.max_width + c.width_tolerance)
      {
        continue;
      }
      ++st.candidates;
      const OpeningEvidence e = det.evidence(fr.full, si.col1, sj.col0, lc, ld, ln, a, w, -1, 0.0);
      if (!(e.total > 0.5 * w))
      {
        ++st.rejected;
        continue;
      }
      DetectedDoorState state = DetectedDoorState::UNKNOWN;
      double support = 0.0;
      const double t = e.total;
      if (e.recess >= c.closed_min_fraction * t && e.recess_angle <= c.closed_max_angle && e.coplanar <= 0.2 * t)
      {
        state = DetectedDoorState::CLOSED;
        support = (e.recess + e.coplanar) / t;
      }
      else if (e.leaf > 0.0 && e.leaf_extent >= c.half_open_min_fraction && e.leaf_count >= 4 &&
               e.front - (e.leaf_angle < 0.0 ? e.leaf : 0.0) <= c.max_front_fraction * t)
      {
        state = DetectedDoorState::HALF_OPEN;
        support =
            std::min(1.0, std::max(e.leaf_extent, (e.leaf + e.through + (e.leaf_angle < 0.0 ? 0.0 : e.recess)) / t));
      }
      else if (e.through + e.wide_leaf >= c.open_min_fraction * t && e.front <= c.max_front_fraction * t &&
               e.coplanar <= 0.2 * t)
      {
        state = DetectedDoorState::OPEN;
        support = std::min(1.0, (e.through + e.wide_leaf + e.recess) / t);
      }
      if (state == DetectedDoorState::UNKNOWN)
      {
        ++st.rejected;
        continue;
      }
      // A leaf swinging towards the sensor hides the wall next to its hinge: the hinge edge is where the leaf's
      // line meets the wall line, when that lies up to 0.3 m beyond the end of the wall seen.
      P2 ea = a, eb = b;
      double ew = w;
      if (state == DetectedDoorState::HALF_OPEN && e.leaf_angle < 0.0 && e.leaf_fit.n >= 4.0)
      {
        P2 fc, fd;
        e.leaf_fit.line(&fc, &fd);
        const double den = fd.x * ln.x + fd.f * ln.f;
        if (std::fabs(den) > 1e-6)
        {
          const double tq = dot(sub(lc, fc), ln) / den;
          const P2 hinge{fc.x + tq * fd.x, fc.f + tq * fd.f};
          const double sh = dot(sub(hinge, a), ld);
          if (e.hinge == 1 && sh > w && sh < w + 0.3)
          {
            eb = hinge;
            ew = sh;
          }
          else if (e.hinge == 0 && sh < 0.0 && sh > -0.3)
          {
            ea = hinge;
            ew = w - sh;
          }
        }
        // Seen from the side it swings into, the leaf may also hide the other jamb: a leaf is as long as the
        // opening is wide, so an opening wider than the leaf seen ends at the leaf's length from the hinge.
        if (ew > e.leaf_rho_max + 0.1 && e.leaf_rho_max >= c.min_width)
        {
          const P2 hinge = e.hinge == 0 ? ea : eb;
          const double sign = e.hinge == 0 ? 1.0 : -1.0;
          const P2 other{hinge.x + sign * e.leaf_rho_max * ld.x, hinge.f + sign * e.leaf_rho_max * ld.f};
          (e.hinge == 0 ? eb : ea) = other;
          ew = e.leaf_rho_max;
        }
        if (ew > c.max_width + c.width_tolerance)
        {
          ++st.rejected;
          continue;
        }
      }
      // Vertical check: both halves of the band show the walls and the state.
      bool vertical_ok = true;
      if (c.vertical_check)
      {
        for (const Profile* p : {&fr.lower, &fr.upper})
        {
          int wall_cols = 0, wall_ok = 0;
          for (const Segment* s : {&si, &sj})
          {
            for (int u = s->col0; u <= s->col1; ++u)
            {
              P2 q;
              if (det.point(*p, u, &q))
              {
                ++wall_cols;
                const double off = -dot(sub(q, lc), ln);
                if (std::fabs(off) <= std::max(c.collinear_offset, 2.0 * det.tolerance(*p, u, q.f)))
                {
                  ++wall_ok;
                }
              }
            }
          }
          const int span = (si.col1 - si.col0 + 1) + (sj.col1 - sj.col0 + 1);
          if (wall_cols < span / 2)
          {
            continue;  // this half is mostly out of view
          }
          if (wall_ok < 0.6 * wall_cols)
          {
            vertical_ok = false;
            break;
          }
          const OpeningEvidence h = det.evidence(*p, si.col1, sj.col0, lc, ld, ln, a, w,
                                                 state == DetectedDoorState::HALF_OPEN ? e.hinge : -1, e.mode_angle);
          if (!(h.total > 0.0))
          {
            continue;
          }
          bool agree = false;
          if (state == DetectedDoorState::CLOSED)
          {
            agree = h.recess + h.coplanar >= 0.5 * h.total;
          }
          else if (state == DetectedDoorState::HALF_OPEN)
          {
            agree = h.leaf > 0.0 && h.leaf_extent >= 0.5 * c.half_open_min_fraction;
          }
          else
          {
            agree = h.through + h.wide_leaf + h.recess + h.mid >= 0.5 * h.total &&
                    h.front <= 2.0 * c.max_front_fraction * h.total;
          }
          if (!agree)
          {
            vertical_ok = false;
            break;
          }
        }
      }
      if (!vertical_ok)
      {
        ++st.rejected;
        continue;
      }
      // Lintel: rows above the band through the middle half of the opening.
      const int u0 = si.col1 + (sj.col0 - si.col1) / 4;
      const int u1 = sj.col0 - (sj.col0 - si.col1) / 4;
      const double lintel_tol = state == DetectedDoorState::CLOSED ? std::max(0.008, 0.5 * e.recess_offset) : 0.1;
      double lintel = std::numeric_limits<double>::quiet_NaN();
      double top_seen = c.band_high;
      bool too_tall = false;
      int lintel_rows = 0;
      std::vector<float> offs, wall_offs;
      int not_wall_rows = 0;
      bool no_walls = false;
      double wall_top = c.band_high;
      for (int v = H - 1; v >= 0; --v)  // bottom to top of the image
      {
        // Height of row v where the middle column's ray crosses the wall line.
        const int um = (u0 + u1) / 2;
        const double rx = fr.ratio_a * um + fr.ratio_b;
        const double qy = fr.row_a * v + fr.row_b;
        const double rf = cp - qy * sp;
        const double ru = -qy * cp - sp;
        const double den = ln.x * rx + ln.f * rf;
        if (!(std::fabs(den) > 1e-9))
        {
          continue;
        }
        const double tt = dot(ln, lc) / den;
        const double hv = c.camera_height + tt * ru;
        if (hv < c.band_high - 0.2)
        {
          continue;
        }
        offs.clear();
        int nan_count = 0;
        const std::uint8_t* row = cloud.data + static_cast<std::size_t>(v) * cloud.row_step;
        for (int u = u0; u <= u1; ++u)
        {
          const std::uint8_t* pt = row + static_cast<std::size_t>(u) * cloud.point_step;
          const float z = readFloat(pt + cloud.z_offset, swap);
          const float y = readFloat(pt + cloud.y_offset, swap);
          const float x = readFloat(pt + cloud.x_offset, swap);
          if (!(z >= c.min_range && z <= c.max_range) || !std::isfinite(x) || !std::isfinite(y))
          {
            ++nan_count;
            continue;
          }
          const P2 q{x, z * cp - y * sp};
          offs.push_back(static_cast<float>(-dot(sub(q, lc), ln)));
        }
        const int total = nan_count + static_cast<int>(offs.size());
        if (total == 0)
        {
          continue;
        }
        top_seen = std::max(top_seen, hv);
        // Walls go up to the lintel: beside the edges the wall line holds above the band too (not so for two
        // cabinets with a gap between them).
        if (hv > c.band_high && hv < c.max_height)
        {
          bool walls = true;
          for (int side = 0; side < 2; ++side)
          {
            const int ua = side == 0 ? std::max(si.col0, si.col1 - 6) : sj.col0 + 1;
            const int ub = side == 0 ? si.col1 - 1 : std::min(sj.col1, sj.col0 + 6);
            wall_offs.clear();
            for (int u = ua; u <= ub; ++u)
            {
              const std::uint8_t* pt = row + static_cast<std::size_t>(u) * cloud.point_step;
              const float z = readFloat(pt + cloud.z_offset, swap);
              const float y = readFloat(pt + cloud.y_offset, swap);
              const float x = readFloat(pt + cloud.x_offset, swap);
              if (z >= c.min_range && z <= c.max_range && std::isfinite(x) && std::isfinite(y))
              {
                wall_offs.push_back(static_cast<float>(-dot(sub(P2{x, z * cp - y * sp}, lc), ln)));
              }
            }
            if (wall_offs.size() >= 2 &&
                std::fabs(median(wall_offs.data(), static_cast<int>(wall_offs.size()))) > c.collinear_offset)
            {
              walls = false;
            }
          }
          not_wall_rows = walls ? 0 : not_wall_rows + 1;
          if (walls)
          {
            wall_top = std::max(wall_top, hv);
          }
          if (not_wall_rows >= 4)
          {
            no_walls = true;
            break;
          }
        }
        bool lintel_like = false;
        if (nan_count * 2 < total)
        {
          const float m = median(offs.data(), static_cast<int>(offs.size()));
          lintel_like = std::fabs(m) <= lintel_tol;
        }
        if (lintel_like)
        {
          if (++lintel_rows >= 3 && !std::isfinite(lintel))
          {
            lintel = hv;
          }
        }
        else
        {
          lintel_rows = 0;
          if (!std::isfinite(lintel) && hv > c.max_height)
          {
            too_tall = true;
          }
        }
        if (std::isfinite(lintel))
        {
          break;
        }
      }
      if (too_tall || no_walls || wall_top < c.min_wall_top || (std::isfinite(lintel) && lintel < c.min_height) ||
          (state == DetectedDoorState::CLOSED && c.closed_requires_lintel && !std::isfinite(lintel)))
      {
        ++st.rejected;
        continue;
      }
      double conf = support;
      conf *= std::min(1.0, std::min(si.length, sj.length) / (2.0 * c.min_wall_length));
      if (ew < c.min_width || ew > c.max_width)
      {
        conf *= 0.75;
      }
      if (conf < c.min_confidence)
      {
        ++st.rejected;
        continue;
      }
      DetectedDoor door;
      // Level frame (X, F, U) to optical: y = -sin(p) F - cos(p) U, z = cos(p) F - sin(p) U.
      auto optical = [&](const P2& q, double up)
      { return Eigen::Vector3d(q.x, -sp * q.f - cp * up, cp * q.f - sp * up); };
      const double floor_u = -c.camera_height;
      // Reported centre_depth behind the wall face (the middle of the opening).
      const P2 back{-c.centre_depth * ln.x, -c.centre_depth * ln.f};
      door.left_edge = optical(P2{ea.x + back.x, ea.f + back.f}, floor_u);
      door.right_edge = optical(P2{eb.x + back.x, eb.f + back.f}, floor_u);
      door.centre = 0.5 * (door.left_edge + door.right_edge);
      door.normal = Eigen::Vector3d(ln.x, -sp * ln.f, cp * ln.f);
      door.normal.normalize();
      door.width = ew;
      door.lintel_seen = std::isfinite(lintel);
      door.height = door.lintel_seen ? lintel : top_seen;
      door.state = state;
      if (state == DetectedDoorState::HALF_OPEN)
      {
        door.leaf_angle = std::fabs(e.leaf_angle);
      }
      door.confidence = std::max(0.0, std::min(1.0, conf));
      door.left_column = si.col1;
      door.right_column = sj.col0;
      candidates.push_back(door);
    }
  }
  // Overlapping candidates: the most confident wins (ties: the narrower, then the leftmost).
  std::sort(candidates.begin(), candidates.end(),
            [](const DetectedDoor& x, const DetectedDoor& y)
            {
              if (x.confidence != y.confidence)
                return x.confidence > y.confidence;
              if (x.width != y.width)
                return x.width < y.width;
              return x.left_column < y.left_column;
            });
  for (const DetectedDoor& d : candidates)
  {
    bool overlaps = false;
    for (const DetectedDoor& k : doors)
    {
      if (d.left_column < k.right_column && k.left_column < d.right_column)
      {
        overlaps = true;
        break;
      }
    }
    if (!overlaps)
    {
      doors.push_back(d);
    }
    else
    {
      ++st.rejected;
    }
  }
  std::sort(doors.begin(), doors.end(),
            [](const DetectedDoor& x, const DetectedDoor& y) { return x.left_column < y.left_column; });
  return doors;
}

}  // namespace semantic_places
