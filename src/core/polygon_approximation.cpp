/**
 * @file polygon_approximation.cpp
 * @brief Region moments, Hu invariants, the Hough polygonal approximation of a scan and its shape parameters.
 *
 * Hot-path buffers are per-thread (thread_local) scratch that only grow: the functions are reentrant, callable from
 * several threads at once, and do not allocate once the buffers have reached the scan size.
 */
#include "semantic_places/core/polygon_approximation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace semantic_places
{
namespace
{
constexpr double PI = 3.14159265358979323846;
constexpr std::size_t MAX_ACCUMULATOR_CELLS = std::size_t(1) << 24;

bool fail(std::string* error, const std::string& message)
{
  if (error != nullptr)
  {
    *error = message;
  }
  return false;
}

/// cos/sin of the beam angles of the last scan geometry seen by this thread.
struct TrigCache
{
  std::vector<double> angles;
  std::vector<double> cos_phi;
  std::vector<double> sin_phi;
};

const TrigCache& trigCache(const CleanScan& scan)
{
  thread_local TrigCache cache;
  const std::size_t n = scan.angles.size();
  if (cache.angles.size() != n ||
      (n > 0 && std::memcmp(cache.angles.data(), scan.angles.data(), n * sizeof(double)) != 0))
  {
    cache.angles = scan.angles;
    cache.cos_phi.resize(n);
    cache.sin_phi.resize(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      cache.cos_phi[i] = std::cos(scan.angles[i]);
      cache.sin_phi[i] = std::sin(scan.angles[i]);
    }
  }
  return cache;
}

double cross(double ax, double ay, double bx, double by)
{
  return ax * by - ay * bx;
}

/// Euclidean norm; std::hypot is several times slower and its overflow guard is not needed at scan scales.
double norm2(double dx, double dy)
{
  return std::sqrt(dx * dx + dy * dy);
}

/// atan2 with |error| < 2e-5 rad; only used to pick the centre of a point's vote window (bins are >= 0.1 deg).
double fastAtan2(double y, double x)
{
  const double ax = std::fabs(x);
  const double ay = std::fabs(y);
  if (ax == 0.0 && ay == 0.0)
  {
    return 0.0;
  }
  const bool swap = ay > ax;
  const double z = swap ? ax / ay : ay / ax;
  const double z2 = z * z;
  double a = z * (0.9998660 + z2 * (-0.3302995 + z2 * (0.1801410 + z2 * (-0.0851330 + z2 * 0.0208351))));
  if (swap)
  {
    a = 0.5 * PI - a;
  }
  if (x < 0.0)
  {
    a = PI - a;
  }
  return y < 0.0 ? -a : a;
}

/// A fitted line n . p = rho with unit normal n and unit direction u = (-n.y, n.x).
struct FitLine
{
  double nx = 0.0;
  double ny = 1.0;
  double rho = 0.0;
};

/// Total least squares (principal axis) fit over the points idx[0..count).
FitLine fitLine(const double* px, const double* py, const int* idx, std::size_t count)
{
  // One pass about the first point (coordinates then span the segment, so the moment sums do not cancel).
  const double ox = px[idx[0]];
  const double oy = py[idx[0]];
  double sx = 0.0, sy = 0.0, sxx_raw = 0.0, sxy_raw = 0.0, syy_raw = 0.0;
  for (std::size_t k = 0; k < count; ++k)
  {
    const double dx = px[idx[k]] - ox;
    const double dy = py[idx[k]] - oy;
    sx += dx;
    sy += dy;
    sxx_raw += dx * dx;
    sxy_raw += dx * dy;
    syy_raw += dy * dy;
  }
  const double inv = 1.0 / static_cast<double>(count);
  const double mdx = sx * inv;
  const double mdy = sy * inv;
  const double mx = ox + mdx;
  const double my = oy + mdy;
  const double sxx = std::max(0.0, sxx_raw - sx * mdx);
  const double sxy = sxy_raw - sx * mdy;
  const double syy = std::max(0.0, syy_raw - sy * mdy);
  // Major eigenvector of [[sxx, sxy], [sxy, syy]] without trigonometry.
  const double half_diff = 0.5 * (sxx - syy);
  const double lambda1 = 0.5 * (sxx + syy) + std::sqrt(half_diff * half_diff + sxy * sxy);
  double ux = sxy;
  double uy = lambda1 - sxx;
  const double vx = lambda1 - syy;
  const double vy = sxy;
  if (vx * vx + vy * vy > ux * ux + uy * uy)
  {
    ux = vx;
    uy = vy;
  }
  double norm = std::sqrt(ux * ux + uy * uy);
  if (!(norm > 0.0))
  {
    ux = 1.0;  // isotropic or single point: any direction
    uy = 0.0;
    norm = 1.0;
  }
  FitLine line;
  line.nx = -uy / norm;
  line.ny = ux / norm;
  line.rho = line.nx * mx + line.ny * my;
  return line;
}

/// A kept segment during extraction: its run in HoughScratch::members and its fit.
struct RawSegment
{
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t new_begin = 0;
  std::size_t new_end = 0;
  std::size_t give_front = 0;  // leading points that go to the previous segment
  std::size_t give_back = 0;   // trailing points that go to the next segment
  double mean_angle = 0.0;
  int first_beam = 0;
  FitLine fit;
};

/// Per-thread scratch of extractLines(). The accumulator is all zero between calls.
struct HoughScratch
{
  std::vector<uint16_t> acc;
  std::vector<double> cos_t;
  std::vector<double> sin_t;
  std::vector<int> column;
  int table_bins = 0;
  int table_spread = -1;
  std::vector<double> px;
  std::vector<double> py;
  std::vector<int> beam;     // compact point -> beam index
  std::vector<int> compact;  // beam index -> compact point or -1
  std::vector<uint8_t> alive;
  std::vector<int32_t> votes;    // compact point * votes_per_point
  std::vector<uint8_t> n_votes;  // 0 (the point did not vote) or 1 (votes_per_point cells)
  std::vector<int> candidates;
  std::vector<int> coarse;
  std::vector<int> fine;
  std::vector<int> fragment_starts;
  std::vector<int> members;  // inliers of the kept segments, each segment's run in beam order
  std::vector<int> rebuilt;
  std::vector<RawSegment> segments;
};

/// Mean beam angle of points idx[0..count): circular on a 360-degree scan.
double meanBeamAngle(const CleanScan& scan, const TrigCache& trig, const HoughScratch& s, const int* idx,
                     std::size_t count)
{
  double sum_c = 0.0;
  double sum_s = 0.0;
  double sum_a = 0.0;
  for (std::size_t k = 0; k < count; ++k)
  {
    const std::size_t b = static_cast<std::size_t>(s.beam[static_cast<std::size_t>(idx[k])]);
    sum_c += trig.cos_phi[b];
    sum_s += trig.sin_phi[b];
    sum_a += scan.angles[b];
  }
  return scan.full_circle ? std::atan2(sum_s, sum_c) : sum_a / static_cast<double>(count);
}

HoughScratch& houghScratch()
{
  thread_local HoughScratch scratch;
  return scratch;
}

/// Returns every touched accumulator cell to zero when extractLines() leaves, on every path.
class AccumulatorReset
{
public:
  AccumulatorReset(HoughScratch* s, std::size_t n_points, std::size_t per_point)
      : s_(s), n_points_(n_points), per_point_(per_point)
  {
  }
  ~AccumulatorReset()
  {
    // A count equals the number of its voters still alive, so zeroing the cells of the alive voters clears all.
    for (std::size_t p = 0; p < n_points_; ++p)
    {
      if (s_->n_votes[p] != 0 && s_->alive[p] != 0)
      {
        const int32_t* cells = &s_->votes[p * per_point_];
        for (std::size_t k = 0; k < per_point_; ++k)
        {
          s_->acc[static_cast<std::size_t>(cells[k])] = 0;
        }
      }
    }
  }
  AccumulatorReset(const AccumulatorReset&) = delete;
  AccumulatorReset& operator=(const AccumulatorReset&) = delete;

private:
  HoughScratch* s_;
  std::size_t n_points_;
  std::size_t per_point_;
};

/// Scalars of the voting pass.
struct VoteGeometry
{
  int n_theta = 0;
  double theta_step = 0.0;
  int spread = 0;
  bool all_theta = false;
  std::size_t per_point = 0;
  int k_window = 1;
  bool full = false;
  int m = 0;
  double inv_rho_step = 0.0;
  double rho_offset = 0.0;
  double split_gap = 0.0;
  double inlier_distance = 0.0;
  uint16_t min_votes = 0;
  const double* cos_t = nullptr;  ///< cos of bin ((j - spread) mod n_theta), j <= n_theta + 2 spread
  const double* sin_t = nullptr;
  const int* column = nullptr;  ///< (j - spread) mod n_theta
};

/**
 * Step 1 voting: every point votes for the theta bins around its local normal (all bins when all_theta), cells
 * (r * n_theta + t) go to votes[p * per_point ..], n_votes[p] = 1 for the points that voted. A cell is appended to
 * candidates once, when it reaches min_votes. Plain pointers keep the hot loop in registers.
 * @return the number of candidates.
 */
std::size_t castVotes(const double* px, const double* py, const int* beam, const int* compact, std::size_t n_points,
                      const VoteGeometry& geometry, uint16_t* acc, int32_t* votes, uint8_t* n_votes, int* candidates)
{
  const VoteGeometry g = geometry;
  std::size_t n_candidates = 0;
  // Compact point of beam i + offset, or -1 outside the scan / no return. |offset| <= m / 4: one wrap at most.
  const auto neighbour = [&](int i, int offset) -> int
  {
    int j = i + offset;
    if (g.full)
    {
      j += j < 0 ? g.m : (j >= g.m ? -g.m : 0);
    }
    else if (j < 0 || j >= g.m)
    {
      return -1;
    }
    return compact[j];
  };
  const double two_sided_max = 2.0 * g.k_window * g.split_gap;
  const double one_sided_max = g.k_window * g.split_gap;
  const int window = 2 * g.spread + 1;
  for (std::size_t p = 0; p < n_points; ++p)
  {
    const double x = px[p];
    const double y = py[p];
    int t_begin = 0;
    int t_count = g.n_theta;
    if (!g.all_theta)
    {
      // Local line direction from a chord of neighbouring points: two-sided first, then one-sided.
      const int i = beam[p];
      const int a2 = neighbour(i, -g.k_window);
      const int b2 = neighbour(i, g.k_window);
      double dx = 0.0;
      double dy = 0.0;
      bool ok = false;
      if (a2 >= 0 && b2 >= 0)
      {
        dx = px[b2] - px[a2];
        dy = py[b2] - py[a2];
        const double len = norm2(dx, dy);
        ok = len > 0.0 && len <= two_sided_max &&
             std::fabs(cross(dx, dy, x - px[a2], y - py[a2])) <= 2.0 * g.inlier_distance * len;
      }
      for (int side = 0; side < 2 && !ok; ++side)
      {
        const int q = side == 0 ? b2 : a2;
        if (q < 0)
        {
          continue;
        }
        dx = px[q] - x;
        dy = py[q] - y;
        const double len = norm2(dx, dy);
        ok = len > 0.0 && len <= one_sided_max;
      }
      if (!ok)
      {
        continue;  // an isolated or edge point: it can still be an inlier, it just does not vote
      }
      // Normal angle in [0, pi) of the chord: normal (-dy, dx); truncation rounds since theta_n >= 0.
      double theta_n = fastAtan2(dx, -dy);
      if (theta_n < 0.0)
      {
        theta_n += PI;
      }
      t_begin = static_cast<int>(theta_n / g.theta_step + 0.5) - g.spread;
      t_count = window;
    }
    // The tables are extended by spread bins on both sides, so the window is contiguous: j0 in [0, n_theta].
    const int j0 = t_begin + (g.all_theta ? 0 : g.spread);
    const double* c = g.cos_t + j0;
    const double* sn = g.sin_t + j0;
    const int* col = g.column + j0;
    int32_t* out = votes + p * g.per_point;
    for (int k = 0; k < t_count; ++k)
    {
      // rho / rho_step + half + 0.5 > 0 since |rho| <= rho_max: truncation is floor (no libm call).
      out[k] = static_cast<int>((x * c[k] + y * sn[k]) * g.inv_rho_step + g.rho_offset) * g.n_theta + col[k];
    }
    for (int k = 0; k < t_count; ++k)
    {
      if (++acc[out[k]] == g.min_votes)
      {
        candidates[n_candidates++] = out[k];
      }
    }
    n_votes[p] = 1;
  }
  return n_candidates;
}

bool checkScan(const CleanScan& scan, std::string* error)
{
  const std::size_t n = scan.ranges.size();
  if (n == 0)
  {
    return fail(error, "the clean scan has no beams");
  }
  if (scan.angles.size() != n || scan.max_range.size() != n)
  {
    return fail(error, "the clean scan's ranges, angles and max_range differ in size");
  }
  if (!(scan.angle_increment > 0.0) || !std::isfinite(scan.angle_increment))
  {
    return fail(error, "the clean scan's angle_increment must be finite and > 0");
  }
  return true;
}

}  // namespace

bool HoughPolygonConfig::validate(std::string* error) const
{
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(rho_step))
  {
    return fail(error, "hough rho_step must be > 0");
  }
  if (!positive(theta_step) || theta_step > PI / 4.0 || theta_step < PI / 18000.0)
  {
    return fail(error, "hough theta_step must be in [pi/18000, pi/4]");
  }
  if (min_votes < 2 || min_votes > 65535)
  {
    return fail(error, "hough min_votes must be in [2, 65535]");
  }
  if (!positive(inlier_distance))
  {
    return fail(error, "hough inlier_distance must be > 0");
  }
  if (min_points < 2)
  {
    return fail(error, "hough min_points must be >= 2");
  }
  if (!positive(split_gap))
  {
    return fail(error, "hough split_gap must be > 0");
  }
  if (!std::isfinite(max_beam_gap) || max_beam_gap < 0.0)
  {
    return fail(error, "hough max_beam_gap must be >= 0");
  }
  if (!std::isfinite(vote_spread) || vote_spread < 0.0)
  {
    return fail(error, "hough vote_spread must be >= 0");
  }
  if (!std::isfinite(normal_half_window) || normal_half_window < 0.0)
  {
    return fail(error, "hough normal_half_window must be >= 0");
  }
  if (!std::isfinite(parallel_angle) || parallel_angle < 0.0 || parallel_angle > 0.5 * PI)
  {
    return fail(error, "hough parallel_angle must be in [0, pi/2]");
  }
  if (!std::isfinite(corner_max_extension) || corner_max_extension < 0.0)
  {
    return fail(error, "hough corner_max_extension must be >= 0");
  }
  if (max_lines < 1 || max_lines > 4096)
  {
    return fail(error, "hough max_lines must be in [1, 4096]");
  }
  return true;
}

