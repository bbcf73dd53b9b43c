/**
 * @file semantic_localizer.h
 * @brief ROS-free facade over MRPT's CMonteCarloLocalization2D with the semantic observation model (Rottmann et al.
 *        2005, "Localization Using Place Recognition", Eq. 5): p(x_t | m, z_1:t, u_0:t-1) = eta p(z_t | m, x_t)
 *        p(x_t | m) int p(x_t | x', u_t-1) p(x' | ...) dx', with p(z_t | m, x_t) = p(z_t | xi(x_t)) from the place
 *        classifier's confusion matrix and p(x_t | m) inversely proportional to the occupancy probability at x_t.
 *
 * No MRPT type appears in this interface (the MRPT map and observation classes are in semantic_grid_map.h). The
 * filter runs in the frame of the map (REP 105 "map"); poses are (x, y, theta) in metres and radians.
 *
 * Modes: SEMANTIC (the paper's experiment: place observations, no metric laser model), LASER (MRPT's likelihood
 * field, the baseline), SEMANTIC_LASER (both), ODOMETRY (the paper's Fig. 7 second row: only p(x_t | m) and
 * odometry; place observations and scans are ignored).
 */
#ifndef SEMANTIC_PLACES_CORE_SEMANTIC_LOCALIZER_H
#define SEMANTIC_PLACES_CORE_SEMANTIC_LOCALIZER_H

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "semantic_places/core/laser_scan.h"

namespace semantic_places
{
class LabelledMap;
struct HmmModel;

/// Which terms weight the particles.
enum class LocalizationMode
{
  SEMANTIC,        ///< place observations + occupancy prior, no laser model
  LASER,           ///< MRPT likelihood field only (baseline)
  SEMANTIC_LASER,  ///< both
  ODOMETRY         ///< occupancy prior only (no observation at all)
};

/// Where augmented MCL injects particles when the short-term average likelihood falls below the long-term one.
enum class RecoveryMode
{
  NONE,     ///< no injection (default)
  UNIFORM,  ///< Probabilistic Robotics Table 8.3: poses uniform over free space, uniform heading
  SEMANTIC  ///< semantic sensor resetting: free cells drawn with probability proportional to P(z | class of the cell)
};

/// "none", "uniform", "semantic".
std::string toString(RecoveryMode recovery);
/// Parses the names of toString(RecoveryMode); false for anything else.
bool parseRecoveryMode(const std::string& name, RecoveryMode* recovery);

/// "semantic", "laser", "semantic_laser", "odometry".
std::string toString(LocalizationMode mode);
/// Parses the names of toString(); false for anything else.
bool parseLocalizationMode(const std::string& name, LocalizationMode* mode);

/// A planar pose or pose increment: metres, radians (REP 103).
struct Pose2D
{
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// The classifier's observation statistics: P(z = j | xi = i), K x K row-major, in the order of classes.
struct PlaceObservationModel
{
  std::vector<std::string> classes;
  std::vector<double> confusion;  ///< K*K, rows sum to 1

  /// From a model's `hmm` section (HmmModel::observation).
  static PlaceObservationModel fromHmm(const HmmModel& hmm);
  /// An idealised classifier: P(z = i | xi = i) = accuracy, the rest spread evenly.
  static PlaceObservationModel symmetric(const std::vector<std::string>& classes, double accuracy);
  /// K >= 2, unique names, K*K finite entries in [0, 1] with rows summing to 1 (1e-6).
  bool validate(std::string* error) const;
};

/// One output of the place classifier, in the class order of the PlaceObservationModel.
struct PlaceObservation
{
  int label = -1;                     ///< hard label (class index), used when probabilities is empty
  std::vector<double> probabilities;  ///< per-class probabilities (soft observation), or empty
  /// True when it carries information: a label in [0, k) or k probabilities.
  bool valid(std::size_t k) const;
};

/// An occupancy grid plus a class grid, as a nav_msgs/OccupancyGrid carries it (row 0 at the bottom, y up).
struct OccupancyClassGrid
{
  int width = 0;
  int height = 0;
  double resolution = 0.05;  ///< m per cell
  double origin_x = 0.0;     ///< m, world position of the corner of cell (0, 0)
  double origin_y = 0.0;
  std::vector<int8_t> occupancy;       ///< width*height, ROS convention: -1 unknown, 0 free .. 100 occupied
  std::vector<uint8_t> class_ids;      ///< width*height class ids (0 unlabelled), or empty for none
  std::map<int, std::string> classes;  ///< class id -> name
};

/// Filter settings (defaults in parentheses are amcl's where amcl has the parameter).
struct SemanticLocalizerConfig
{
  LocalizationMode mode = LocalizationMode::SEMANTIC_LASER;
  std::size_t particles = 5000;  ///< sample size of a reset (fixed-size filter) / initial size with KLD
  bool kld_adaptive = false;     ///< MRPT KLD-sampling (adaptiveSampleSize)
  std::size_t min_particles = 100;
  std::size_t max_particles = 10000;
  double kld_bin_xy = 0.2;                                    ///< m (KLD_binSize_XY)
  double kld_bin_phi = 5.0 * 3.14159265358979323846 / 180.0;  ///< rad (KLD_binSize_PHI, set in degrees in MRPT)
  double kld_err = 0.02;                                      ///< KLD_epsilon (amcl kld_err 0.01)
  double kld_delta = 0.01;                                    ///< KLD_delta (amcl: 1 - kld_z, kld_z 0.99)
  double resample_ess = 0.5;  ///< resample when ESS < this fraction (BETA), fixed-size filter only

