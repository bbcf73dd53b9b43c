/**
 * @file laser_features.h
 * @brief The laser place features: Mozos raw-beam set B (B1..B16), polygon set P (P1..P15, P2b, P6b), an optional
 *        max-range fraction, and the Siemiatkowska shape parameters of the Hough polygon.
 *
 * Sources: Martinez Mozos, Stachniss, Burgard, ICRA 2005; Martinez Mozos et al., RAS 55(5) 2007; Mozos, Springer STAR
 * 2010, Appendix A; Siemiatkowska et al. (Dempster-Shafer place labelling), Eq. 1. Reference note:
 * ../shared/reference/laser_features.md (cited below as "md").
 *
 * Notation (md "Notation"): M beams, lengths l_i at angles phi_i, points p_i = l_i (cos phi_i, sin phi_i).
 * The scan is a CleanScan (see laser_scan.h): every l_i is finite, > 0 and <= L_max.
 *
 * Decisions (md "Formula ambiguities", "180 vs 360 scans", "Max-range and invalid beams"), made once here:
 *  - Differences. Delta_i = |l_i - l_{i+1}| over the N_d consecutive pairs: N_d = M on a 360-degree scan (cyclic,
 *    l_{M+1} = l_1), N_d = M - 1 on a partial field of view (no wrap across the blind sector). B1-B4, B7, B11, B12,
 *    B15 average over N_d; they are 0 when N_d = 0.
 *  - Standard deviations are population ones (divide by N, as sigma in md "Notation"), computed about the mean.
 *  - B3/B4: theta_k = cut_min + k * cut_step, k = 0 .. cut_count-1 (integer counter; default 0.15 .. 7.5 m, 50 values).
 *    A cut above L_max equals B1/B2 (md: B3/B4 need theta <= L_max); the grid is fixed so names stay stable.
 *  - B7 (gaps Delta_i > theta_g, grid gap_min + k * gap_step) and B15 (relative gaps r_i < theta_r, grid
 *    rel_gap_min + k * rel_gap_step; default one value 0.5) and B8 (beams on lines) are divided by N_d (B7, B15) or
 *    by M (B8) when normalise_counts is set (default), so they do not scale with the beam count; the names then say
 *    "per_beam" / "fraction". Set normalise_counts = 0 for Mozos's raw counts ("count" in the names).
 *  - B8: beams that are inliers (within hough.inlier_distance) of a Hough segment with >= hough.min_points points;
 *    the same line extraction as the Siemiatkowska polygon (polygon_approximation.h), max-range beams excluded.
 *  - B9/B10 ("two consecutive global minima"): smooth l over a box window of minima_smoothing radians (odd beam
 *    count, cyclic on 360 degrees, truncated at the ends of a partial scan), find the local minima (plateaus count
 *    once, at their middle; the ends of a partial scan are not minima), take the smallest, then the smallest one at
 *    least minima_min_separation away in angle. B9 = ||p_a - p_b|| with the smoothed lengths, B10 = |phi_a - phi_b|
 *    wrapped to [0, pi]. Both 0 when fewer than two such minima exist (e.g. the centre of a circular room).
 *  - B11: r_i = min(l_i, l_{i+1}) / max(l_i, l_{i+1}) in (0, 1] (symmetric), not l_i / l_{i+1}.
 *  - B13/B14: l_i / max_j l_j (= l_i / L_max as soon as one beam is a max-range beam).
 *  - B16: excess kurtosis sum (l_i - mean)^4 / (M sigma^4) - 3; 0 when sigma <= 1e-9 * mean (all beams equal).
 *  - X1 (ours, optional, default on): fraction of max-range beams.
 *  - Polygon P(z): the beam endpoints p_1..p_M in beam order (counter-clockwise). On a partial field of view it is
 *    closed through the sensor origin (p_M -> 0 -> p_1), which changes A, Per and every shape ratio. Max-range beams
 *    are vertices at L_max.
 *  - Moments are REGION moments of P(z) by Green's theorem (as cv::moments on a contour), never vertex moments;
 *    the centroid c is the AREA centroid (vertex mean only when A = 0).
 *  - P3/P4/P14/P15: d_i = ||p_i - c|| over the M beam endpoints (the origin vertex is not a measurement).
 *  - P5: the closed contour (with the origin on a partial scan) is resampled at fourier_samples points uniformly in
 *    arc length, starting at p_1; a_n = (1/N) sum_k z_k exp(-2 pi i n k / N). a_0 is dropped (translation), a_1
 *    normalises (scale; the contour runs counter-clockwise so a_1 dominates), |a_n| / |a_1| is kept (rotation and
 *    start point). The fourier_count descriptors are n = -1, +2, -2, +3, -3, ... in that order (default 23: all
 *    |n| <= 12). Not 200 as in ICRA 2005: for n > ~12 the normalised magnitudes of room polygons are below 1e-3 and
 *    carry the beam sampling and range noise rather than the room shape, n >= N/2 aliases, and 200 near-constant
 *    features only slow the AdaBoost weak-learner search.
 *  - P6/P7: semi-axes |a_1| + |a_-1| and ||a_1| - |a_-1|| (metres, the DFT is normalised by 1/N); P6b = P6 / P7.
 *  - P8: Hu phi1..phi7 from eta_pq = mu_pq / mu00^((p+q)/2+1), as cv::HuMoments (standard phi5/phi7 terms).
 *  - P9 (compactness): the normalised mu00^2 / (2 pi (mu20 + mu02)), 1 for a disk (not A / (mu20 + mu02)).
 *  - P10 (eccentricity): sqrt((mu20 - mu02)^2 + 4 mu11^2) / (mu20 + mu02) in [0, 1] ("-": the "+" is a typo).
 *  - P11 (form factor): A / (pi R_max^2), R_max the largest distance from c to a vertex (origin included): area over
 *    the circumscribed circle about the centroid, in (0, 1]. 4 pi A / Per^2 would duplicate P13 and 4 pi A / sqrt(Per)
 *    has no consistent unit.
 *  - P12 = Per^2 / A, P13 = 4 pi A / Per^2.
 *  - Degenerate inputs (sigma = 0, A = 0, Per = 0, |a_1| = 0, zero axes): every ratio has a defined value (0, 1 or
 *    SHAPE_RATIO_CAP for ratios that would be infinite), so every output is finite.
 *  - Siemiatkowska (S_*): shape of the Hough polygon (polygon_approximation.h). S_eccentricity uses
 *    (lambda1 - lambda2) / (lambda1 + lambda2) (= P10 on that polygon), S_eccentricity_conic sqrt(1 - lambda2/lambda1),
 *    S_compactness p^2 / A (Siemiatkowska Eq. 1), S_max_side_length the longest side in m, S_span_ratio the paper's
 *    wording "longest spanning line over the shortest" read as convex-hull diameter / minimum width. When no Hough
 *    polygon can be built (fewer than 2 lines on 360 degrees, e.g. a circular room), the raw polygon P(z) is used
 *    instead and S_hough_ok is 0 (else 1).
 *
 * Output order (names() gives every name): B1, B2, B3 x cut_count, B4 x cut_count, B5, B6, B7 x gap_count, B8, B9,
 * B10, B11, B12, B13, B14, B15 x rel_gap_count, B16, [X1], P1, P2, P2b, P3, P4, P5 x fourier_count, P6, P6b, P7,
 * P8 (hu1..hu7), P9 .. P15, S_hough_ok, S_eccentricity, S_eccentricity_conic, S_compactness, S_max_side_length,
 * S_span_ratio. The default set has 215 features.
 */