PolygonMoments polygonMoments(const double* x, const double* y, std::size_t n)
{
  PolygonMoments m;
  if (n == 0)
  {
    return m;
  }
  // Work about the vertex mean for accuracy; translation does not change central moments.
  double ox = 0.0;
  double oy = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    ox += x[i];
    oy += y[i];
  }
  ox /= static_cast<double>(n);
  oy /= static_cast<double>(n);
  double extent2 = 0.0;
  double a00 = 0.0, a10 = 0.0, a01 = 0.0, a20 = 0.0, a11 = 0.0, a02 = 0.0;
  double a30 = 0.0, a21 = 0.0, a12 = 0.0, a03 = 0.0;
  double xi = x[n - 1] - ox;
  double yi = y[n - 1] - oy;
  for (std::size_t j = 0; j < n; ++j)
  {
    const double xj = x[j] - ox;
    const double yj = y[j] - oy;
    extent2 = std::max(extent2, xj * xj + yj * yj);
    // Green's theorem over edge i -> j (the formulas of cv::moments for a contour).
    const double a = xi * yj - xj * yi;
    const double xi2 = xi * xi;
    const double yi2 = yi * yi;
    const double xj2 = xj * xj;
    const double yj2 = yj * yj;
    a00 += a;
    a10 += a * (xi + xj);
    a01 += a * (yi + yj);
    a20 += a * (xi2 + xi * xj + xj2);
    a02 += a * (yi2 + yi * yj + yj2);
    a11 += a * (xi * (2.0 * yi + yj) + xj * (yi + 2.0 * yj));
    a30 += a * (xi + xj) * (xi2 + xj2);
    a03 += a * (yi + yj) * (yi2 + yj2);
    a21 += a * (xi2 * (3.0 * yi + yj) + 2.0 * xi * xj * (yi + yj) + xj2 * (yi + 3.0 * yj));
    a12 += a * (yi2 * (3.0 * xi + xj) + 2.0 * yi * yj * (xi + xj) + yj2 * (xi + 3.0 * xj));
    xi = xj;
    yi = yj;
  }
  a00 *= 0.5;
  a10 /= 6.0;
  a01 /= 6.0;
  a20 /= 12.0;
  a02 /= 12.0;
  a11 /= 24.0;
  a30 /= 20.0;
  a03 /= 20.0;
  a21 /= 60.0;
  a12 /= 60.0;
  if (!(std::fabs(a00) > 1e-12 * extent2) || !std::isfinite(a00))
  {
    // No area (collinear or coincident vertices): a point set, not a region.
    m.cx = ox;
    m.cy = oy;
    return m;
  }
  if (a00 < 0.0)
  {
    // Clockwise polygon: the same region, so flip every moment (as cv::moments does).
    a00 = -a00;
    a10 = -a10;
    a01 = -a01;
    a20 = -a20;
    a11 = -a11;
    a02 = -a02;
    a30 = -a30;
    a21 = -a21;
    a12 = -a12;
    a03 = -a03;
  }
  const double cx = a10 / a00;
  const double cy = a01 / a00;
  m.m00 = a00;
  m.cx = cx + ox;
  m.cy = cy + oy;
  m.mu20 = a20 - cx * a10;
  m.mu11 = a11 - cx * a01;
  m.mu02 = a02 - cy * a01;
  m.mu30 = a30 - cx * (3.0 * a20 - 2.0 * cx * a10);
  m.mu21 = a21 - cx * (2.0 * a11 - 2.0 * cx * a01) - cy * a20;
  m.mu12 = a12 - cy * (2.0 * a11 - 2.0 * cy * a10) - cx * a02;
  m.mu03 = a03 - cy * (3.0 * a02 - 2.0 * cy * a01);
  return m;
}