  /// Lean filter step for the SEMANTIC and ODOMETRY modes (fixed-size filter only): the same Gaussian odometry
  /// model (mean and covariance from MRPT's CActionRobotMovement2D), the same per-particle log-likelihood
  /// (CSemanticGridMap2D::logLikelihoodAt, Eq. 5), normalisation and systematic resampling when ESS < resample_ess,
  /// without MRPT's per-particle CPose3D / sensory-frame dispatch. Statistically equivalent to the MRPT path (not
  /// draw-for-draw: the increments come from the facade's seeded generator). Ignored in the laser modes and with
  /// kld_adaptive. Default false (MRPT's CMonteCarloLocalization2D step).
  bool semantic_fast_path = false;

  // Recovery from wrong modes: augmented MCL (Thrun et al., Probabilistic Robotics, Table 8.3; amcl's
  // recovery_alpha_slow / recovery_alpha_fast). w_avg = mean over the particles of the observation likelihood of a
  // step; w_slow += alpha_slow (w_avg - w_slow), w_fast += alpha_fast (w_avg - w_fast); after the step the set is
  // resampled and each particle replaced with probability max(0, 1 - w_fast / w_slow) (capped at
  // recovery_max_fraction) by an injected pose. Off when recovery is NONE or alpha_slow is 0 (the default).
  RecoveryMode recovery = RecoveryMode::NONE;
  double recovery_alpha_slow = 0.0;     ///< amcl default 0 (= off); Thrun suggests alpha_slow << alpha_fast
  double recovery_alpha_fast = 0.0;     ///< in [0, 1]
  double recovery_max_fraction = 0.25;  ///< at most this fraction of the set is replaced in one step, in [0, 1]

  // Motion model: MRPT's Gaussian odometry model, standard deviations per update (amcl's roles of the alphas):
  // std_xy = odom_additional_std_xy + odom_alpha3 trans + odom_alpha4 |rot|,
  // std_theta = odom_additional_std_phi + odom_alpha2 trans + odom_alpha1 |rot|.
  double odom_alpha1 = 0.1;               ///< rotation noise from rotation (rad/rad)
  double odom_alpha2 = 0.05;              ///< rotation noise from translation (rad/m)
  double odom_alpha3 = 0.1;               ///< translation noise from translation (m/m)
  double odom_alpha4 = 0.02;              ///< translation noise from rotation (m/rad)
  double odom_additional_std_xy = 0.02;   ///< m per update
  double odom_additional_std_phi = 0.01;  ///< rad per update

  // Likelihood-field laser model (MRPT lmLikelihoodField_Thrun).
  double laser_sigma_hit = 0.2;       ///< m (LF_stdHit)
  double laser_z_hit = 0.95;          ///< LF_zHit
  double laser_z_random = 0.05;       ///< LF_zRandom
  double laser_max_range = 30.0;      ///< m (LF_maxRange)
  double laser_max_corr_dist = 0.3;   ///< m (LF_maxCorrsDistance)
  std::size_t laser_decimation = 10;  ///< use every n-th beam (LF_decimation)
  /// Tempering exponent of the laser log-likelihood in (0, 1] (ours; 1 = MRPT's likelihood field unchanged). Below 1
  /// the laser collapses a global particle cloud less early, which leaves the place observations time to act.
  double laser_alpha = 1.0;

  // Semantic term (Eq. 5): log-likelihood alpha * log(eps + (1 - eps) p(z | xi)).
  double semantic_alpha = 1.0;    ///< tempering exponent in (0, 1]
  double semantic_epsilon = 0.1;  ///< floor epsilon in [0, 1): no particle dies from one misclassification
  bool occupancy_prior = true;    ///< p(x_t | m): + log(max(floor, P(free at x))) once per update (not in LASER mode)
  double occupancy_prior_floor = 1e-3;  ///< > 0

  double update_min_d = 0.2;                           ///< m of accumulated travel before a filter update
  double update_min_a = 3.14159265358979323846 / 6.0;  ///< rad of accumulated turn before a filter update
  double free_threshold = 0.7;                         ///< P(free) of the cells resetUniformFreeSpace() samples
  double converged_std_xy = 0.5;                       ///< m: converged() when the position std is below this ...
  double converged_std_theta = 15.0 * 3.14159265358979323846 / 180.0;  ///< ... and the heading std below this
  uint64_t seed = 1;  ///< seeds the filter's random generator (deterministic runs)