#ifndef SEMANTIC_PLACES_CORE_LASER_FEATURES_H
#define SEMANTIC_PLACES_CORE_LASER_FEATURES_H

#include <complex>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "semantic_places/core/laser_scan.h"
#include "semantic_places/core/polygon_approximation.h"

namespace semantic_places
{
/// Parameter grids and options of the feature set. The defaults are the reference set (md "Set B", "Set P").
struct FeatureConfig
{
  double cut_min = 0.15;   ///< m, B3/B4 first max-range cut theta
  double cut_step = 0.15;  ///< m
  int cut_count = 50;      ///< B3/B4 cuts: 0.15 .. 7.5 m

  double gap_min = 0.15;   ///< m, B7 first gap threshold theta_g
  double gap_step = 0.15;  ///< m
  int gap_count = 50;      ///< B7 thresholds: 0.15 .. 7.5 m

  double rel_gap_min = 0.5;   ///< B15 first relative-gap threshold theta_r (r_i < theta_r)
  double rel_gap_step = 0.1;  ///< B15 step
  int rel_gap_count = 1;      ///< B15 thresholds (default: only 0.5)

  bool normalise_counts = true;            ///< B7, B15 per pair, B8 per beam (see the file comment)
  bool include_max_range_fraction = true;  ///< X1