double polygonPerimeter(const double* x, const double* y, std::size_t n)
{
  double perimeter = 0.0;
  if (n < 2)
  {
    return perimeter;
  }
  std::size_t i = n - 1;
  for (std::size_t j = 0; j < n; ++j)
  {
    perimeter += norm2(x[j] - x[i], y[j] - y[i]);
    i = j;
  }
  return perimeter;
}

void huInvariants(const PolygonMoments& m, double hu[7])
{
  for (int k = 0; k < 7; ++k)
  {
    hu[k] = 0.0;
  }
  if (!(m.m00 > 0.0))
  {
    return;
  }
  // laser_features.md P8: eta_pq = mu_pq / mu00^((p+q)/2+1).
  const double s2 = 1.0 / (m.m00 * m.m00);
  const double s3 = s2 / std::sqrt(m.m00);
  const double n20 = m.mu20 * s2, n11 = m.mu11 * s2, n02 = m.mu02 * s2;
  const double n30 = m.mu30 * s3, n21 = m.mu21 * s3, n12 = m.mu12 * s3, n03 = m.mu03 * s3;
  const double t0 = n30 + n12;
  const double t1 = n21 + n03;
  const double q0 = t0 * t0;
  const double q1 = t1 * t1;
  const double d0 = n30 - 3.0 * n12;
  const double d1 = 3.0 * n21 - n03;
  hu[0] = n20 + n02;
  hu[1] = (n20 - n02) * (n20 - n02) + 4.0 * n11 * n11;
  hu[2] = d0 * d0 + d1 * d1;
  hu[3] = q0 + q1;
  hu[4] = d0 * t0 * (q0 - 3.0 * q1) + d1 * t1 * (3.0 * q0 - q1);
  hu[5] = (n20 - n02) * (q0 - q1) + 4.0 * n11 * t0 * t1;
  hu[6] = d1 * t0 * (q0 - 3.0 * q1) - d0 * t1 * (3.0 * q0 - q1);
}

