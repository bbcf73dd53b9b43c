/**
 * @file polygon_approximation.h
 * @brief Polygon geometry for the laser place features: region moments (Green's theorem), Hu invariants, and the
 *        Siemiatkowska polygonal approximation of a scan by a Hough transform with its shape parameters
 *        (eccentricity, compactness c = p^2 / A, maximum side length).
 *
 * Reference: ../shared/reference/laser_features.md, "Siemiatkowska polygon parameters" and "Formula ambiguities";
 * Siemiatkowska et al., "Semantic place labelling ... Dempster-Shafer", Eq. 1 (compactness).
 *
 * Hough approximation (laser_features.md, outline steps 1-4), as implemented by approximatePolygon():
 *  1. Every beam that is not a max-range beam gives a point p_i = l_i (cos phi_i, sin phi_i) in the sensor frame.
 *     Max-range beams are not wall points and never vote. Each point votes in a (theta, rho) accumulator for the
 *     lines x cos(theta) + y sin(theta) = rho, theta in [0, pi) with step theta_step, rho step rho_step.
 *     "Efficient" variant (default): a point votes only for the theta bins within +-vote_spread of its local normal,
 *     estimated from the chord p_{i-k} -> p_{i+k} (k beams = normal_half_window / angle_increment). This gives
 *     ~11 instead of 180 votes per point (the classic all-theta transform is selected with vote_spread >= pi/2).
 *  2. Repeatedly take the strongest cell (ties: lowest cell index) with at least min_votes votes, collect the
 *     remaining points within inlier_distance + rho_step of its line, refit by total least squares and keep the
 *     points within inlier_distance of the refitted line (twice). These inliers are removed and their votes
 *     decremented, so one wall gives no duplicate peaks. The inliers are split (in beam order) where consecutive
 *     inliers are more than split_gap metres apart, or more than max(1 beam, max_beam_gap) apart in angle
 *     (occlusions, doors); every piece with at least min_points points becomes a segment. On a 360-degree scan the
 *     pieces at both ends of the beam order are merged when they meet across index 0. An empty peak (no inlier after
 *     the refit) is dropped. At most max_lines segments and 4 max_lines + 16 peaks are examined.
 *  2b. Corner points lie within inlier_distance of both walls and first go to the wall extracted first, which tilts
 *     its fit. After ordering (step 3), the end points of each segment that are closer to the adjacent segment's
 *     line (and within inlier_distance of it and split_gap of its end) are handed over, and every segment is refitted
 *     by total least squares. Its endpoints are the projections of its first and last inlier.
 *  3. The segments are ordered by the (circular on 360 degrees) mean angle of their beams. Consecutive segments are
 *     intersected; when their directions differ by less than parallel_angle, or when the intersection is farther than
 *     corner_max_extension from either segment end, their endpoints are joined by a side instead.
 *  4. A 360-degree scan closes cyclically (needs >= 2 segments). A partial field of view starts at the first segment's
 *     start point, ends at the last segment's end point and closes through the sensor origin (needs >= 1 segment).
 */
#ifndef SEMANTIC_PLACES_CORE_POLYGON_APPROXIMATION_H
#define SEMANTIC_PLACES_CORE_POLYGON_APPROXIMATION_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "semantic_places/core/laser_scan.h"

namespace semantic_places
{
/// A point in the sensor frame, metres.
struct Point2
{
  double x = 0.0;
  double y = 0.0;
};

/// Parameters of the Hough polygonal approximation (defaults: laser_features.md outline step 1-3).
struct HoughPolygonConfig
{
  double rho_step = 0.05;                           ///< m, accumulator rho resolution
  double theta_step = 0.017453292519943295;         ///< rad (1 deg); rounded so that pi / theta_step is an integer
  int min_votes = 10;                               ///< Hough threshold: a peak needs this many votes
  double inlier_distance = 0.05;                    ///< m, a point belongs to a line within this distance (B8 "d")
  int min_points = 10;                              ///< points a segment needs to be kept (B8 "n_min")
  double split_gap = 0.5;                           ///< m, "g": split a line's inliers at larger gaps
  double max_beam_gap = 0.05;                       ///< rad, also split inliers farther apart in angle (>= 1 beam)
  double vote_spread = 0.08726646259971647;         ///< rad (5 deg) around the local normal; >= pi/2: all theta
  double normal_half_window = 0.03490658503988659;  ///< rad (2 deg) each side for the local normal (>= 1 beam)
  double parallel_angle = 0.17453292519943295;      ///< rad (10 deg): nearly parallel neighbours are joined
  double corner_max_extension = 1.0;                ///< m, how far a corner may extend a segment
  int max_lines = 32;                               ///< at most this many segments