  double minima_smoothing = 0.08726646259971647;       ///< rad (5 deg), B9/B10 box filter width
  double minima_min_separation = 0.17453292519943295;  ///< rad (10 deg), B9/B10 minimum angle between the minima

  int fourier_count = 23;     ///< P5 descriptors (n = -1, +2, -2, ...)
  int fourier_samples = 128;  ///< P5 arc-length resampling points N

  HoughPolygonConfig hough;  ///< B8 and Siemiatkowska polygon

  /// @return false with a reason in *error when a value is out of range.
  bool validate(std::string* error) const;

  /// Every parameter as (key, value), in a fixed order; booleans as 0/1, integers as exact doubles.
  std::vector<std::pair<std::string, double>> toKeyValues() const;

  /**
   * Reads parameters written by toKeyValues(). Missing keys keep their defaults; unknown or repeated keys,
   * non-integral integers and values that fail validate() are errors.
   */
  static bool fromKeyValues(const std::vector<std::pair<std::string, double>>& key_values, FeatureConfig* config,
                            std::string* error);
};

/**
 * Computes the feature vector of a scan. Immutable after construction: extract() is const, reentrant and may run on
 * several threads at once (its scratch buffers are per thread and grow once to the scan size).
 */
class LaserFeatureExtractor
{
public:
  static constexpr int VERSION = 1;

  /// @throws std::invalid_argument when config.validate() fails.
  explicit LaserFeatureExtractor(const FeatureConfig& config = FeatureConfig());

  /// Stable, explanatory feature names in output order, e.g. "B3_mean_diff_cut_0.45".
  const std::vector<std::string>& names() const
  {
    return names_;
  }
  std::size_t size() const
  {
    return names_.size();
  }
  const FeatureConfig& config() const
  {
    return config_;
  }

  /// "mozos_bp+siemiatkowska/v<VERSION>/<8 hex digits>", the digits an FNV-1a hash of the names and the config.
  std::string featureSetId() const;

  /// Index of a feature by name, or size() when there is none.
  std::size_t indexOf(const std::string& name) const;

  /**
   * Fills out[0 .. size()) with finite values.
   * @return false with a reason in *error when the scan breaks the CleanScan invariants (no beams, sizes differ,
   *         a length not finite and > 0, angles not finite and strictly increasing, increment not > 0).
   */
  bool extract(const CleanScan& scan, float* out, std::string* error) const;

  /// cleanScan() with the policy, then extract(); false when cleanScan() fails (e.g. no valid beam).
  bool extract(const LaserScan& scan, const ScanPolicy& policy, float* out, std::string* error) const;

private:
  FeatureConfig config_;
  std::vector<std::string> names_;
  std::vector<double> cuts_;            ///< B3/B4 grid
  std::vector<double> gap_thresholds_;  ///< B7 grid
  std::vector<double> rel_thresholds_;  ///< B15 grid
  std::vector<int> fourier_n_;          ///< P5 harmonics in output order
  int fourier_max_n_ = 1;
  std::vector<std::complex<double>> twiddle_;  ///< exp(-2 pi i k / N), k < N
};

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_LASER_FEATURES_H