double momentEccentricity(const PolygonMoments& m)
{
  // laser_features.md P10 with (mu20 - mu02)^2 (the "+" variant is a transcription error).
  const double trace = m.mu20 + m.mu02;
  if (!(trace > 0.0))
  {
    return 0.0;
  }
  const double d = m.mu20 - m.mu02;
  return std::min(1.0, std::sqrt(d * d + 4.0 * m.mu11 * m.mu11) / trace);
}

double conicEccentricity(const PolygonMoments& m)
{
  const double trace = m.mu20 + m.mu02;
  if (!(trace > 0.0))
  {
    return 0.0;
  }
  const double d = m.mu20 - m.mu02;
  const double root = std::sqrt(d * d + 4.0 * m.mu11 * m.mu11);
  const double lambda1 = 0.5 * (trace + root);
  const double lambda2 = std::max(0.0, 0.5 * (trace - root));
  return std::sqrt(std::max(0.0, 1.0 - lambda2 / lambda1));
}

void beamEndpoints(const CleanScan& scan, double* x, double* y)
{
  const TrigCache& trig = trigCache(scan);
  const std::size_t n = std::min(scan.ranges.size(), scan.angles.size());
  for (std::size_t i = 0; i < n; ++i)
  {
    x[i] = scan.ranges[i] * trig.cos_phi[i];
    y[i] = scan.ranges[i] * trig.sin_phi[i];
  }
}