  /// @return false with a reason in *error when a value is out of range.
  bool validate(std::string* error) const;
};

/// One wall segment found by the Hough transform.
struct LineSegment
{
  Point2 start;                ///< projection of the first inlier (in beam order) onto the fitted line
  Point2 end;                  ///< projection of the last inlier (in beam order) onto the fitted line
  double normal_angle = 0.0;   ///< theta of the fitted line x cos(theta) + y sin(theta) = rho, in [0, pi)
  double rho = 0.0;            ///< m
  double mean_angle = 0.0;     ///< rad, mean beam angle of the inliers (circular mean on a 360-degree scan)
  std::size_t first_beam = 0;  ///< CleanScan index of the first inlier in beam order
  std::size_t last_beam = 0;   ///< CleanScan index of the last inlier in beam order
  std::size_t n_points = 0;    ///< number of inlier beams
};

/// What a polygon side comes from.
enum class SideKind : uint8_t
{
  kLine,    ///< part of an extracted wall line
  kJoin,    ///< joins the endpoints of two consecutive lines (nearly parallel, or corner too far)
  kClosure  ///< closes a partial field of view through the sensor origin
};

/// Side i runs from vertices[i] to vertices[(i + 1) % n].
struct PolygonSide
{
  Point2 a;
  Point2 b;
  SideKind kind = SideKind::kLine;
  int line = -1;  ///< index into ApproxPolygon::lines for kLine sides, else -1
};

/// The Hough approximation of a scan: counter-clockwise vertices in the sensor frame.
struct ApproxPolygon
{
  std::vector<Point2> vertices;
  std::vector<PolygonSide> sides;
  std::vector<LineSegment> lines;      ///< the extracted segments, ordered by mean beam angle
  std::size_t n_beams_on_lines = 0;    ///< sum of lines[i].n_points
  bool closed_through_origin = false;  ///< true on a partial field of view
};

/// Shape parameters of a polygon (Siemiatkowska et al. Sec. 3; laser_features.md).
struct PolygonShape
{
  double area = 0.0;                ///< m^2, region area (Green's theorem), >= 0
  double perimeter = 0.0;           ///< m
  double eccentricity = 0.0;        ///< (lambda1 - lambda2) / (lambda1 + lambda2) of the region covariance, [0, 1]
  double eccentricity_conic = 0.0;  ///< conic form sqrt(1 - lambda2 / lambda1), [0, 1]
  double compactness = 0.0;         ///< p^2 / A (Siemiatkowska Eq. 1), >= 4 pi; SHAPE_RATIO_CAP when A == 0
  double max_side = 0.0;            ///< m, longest side
  double span_ratio = 0.0;          ///< Siemiatkowska's wording "longest spanning line / shortest": convex-hull
                                    ///< diameter / minimum width, >= 1; SHAPE_RATIO_CAP when the width is 0
  std::size_t n_sides = 0;
};

/// Upper bound returned instead of an infinite ratio on degenerate polygons (zero area / width).
constexpr double SHAPE_RATIO_CAP = 1.0e6;

/**
 * Region moments of a simple polygon, from Green's theorem over its edges (as cv::moments does on a contour).
 * All values refer to the area, not to the vertices; the sign is normalised so that m00 >= 0 whatever the
 * orientation. Central moments mu_pq are about the area centroid (cx, cy).
 */
struct PolygonMoments
{
  double m00 = 0.0;  ///< area
  double cx = 0.0;   ///< area centroid (vertex mean when the area is 0)
  double cy = 0.0;
  double mu20 = 0.0;
  double mu11 = 0.0;
  double mu02 = 0.0;
  double mu30 = 0.0;
  double mu21 = 0.0;
  double mu12 = 0.0;
  double mu03 = 0.0;
};

/// Region moments of the closed polygon (x[i], y[i]), i < n (last vertex joins the first).
PolygonMoments polygonMoments(const double* x, const double* y, std::size_t n);

/// Perimeter of the closed polygon (x[i], y[i]), i < n.
double polygonPerimeter(const double* x, const double* y, std::size_t n);

/**
 * The seven Hu invariants phi1..phi7 from eta_pq = mu_pq / mu00^((p+q)/2+1) (laser_features.md P8; same
 * definition as cv::HuMoments). All zero when the area is 0.
 */
void huInvariants(const PolygonMoments& m, double hu[7]);

/// sqrt((mu20 - mu02)^2 + 4 mu11^2) / (mu20 + mu02) = (lambda1 - lambda2) / (lambda1 + lambda2); 0 when undefined.
double momentEccentricity(const PolygonMoments& m);

/// sqrt(1 - lambda2 / lambda1) of the region covariance; 0 when undefined.
double conicEccentricity(const PolygonMoments& m);

/**
 * Beam endpoints p_i = l_i (cos phi_i, sin phi_i) of a clean scan, written to x[0..M) and y[0..M).
 * The cosines and sines of the beam angles are cached per thread (the angles of one scanner do not change), so this
 * costs two multiplications per beam after the first call.
 */
void beamEndpoints(const CleanScan& scan, double* x, double* y);

/**
 * Steps 1-2 of the outline: the wall segments of a scan, ordered by mean beam angle.
 * @param n_beams_on_lines if not null, receives the number of beams that are inliers of a kept segment.
 * @return false with a reason in *error on an invalid config or scan, or when the accumulator would be too
 *         large (more than 2^24 cells, e.g. max range / rho_step too big); finding no line is not an error.
 */
bool extractLines(const CleanScan& scan, const HoughPolygonConfig& config, std::vector<LineSegment>* lines,
                  std::size_t* n_beams_on_lines, std::string* error);

/**
 * Steps 3-4 of the outline: the polygon through the ordered segments of extractLines().
 * @return false with a reason in *error when there are too few segments (a 360-degree scan needs 2, a partial
 *         field of view 1) or the polygon has no area.
 */
bool buildPolygon(const CleanScan& scan, const std::vector<LineSegment>& lines, const HoughPolygonConfig& config,
                  ApproxPolygon* out, std::string* error);

/// extractLines() followed by buildPolygon(). On failure *out still holds the extracted lines.
bool approximatePolygon(const CleanScan& scan, const HoughPolygonConfig& config, ApproxPolygon* out,
                        std::string* error);

/// Shape parameters of an approximated polygon (uses its vertices).
PolygonShape shapeOf(const ApproxPolygon& polygon);

/// Shape parameters of any closed polygon given by its vertices (counter-clockwise or clockwise).
PolygonShape shapeOf(const Point2* vertices, std::size_t n);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_POLYGON_APPROXIMATION_H
