/**
 * @file scan_simulator.h
 * @brief Ray-cast laser scans on a LabelledMap and sampling of labelled training examples.
 *
 * The simulated LaserScan is encoded the way a real scanner reports it (laser_scan.h beam rules), so that
 * cleanScan() treats simulated and real scans alike: a hit closer than max_range is a number in
 * [range_min, max_range), a beam with no hit within max_range gets the configured no-return value
 * (+Inf as in REP 117, range_max + 1.83 as the SICK/CARMEN logs record 81.83 m for 80 m, or range_max as some
 * older drivers do); LaserScan::range_max = max_range.
 *
 * Ray casting (the hot path): sphere tracing on a precomputed exact Euclidean distance transform of the blocked
 * cells (cv::distanceTransform, DIST_L2, DIST_MASK_PRECISE). D = distance from a cell centre to the nearest
 * blocked cell centre, so every point of that cell is at least D - sqrt(2) cells from any blocked cell and the
 * ray may advance that far safely. Close to obstacles it switches to an exact grid traversal (Amanatides & Woo
 * DDA) over a few cells, so the returned distance is the exact distance to the boundary of the first blocked cell
 * the ray enters (i.e. accurate to the cell size). Blocked = OCCUPIED, plus UNKNOWN when unknown_is_occupied;
 * the area outside the image counts as UNKNOWN. Internally the grid is cropped to the bounding box of known
 * cells plus a one-cell border, which gives exactly the same rays and keeps the mostly-unknown COLD maps small.
 *
 * Determinism: all randomness comes from the std::mt19937_64 passed in (whose output sequence the C++ standard
 * fixes), through this file's own uniform / index / Gaussian (Box-Muller) transforms rather than
 * std::uniform_real_distribution / std::normal_distribution, whose algorithms differ between standard libraries.
 * A seed therefore gives the same draws with any compiler and standard library (the poses and ranges computed
 * from them can still differ in the last bit where libm's cos / log differ). The draw order per sample is
 * documented in sampleLabelled().
 */
#ifndef SEMANTIC_PLACES_CORE_SCAN_SIMULATOR_H
#define SEMANTIC_PLACES_CORE_SCAN_SIMULATOR_H

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/laser_scan.h"

namespace semantic_places
{
/// How a beam without a hit within max_range is written into LaserScan::ranges.
enum class NoReturnEncoding
{
  POSITIVE_INFINITY,    ///< +Inf (REP 117)
  RANGE_MAX_PLUS_1_83,  ///< range_max + 1.83 m, as the SICK / CARMEN logs record 81.83 for an 80 m range_max
  RANGE_MAX             ///< exactly range_max (older drivers)
};

/// Parses "inf", "range_max+1.83" or "range_max"; false for anything else.
bool parseNoReturnEncoding(const std::string& text, NoReturnEncoding* encoding);
/// The inverse of parseNoReturnEncoding().
std::string toString(NoReturnEncoding encoding);

/// Sensor model of the simulator (SI units: m, rad).
struct ScanSimulatorConfig
{
  double fov = 6.283185307179586;  ///< field of view, rad, in (0, 2 pi]; default a full circle
  int beams = 360;                 ///< number of beams, >= 1
  /// First beam angle in the laser frame; NaN means centred: -fov / 2.
  double angle_min = std::numeric_limits<double>::quiet_NaN();
  /// Beam spacing; 0 means derived: fov / beams for a full circle (no duplicated beam), fov / (beams - 1) else.
  double angle_increment = 0.0;
  double range_min = 0.0;          ///< m; hits closer than this are reported unchanged (as invalid, like a real sensor)
  double max_range = 30.0;         ///< m; also the LaserScan's range_max
  double range_noise_sigma = 0.0;  ///< m, Gaussian; the noisy value is clipped into [range_min, max_range)
  NoReturnEncoding no_return = NoReturnEncoding::POSITIVE_INFINITY;
  bool unknown_is_occupied = true;  ///< UNKNOWN cells (and outside the map) block rays and count against clearance
  double sensor_x = 0.0;            ///< laser mounting in the robot frame, m
  double sensor_y = 0.0;            ///< m
  double sensor_yaw = 0.0;          ///< rad
  uint64_t seed = 0;                ///< seed for the convenience sampleLabelled() overload without an rng

  /// The angle_min actually used.
  double effectiveAngleMin() const;
  /// The angle_increment actually used.
  double effectiveAngleIncrement() const;
  /// Checks ranges and consistency; false with a reason in *error.
  bool validate(std::string* error) const;
  /**
   * The geometry of a real scan (angle_min, angle_increment, beams, range_min) with max_range = range_max of the
   * scan when max_range <= 0, so that training scans match the robot's scanner.
   */
  static ScanSimulatorConfig matching(const LaserScan& real_scan, double max_range = 0.0);
};

/// Where and how to sample training poses.
struct SamplingOptions
{
  double robot_radius = 0.2;     ///< m; a pose needs this clearance to the nearest blocked cell (doorways are narrow)
  bool balance_classes = false;  ///< true: equal counts per class; false: in proportion to each class's area
  std::vector<int> class_ids;    ///< restrict to these class ids; empty = every listed class
};

/// Sensor plus sampling configuration, for the one-call sampleLabelled().
struct SamplingConfig
{
  ScanSimulatorConfig sensor;
  SamplingOptions sampling;
};

/// One simulated training example.
struct SimulatedSample
{
  double x = 0.0;      ///< robot pose in the map frame, m
  double y = 0.0;      ///< m
  double theta = 0.0;  ///< rad, in [-pi, pi)
  int class_id = 0;    ///< class id of the cell under the robot
  std::string class_name;
  LaserScan scan;  ///< as the configured scanner would report it
};

/**
 * A ray caster over one map, with the distance transform precomputed. After setup() every const method only
 * reads the simulator's own data, so one simulator may be shared by several threads (each with its own rng).
 * It copies what it needs from the map, which may be destroyed afterwards.
 */
class ScanSimulator
{
public:
  ScanSimulator() = default;