bool extractLines(const CleanScan& scan, const HoughPolygonConfig& config, std::vector<LineSegment>* lines,
                  std::size_t* n_beams_on_lines, std::string* error)
{
  if (lines == nullptr)
  {
    return fail(error, "extractLines: lines is null");
  }
  lines->clear();
  if (n_beams_on_lines != nullptr)
  {
    *n_beams_on_lines = 0;
  }
  if (!config.validate(error) || !checkScan(scan, error))
  {
    return false;
  }
  const std::size_t m = scan.size();
  if (m > 65535)
  {
    return fail(error, "extractLines: more than 65535 beams");
  }
  const bool full = scan.full_circle;
  const TrigCache& trig = trigCache(scan);
  HoughScratch& s = houghScratch();

  // Step 1: points of the beams that returned (laser_features.md Hough outline step 1).
  s.px.resize(m);
  s.py.resize(m);
  s.beam.resize(m);
  s.compact.resize(m);
  std::size_t n_points = 0;
  double rho_max = 0.0;
  for (std::size_t i = 0; i < m; ++i)
  {
    if (scan.max_range[i] != 0 || !(scan.ranges[i] > 0.0) || !std::isfinite(scan.ranges[i]))
    {
      s.compact[i] = -1;
      continue;
    }
    s.compact[i] = static_cast<int>(n_points);
    s.px[n_points] = scan.ranges[i] * trig.cos_phi[i];
    s.py[n_points] = scan.ranges[i] * trig.sin_phi[i];
    s.beam[n_points] = static_cast<int>(i);
    rho_max = std::max(rho_max, scan.ranges[i]);
    ++n_points;
  }
  const std::size_t min_points = static_cast<std::size_t>(config.min_points);
  const std::size_t min_votes = static_cast<std::size_t>(config.min_votes);
  if (n_points < std::min(min_points, min_votes))
  {
    return true;  // nothing can reach the threshold: no line, not an error
  }

  const int n_theta = std::max(4, static_cast<int>(std::lround(PI / config.theta_step)));
  const double theta_step = PI / n_theta;
  const double inv_rho_step = 1.0 / config.rho_step;
  // The size check is done in double first: a huge max range (e.g. L_max = 1e23 m) must not overflow the int cast.
  const double half_bins = std::ceil(rho_max * inv_rho_step) + 1.0;
  if (!((2.0 * half_bins + 1.0) * n_theta <= static_cast<double>(MAX_ACCUMULATOR_CELLS)))
  {
    return fail(error, "extractLines: Hough accumulator too large (max range " + std::to_string(rho_max) +
                           " m / rho_step " + std::to_string(config.rho_step) + ")");
  }
  const int half = static_cast<int>(half_bins);
  const std::size_t n_rho = 2 * static_cast<std::size_t>(half) + 1;
  const double rho_offset = static_cast<double>(half) + 0.5;
  if (n_rho * static_cast<std::size_t>(n_theta) > MAX_ACCUMULATOR_CELLS)
  {
    return fail(error, "extractLines: Hough accumulator too large (max range " + std::to_string(rho_max) +
                           " m / rho_step " + std::to_string(config.rho_step) + ")");
  }
  const std::size_t n_cells = n_rho * static_cast<std::size_t>(n_theta);
  if (s.acc.size() < n_cells)
  {
    s.acc.resize(n_cells, 0);
  }
  const int spread_bins = static_cast<int>(std::lround(config.vote_spread / theta_step));
  const bool all_theta = 2 * spread_bins + 1 >= n_theta;
  const int spread = all_theta ? 0 : spread_bins;
  if (s.table_bins != n_theta || s.table_spread != spread)
  {
    // Bin tables extended by spread bins on each side (wrapped), so a vote window never wraps.
    const std::size_t n_ext = static_cast<std::size_t>(n_theta + 2 * spread + 1);  // window start j0 <= n_theta
    s.cos_t.resize(n_ext);
    s.sin_t.resize(n_ext);
    s.column.resize(n_ext);
    for (std::size_t j = 0; j < n_ext; ++j)
    {
      const int t = (static_cast<int>(j) - spread + n_theta) % n_theta;
      s.cos_t[j] = std::cos(t * theta_step);
      s.sin_t[j] = std::sin(t * theta_step);
      s.column[j] = t;
    }
    s.table_bins = n_theta;
    s.table_spread = spread;
  }

  const std::size_t per_point =
      all_theta ? static_cast<std::size_t>(n_theta) : static_cast<std::size_t>(2 * spread + 1);
  if (s.votes.size() < n_points * per_point)
  {
    s.votes.resize(n_points * per_point);
  }
  s.n_votes.assign(n_points, 0);
  s.alive.assign(n_points, 1);
  AccumulatorReset reset(&s, n_points, per_point);

  const long long mm = static_cast<long long>(m);
  VoteGeometry g;
  g.n_theta = n_theta;
  g.theta_step = theta_step;
  g.spread = spread;
  g.all_theta = all_theta;
  g.per_point = per_point;
  g.k_window = static_cast<int>(
      std::max<long long>(1, std::min<long long>(std::llround(config.normal_half_window / scan.angle_increment),
                                                 std::max<long long>(1, mm / 4))));
  g.full = full;
  g.m = static_cast<int>(m);
  g.inv_rho_step = inv_rho_step;
  g.rho_offset = rho_offset;
  g.split_gap = config.split_gap;
  g.inlier_distance = config.inlier_distance;
  g.min_votes = static_cast<uint16_t>(min_votes);
  g.cos_t = s.cos_t.data();
  g.sin_t = s.sin_t.data();
  g.column = s.column.data();
  // Each candidate took min_votes votes: this bounds their number.
  s.candidates.resize(n_points * per_point / min_votes + 1);
  const std::size_t n_candidates = castVotes(s.px.data(), s.py.data(), s.beam.data(), s.compact.data(), n_points, g,
                                             s.acc.data(), s.votes.data(), s.n_votes.data(), s.candidates.data());
  s.candidates.resize(n_candidates);
  const double* px = s.px.data();
  const double* py = s.py.data();

  const double coarse_band = config.inlier_distance + config.rho_step;
  const int max_beam_diff =
      std::max(1, static_cast<int>(
                      std::min(static_cast<double>(m), std::floor(config.max_beam_gap / scan.angle_increment + 1e-9))));
  const auto splits = [&](int a, int b)
  {
    int diff = s.beam[static_cast<std::size_t>(b)] - s.beam[static_cast<std::size_t>(a)];
    if (diff < 0)
    {
      diff += static_cast<int>(m);
    }
    return diff > max_beam_diff || norm2(px[b] - px[a], py[b] - py[a]) > config.split_gap;
  };
  const std::size_t max_segments = static_cast<std::size_t>(config.max_lines);
  const int max_iterations = 4 * config.max_lines + 16;

  s.members.clear();
  s.segments.clear();
  for (int iteration = 0; iteration < max_iterations && s.segments.size() < max_segments; ++iteration)
  {
    // Step 2: the strongest remaining cell.
    int best = -1;
    uint16_t best_votes = 0;
    for (std::size_t c = 0; c < s.candidates.size();)
    {
      const int cell = s.candidates[c];
      const uint16_t v = s.acc[static_cast<std::size_t>(cell)];
      if (v < min_votes)
      {
        s.candidates[c] = s.candidates.back();
        s.candidates.pop_back();
        continue;
      }
      if (v > best_votes || (v == best_votes && cell < best))
      {
        best_votes = v;
        best = cell;
      }
      ++c;
    }
    if (best < 0)
    {
      break;
    }
    const int t = best % n_theta;
    const int r = best / n_theta;
    const double c_t = s.cos_t[static_cast<std::size_t>(t + spread)];
    const double s_t = s.sin_t[static_cast<std::size_t>(t + spread)];
    const double rho = (r - half) * config.rho_step;

    {
      s.coarse.resize(n_points);
      int* coarse = s.coarse.data();
      const uint8_t* alive = s.alive.data();
      std::size_t n_coarse = 0;
      for (std::size_t p = 0; p < n_points; ++p)
      {
        if (alive[p] != 0 && std::fabs(px[p] * c_t + py[p] * s_t - rho) <= coarse_band)
        {
          coarse[n_coarse++] = static_cast<int>(p);
        }
      }
      s.coarse.resize(n_coarse);
    }
    s.fine.clear();
    if (s.coarse.size() >= 2)
    {
      // Refit by total least squares and keep the points within inlier_distance, twice.
      const std::vector<int>* source = &s.coarse;
      for (int pass = 0; pass < 2; ++pass)
      {
        const FitLine fit = fitLine(px, py, source->data(), source->size());
        s.fine.clear();
        for (int p : s.coarse)
        {
          if (std::fabs(px[p] * fit.nx + py[p] * fit.ny - fit.rho) <= config.inlier_distance)
          {
            s.fine.push_back(p);
          }
        }
        if (s.fine.size() < 2)
        {
          break;
        }
        source = &s.fine;
      }
    }
    if (s.fine.empty())
    {
      // An empty peak (quantisation): drop the cell from the candidates, keep the points.
      s.candidates.erase(std::find(s.candidates.begin(), s.candidates.end(), best));
      continue;
    }
    // Remove the inliers and their votes. Each point is removed once, so a count never goes below the number of
    // its remaining voters (>= 0).
    {
      uint16_t* acc = s.acc.data();
      uint8_t* alive = s.alive.data();
      const uint8_t* n_votes = s.n_votes.data();
      const int32_t* votes = s.votes.data();
      for (int p : s.fine)
      {
        alive[p] = 0;
        if (n_votes[p] != 0)
        {
          const int32_t* cells = votes + static_cast<std::size_t>(p) * per_point;
          for (std::size_t k = 0; k < per_point; ++k)
          {
            --acc[cells[k]];
          }
        }
      }
    }

    // Split the inliers (beam order) at gaps; on 360 degrees merge the pieces that meet across index 0.
    std::vector<int>& in = s.fine;
    s.fragment_starts.clear();
    s.fragment_starts.push_back(0);
    for (std::size_t k = 1; k < in.size(); ++k)
    {
      if (splits(in[k - 1], in[k]))
      {
        s.fragment_starts.push_back(static_cast<int>(k));
      }
    }
    if (full && s.fragment_starts.size() >= 2 && !splits(in.back(), in.front()))
    {
      const int last_start = s.fragment_starts.back();
      std::rotate(in.begin(), in.begin() + last_start, in.end());
      s.fragment_starts.pop_back();
      for (int& start : s.fragment_starts)
      {
        start += static_cast<int>(in.size()) - last_start;
      }
      s.fragment_starts[0] = 0;
    }
    for (std::size_t f = 0; f < s.fragment_starts.size() && s.segments.size() < max_segments; ++f)
    {
      const std::size_t begin = static_cast<std::size_t>(s.fragment_starts[f]);
      const std::size_t end =
          f + 1 < s.fragment_starts.size() ? static_cast<std::size_t>(s.fragment_starts[f + 1]) : in.size();
      if (end - begin < min_points)
      {
        continue;
      }
      RawSegment seg;
      seg.begin = s.members.size();
      s.members.insert(s.members.end(), in.begin() + static_cast<std::ptrdiff_t>(begin),
                       in.begin() + static_cast<std::ptrdiff_t>(end));
      seg.end = s.members.size();
      seg.mean_angle = meanBeamAngle(scan, trig, s, s.members.data() + seg.begin, seg.end - seg.begin);
      seg.first_beam = s.beam[static_cast<std::size_t>(in[begin])];
      s.segments.push_back(seg);
    }
  }

  // Step 3: order by mean beam angle.
  std::sort(s.segments.begin(), s.segments.end(),
            [](const RawSegment& a, const RawSegment& b)
            { return a.mean_angle < b.mean_angle || (a.mean_angle == b.mean_angle && a.first_beam < b.first_beam); });
  const std::size_t n_seg = s.segments.size();
  for (RawSegment& seg : s.segments)
  {
    seg.fit = fitLine(px, py, s.members.data() + seg.begin, seg.end - seg.begin);
  }

  // Corner points lie within inlier_distance of both walls and go to the line extracted first, which tilts its fit.
  // Hand the end points of each segment to the adjacent segment's line when it is closer, then refit.
  if (n_seg >= 2)
  {
    const auto residual = [&](const FitLine& f, int p) { return std::fabs(px[p] * f.nx + py[p] * f.ny - f.rho); };
    for (std::size_t k = 0; k < n_seg; ++k)
    {
      RawSegment& seg = s.segments[k];
      const bool has_next = full || k + 1 < n_seg;
      const bool has_prev = full || k > 0;
      const RawSegment& next = s.segments[(k + 1) % n_seg];
      const RawSegment& prev = s.segments[(k + n_seg - 1) % n_seg];
      const std::size_t size = seg.end - seg.begin;
      seg.give_back = 0;
      seg.give_front = 0;
      const int next_first = s.members[next.begin];
      const int prev_last = s.members[prev.end - 1];
      while (has_next && seg.give_back + 2 < size)
      {
        const int p = s.members[seg.end - 1 - seg.give_back];
        const double r_next = residual(next.fit, p);
        if (!(r_next < residual(seg.fit, p)) || r_next > config.inlier_distance ||
            norm2(px[p] - px[next_first], py[p] - py[next_first]) > config.split_gap)
        {
          break;
        }
        ++seg.give_back;
      }
      while (has_prev && seg.give_front + seg.give_back + 2 < size)
      {
        const int p = s.members[seg.begin + seg.give_front];
        const double r_prev = residual(prev.fit, p);
        if (!(r_prev < residual(seg.fit, p)) || r_prev > config.inlier_distance ||
            norm2(px[p] - px[prev_last], py[p] - py[prev_last]) > config.split_gap)
        {
          break;
        }
        ++seg.give_front;
      }
    }
    // Rebuild the member lists: [prev's given-back points] + own kept points + [next's given-front points].
    s.rebuilt.clear();
    for (std::size_t k = 0; k < n_seg; ++k)
    {
      RawSegment& seg = s.segments[k];
      seg.new_begin = s.rebuilt.size();
      const RawSegment& prev = s.segments[(k + n_seg - 1) % n_seg];
      const RawSegment& next = s.segments[(k + 1) % n_seg];
      if (full || k > 0)
      {
        s.rebuilt.insert(s.rebuilt.end(), s.members.begin() + static_cast<std::ptrdiff_t>(prev.end - prev.give_back),
                         s.members.begin() + static_cast<std::ptrdiff_t>(prev.end));
      }
      s.rebuilt.insert(s.rebuilt.end(), s.members.begin() + static_cast<std::ptrdiff_t>(seg.begin + seg.give_front),
                       s.members.begin() + static_cast<std::ptrdiff_t>(seg.end - seg.give_back));
      if (full || k + 1 < n_seg)
      {
        s.rebuilt.insert(s.rebuilt.end(), s.members.begin() + static_cast<std::ptrdiff_t>(next.begin),
                         s.members.begin() + static_cast<std::ptrdiff_t>(next.begin + next.give_front));
      }
      seg.new_end = s.rebuilt.size();
    }
    s.members.swap(s.rebuilt);
    for (RawSegment& seg : s.segments)
    {
      seg.begin = seg.new_begin;
      seg.end = seg.new_end;
      seg.fit = fitLine(px, py, s.members.data() + seg.begin, seg.end - seg.begin);
    }
  }

  std::size_t on_lines = 0;
  for (const RawSegment& seg : s.segments)
  {
    const std::size_t count = seg.end - seg.begin;
    const FitLine& fit = seg.fit;
    LineSegment out;
    const int first = s.members[seg.begin];
    const int last = s.members[seg.end - 1];
    const double d_first = px[first] * fit.nx + py[first] * fit.ny - fit.rho;
    const double d_last = px[last] * fit.nx + py[last] * fit.ny - fit.rho;
    out.start.x = px[first] - d_first * fit.nx;
    out.start.y = py[first] - d_first * fit.ny;
    out.end.x = px[last] - d_last * fit.nx;
    out.end.y = py[last] - d_last * fit.ny;
    double theta = std::atan2(fit.ny, fit.nx);
    double rho_fit = fit.rho;
    if (theta < 0.0)
    {
      theta += PI;
      rho_fit = -rho_fit;
    }
    if (theta >= PI)
    {
      theta -= PI;
      rho_fit = -rho_fit;
    }
    out.normal_angle = theta;
    out.rho = rho_fit;
    out.first_beam = static_cast<std::size_t>(s.beam[static_cast<std::size_t>(first)]);
    out.last_beam = static_cast<std::size_t>(s.beam[static_cast<std::size_t>(last)]);
    out.n_points = count;
    out.mean_angle = meanBeamAngle(scan, trig, s, s.members.data() + seg.begin, count);
    on_lines += count;
    lines->push_back(out);
  }
  if (n_beams_on_lines != nullptr)
  {
    *n_beams_on_lines = on_lines;
  }
  return true;
}