  /// Checks ranges; false with "<field>: <problem>" in *error.
  bool validate(std::string* error) const;
};

/// What one update() call did.
struct LocalizerUpdate
{
  bool updated = false;       ///< the filter ran (enough motion, or force)
  double seconds = 0.0;       ///< wall time of the filter step
  std::size_t particles = 0;  ///< particle count after the step
  bool fast_path = false;     ///< the step ran the lean semantic path instead of MRPT's particle filter
  double log_w_avg = 0.0;     ///< log of the mean observation likelihood over the particles (augmented MCL's w_avg)
  std::size_t injected = 0;   ///< particles replaced by the recovery in this step
};

/**
 * Monte-Carlo localization in a labelled map. Not thread-safe; one instance per filter.
 *
 * Usage: init(), then resetUniformFreeSpace() or resetGaussian(), then update() for every scan / place output.
 */
class SemanticLocalizer
{
public:
  SemanticLocalizer();
  ~SemanticLocalizer();
  SemanticLocalizer(const SemanticLocalizer&) = delete;
  SemanticLocalizer& operator=(const SemanticLocalizer&) = delete;

  /**
   * Builds the maps from a labelled map. Class names of the map that are not in model.classes (after class_map,
   * "source=target" renamings, e.g. office=room) count as unlabelled: their cells do not discriminate.
   * @return false with a reason in *error (bad config, bad model, empty map).
   */
  bool init(const LabelledMap& map, const PlaceObservationModel& model, const SemanticLocalizerConfig& config,
            std::string* error, const std::map<std::string, std::string>& class_map = {});
  /// The same from a ROS-style occupancy + class grid.
  bool init(const OccupancyClassGrid& grid, const PlaceObservationModel& model, const SemanticLocalizerConfig& config,
            std::string* error, const std::map<std::string, std::string>& class_map = {});
  bool initialized() const;

  /// Global localization: config.particles poses uniform over cells with P(free) >= config.free_threshold.
  void resetUniformFreeSpace();
  /// config.particles poses drawn from N(mean, cov); cov is 3x3 row-major over (x, y, theta).
  void resetGaussian(const Pose2D& mean, const std::array<double, 9>& cov);

  /**
   * Accumulates the odometry increment (in the robot frame of the previous call, as CPose2D composition) and runs
   * one filter step when the accumulated motion exceeds update_min_d / update_min_a or force is set. The step uses
   * the given scan (laser_pose: the laser in the base frame) and place observation, if any; in SEMANTIC /
   * ODOMETRY mode the scan is ignored, in LASER / ODOMETRY mode the place observation is ignored. Bad inputs
   * (NaN increment, invalid place observation) are ignored (the increment counts as zero).
   * @param stamp time of the inputs (s), reported by lastUpdateStamp().
   */
  LocalizerUpdate update(const Pose2D& odometry_increment, const LaserScan* scan, const Pose2D& laser_pose,
                         const PlaceObservation* place, double stamp, bool force = false);

  /// Weighted mean pose (circular mean of theta).
  Pose2D meanPose() const;
  /// Weighted 3x3 covariance over (x, y, theta), row-major.
  std::array<double, 9> covariance() const;
  std::vector<Pose2D> particlePoses() const;
  /// Normalised linear weights (sum 1), in the order of particlePoses().
  std::vector<double> particleWeights() const;
  std::size_t particleCount() const;
  /// Position std (sqrt of the larger eigenvalue of the xy covariance) and heading std below the config bounds.
  bool converged() const;
  /// stamp of the last update() that ran the filter; NaN before the first.
  double lastUpdateStamp() const;
  /// Augmented MCL's long- and short-term average likelihoods (log), NaN before the first step with recovery.
  double recoveryLogWSlow() const;
  double recoveryLogWFast() const;
  /// Probability of replacing a particle that the recovery computed in the last step (0 when off).
  double recoveryProbability() const;
  /**
   * Draws n poses from the recovery's proposal: with recovery SEMANTIC and a valid place observation, free cells
   * (P(free) >= free_threshold) with probability proportional to eps + (1 - eps) L(z | class of the cell) (Eq. 5's
   * floored class term, no tempering); otherwise uniformly over the free cells. Uniform position inside the cell,
   * uniform heading. Exposed for tests; uses the filter's seeded generator.
   */
  std::vector<Pose2D> sampleRecoveryPoses(std::size_t n, const PlaceObservation* place);
  /// Number of filter steps run since the last reset.
  std::size_t updateCount() const;
  const SemanticLocalizerConfig& config() const;
  const PlaceObservationModel& observationModel() const;

  /// The semantic grid's cells and geometry (issue 8: for fusedToSemanticLayer()); false before init().
  bool semanticGridGeometry(int* width, int* height, double* resolution, double* origin_x, double* origin_y) const;
  /**
   * Replaces the semantic grid's classes by distributions (CSemanticGridMap2D::setDistributions(); cell index
   * cy * width + cx, rows of K values in the model's class order), e.g. from the fused semantic map. The particles
   * are kept. False with a reason before init() or on a size mismatch.
   */
  bool setSemanticDistributions(const std::vector<int32_t>& cell_distribution, const std::vector<double>& distributions,
                                std::string* error);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_SEMANTIC_LOCALIZER_H