  /// Precomputes the blocked grid and its distance transform. False with a reason when config is invalid.
  bool setup(const LabelledMap& map, const ScanSimulatorConfig& config, std::string* error);
  bool ready() const
  {
    return width_ > 0;
  }
  const ScanSimulatorConfig& config() const
  {
    return config_;
  }

  /**
   * Distance (m) from world point (x, y) along the world-frame direction angle to the boundary of the first
   * blocked cell, or +Inf when there is none within max_range (m). 0 when (x, y) itself is blocked.
   */
  double castRay(double x, double y, double angle, double max_range) const;

  /**
   * The scan the configured sensor reports with the robot at (x, y, theta) in the map frame (the sensor
   * mounting is applied). Noise (if range_noise_sigma > 0) takes one Gaussian per beam, hit or not, from *rng
   * (Box-Muller pairs: beams 2k and 2k + 1 share two uniform draws); with rng == nullptr no noise is added.
   */
  void simulate(double x, double y, double theta, std::mt19937_64* rng, LaserScan* scan) const;

  /// Clearance (m) of the cell containing (x, y): distance from its centre to the nearest blocked cell's boundary
  /// ((D - 0.5) * resolution, exact for axis-aligned walls); 0 when blocked; NaN outside the known area.
  double clearance(double x, double y) const;

  /// Number of candidate cells per class id (FREE, labelled, clearance >= robot_radius, allowed by class_ids).
  std::map<int, std::size_t> candidateCounts(const SamplingOptions& options) const;

  /**
   * Samples n labelled poses and their scans. A pose is drawn uniformly over the candidate cells (see
   * candidateCounts()) — over all of them (area-proportional) or over those of a class chosen so that every
   * class with candidates gets n / K samples (the first n mod K classes in id order one more; the class order is
   * shuffled) — then uniformly inside the cell, with a uniform heading in [-pi, pi). A pose whose sensor origin
   * (after the mounting offset) falls in a blocked cell is redrawn. Draws per sample, in order: cell, x offset,
   * y offset, heading, then the beams' Gaussians when noise is on (see simulate()).
   * @return false with a reason when no class has candidate cells or the redraw limit (100 n) is hit.
   */
  bool sampleLabelled(std::size_t n, const SamplingOptions& options, std::mt19937_64* rng,
                      std::vector<SimulatedSample>* samples, std::string* error) const;

private:
  ScanSimulatorConfig config_;
  int width_ = 0;  ///< padded, cropped grid; cell (i, j) with j counted upwards
  int height_ = 0;
  int col0_ = 0;  ///< map column of padded cell i = 1
  int up0_ = 0;   ///< map "rows from the bottom" index of padded cell j = 1
  double resolution_ = 0.0;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  double cos_yaw_ = 1.0;
  double sin_yaw_ = 0.0;
  double origin_yaw_ = 0.0;
  /// Centre-to-centre distance (cells) to the nearest blocked cell; exactly 0 for blocked cells.
  std::vector<float> dist_;
  std::vector<uint8_t> labels_;  ///< class id per padded cell
  std::vector<uint8_t> free_;    ///< 1 where the map cell is FREE
  std::map<int, std::string> classes_;
  std::vector<double> beam_cos_;  ///< cos / sin of the beam angles in the robot frame (mounting yaw included)
  std::vector<double> beam_sin_;

  void toGrid(double x, double y, double* px, double* py) const;
  double castGrid(double px, double py, double dx, double dy, double t_max) const;
};

/**
 * One call: builds a ScanSimulator on map with config.sensor and samples n examples with config.sampling.
 * Returns an empty vector (and the reason in *error) on failure.
 */
std::vector<SimulatedSample> sampleLabelled(const LabelledMap& map, std::size_t n, const SamplingConfig& config,
                                            std::mt19937_64* rng, std::string* error = nullptr);
/// Same, with an rng seeded from config.sensor.seed.
std::vector<SimulatedSample> sampleLabelled(const LabelledMap& map, std::size_t n, const SamplingConfig& config,
                                            std::string* error = nullptr);

/// Uniform double in [0, 1) from the top 53 bits of one draw (portable).
double uniform01(std::mt19937_64* rng);
/// Uniform integer in [0, n) by rejection (unbiased, portable); n > 0.
uint64_t uniformIndex(std::mt19937_64* rng, uint64_t n);
/// Two independent standard normals by Box-Muller from two draws (portable).
void standardNormalPair(std::mt19937_64* rng, double* z0, double* z1);
/// The first of standardNormalPair() (two draws per value).
double standardNormal(std::mt19937_64* rng);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_SCAN_SIMULATOR_H