bool buildPolygon(const CleanScan& scan, const std::vector<LineSegment>& lines, const HoughPolygonConfig& config,
                  ApproxPolygon* out, std::string* error)
{
  if (out == nullptr)
  {
    return fail(error, "buildPolygon: out is null");
  }
  out->vertices.clear();
  out->sides.clear();
  if (&out->lines != &lines)
  {
    out->lines = lines;
  }
  out->n_beams_on_lines = 0;
  for (const LineSegment& l : lines)
  {
    out->n_beams_on_lines += l.n_points;
  }
  const bool full = scan.full_circle;
  out->closed_through_origin = !full;
  const std::size_t k_lines = lines.size();
  if ((full && k_lines < 2) || k_lines < 1)
  {
    return fail(error, full ? "buildPolygon: fewer than 2 lines on a 360-degree scan"
                            : "buildPolygon: no line on a partial scan");
  }
  const double sin_parallel = std::sin(config.parallel_angle);
  std::vector<Point2>& v = out->vertices;
  // Side kind of the side that starts at each vertex, and its line.
  thread_local std::vector<std::pair<SideKind, int>> tags;
  tags.clear();
  const auto push = [&](const Point2& p, SideKind kind, int line)
  {
    v.push_back(p);
    tags.emplace_back(kind, line);
  };
  if (!full)
  {
    push(lines[0].start, SideKind::kLine, 0);
  }
  const std::size_t n_junctions = full ? k_lines : k_lines - 1;
  for (std::size_t k = 0; k < n_junctions; ++k)
  {
    const std::size_t k2 = (k + 1) % k_lines;
    const LineSegment& a = lines[k];
    const LineSegment& b = lines[k2];
    const double ax = std::cos(a.normal_angle), ay = std::sin(a.normal_angle);
    const double bx = std::cos(b.normal_angle), by = std::sin(b.normal_angle);
    const double det = ax * by - ay * bx;  // sin of the angle between the lines
    bool joined = true;
    if (std::fabs(det) >= sin_parallel && std::fabs(det) > 1e-12)
    {
      const Point2 p{(a.rho * by - b.rho * ay) / det, (ax * b.rho - bx * a.rho) / det};
      if (norm2(p.x - a.end.x, p.y - a.end.y) <= config.corner_max_extension &&
          norm2(p.x - b.start.x, p.y - b.start.y) <= config.corner_max_extension)
      {
        push(p, SideKind::kLine, static_cast<int>(k2));
        joined = false;
      }
    }
    if (joined)
    {
      push(a.end, SideKind::kJoin, -1);
      push(b.start, SideKind::kLine, static_cast<int>(k2));
    }
  }
  if (!full)
  {
    push(lines[k_lines - 1].end, SideKind::kClosure, -1);
    push(Point2{0.0, 0.0}, SideKind::kClosure, -1);
  }
  const std::size_t n = v.size();
  double area2 = 0.0;
  double extent2 = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const Point2& p = v[i];
    const Point2& q = v[(i + 1) % n];
    area2 += p.x * q.y - q.x * p.y;
    extent2 = std::max(extent2, p.x * p.x + p.y * p.y);
    out->sides.push_back(PolygonSide{p, q, tags[i].first, tags[i].second});
  }
  if (!(std::fabs(area2) > 1e-12 * extent2) || !std::isfinite(area2))
  {
    return fail(error, "buildPolygon: the polygon has no area");
  }
  return true;
}

