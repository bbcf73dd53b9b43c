/**
 * @file laser_features.cpp
 * @brief Mozos set B / set P and the Siemiatkowska polygon parameters (formulas and decisions: laser_features.h).
 *
 * Speed: the parameter grids are evaluated in O(M + K) (difference arrays / histograms over the grid instead of one
 * pass per threshold), trigonometry of the beam angles is cached per thread (beamEndpoints()), the DFT is evaluated
 * only at the kept harmonics with a twiddle table, and all buffers are per-thread scratch that only grows.
 */
#include "semantic_places/core/laser_features.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace semantic_places
{
namespace
{
constexpr double PI = 3.14159265358979323846;
constexpr double TWO_PI = 2.0 * PI;

bool fail(std::string* error, const std::string& message)
{
  if (error != nullptr)
  {
    *error = message;
  }
  return false;
}

/// Shortest fixed-point text of a grid value: 0.45, 7.5, 1.
std::string formatValue(double v)
{
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6f", v);
  std::string text(buffer);
  while (!text.empty() && text.back() == '0')
  {
    text.pop_back();
  }
  if (!text.empty() && text.back() == '.')
  {
    text.pop_back();
  }
  return text;
}

/// theta_k = first + k * step with an integer counter (md "Feature count": never accumulate a float step).
std::vector<double> makeGrid(double first, double step, int count)
{
  std::vector<double> grid(static_cast<std::size_t>(std::max(0, count)));
  for (std::size_t k = 0; k < grid.size(); ++k)
  {
    grid[k] = first + static_cast<double>(k) * step;
  }
  return grid;
}

/// First k with grid[k] > v (strict) or, with at_least, grid[k] >= v; grid uniform from first with 1/step inv_step.
inline std::size_t gridIndex(const std::vector<double>& grid, double first, double inv_step, double v, bool at_least)
{
  const std::size_t count = grid.size();
  const double f = (v - first) * inv_step;
  std::size_t k = 0;
  if (f >= static_cast<double>(count))
  {
    k = count;
  }
  else if (f > 0.0)
  {
    k = static_cast<std::size_t>(f);
  }
  // Exact fix-up against the very values that name the features.
  if (at_least)
  {
    while (k > 0 && grid[k - 1] >= v)
    {
      --k;
    }
    while (k < count && grid[k] < v)
    {
      ++k;
    }
  }
  else
  {
    while (k > 0 && grid[k - 1] > v)
    {
      --k;
    }
    while (k < count && grid[k] <= v)
    {
      ++k;
    }
  }
  return k;
}

/// Population mean and standard deviation (two passes, about the mean).
void meanStd(const double* a, std::size_t n, double* mean, double* stddev)
{
  *mean = 0.0;
  *stddev = 0.0;
  if (n == 0)
  {
    return;
  }
  // Four interleaved accumulators (fixed order, so still deterministic) break the add latency chain.
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
  {
    s0 += a[i];
    s1 += a[i + 1];
    s2 += a[i + 2];
    s3 += a[i + 3];
  }
  for (; i < n; ++i)
  {
    s0 += a[i];
  }
  const double m = ((s0 + s1) + (s2 + s3)) / static_cast<double>(n);
  double q0 = 0.0, q1 = 0.0, q2 = 0.0, q3 = 0.0;
  for (i = 0; i + 4 <= n; i += 4)
  {
    const double d0 = a[i] - m;
    const double d1 = a[i + 1] - m;
    const double d2 = a[i + 2] - m;
    const double d3 = a[i + 3] - m;
    q0 += d0 * d0;
    q1 += d1 * d1;
    q2 += d2 * d2;
    q3 += d3 * d3;
  }
  for (; i < n; ++i)
  {
    const double d = a[i] - m;
    q0 += d * d;
  }
  *mean = m;
  *stddev = std::sqrt(((q0 + q1) + (q2 + q3)) / static_cast<double>(n));
}

/// Ratio guarded for degenerate denominators; fallback when den is 0, capped at SHAPE_RATIO_CAP.
double safeRatio(double num, double den, double fallback)
{
  if (!(den > 0.0))
  {
    return num > 0.0 ? SHAPE_RATIO_CAP : fallback;
  }
  return std::min(SHAPE_RATIO_CAP, num / den);
}

double angularDistance(double a, double b)
{
  double d = std::fmod(std::fabs(a - b), TWO_PI);
  if (d > PI)
  {
    d = TWO_PI - d;
  }
  return d;
}

uint32_t fnv1a(const std::string& text, uint32_t hash)
{
  for (unsigned char c : text)
  {
    hash ^= c;
    hash *= 16777619u;
  }
  return hash;
}

/// Per-thread buffers of extract().
struct FeatureScratch
{
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> diff;
  std::vector<double> ratio;
  std::vector<double> smooth;
  std::vector<double> dist;
  std::vector<std::size_t> minima;
  std::vector<double> grid_cnt;
  std::vector<double> grid_lo;
  std::vector<double> grid_lo2;
  std::vector<double> grid_full;
  std::vector<double> grid_full2;
  std::vector<std::size_t> hist;
  std::vector<double> cum;
  std::vector<double> zr;
  std::vector<double> zi;
  std::vector<double> coef_pos;  // |a_n|, n >= 0
  std::vector<double> coef_neg;  // |a_-n|
  std::vector<double> values;
  std::vector<Point2> raw;
  ApproxPolygon polygon;
};

FeatureScratch& featureScratch()
{
  thread_local FeatureScratch scratch;
  return scratch;
}

enum class ParamKind
{
  kDouble,
  kInt,
  kBool
};

struct Param
{
  const char* key;
  ParamKind kind;
  double* d;
  int* i;
  bool* b;
};

Param pd(const char* key, double* v)
{
  return Param{key, ParamKind::kDouble, v, nullptr, nullptr};
}
Param pi(const char* key, int* v)
{
  return Param{key, ParamKind::kInt, nullptr, v, nullptr};
}
Param pb(const char* key, bool* v)
{
  return Param{key, ParamKind::kBool, nullptr, nullptr, v};
}

/// Every parameter of a config, in the fixed order of toKeyValues().
std::vector<Param> parameters(FeatureConfig* c)
{
  HoughPolygonConfig* h = &c->hough;
  return {pd("cut_min", &c->cut_min),
          pd("cut_step", &c->cut_step),
          pi("cut_count", &c->cut_count),
          pd("gap_min", &c->gap_min),
          pd("gap_step", &c->gap_step),
          pi("gap_count", &c->gap_count),
          pd("rel_gap_min", &c->rel_gap_min),
          pd("rel_gap_step", &c->rel_gap_step),
          pi("rel_gap_count", &c->rel_gap_count),
          pb("normalise_counts", &c->normalise_counts),
          pb("include_max_range_fraction", &c->include_max_range_fraction),
          pd("minima_smoothing", &c->minima_smoothing),
          pd("minima_min_separation", &c->minima_min_separation),
          pi("fourier_count", &c->fourier_count),
          pi("fourier_samples", &c->fourier_samples),
          pd("hough_rho_step", &h->rho_step),
          pd("hough_theta_step", &h->theta_step),
          pi("hough_min_votes", &h->min_votes),
          pd("hough_inlier_distance", &h->inlier_distance),
          pi("hough_min_points", &h->min_points),
          pd("hough_split_gap", &h->split_gap),
          pd("hough_max_beam_gap", &h->max_beam_gap),
          pd("hough_vote_spread", &h->vote_spread),
          pd("hough_normal_half_window", &h->normal_half_window),
          pd("hough_parallel_angle", &h->parallel_angle),
          pd("hough_corner_max_extension", &h->corner_max_extension),
          pi("hough_max_lines", &h->max_lines)};
}

/// Harmonic of the j-th Fourier descriptor: -1, +2, -2, +3, -3, ...
int fourierHarmonic(int j)
{
  if (j == 0)
  {
    return -1;
  }
  const int magnitude = (j + 1) / 2 + 1;
  return (j % 2 == 1) ? magnitude : -magnitude;
}

}  // namespace

bool FeatureConfig::validate(std::string* error) const
{
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto grid_ok = [&](double first, double step, int count, const char* what)
  {
    if (!positive(first) || !positive(step) || count < 0 || count > 10000)
    {
      return fail(error, std::string(what) + ": the first value and the step must be > 0, the count in [0, 10000]");
    }
    return true;
  };
  if (!grid_ok(cut_min, cut_step, cut_count, "cut (B3/B4) grid") ||
      !grid_ok(gap_min, gap_step, gap_count, "gap (B7) grid") ||
      !grid_ok(rel_gap_min, rel_gap_step, rel_gap_count, "relative gap (B15) grid"))
  {
    return false;
  }
  if (!std::isfinite(minima_smoothing) || minima_smoothing < 0.0)
  {
    return fail(error, "minima_smoothing must be >= 0");
  }
  if (!std::isfinite(minima_min_separation) || minima_min_separation < 0.0 || minima_min_separation > PI)
  {
    return fail(error, "minima_min_separation must be in [0, pi]");
  }
  if (fourier_count < 0 || fourier_count > 4096)
  {
    return fail(error, "fourier_count must be in [0, 4096]");
  }
  int max_n = 1;
  for (int j = 0; j < fourier_count; ++j)
  {
    max_n = std::max(max_n, std::abs(fourierHarmonic(j)));
  }
  if (fourier_samples < 2 * max_n + 1 || fourier_samples < 8 || fourier_samples > 65536)
  {
    return fail(error,
                "fourier_samples must be in [8, 65536] and > 2 * the highest harmonic (" + std::to_string(max_n) + ")");
  }
  return hough.validate(error);
}

std::vector<std::pair<std::string, double>> FeatureConfig::toKeyValues() const
{
  FeatureConfig copy = *this;
  std::vector<std::pair<std::string, double>> out;
  for (const Param& p : parameters(&copy))
  {
    double value = 0.0;
    switch (p.kind)
    {
      case ParamKind::kDouble:
        value = *p.d;
        break;
      case ParamKind::kInt:
        value = static_cast<double>(*p.i);
        break;
      case ParamKind::kBool:
        value = *p.b ? 1.0 : 0.0;
        break;
    }
    out.emplace_back(p.key, value);
  }
  return out;
}

bool FeatureConfig::fromKeyValues(const std::vector<std::pair<std::string, double>>& key_values, FeatureConfig* config,
                                  std::string* error)
{
  if (config == nullptr)
  {
    return fail(error, "FeatureConfig::fromKeyValues: config is null");
  }
  FeatureConfig result;
  std::vector<Param> params = parameters(&result);
  std::vector<bool> seen(params.size(), false);
  for (const auto& kv : key_values)
  {
    std::size_t k = 0;
    while (k < params.size() && kv.first != params[k].key)
    {
      ++k;
    }
    if (k == params.size())
    {
      return fail(error, "unknown feature parameter '" + kv.first + "'");
    }
    if (seen[k])
    {
      return fail(error, "feature parameter '" + kv.first + "' given twice");
    }
    seen[k] = true;
    const double v = kv.second;
    if (!std::isfinite(v))
    {
      return fail(error, "feature parameter '" + kv.first + "' is not finite");
    }
    switch (params[k].kind)
    {
      case ParamKind::kDouble:
        *params[k].d = v;
        break;
      case ParamKind::kInt:
        if (v != std::floor(v) || std::fabs(v) > 1.0e9)
        {
          return fail(error, "feature parameter '" + kv.first + "' must be an integer");
        }
        *params[k].i = static_cast<int>(v);
        break;
      case ParamKind::kBool:
        if (v != 0.0 && v != 1.0)
        {
          return fail(error, "feature parameter '" + kv.first + "' must be 0 or 1");
        }
        *params[k].b = v == 1.0;
        break;
    }
  }
  std::string reason;
  if (!result.validate(&reason))
  {
    return fail(error, "invalid feature parameters: " + reason);
  }
  *config = result;
  return true;
}

LaserFeatureExtractor::LaserFeatureExtractor(const FeatureConfig& config) : config_(config)
{
  std::string reason;
  if (!config_.validate(&reason))
  {
    throw std::invalid_argument("LaserFeatureExtractor: " + reason);
  }
  cuts_ = makeGrid(config_.cut_min, config_.cut_step, config_.cut_count);
  gap_thresholds_ = makeGrid(config_.gap_min, config_.gap_step, config_.gap_count);
  rel_thresholds_ = makeGrid(config_.rel_gap_min, config_.rel_gap_step, config_.rel_gap_count);
  for (int j = 0; j < config_.fourier_count; ++j)
  {
    fourier_n_.push_back(fourierHarmonic(j));
    fourier_max_n_ = std::max(fourier_max_n_, std::abs(fourier_n_.back()));
  }
  const int n_samples = config_.fourier_samples;
  twiddle_.resize(static_cast<std::size_t>(n_samples));
  for (int k = 0; k < n_samples; ++k)
  {
    const double a = -TWO_PI * k / n_samples;
    twiddle_[static_cast<std::size_t>(k)] = std::complex<double>(std::cos(a), std::sin(a));
  }

  const bool norm = config_.normalise_counts;
  names_.push_back("B1_mean_diff");
  names_.push_back("B2_std_diff");
  for (double c : cuts_)
  {
    names_.push_back("B3_mean_diff_cut_" + formatValue(c));
  }
  for (double c : cuts_)
  {
    names_.push_back("B4_std_diff_cut_" + formatValue(c));
  }
  names_.push_back("B5_mean_length");
  names_.push_back("B6_std_length");
  for (double g : gap_thresholds_)
  {
    names_.push_back(std::string(norm ? "B7_gaps_per_beam_thr_" : "B7_gap_count_thr_") + formatValue(g));
  }
  names_.push_back(norm ? "B8_fraction_beams_on_lines" : "B8_count_beams_on_lines");
  names_.push_back("B9_minima_distance");
  names_.push_back("B10_minima_angle");
  names_.push_back("B11_mean_ratio");
  names_.push_back("B12_std_ratio");
  names_.push_back("B13_mean_norm_length");
  names_.push_back("B14_std_norm_length");
  for (double r : rel_thresholds_)
  {
    names_.push_back(std::string(norm ? "B15_rel_gaps_per_beam_thr_" : "B15_rel_gap_count_thr_") + formatValue(r));
  }
  names_.push_back("B16_kurtosis");
  if (config_.include_max_range_fraction)
  {
    names_.push_back("X1_max_range_fraction");
  }
  names_.push_back("P1_area");
  names_.push_back("P2_perimeter");
  names_.push_back("P2b_area_over_perimeter");
  names_.push_back("P3_mean_centroid_dist");
  names_.push_back("P4_std_centroid_dist");
  for (int n : fourier_n_)
  {
    names_.push_back(std::string("P5_fourier_n") + (n > 0 ? "+" : "-") + std::to_string(std::abs(n)));
  }
  names_.push_back("P6_ellipse_major_semi_axis");
  names_.push_back("P6b_ellipse_axis_ratio");
  names_.push_back("P7_ellipse_minor_semi_axis");
  for (int k = 1; k <= 7; ++k)
  {
    names_.push_back("P8_hu" + std::to_string(k));
  }
  names_.push_back("P9_norm_compactness");
  names_.push_back("P10_norm_eccentricity");
  names_.push_back("P11_form_factor_area_over_circumcircle");
  names_.push_back("P12_circularity");
  names_.push_back("P13_norm_circularity");
  names_.push_back("P14_mean_norm_centroid_dist");
  names_.push_back("P15_std_norm_centroid_dist");
  names_.push_back("S_hough_ok");
  names_.push_back("S_eccentricity");
  names_.push_back("S_eccentricity_conic");
  names_.push_back("S_compactness");
  names_.push_back("S_max_side_length");
  names_.push_back("S_span_ratio");
}

std::string LaserFeatureExtractor::featureSetId() const
{
  uint32_t hash = 2166136261u;
  for (const std::string& name : names_)
  {
    hash = fnv1a(name + "\n", hash);
  }
  char buffer[64];
  for (const auto& kv : config_.toKeyValues())
  {
    std::snprintf(buffer, sizeof(buffer), "=%.17g\n", kv.second);
    hash = fnv1a(kv.first + buffer, hash);
  }
  std::snprintf(buffer, sizeof(buffer), "%08x", static_cast<unsigned>(hash));
  return "mozos_bp+siemiatkowska/v" + std::to_string(VERSION) + "/" + buffer;
}

std::size_t LaserFeatureExtractor::indexOf(const std::string& name) const
{
  return static_cast<std::size_t>(std::find(names_.begin(), names_.end(), name) - names_.begin());
}

bool LaserFeatureExtractor::extract(const LaserScan& scan, const ScanPolicy& policy, float* out,
                                    std::string* error) const
{
  thread_local CleanScan clean;
  if (!cleanScan(scan, policy, &clean, error))
  {
    return false;
  }
  return extract(clean, out, error);
}

bool LaserFeatureExtractor::extract(const CleanScan& scan, float* out, std::string* error) const
{
  if (out == nullptr)
  {
    return fail(error, "extract: out is null");
  }
  const std::size_t m = scan.ranges.size();
  if (m == 0)
  {
    return fail(error, "extract: the scan has no beams");
  }
  if (scan.angles.size() != m || scan.max_range.size() != m)
  {
    return fail(error, "extract: ranges, angles and max_range differ in size");
  }
  if (!(scan.angle_increment > 0.0) || !std::isfinite(scan.angle_increment))
  {
    return fail(error, "extract: angle_increment must be finite and > 0");
  }
  const double* l = scan.ranges.data();
  for (std::size_t i = 0; i < m; ++i)
  {
    if (!(l[i] > 0.0) || !std::isfinite(l[i]) || !std::isfinite(scan.angles[i]) ||
        (i > 0 && !(scan.angles[i] > scan.angles[i - 1])))
    {
      return fail(error, "extract: beam " + std::to_string(i) +
                             " breaks the CleanScan rules (length finite and > 0, angles increasing)");
    }
  }

  FeatureScratch& s = featureScratch();
  const bool full = scan.full_circle;
  const std::size_t nd = full ? m : m - 1;  // consecutive pairs (md "180 vs 360": no wrap on a partial scan)
  const double inv_nd = nd > 0 ? 1.0 / static_cast<double>(nd) : 0.0;
  const double inv_m = 1.0 / static_cast<double>(m);
  s.values.resize(names_.size());
  double* v = s.values.data();
  std::size_t o = 0;

  // Beam endpoints and the polygon P(z) (closed through the origin on a partial field of view).
  const std::size_t n_vertices = full ? m : m + 1;
  s.x.resize(n_vertices);
  s.y.resize(n_vertices);
  beamEndpoints(scan, s.x.data(), s.y.data());
  if (!full)
  {
    s.x[m] = 0.0;
    s.y[m] = 0.0;
  }
  const double* x = s.x.data();
  const double* y = s.y.data();

  // ---- Set B (md "Set B") ----
  s.diff.resize(nd);
  s.ratio.resize(nd);
  for (std::size_t i = 0; i < nd; ++i)
  {
    const double a = l[i];
    const double b = l[i + 1 == m ? 0 : i + 1];
    const double lo = std::min(a, b);
    const double hi = std::max(a, b);
    s.diff[i] = hi - lo;   // Delta_i
    s.ratio[i] = lo / hi;  // r_i, md B11 (min/max, symmetric)
  }
  double mean = 0.0;
  double stddev = 0.0;
  meanStd(s.diff.data(), nd, &mean, &stddev);
  v[o++] = mean;    // B1
  v[o++] = stddev;  // B2

  // B3/B4: |min(a,t) - min(b,t)| is 0 for t <= lo, t - lo for lo < t < hi, hi - lo for t >= hi. Summing these
  // piecewise polynomials over the pairs with difference arrays gives every cut in O(M + K).
  const std::size_t n_cuts = cuts_.size();
  if (n_cuts > 0)
  {
    s.grid_cnt.assign(n_cuts + 1, 0.0);
    s.grid_lo.assign(n_cuts + 1, 0.0);
    s.grid_lo2.assign(n_cuts + 1, 0.0);
    s.grid_full.assign(n_cuts + 1, 0.0);
    s.grid_full2.assign(n_cuts + 1, 0.0);
    const double inv_step = 1.0 / config_.cut_step;
    for (std::size_t i = 0; i < nd; ++i)
    {
      const double a = l[i];
      const double b = l[i + 1 == m ? 0 : i + 1];
      const double lo = std::min(a, b);
      const double hi = std::max(a, b);
      if (!(hi > lo))
      {
        continue;
      }
      const std::size_t k1 = gridIndex(cuts_, config_.cut_min, inv_step, lo, false);  // first t > lo
      const std::size_t k2 = gridIndex(cuts_, config_.cut_min, inv_step, hi, true);   // first t >= hi
      s.grid_cnt[k1] += 1.0;
      s.grid_cnt[k2] -= 1.0;
      s.grid_lo[k1] += lo;
      s.grid_lo[k2] -= lo;
      s.grid_lo2[k1] += lo * lo;
      s.grid_lo2[k2] -= lo * lo;
      const double d = hi - lo;
      s.grid_full[k2] += d;
      s.grid_full2[k2] += d * d;
    }
    double cnt = 0.0, slo = 0.0, slo2 = 0.0, sfull = 0.0, sfull2 = 0.0;
    double* b3 = v + o;
    double* b4 = v + o + n_cuts;
    for (std::size_t k = 0; k < n_cuts; ++k)
    {
      cnt += s.grid_cnt[k];
      slo += s.grid_lo[k];
      slo2 += s.grid_lo2[k];
      sfull += s.grid_full[k];
      sfull2 += s.grid_full2[k];
      const double t = cuts_[k];
      const double sum1 = cnt * t - slo + sfull;                        // sum of d
      const double sum2 = cnt * t * t - 2.0 * slo * t + slo2 + sfull2;  // sum of d^2
      const double m1 = std::max(0.0, sum1 * inv_nd);
      b3[k] = m1;
      b4[k] = std::sqrt(std::max(0.0, sum2 * inv_nd - m1 * m1));  // clamped: no NaN from rounding
    }
    o += 2 * n_cuts;
  }

  meanStd(l, m, &mean, &stddev);
  const double length_mean = mean;
  const double length_std = stddev;
  v[o++] = length_mean;  // B5
  v[o++] = length_std;   // B6

  // B7: Delta_i > theta_g for the grid indices below the first theta_g >= Delta_i (histogram + suffix sums).
  {
    const std::size_t n_g = gap_thresholds_.size();
    s.hist.assign(n_g + 1, 0);
    const double inv_step = 1.0 / config_.gap_step;
    for (std::size_t i = 0; i < nd; ++i)
    {
      ++s.hist[gridIndex(gap_thresholds_, config_.gap_min, inv_step, s.diff[i], true)];
    }
    const double scale = config_.normalise_counts ? inv_nd : 1.0;
    std::size_t above = 0;
    for (std::size_t k = n_g; k-- > 0;)
    {
      above += s.hist[k + 1];
      v[o + k] = static_cast<double>(above) * scale;
    }
    o += n_g;
  }

  // B8 and the Siemiatkowska polygon share one Hough line extraction.
  ApproxPolygon& polygon = s.polygon;
  std::size_t on_lines = 0;
  std::string hough_error;
  extractLines(scan, config_.hough, &polygon.lines, &on_lines, &hough_error);
  v[o++] = config_.normalise_counts ? static_cast<double>(on_lines) * inv_m : static_cast<double>(on_lines);  // B8

  // B9/B10: smoothed scan, local minima, the two smallest with a minimum separation.
  {
    s.smooth.resize(m);
    long long w = std::llround(config_.minima_smoothing / scan.angle_increment);
    w = std::max<long long>(1, w);
    if (w % 2 == 0)
    {
      ++w;
    }
    long long half = w / 2;
    const long long mm = static_cast<long long>(m);
    if (full)
    {
      half = std::min(half, (mm - 1) / 2);
      // half <= (m - 1) / 2, so every index below needs at most one wrap (no integer division).
      const auto wrap = [mm](long long j) { return static_cast<std::size_t>(j < 0 ? j + mm : (j >= mm ? j - mm : j)); };
      double sum = 0.0;
      for (long long j = -half; j <= half; ++j)
      {
        sum += l[wrap(j)];
      }
      const double inv_w = 1.0 / static_cast<double>(2 * half + 1);
      double* smooth = s.smooth.data();
      for (long long i = 0; i < mm; ++i)
      {
        smooth[i] = sum * inv_w;
        sum += l[wrap(i + half + 1)] - l[wrap(i - half)];
      }
    }
    else
    {
      // Truncated window at the ends; prefix sums in the cum buffer.
      s.cum.resize(m + 1);
      s.cum[0] = 0.0;
      for (std::size_t i = 0; i < m; ++i)
      {
        s.cum[i + 1] = s.cum[i] + l[i];
      }
      for (long long i = 0; i < mm; ++i)
      {
        const long long lo = std::max<long long>(0, i - half);
        const long long hi = std::min<long long>(mm - 1, i + half);
        s.smooth[static_cast<std::size_t>(i)] =
            (s.cum[static_cast<std::size_t>(hi + 1)] - s.cum[static_cast<std::size_t>(lo)]) /
            static_cast<double>(hi - lo + 1);
      }
    }
    // Local minima; a plateau counts once, at its middle.
    const double* sm = s.smooth.data();
    s.minima.clear();
    if (full)
    {
      // Index start + q for q in [-1, 2m): at most two wraps, no integer division.
      const auto at = [m](std::size_t start, std::size_t q)
      {
        std::size_t i = start + q;
        while (i >= m)
        {
          i -= m;
        }
        return i;
      };
      std::size_t start = m;
      for (std::size_t i = 0; i < m; ++i)
      {
        if (sm[i] != sm[i == 0 ? m - 1 : i - 1])
        {
          start = i;
          break;
        }
      }
      if (start < m)
      {
        std::size_t q = 0;
        while (q < m)
        {
          const double value = sm[at(start, q)];
          std::size_t r = q;
          while (r + 1 < m && sm[at(start, r + 1)] == value)
          {
            ++r;
          }
          const double prev = sm[at(start, q + m - 1)];
          const double next = sm[at(start, r + 1)];
          if (prev > value && next > value)
          {
            s.minima.push_back(at(start, (q + r) / 2));
          }
          q = r + 1;
        }
      }
    }
    else
    {
      std::size_t i = 0;
      while (i < m)
      {
        std::size_t j = i;
        while (j + 1 < m && sm[j + 1] == sm[i])
        {
          ++j;
        }
        if (i > 0 && j + 1 < m && sm[i - 1] > sm[i] && sm[j + 1] > sm[i])
        {
          s.minima.push_back((i + j) / 2);
        }
        i = j + 1;
      }
    }
    const auto smaller = [&](std::size_t a, std::size_t b) { return sm[a] < sm[b] || (sm[a] == sm[b] && a < b); };
    std::size_t ia = m;
    for (std::size_t k : s.minima)
    {
      if (ia == m || smaller(k, ia))
      {
        ia = k;
      }
    }
    std::size_t ib = m;
    for (std::size_t k : s.minima)
    {
      if (k != ia && angularDistance(scan.angles[k], scan.angles[ia]) >= config_.minima_min_separation &&
          (ib == m || smaller(k, ib)))
      {
        ib = k;
      }
    }
    double b9 = 0.0;
    double b10 = 0.0;
    if (ia < m && ib < m)
    {
      const double fa = sm[ia] / l[ia];  // smoothed point = (s / l) * raw point
      const double fb = sm[ib] / l[ib];
      const double dx = fa * x[ia] - fb * x[ib];
      const double dy = fa * y[ia] - fb * y[ib];
      b9 = std::sqrt(dx * dx + dy * dy);
      b10 = angularDistance(scan.angles[ia], scan.angles[ib]);
    }
    v[o++] = b9;   // B9
    v[o++] = b10;  // B10
  }

  meanStd(s.ratio.data(), nd, &mean, &stddev);
  v[o++] = mean;    // B11
  v[o++] = stddev;  // B12

  double l_max = 0.0;
  for (std::size_t i = 0; i < m; ++i)
  {
    l_max = std::max(l_max, l[i]);
  }
  v[o++] = length_mean / l_max;  // B13 (mean of l_i / max l; l_max > 0)
  v[o++] = length_std / l_max;   // B14

  // B15: r_i < theta_r for the grid indices from the first theta_r > r_i on (histogram + prefix sums).
  {
    const std::size_t n_r = rel_thresholds_.size();
    s.hist.assign(n_r + 1, 0);
    const double inv_step = 1.0 / config_.rel_gap_step;
    for (std::size_t i = 0; i < nd; ++i)
    {
      ++s.hist[gridIndex(rel_thresholds_, config_.rel_gap_min, inv_step, s.ratio[i], false)];
    }
    const double scale = config_.normalise_counts ? inv_nd : 1.0;
    std::size_t below = 0;
    for (std::size_t k = 0; k < n_r; ++k)
    {
      below += s.hist[k];
      v[o + k] = static_cast<double>(below) * scale;
    }
    o += n_r;
  }

  // B16: excess kurtosis, 0 when all beams are (numerically) equal.
  {
    double m2 = 0.0;
    double m4 = 0.0;
    for (std::size_t i = 0; i < m; ++i)
    {
      const double d = l[i] - length_mean;
      const double d2 = d * d;
      m2 += d2;
      m4 += d2 * d2;
    }
    m2 *= inv_m;
    m4 *= inv_m;
    v[o++] = std::sqrt(m2) > 1e-9 * length_mean ? m4 / (m2 * m2) - 3.0 : 0.0;
  }

  if (config_.include_max_range_fraction)
  {
    std::size_t n_max = 0;
    for (std::size_t i = 0; i < m; ++i)
    {
      n_max += scan.max_range[i] != 0 ? 1 : 0;
    }
    v[o++] = static_cast<double>(n_max) * inv_m;  // X1
  }

  // ---- Set P (md "Set P") on P(z) ----
  const PolygonMoments mom = polygonMoments(x, y, n_vertices);
  const double area = mom.m00;
  const double perimeter = polygonPerimeter(x, y, n_vertices);
  v[o++] = area;                             // P1
  v[o++] = perimeter;                        // P2
  v[o++] = safeRatio(area, perimeter, 0.0);  // P2b
  s.dist.resize(m);
  double d_max = 0.0;
  for (std::size_t i = 0; i < m; ++i)
  {
    const double dx = x[i] - mom.cx;
    const double dy = y[i] - mom.cy;
    s.dist[i] = std::sqrt(dx * dx + dy * dy);
    d_max = std::max(d_max, s.dist[i]);
  }
  double r_max = d_max;  // for P11 the circle must hold every vertex, the origin too
  if (!full)
  {
    r_max = std::max(r_max, std::sqrt(mom.cx * mom.cx + mom.cy * mom.cy));
  }
  double dist_mean = 0.0;
  double dist_std = 0.0;
  meanStd(s.dist.data(), m, &dist_mean, &dist_std);
  v[o++] = dist_mean;  // P3
  v[o++] = dist_std;   // P4

  // P5-P7: uniform arc-length resampling, DFT at the kept harmonics only.
  {
    const std::size_t n_s = static_cast<std::size_t>(config_.fourier_samples);
    const std::size_t max_n = static_cast<std::size_t>(fourier_max_n_);
    s.coef_pos.assign(max_n + 1, 0.0);
    s.coef_neg.assign(max_n + 1, 0.0);
    if (perimeter > 0.0)
    {
      s.cum.resize(n_vertices + 1);
      s.cum[0] = 0.0;
      for (std::size_t i = 0; i < n_vertices; ++i)
      {
        const std::size_t j = i + 1 == n_vertices ? 0 : i + 1;
        const double dx = x[j] - x[i];
        const double dy = y[j] - y[i];
        s.cum[i + 1] = s.cum[i] + std::sqrt(dx * dx + dy * dy);
      }
      const double total = s.cum[n_vertices];
      s.zr.resize(n_s);
      s.zi.resize(n_s);
      std::size_t e = 0;
      for (std::size_t k = 0; k < n_s; ++k)
      {
        const double t = total * static_cast<double>(k) / static_cast<double>(n_s);
        while (e + 1 < n_vertices && s.cum[e + 1] <= t)
        {
          ++e;
        }
        const std::size_t e2 = e + 1 == n_vertices ? 0 : e + 1;
        const double len = s.cum[e + 1] - s.cum[e];
        const double u = len > 0.0 ? (t - s.cum[e]) / len : 0.0;
        s.zr[k] = x[e] + u * (x[e2] - x[e]);
        s.zi[k] = y[e] + u * (y[e2] - y[e]);
      }
      const double inv_ns = 1.0 / static_cast<double>(n_s);
      const double* zr = s.zr.data();
      const double* zi = s.zi.data();
      const std::complex<double>* tw = twiddle_.data();
      for (std::size_t n = 1; n <= max_n; ++n)
      {
        // a_n = sum z w and a_-n = sum z conj(w) share the four real products.
        double a = 0.0, b = 0.0, c = 0.0, d = 0.0;
        std::size_t idx = 0;
        const std::size_t step = n % n_s;
        for (std::size_t k = 0; k < n_s; ++k)
        {
          const double wr = tw[idx].real();
          const double wi = tw[idx].imag();
          a += zr[k] * wr;
          b += zi[k] * wi;
          c += zr[k] * wi;
          d += zi[k] * wr;
          idx += step;
          if (idx >= n_s)
          {
            idx -= n_s;
          }
        }
        const double pr = a - b;  // a_n
        const double pim = c + d;
        const double nr = a + b;  // a_-n
        const double nim = d - c;
        s.coef_pos[n] = std::sqrt(pr * pr + pim * pim) * inv_ns;
        s.coef_neg[n] = std::sqrt(nr * nr + nim * nim) * inv_ns;
      }
    }
    const double a1 = s.coef_pos[1];
    const double am1 = s.coef_neg[1];
    for (int n : fourier_n_)
    {
      const double mag = n > 0 ? s.coef_pos[static_cast<std::size_t>(n)] : s.coef_neg[static_cast<std::size_t>(-n)];
      v[o++] = a1 > 0.0 ? mag / a1 : 0.0;  // P5
    }
    const double major = a1 + am1;
    const double minor = std::fabs(a1 - am1);
    v[o++] = major;                                             // P6
    v[o++] = major > 0.0 ? safeRatio(major, minor, 1.0) : 1.0;  // P6b
    v[o++] = minor;                                             // P7
  }

  double hu[7];
  huInvariants(mom, hu);
  for (int k = 0; k < 7; ++k)
  {
    v[o++] = hu[k];  // P8
  }
  const double trace = mom.mu20 + mom.mu02;
  v[o++] = trace > 0.0 ? std::min(1.0, area * area / (TWO_PI * trace)) : 0.0;                       // P9, 1 for a disk
  v[o++] = momentEccentricity(mom);                                                                 // P10
  v[o++] = r_max > 0.0 ? std::min(1.0, area / (PI * r_max * r_max)) : 0.0;                          // P11
  v[o++] = area > 0.0 ? std::min(SHAPE_RATIO_CAP, perimeter * perimeter / area) : SHAPE_RATIO_CAP;  // P12
  v[o++] = perimeter > 0.0 ? 4.0 * PI * area / (perimeter * perimeter) : 0.0;                       // P13
  v[o++] = d_max > 0.0 ? dist_mean / d_max : 0.0;                                                   // P14
  v[o++] = d_max > 0.0 ? dist_std / d_max : 0.0;                                                    // P15

  // ---- Siemiatkowska polygon parameters ----
  PolygonShape shape;
  const bool hough_ok = buildPolygon(scan, polygon.lines, config_.hough, &polygon, &hough_error);
  if (hough_ok)
  {
    shape = shapeOf(polygon);
  }
  else
  {
    s.raw.resize(n_vertices);
    for (std::size_t i = 0; i < n_vertices; ++i)
    {
      s.raw[i] = Point2{x[i], y[i]};
    }
    shape = shapeOf(s.raw.data(), n_vertices);
  }
  v[o++] = hough_ok ? 1.0 : 0.0;
  v[o++] = shape.eccentricity;
  v[o++] = shape.eccentricity_conic;
  v[o++] = shape.compactness;
  v[o++] = shape.max_side;
  v[o++] = shape.span_ratio;

  if (o != names_.size())
  {
    return fail(error, "extract: internal error, wrote " + std::to_string(o) + " of " + std::to_string(names_.size()) +
                           " features");
  }
  const double float_max = static_cast<double>(std::numeric_limits<float>::max());
  for (std::size_t k = 0; k < o; ++k)
  {
    if (!std::isfinite(v[k]))
    {
      return fail(error, "extract: feature " + names_[k] + " is not finite");
    }
    out[k] = static_cast<float>(std::max(-float_max, std::min(float_max, v[k])));
  }
  return true;
}

}  // namespace semantic_places