bool approximatePolygon(const CleanScan& scan, const HoughPolygonConfig& config, ApproxPolygon* out, std::string* error)
{
  if (out == nullptr)
  {
    return fail(error, "approximatePolygon: out is null");
  }
  out->vertices.clear();
  out->sides.clear();
  if (!extractLines(scan, config, &out->lines, &out->n_beams_on_lines, error))
  {
    return false;
  }
  return buildPolygon(scan, out->lines, config, out, error);
}

PolygonShape shapeOf(const ApproxPolygon& polygon)
{
  return shapeOf(polygon.vertices.data(), polygon.vertices.size());
}

PolygonShape shapeOf(const Point2* vertices, std::size_t n)
{
  PolygonShape shape;
  shape.n_sides = n;
  if (n == 0)
  {
    return shape;
  }
  thread_local std::vector<double> xs;
  thread_local std::vector<double> ys;
  thread_local std::vector<Point2> pts;
  thread_local std::vector<Point2> hull;
  xs.resize(n);
  ys.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    xs[i] = vertices[i].x;
    ys[i] = vertices[i].y;
  }
  const PolygonMoments m = polygonMoments(xs.data(), ys.data(), n);
  shape.area = m.m00;
  shape.perimeter = polygonPerimeter(xs.data(), ys.data(), n);
  for (std::size_t i = 0; i < n && n >= 2; ++i)
  {
    const std::size_t j = (i + 1) % n;
    shape.max_side = std::max(shape.max_side, norm2(xs[j] - xs[i], ys[j] - ys[i]));
  }
  shape.eccentricity = momentEccentricity(m);
  shape.eccentricity_conic = conicEccentricity(m);
  // Siemiatkowska Eq. 1: c = p^2 / A.
  shape.compactness =
      shape.area > 0.0 ? std::min(SHAPE_RATIO_CAP, shape.perimeter * shape.perimeter / shape.area) : SHAPE_RATIO_CAP;

  // Convex hull (Andrew's monotone chain), then rotating calipers for diameter and minimum width.
  pts.assign(vertices, vertices + n);
  std::sort(pts.begin(), pts.end(),
            [](const Point2& a, const Point2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  hull.assign(2 * n + 1, Point2{});
  std::size_t h = 0;
  const auto turn = [](const Point2& o, const Point2& a, const Point2& b)
  { return cross(a.x - o.x, a.y - o.y, b.x - o.x, b.y - o.y); };
  for (std::size_t i = 0; i < n; ++i)
  {
    while (h >= 2 && turn(hull[h - 2], hull[h - 1], pts[i]) <= 0.0)
    {
      --h;
    }
    hull[h++] = pts[i];
  }
  for (std::size_t i = n - 1, lower = h + 1; i-- > 0;)
  {
    while (h >= lower && turn(hull[h - 2], hull[h - 1], pts[i]) <= 0.0)
    {
      --h;
    }
    hull[h++] = pts[i];
  }
  if (h > 1)
  {
    --h;  // the last point repeats the first
  }
  double diameter = 0.0;
  double width = 0.0;
  if (h == 2)
  {
    diameter = norm2(hull[1].x - hull[0].x, hull[1].y - hull[0].y);
  }
  else if (h >= 3)
  {
    width = std::numeric_limits<double>::infinity();
    std::size_t j = 1;
    for (std::size_t i = 0; i < h; ++i)
    {
      const std::size_t i2 = (i + 1) % h;
      const double ex = hull[i2].x - hull[i].x;
      const double ey = hull[i2].y - hull[i].y;
      const double len = norm2(ex, ey);
      for (std::size_t guard = 0; guard < h; ++guard)
      {
        const std::size_t j2 = (j + 1) % h;
        if (cross(ex, ey, hull[j2].x - hull[i].x, hull[j2].y - hull[i].y) >
            cross(ex, ey, hull[j].x - hull[i].x, hull[j].y - hull[i].y))
        {
          j = j2;
        }
        else
        {
          break;
        }
      }
      if (len > 0.0)
      {
        width = std::min(width, cross(ex, ey, hull[j].x - hull[i].x, hull[j].y - hull[i].y) / len);
      }
      diameter = std::max(diameter, norm2(hull[j].x - hull[i].x, hull[j].y - hull[i].y));
      diameter = std::max(diameter, norm2(hull[j].x - hull[i2].x, hull[j].y - hull[i2].y));
    }
    if (!std::isfinite(width))
    {
      width = 0.0;
    }
  }
  if (!(diameter > 0.0))
  {
    shape.span_ratio = 1.0;
  }
  else
  {
    shape.span_ratio = width > diameter / SHAPE_RATIO_CAP ? diameter / width : SHAPE_RATIO_CAP;
  }
  return shape;
}

}  // namespace semantic_places
