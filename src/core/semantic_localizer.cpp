#include "semantic_places/core/semantic_localizer.h"

#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/maps/CMultiMetricMap.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/random/RandomGenerators.h>
#include <mrpt/slam/CMonteCarloLocalization2D.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>

#include "semantic_places/core/hmm_filter.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/observation_place_class.h"
#include "semantic_places/core/semantic_grid_map.h"

namespace semantic_places
{
namespace
{
constexpr double PI = 3.14159265358979323846;

double wrapAngle(double a)
{
  return std::atan2(std::sin(a), std::cos(a));
}
}  // namespace

std::string toString(LocalizationMode mode)
{
  switch (mode)
  {
    case LocalizationMode::SEMANTIC:
      return "semantic";
    case LocalizationMode::LASER:
      return "laser";
    case LocalizationMode::SEMANTIC_LASER:
      return "semantic_laser";
    case LocalizationMode::ODOMETRY:
      return "odometry";
  }
  return "semantic_laser";
}

std::string toString(RecoveryMode recovery)
{
  switch (recovery)
  {
    case RecoveryMode::NONE:
      return "none";
    case RecoveryMode::UNIFORM:
      return "uniform";
    case RecoveryMode::SEMANTIC:
      return "semantic";
  }
  return "none";
}

bool parseRecoveryMode(const std::string& name, RecoveryMode* recovery)
{
  for (RecoveryMode r : {RecoveryMode::NONE, RecoveryMode::UNIFORM, RecoveryMode::SEMANTIC})
    if (toString(r) == name)
    {
      *recovery = r;
      return true;
    }
  return false;
}

bool parseLocalizationMode(const std::string& name, LocalizationMode* mode)
{
  for (LocalizationMode m : {LocalizationMode::SEMANTIC, LocalizationMode::LASER, LocalizationMode::SEMANTIC_LASER,
                             LocalizationMode::ODOMETRY})
    if (toString(m) == name)
    {
      *mode = m;
      return true;
    }
  return false;
}

// ------------------------------------------------------------------------------------------------------------------

PlaceObservationModel PlaceObservationModel::fromHmm(const HmmModel& hmm)
{
  PlaceObservationModel m;
  m.classes = hmm.classes;
  m.confusion = hmm.observation;
  return m;
}

PlaceObservationModel PlaceObservationModel::symmetric(const std::vector<std::string>& classes, double accuracy)
{
  PlaceObservationModel m;
  m.classes = classes;
  const std::size_t k = classes.size();
  m.confusion.assign(k * k, k > 1 ? (1.0 - accuracy) / static_cast<double>(k - 1) : 1.0);
  for (std::size_t i = 0; i < k; ++i)
    m.confusion[i * k + i] = accuracy;
  return m;
}

bool PlaceObservationModel::validate(std::string* error) const
{
  auto fail = [&](const std::string& e)
  {
    if (error)
      *error = e;
    return false;
  };
  const std::size_t k = classes.size();
  if (k < 2)
    return fail("observation model: needs at least 2 classes, has " + std::to_string(k));
  if (k > 254)
    return fail("observation model: at most 254 classes");
  std::set<std::string> names;
  for (const auto& c : classes)
    if (c.empty() || !names.insert(c).second)
      return fail("observation model: empty or duplicate class name '" + c + "'");
  if (confusion.size() != k * k)
    return fail("observation model: confusion has " + std::to_string(confusion.size()) + " entries, expected " +
                std::to_string(k * k));
  for (std::size_t i = 0; i < k; ++i)
  {
    double sum = 0.0;
    for (std::size_t j = 0; j < k; ++j)
    {
      const double v = confusion[i * k + j];
      if (!std::isfinite(v) || v < 0.0 || v > 1.0)
        return fail("observation model: confusion entry (" + std::to_string(i) + ", " + std::to_string(j) +
                    ") is not in [0, 1]");
      sum += v;
    }
    if (std::abs(sum - 1.0) > 1e-6)
      return fail("observation model: confusion row " + std::to_string(i) + " sums to " + std::to_string(sum) +
                  ", not 1");
  }
  return true;
}

bool PlaceObservation::valid(std::size_t k) const
{
  if (!probabilities.empty())
  {
    if (probabilities.size() != k)
      return false;
    double sum = 0.0;
    for (double p : probabilities)
    {
      if (!std::isfinite(p) || p < 0.0)
        return false;
      sum += p;
    }
    return sum > 0.0;
  }
  return label >= 0 && static_cast<std::size_t>(label) < k;
}

bool SemanticLocalizerConfig::validate(std::string* error) const
{
  auto fail = [&](const std::string& field, const std::string& problem)
  {
    if (error)
      *error = field + ": " + problem;
    return false;
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (particles < 1)
    return fail("particles", "must be >= 1");
  if (kld_adaptive && (min_particles < 1 || max_particles < min_particles))
    return fail("min_particles/max_particles", "need 1 <= min_particles <= max_particles");
  if (!positive(kld_bin_xy))
    return fail("kld_bin_xy", "must be > 0");
  if (!positive(kld_bin_phi))
    return fail("kld_bin_phi", "must be > 0");
  if (!positive(kld_err) || kld_err >= 1.0)
    return fail("kld_err", "must be in (0, 1)");
  if (!positive(kld_delta) || kld_delta >= 1.0)
    return fail("kld_delta", "must be in (0, 1)");
  if (!non_negative(resample_ess) || resample_ess > 1.0)
    return fail("resample_ess", "must be in [0, 1]");
  const double alphas[] = {
      odom_alpha1, odom_alpha2, odom_alpha3, odom_alpha4, odom_additional_std_xy, odom_additional_std_phi};
  const char* alpha_names[] = {
      "odom_alpha1", "odom_alpha2", "odom_alpha3", "odom_alpha4", "odom_additional_std_xy", "odom_additional_std_phi"};
  for (int i = 0; i < 6; ++i)
    if (!non_negative(alphas[i]))
      return fail(alpha_names[i], "must be finite and >= 0");
  if (!non_negative(recovery_alpha_slow) || recovery_alpha_slow > 1.0)
    return fail("recovery_alpha_slow", "must be in [0, 1]");
  if (!non_negative(recovery_alpha_fast) || recovery_alpha_fast > 1.0)
    return fail("recovery_alpha_fast", "must be in [0, 1]");
  if (recovery != RecoveryMode::NONE && recovery_alpha_slow > 0.0 && recovery_alpha_fast <= recovery_alpha_slow)
    return fail("recovery_alpha_fast", "must be > recovery_alpha_slow when the recovery is on");
  if (!non_negative(recovery_max_fraction) || recovery_max_fraction > 1.0)
    return fail("recovery_max_fraction", "must be in [0, 1]");
  if (!positive(laser_alpha) || laser_alpha > 1.0)
    return fail("laser_alpha", "must be in (0, 1]");
  if (!positive(laser_sigma_hit))
    return fail("laser_sigma_hit", "must be > 0");
  if (!non_negative(laser_z_hit) || !non_negative(laser_z_random) || laser_z_hit + laser_z_random <= 0.0)
    return fail("laser_z_hit/laser_z_random", "must be >= 0 with a positive sum");
  if (!positive(laser_max_range))
    return fail("laser_max_range", "must be > 0");
  if (!positive(laser_max_corr_dist))
    return fail("laser_max_corr_dist", "must be > 0");
  if (laser_decimation < 1)
    return fail("laser_decimation", "must be >= 1");
  if (!positive(semantic_alpha) || semantic_alpha > 1.0)
    return fail("semantic_alpha", "must be in (0, 1]");
  if (!non_negative(semantic_epsilon) || semantic_epsilon >= 1.0)
    return fail("semantic_epsilon", "must be in [0, 1)");
  if (!positive(occupancy_prior_floor) || occupancy_prior_floor > 1.0)
    return fail("occupancy_prior_floor", "must be in (0, 1]");
  if (!non_negative(update_min_d))
    return fail("update_min_d", "must be >= 0");
  if (!non_negative(update_min_a))
    return fail("update_min_a", "must be >= 0");
  if (!positive(free_threshold) || free_threshold > 1.0)
    return fail("free_threshold", "must be in (0, 1]");
  if (!positive(converged_std_xy))
    return fail("converged_std_xy", "must be > 0");
  if (!positive(converged_std_theta))
    return fail("converged_std_theta", "must be > 0");
  return true;
}

// ------------------------------------------------------------------------------------------------------------------

namespace
{
/// Streaming log-sum-exp: value() = log(sum_i exp(v_i)) without overflow.
struct LogSumExpAccumulator
{
  double max = -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  void add(double v)
  {
    if (v > max)
    {
      sum = sum * std::exp(max - v) + 1.0;
      max = v;
    }
    else
      sum += std::exp(v - max);
  }
  double value() const
  {
    return sum > 0.0 ? max + std::log(sum) : -std::numeric_limits<double>::infinity();
  }
};

/**
 * CMonteCarloLocalization2D with the per-particle hook scoring the two maps directly: the laser scan against the
 * occupancy grid (MRPT's likelihood field) scaled by laser_alpha, every CObservationPlaceClass against the semantic
 * grid. With laser_alpha = 1 this is exactly the sum CMultiMetricMap computes (mrpt_extension.md, section 1), the
 * constant 1 of the base hook left out (it cancels in the normalisation).
 */
class SemanticMonteCarloLocalization2D : public mrpt::slam::CMonteCarloLocalization2D
{
public:
  const mrpt::maps::COccupancyGridMap2D* grid = nullptr;
  const CSemanticGridMap2D* semantic = nullptr;
  double laser_alpha = 1.0;

  /// Over the particles of one step: log-sum-exp of the prior log-weights and of log-weight + observation term.
  mutable LogSumExpAccumulator prior_weights;
  mutable LogSumExpAccumulator posterior_weights;

  double PF_SLAM_computeObservationLikelihoodForParticle(
      const mrpt::bayes::CParticleFilter::TParticleFilterOptions& /*pf_options*/, const size_t index,
      const mrpt::obs::CSensoryFrame& observation, const mrpt::poses::CPose3D& x) const override
  {
    double ll = 0.0;
    for (const auto& obs : observation)
    {
      if (!obs)
        continue;
      if (IS_CLASS(*obs, CObservationPlaceClass))
        ll += semantic->computeObservationLikelihood(*obs, x);
      else
        ll += laser_alpha * grid->computeObservationLikelihood(*obs, x);
    }
    // The hook runs before MRPT adds ll to the particle's log-weight: accumulate w_avg = sum_i w_i p(z | x_i) /
    // sum_i w_i for augmented MCL (Table 8.3's w_avg, weighted because MRPT keeps weights between resamplings).
    if (index < m_particles.size())
    {
      prior_weights.add(m_particles[index].log_w);
      posterior_weights.add(m_particles[index].log_w + ll);
    }
    return ll;
  }
};
}  // namespace

struct SemanticLocalizer::Impl
{
  SemanticLocalizerConfig config;
  PlaceObservationModel model;
  bool initialized = false;
  mrpt::maps::CMultiMetricMap::Ptr maps;
  mrpt::maps::COccupancyGridMap2D::Ptr grid;
  CSemanticGridMap2D::Ptr semantic;
  SemanticMonteCarloLocalization2D pdf;
  mrpt::bayes::CParticleFilter pf;
  mrpt::poses::CPose2D accumulated;  ///< odometry since the last filter step
  double last_stamp = std::numeric_limits<double>::quiet_NaN();
  std::size_t updates = 0;
  std::mt19937_64 rng;
  // Augmented MCL state (linear averages as in Table 8.3; 0 = not yet initialised, amcl's convention).
  double w_slow = 0.0;
  double w_fast = 0.0;
  double last_p_inject = 0.0;
  std::vector<std::size_t> free_cells;  ///< semantic-grid cell indices with P(free) >= free_threshold
  // Lean path tables (built by build()), 2 bytes per semantic-grid cell to stay in cache: the index into
  // classLogTerms() (K for unlabelled) and the index into lean_prior_values of the cell's occupancy-prior term;
  // LEAN_EXACT in either for a cell scored through logLikelihoodAt() (a class distribution, or more than 254
  // distinct prior values).
  static constexpr uint8_t LEAN_EXACT = 255;
  struct LeanCell
  {
    uint8_t cls;
    uint8_t prior;
  };
  std::vector<LeanCell> lean_cells;
  std::vector<double> lean_prior_values;
  double lean_prior_outside = 0.0;
  // Scratch buffers of resampleEqual(), kept between steps (no ~320 kB allocation per 10,000-particle resampling).
  std::vector<double> scratch_cdf;
  std::vector<mrpt::math::TPose2D> scratch_poses;

  void resetRecovery();
  /// Systematic (low-variance) resampling of the MRPT set to equal weights.
  void resampleEqual();
  std::vector<Pose2D> sampleRecovery(std::size_t n, const PlaceObservation* place);
  /// Augmented MCL after a step: updates w_slow / w_fast from log_w_avg and injects; returns the count injected.
  std::size_t recover(double log_w_avg, const PlaceObservation* place);
  /// The lean SEMANTIC / ODOMETRY step (config.semantic_fast_path); returns log w_avg.
  double leanStep(const mrpt::obs::CActionRobotMovement2D& move, const CObservationPlaceClass& z);

  bool build(const OccupancyClassGrid& g, const PlaceObservationModel& m, const SemanticLocalizerConfig& c,
             std::string* error, const std::map<std::string, std::string>& class_map);
  void configure();
};

bool SemanticLocalizer::Impl::build(const OccupancyClassGrid& g, const PlaceObservationModel& m,
                                    const SemanticLocalizerConfig& c, std::string* error,
                                    const std::map<std::string, std::string>& class_map)
{
  if (!c.validate(error) || !m.validate(error))
    return false;
  const std::size_t n =
      static_cast<std::size_t>(std::max(0, g.width)) * static_cast<std::size_t>(std::max(0, g.height));
  if (g.width <= 0 || g.height <= 0 || g.occupancy.size() != n)
  {
    if (error)
      *error = "map: empty, or occupancy size does not match width * height";
    return false;
  }
  if (!g.class_ids.empty() && g.class_ids.size() != n)
  {
    if (error)
      *error = "map: class_ids size does not match width * height";
    return false;
  }
  if (!(std::isfinite(g.resolution) && g.resolution > 0.0) || !std::isfinite(g.origin_x) || !std::isfinite(g.origin_y))
  {
    if (error)
      *error = "map: resolution must be > 0 and the origin finite";
    return false;
  }
  config = c;
  model = m;
  // Class id -> class index in the observation model (through the renaming), or unlabelled.
  std::vector<uint8_t> class_of_id(256, SEMANTIC_CELL_UNLABELLED);
  for (const auto& [id, name] : g.classes)
  {
    if (id <= 0 || id > 255)
      continue;
    auto r = class_map.find(name);
    const std::string& target = r == class_map.end() ? name : r->second;
    auto it = std::find(model.classes.begin(), model.classes.end(), target);
    if (it != model.classes.end())
      class_of_id[static_cast<std::size_t>(id)] = static_cast<uint8_t>(it - model.classes.begin());
  }
  const double x_max = g.origin_x + g.width * g.resolution;
  const double y_max = g.origin_y + g.height * g.resolution;
  grid = std::make_shared<mrpt::maps::COccupancyGridMap2D>();
  grid->setSize(static_cast<float>(g.origin_x), static_cast<float>(x_max), static_cast<float>(g.origin_y),
                static_cast<float>(y_max), static_cast<float>(g.resolution), 0.5f);
  semantic =
      std::make_shared<CSemanticGridMap2D>(g.origin_x, x_max, g.origin_y, y_max, g.resolution, model.classes.size());
  const int gx = static_cast<int>(grid->getSizeX());
  const int gy = static_cast<int>(grid->getSizeY());
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx)
    {
      const std::size_t i = static_cast<std::size_t>(cy) * g.width + cx;
      const int8_t o = g.occupancy[i];
      // ROS occupancy i in [0, 100] -> P(free) = 1 - i / 100; -1 unknown -> 0.5 (mrpt_extension.md, section 5).
      const float p_free = o < 0 ? 0.5f : 1.0f - std::min<int>(o, 100) / 100.0f;
      if (cx < gx && cy < gy)
        grid->setCell(cx, cy, p_free);
      semantic->setCellFree(cx, cy, p_free);
      if (!g.class_ids.empty())
        semantic->setCellClass(cx, cy, class_of_id[g.class_ids[i]]);
    }
  semantic->likelihoodOptions.epsilon = config.semantic_epsilon;
  semantic->likelihoodOptions.alpha = config.semantic_alpha;
  semantic->likelihoodOptions.occupancy_prior = config.occupancy_prior && config.mode != LocalizationMode::LASER;
  semantic->likelihoodOptions.occupancy_prior_floor = config.occupancy_prior_floor;
  semantic->likelihoodOptions.confusion = model.confusion;

  auto& lo = grid->likelihoodOptions;
  lo.likelihoodMethod = mrpt::maps::COccupancyGridMap2D::lmLikelihoodField_Thrun;
  lo.LF_stdHit = static_cast<float>(config.laser_sigma_hit);
  lo.LF_zHit = static_cast<float>(config.laser_z_hit);
  lo.LF_zRandom = static_cast<float>(config.laser_z_random);
  lo.LF_maxRange = static_cast<float>(config.laser_max_range);
  lo.LF_maxCorrsDistance = static_cast<float>(config.laser_max_corr_dist);
  lo.LF_decimation = static_cast<uint32_t>(config.laser_decimation);
  lo.enableLikelihoodCache = true;

  free_cells.clear();
  const std::size_t k = model.classes.size();
  const bool prior = semantic->likelihoodOptions.occupancy_prior;
  const double floor_p = std::max(config.occupancy_prior_floor, 1e-300);
  const std::size_t cells = static_cast<std::size_t>(semantic->sizeX()) * static_cast<std::size_t>(semantic->sizeY());
  lean_cells.assign(cells, LeanCell{static_cast<uint8_t>(k), 0});
  lean_prior_values.assign(1, 0.0);
  std::map<float, uint8_t> prior_index;
  // Outside the grid logLikelihoodAt() scores P(free) 0: the floored prior.
  lean_prior_outside = prior ? std::log(floor_p) : 0.0;
  for (int cy = 0; cy < semantic->sizeY(); ++cy)
    for (int cx = 0; cx < semantic->sizeX(); ++cx)
    {
      const std::size_t i = static_cast<std::size_t>(cy) * static_cast<std::size_t>(semantic->sizeX()) + cx;
      const float p_free = semantic->cellFree(cx, cy);
      if (p_free >= config.free_threshold)
        free_cells.push_back(i);
      const uint8_t c = semantic->cellClass(cx, cy);
      LeanCell& lc = lean_cells[i];
      lc.cls = semantic->cellHasDistribution(cx, cy) ? LEAN_EXACT : (c < k ? c : static_cast<uint8_t>(k));
      // The same expression as CSemanticGridMap2D::logLikelihoodAt (log(1) = 0 skipped).
      if (prior && p_free < 1.0f)
      {
        auto it = prior_index.find(p_free);
        if (it == prior_index.end() && lean_prior_values.size() < LEAN_EXACT)
        {
          it = prior_index.emplace(p_free, static_cast<uint8_t>(lean_prior_values.size())).first;
          lean_prior_values.push_back(std::log(std::max(floor_p, static_cast<double>(p_free))));
        }
        lc.prior = it == prior_index.end() ? LEAN_EXACT : it->second;
      }
    }
  maps = std::make_shared<mrpt::maps::CMultiMetricMap>();
  maps->maps.push_back(grid);
  maps->maps.push_back(semantic);
  configure();
  initialized = true;
  return true;
}

void SemanticLocalizer::Impl::configure()
{
  rng.seed(config.seed);
  mrpt::random::getRandomGenerator().randomize(static_cast<uint32_t>(config.seed & 0xffffffffu));
  pdf.options.metricMap = maps;
  pdf.grid = grid.get();
  pdf.semantic = semantic.get();
  pdf.laser_alpha = config.laser_alpha;
  auto& kld = pdf.options.KLD_params;
  kld.KLD_binSize_XY = config.kld_bin_xy;
  kld.KLD_binSize_PHI = config.kld_bin_phi;  // radians in the struct (the INI key KLD_binSize_PHI is in degrees)
  kld.KLD_delta = config.kld_delta;
  kld.KLD_epsilon = config.kld_err;
  kld.KLD_minSampleSize = static_cast<unsigned int>(config.min_particles);
  kld.KLD_maxSampleSize = static_cast<unsigned int>(config.max_particles);
  auto& o = pf.m_options;
  o.PF_algorithm = mrpt::bayes::CParticleFilter::pfStandardProposal;
  // KLD sampling draws a set of unknown size through fastDrawSample(), which MRPT 2.5.8 only implements for
  // multinomial resampling (prepareFastDrawSample throws for the others); the fixed-size filter keeps systematic.
  o.resamplingMethod =
      config.kld_adaptive ? mrpt::bayes::CParticleFilter::prMultinomial : mrpt::bayes::CParticleFilter::prSystematic;
  o.adaptiveSampleSize = config.kld_adaptive;
  o.BETA = config.resample_ess;
  o.sampleSize = 1;
  o.powFactor = 1.0;
  // The semantic floor bounds one update's dynamic range; MRPT's default (15) also suits the laser model.
  o.max_loglikelihood_dyn_range = 15.0;
  pf.setVerbosityLevel(mrpt::system::LVL_ERROR);
}

SemanticLocalizer::SemanticLocalizer() : impl_(new Impl)
{
}
SemanticLocalizer::~SemanticLocalizer() = default;

bool SemanticLocalizer::init(const LabelledMap& map, const PlaceObservationModel& model,
                             const SemanticLocalizerConfig& config, std::string* error,
                             const std::map<std::string, std::string>& class_map)
{
  if (map.empty())
  {
    if (error)
      *error = "map: the labelled map is empty";
    return false;
  }
  if (std::abs(map.originYaw()) > 1e-9)
  {
    if (error)
      *error = "map: rotated origins (yaw != 0) are not supported";
    return false;
  }
  OccupancyClassGrid g;
  g.width = map.width();
  g.height = map.height();
  g.resolution = map.resolution();
  g.origin_x = map.originX();
  g.origin_y = map.originY();
  g.classes = map.classes();
  const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  g.occupancy.resize(n);
  g.class_ids.resize(n);
  for (int row = 0; row < g.height; ++row)
    for (int col = 0; col < g.width; ++col)
    {
      const std::size_t i = static_cast<std::size_t>(g.height - 1 - row) * g.width + col;
      const CellState s = map.state(col, row);
      g.occupancy[i] = s == CellState::FREE ? 0 : (s == CellState::OCCUPIED ? 100 : -1);
      g.class_ids[i] = static_cast<uint8_t>(map.classId(col, row));
    }
  return impl_->build(g, model, config, error, class_map);
}

bool SemanticLocalizer::init(const OccupancyClassGrid& grid, const PlaceObservationModel& model,
                             const SemanticLocalizerConfig& config, std::string* error,
                             const std::map<std::string, std::string>& class_map)
{
  return impl_->build(grid, model, config, error, class_map);
}

bool SemanticLocalizer::initialized() const
{
  return impl_->initialized;
}

void SemanticLocalizer::resetUniformFreeSpace()
{
  if (!impl_->initialized)
    return;
  impl_->configure();
  impl_->pdf.resetUniformFreeSpace(impl_->grid.get(), impl_->config.free_threshold,
                                   static_cast<int>(impl_->config.particles));
  impl_->accumulated = mrpt::poses::CPose2D();
  impl_->updates = 0;
  impl_->resetRecovery();
}

void SemanticLocalizer::resetGaussian(const Pose2D& mean, const std::array<double, 9>& cov)
{
  if (!impl_->initialized)
    return;
  impl_->configure();
  // Cholesky of the 3x3 covariance (non-positive pivots treated as zero variance).
  double l[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j <= i; ++j)
    {
      double s = cov[static_cast<std::size_t>(i * 3 + j)];
      for (int k = 0; k < j; ++k)
        s -= l[i][k] * l[j][k];
      if (i == j)
        l[i][i] = (std::isfinite(s) && s > 0.0) ? std::sqrt(s) : 0.0;
      else
        l[i][j] = l[j][j] > 0.0 && std::isfinite(s) ? s / l[j][j] : 0.0;
    }
  auto& parts = impl_->pdf.m_particles;
  parts.resize(impl_->config.particles);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (auto& p : parts)
  {
    const double z[3] = {n01(impl_->rng), n01(impl_->rng), n01(impl_->rng)};
    p.d.x = mean.x + l[0][0] * z[0];
    p.d.y = mean.y + l[1][0] * z[0] + l[1][1] * z[1];
    p.d.phi = wrapAngle(mean.theta + l[2][0] * z[0] + l[2][1] * z[1] + l[2][2] * z[2]);
    p.log_w = 0.0;
  }
  impl_->accumulated = mrpt::poses::CPose2D();
  impl_->updates = 0;
  impl_->resetRecovery();
}

LocalizerUpdate SemanticLocalizer::update(const Pose2D& odometry_increment, const LaserScan* scan,
                                          const Pose2D& laser_pose, const PlaceObservation* place, double stamp,
                                          bool force)
{
  LocalizerUpdate result;
  Impl& s = *impl_;
  if (!s.initialized || s.pdf.m_particles.empty())
    return result;
  if (std::isfinite(odometry_increment.x) && std::isfinite(odometry_increment.y) &&
      std::isfinite(odometry_increment.theta))
    s.accumulated =
        s.accumulated + mrpt::poses::CPose2D(odometry_increment.x, odometry_increment.y, odometry_increment.theta);
  const double d = std::hypot(s.accumulated.x(), s.accumulated.y());
  const double a = std::abs(wrapAngle(s.accumulated.phi()));
  if (!force && d < s.config.update_min_d && a < s.config.update_min_a)
    return result;

  const auto t0 = std::chrono::steady_clock::now();
  // Prediction: MRPT's Gaussian odometry model (CActionRobotMovement2D::mmGaussian). MRPT 2.5.8's particle filter
  // draws the increments through CPoseRandomSampler, which gives every particle the same increment for the
  // particle-based Thrun model (measured: zero spread), so the Gaussian model is used; std_xy = min + a1 trans +
  // a2 |rot|, std_phi = min + a3 trans + a4 |rot|, with amcl's roles of the four alphas.
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions mm;
  mm.modelSelection = mrpt::obs::CActionRobotMovement2D::mmGaussian;
  mm.gaussianModel.a1 = s.config.odom_alpha3;  // translation noise from translation (m/m)
  mm.gaussianModel.a2 = s.config.odom_alpha4;  // translation noise from rotation (m/rad)
  mm.gaussianModel.a3 = s.config.odom_alpha2;  // rotation noise from translation (rad/m)
  mm.gaussianModel.a4 = s.config.odom_alpha1;  // rotation noise from rotation (rad/rad)
  mm.gaussianModel.minStdXY = s.config.odom_additional_std_xy;
  mm.gaussianModel.minStdPHI = s.config.odom_additional_std_phi;
  mrpt::obs::CActionRobotMovement2D move;
  move.computeFromOdometry(s.accumulated, mm);
  mrpt::obs::CActionCollection actions;
  actions.insert(move);

  // Update: the sensory frame holds what the mode uses. Eq. 5 adds p(x_t | m) once per update through the one
  // CObservationPlaceClass of the frame (an observation without class information where none is given).
  mrpt::obs::CSensoryFrame sf;
  const LocalizationMode mode = s.config.mode;
  const bool use_laser = mode == LocalizationMode::LASER || mode == LocalizationMode::SEMANTIC_LASER;
  const bool use_place = mode == LocalizationMode::SEMANTIC || mode == LocalizationMode::SEMANTIC_LASER;
  if (use_laser && scan && scan->size() >= 2 && std::isfinite(scan->angle_increment) && scan->angle_increment != 0.0)
  {
    auto obs = std::make_shared<mrpt::obs::CObservation2DRangeScan>();
    const std::size_t m = scan->size();
    const bool reversed = scan->angle_increment < 0.0;
    const double inc = std::abs(scan->angle_increment);
    const double first = reversed ? scan->angle(m - 1) : scan->angle_min;
    obs->resizeScan(m);
    // MRPT beam i is at -aperture/2 + i * aperture / (m - 1): aperture = (m - 1) * increment, and the sensor yaw is
    // turned so that beam 0 points at the scan's first angle.
    obs->aperture = static_cast<float>(inc * static_cast<double>(m - 1));
    obs->rightToLeft = true;
    obs->maxRange = static_cast<float>(std::isfinite(scan->range_max) ? scan->range_max : s.config.laser_max_range);
    for (std::size_t i = 0; i < m; ++i)
    {
      const float r = scan->ranges[reversed ? m - 1 - i : i];
      const bool ok = std::isfinite(r) && r >= scan->range_min && r < scan->range_max && r > 0.0f;
      obs->setScanRange(i, ok ? r : 0.0f);
      obs->setScanRangeValidity(i, ok);
    }
    const double yaw = laser_pose.theta + first + 0.5 * obs->aperture;
    obs->sensorPose = mrpt::poses::CPose3D(laser_pose.x, laser_pose.y, 0.0, yaw, 0.0, 0.0);
    sf.insert(obs);
  }
  // Always one place observation: MRPT skips the whole step (prediction included) on an empty sensory frame. In
  // LASER mode it carries no class information and the prior is off, so it scores 0.
  auto place_obs = std::make_shared<CObservationPlaceClass>();
  {
    auto& z = place_obs;
    if (use_place && place && place->valid(s.model.classes.size()))
    {
      z->label = place->label;
      z->probabilities = place->probabilities;
    }
    z->sensorPose = mrpt::poses::CPose3D(laser_pose.x, laser_pose.y, 0.0, laser_pose.theta, 0.0, 0.0);
    sf.insert(z);
  }
  const bool lean = s.config.semantic_fast_path && !s.config.kld_adaptive &&
                    (mode == LocalizationMode::SEMANTIC || mode == LocalizationMode::ODOMETRY);
  if (lean)
  {
    result.fast_path = true;
    result.log_w_avg = s.leanStep(move, *place_obs);
  }
  else
  {
    s.pdf.prior_weights = LogSumExpAccumulator();
    s.pdf.posterior_weights = LogSumExpAccumulator();
    s.pf.executeOn(s.pdf, &actions, &sf);
    result.log_w_avg = s.pdf.posterior_weights.value() - s.pdf.prior_weights.value();
  }
  result.injected =
      s.recover(result.log_w_avg, use_place && place && place->valid(s.model.classes.size()) ? place : nullptr);
  const auto t1 = std::chrono::steady_clock::now();
  s.accumulated = mrpt::poses::CPose2D();
  s.last_stamp = stamp;
  ++s.updates;
  result.updated = true;
  result.seconds = std::chrono::duration<double>(t1 - t0).count();
  result.particles = s.pdf.m_particles.size();
  return result;
}

void SemanticLocalizer::Impl::resetRecovery()
{
  w_slow = 0.0;
  w_fast = 0.0;
  last_p_inject = 0.0;
}

void SemanticLocalizer::Impl::resampleEqual()
{
  auto& parts = pdf.m_particles;
  const std::size_t n = parts.size();
  if (n == 0)
    return;
  double max_lw = -std::numeric_limits<double>::infinity();
  for (const auto& p : parts)
    max_lw = std::max(max_lw, p.log_w);
  std::vector<double>& cdf = scratch_cdf;
  cdf.resize(n);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    sum += std::exp(parts[i].log_w - max_lw);
    cdf[i] = sum;
  }
  // Low-variance sampler (Probabilistic Robotics Table 4.4): one uniform offset, n equally spaced pointers.
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double step = sum / static_cast<double>(n);
  double r = u01(rng) * step;
  std::vector<mrpt::math::TPose2D>& next = scratch_poses;
  next.resize(n);
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i, r += step)
  {
    while (j + 1 < n && cdf[j] < r)
      ++j;
    next[i] = parts[j].d;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    parts[i].d = next[i];
    parts[i].log_w = 0.0;
  }
}

double SemanticLocalizer::Impl::leanStep(const mrpt::obs::CActionRobotMovement2D& move, const CObservationPlaceClass& z)
{
  auto& parts = pdf.m_particles;
  const std::size_t n = parts.size();
  // Prediction: the increment's Gaussian (mean, covariance) exactly as MRPT's mmGaussian model builds it, drawn
  // through its Cholesky factor and composed with each particle (pose (+) increment, as the MRPT filter does).
  const auto [cov, mean] = move.poseChange->getCovarianceAndMean();
  double l[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j <= i; ++j)
    {
      double v = cov(i, j);
      for (int k = 0; k < j; ++k)
        v -= l[i][k] * l[j][k];
      if (i == j)
        l[i][i] = (std::isfinite(v) && v > 0.0) ? std::sqrt(v) : 0.0;
      else
        l[i][j] = l[j][j] > 0.0 && std::isfinite(v) ? v / l[j][j] : 0.0;
    }
  const double mx = mean.x();
  const double my = mean.y();
  const double mphi = mean.phi();
  std::normal_distribution<double> n01(0.0, 1.0);
  const std::vector<double> terms = semantic->classLogTerms(z);  // K + 1 entries
  const std::size_t k = semantic->numClasses();
  const double x0 = semantic->xMin();
  const double y0 = semantic->yMin();
  const double res = semantic->resolution();
  const double sx = semantic->sizeX();
  const double sy = semantic->sizeY();
  const std::size_t stride = static_cast<std::size_t>(semantic->sizeX());
  // w_avg = sum_i w_i p(z | x_i) / sum_i w_i: the prior sum directly (log-weights are <= 0 after any
  // normalisation or reset; exp skipped for the 0 of a resampled set), the posterior sum from the normalisation.
  double prior_sum = 0.0;
  double max_lw = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i)
  {
    const double z0 = n01(rng);
    const double z1 = n01(rng);
    const double z2 = n01(rng);
    const double ix = mx + l[0][0] * z0;
    const double iy = my + l[1][0] * z0 + l[1][1] * z1;
    const double iphi = mphi + l[2][0] * z0 + l[2][1] * z1 + l[2][2] * z2;
    auto& d = parts[i].d;
    const double c = std::cos(d.phi);
    const double sn = std::sin(d.phi);
    d.x += c * ix - sn * iy;
    d.y += sn * ix + c * iy;
    double phi = d.phi + iphi;
    if (phi > PI)
      phi -= 2.0 * PI;
    else if (phi < -PI)
      phi += 2.0 * PI;
    d.phi = std::abs(phi) <= PI ? phi : wrapAngle(phi);
    // Update: the same Eq. 5 term the MRPT hook adds (CSemanticGridMap2D::logLikelihoodAt at the robot pose),
    // from the per-cell tables: class term of the cell's class + the cell's occupancy-prior term.
    const double gx = std::floor((d.x - x0) / res);  // as worldToCell() (a division, bit-identical cells)
    const double gy = std::floor((d.y - y0) / res);
    double ll;
    if (!(gx >= 0.0 && gy >= 0.0 && gx < sx && gy < sy))
      ll = terms[k] + lean_prior_outside;
    else
    {
      const LeanCell lc = lean_cells[static_cast<std::size_t>(gy) * stride + static_cast<std::size_t>(gx)];
      ll = (lc.cls == LEAN_EXACT || lc.prior == LEAN_EXACT) ? semantic->logLikelihoodAt(z, d.x, d.y)
                                                            : terms[lc.cls] + lean_prior_values[lc.prior];
    }
    const double lw = parts[i].log_w;
    prior_sum += lw == 0.0 ? 1.0 : std::exp(lw);
    parts[i].log_w = lw + ll;
    max_lw = std::max(max_lw, parts[i].log_w);
  }
  // Normalisation (max log-weight 0, as MRPT's normalizeWeights) and ESS = 1 / (N sum w^2) as a fraction.
  double sum = 0.0;
  double sum2 = 0.0;
  for (auto& p : parts)
  {
    p.log_w -= max_lw;
    const double w = std::exp(p.log_w);
    sum += w;
    sum2 += w * w;
  }
  const double ess = sum2 > 0.0 ? (sum * sum) / (sum2 * static_cast<double>(n)) : 0.0;
  const double log_w_avg = (std::log(sum) + max_lw) - std::log(prior_sum);
  if (ess < config.resample_ess)
    resampleEqual();
  return log_w_avg;
}

std::vector<Pose2D> SemanticLocalizer::Impl::sampleRecovery(std::size_t n, const PlaceObservation* place)
{
  std::vector<Pose2D> out;
  if (n == 0 || free_cells.empty() || !semantic)
    return out;
  out.reserve(n);
  const bool semantic_proposal =
      config.recovery == RecoveryMode::SEMANTIC && place && place->valid(model.classes.size());
  const std::size_t sx = static_cast<std::size_t>(semantic->sizeX());
  std::vector<double> cdf;
  if (semantic_proposal)
  {
    // Semantic sensor resetting: a free cell with probability proportional to Eq. 5's floored class term
    // eps + (1 - eps) L(z | xi(cell)), so cells of the observed class dominate and no free cell is impossible.
    CObservationPlaceClass z;
    z.label = place->label;
    z.probabilities = place->probabilities;
    const double eps = config.semantic_epsilon;
    cdf.resize(free_cells.size());
    double sum = 0.0;
    for (std::size_t i = 0; i < free_cells.size(); ++i)
    {
      const int cx = static_cast<int>(free_cells[i] % sx);
      const int cy = static_cast<int>(free_cells[i] / sx);
      sum += eps + (1.0 - eps) * semantic->classLikelihood(z, cx, cy);
      cdf[i] = sum;
    }
  }
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, free_cells.size() - 1);
  const double res = semantic->resolution();
  for (std::size_t k = 0; k < n; ++k)
  {
    std::size_t i = 0;
    if (semantic_proposal)
    {
      const double r = u01(rng) * cdf.back();
      i = static_cast<std::size_t>(std::lower_bound(cdf.begin(), cdf.end(), r) - cdf.begin());
      i = std::min(i, free_cells.size() - 1);
    }
    else
      i = pick(rng);
    const double cx = static_cast<double>(free_cells[i] % sx);
    const double cy = static_cast<double>(free_cells[i] / sx);
    Pose2D p;
    p.x = semantic->xMin() + (cx + u01(rng)) * res;
    p.y = semantic->yMin() + (cy + u01(rng)) * res;
    p.theta = -PI + 2.0 * PI * u01(rng);
    out.push_back(p);
  }
  return out;
}

std::size_t SemanticLocalizer::Impl::recover(double log_w_avg, const PlaceObservation* place)
{
  last_p_inject = 0.0;
  if (config.recovery == RecoveryMode::NONE || config.recovery_alpha_slow <= 0.0 || !std::isfinite(log_w_avg))
    return 0;
  // Table 8.3: w_slow += alpha_slow (w_avg - w_slow), w_fast += alpha_fast (w_avg - w_fast); amcl initialises both
  // with the first w_avg. Clamped so that exp() stays a normal double.
  const double w_avg = std::exp(std::clamp(log_w_avg, -700.0, 700.0));
  w_slow = w_slow == 0.0 ? w_avg : w_slow + config.recovery_alpha_slow * (w_avg - w_slow);
  w_fast = w_fast == 0.0 ? w_avg : w_fast + config.recovery_alpha_fast * (w_avg - w_fast);
  if (!(w_slow > 0.0))
    return 0;
  const double p = std::min(config.recovery_max_fraction, std::max(0.0, 1.0 - w_fast / w_slow));
  last_p_inject = p;
  if (!(p > 0.0))
    return 0;
  // Resample to equal weights, then replace each particle with probability p (Table 8.3, line 11).
  resampleEqual();
  auto& parts = pdf.m_particles;
  std::bernoulli_distribution coin(p);
  std::vector<std::size_t> replaced;
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (coin(rng))
      replaced.push_back(i);
  const std::vector<Pose2D> poses = sampleRecovery(replaced.size(), place);
  for (std::size_t k = 0; k < poses.size(); ++k)
  {
    auto& d = parts[replaced[k]].d;
    d.x = poses[k].x;
    d.y = poses[k].y;
    d.phi = poses[k].theta;
  }
  // amcl resets the averages after an injection ("to avoid spiraling off into complete randomness").
  w_slow = 0.0;
  w_fast = 0.0;
  return poses.size();
}

double SemanticLocalizer::recoveryLogWSlow() const
{
  return impl_->w_slow > 0.0 ? std::log(impl_->w_slow) : std::numeric_limits<double>::quiet_NaN();
}

double SemanticLocalizer::recoveryLogWFast() const
{
  return impl_->w_fast > 0.0 ? std::log(impl_->w_fast) : std::numeric_limits<double>::quiet_NaN();
}

double SemanticLocalizer::recoveryProbability() const
{
  return impl_->last_p_inject;
}

std::vector<Pose2D> SemanticLocalizer::sampleRecoveryPoses(std::size_t n, const PlaceObservation* place)
{
  if (!impl_->initialized)
    return {};
  return impl_->sampleRecovery(n, place);
}

Pose2D SemanticLocalizer::meanPose() const
{
  Pose2D p;
  if (impl_->pdf.m_particles.empty())
    return p;
  mrpt::poses::CPose2D m;
  impl_->pdf.getMean(m);
  p.x = m.x();
  p.y = m.y();
  p.theta = m.phi();
  return p;
}

std::array<double, 9> SemanticLocalizer::covariance() const
{
  std::array<double, 9> c{};
  if (impl_->pdf.m_particles.empty())
    return c;
  const auto [cov, mean] = impl_->pdf.getCovarianceAndMean();
  (void)mean;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      c[static_cast<std::size_t>(i * 3 + j)] = cov(i, j);
  return c;
}

std::vector<Pose2D> SemanticLocalizer::particlePoses() const
{
  std::vector<Pose2D> out;
  out.reserve(impl_->pdf.m_particles.size());
  for (const auto& p : impl_->pdf.m_particles)
    out.push_back(Pose2D{p.d.x, p.d.y, p.d.phi});
  return out;
}

std::vector<double> SemanticLocalizer::particleWeights() const
{
  const auto& parts = impl_->pdf.m_particles;
  std::vector<double> w(parts.size(), 0.0);
  if (parts.empty())
    return w;
  double max_lw = -std::numeric_limits<double>::infinity();
  for (const auto& p : parts)
    max_lw = std::max(max_lw, p.log_w);
  double sum = 0.0;
  for (std::size_t i = 0; i < parts.size(); ++i)
  {
    w[i] = std::exp(parts[i].log_w - max_lw);
    sum += w[i];
  }
  for (double& v : w)
    v /= sum;
  return w;
}

std::size_t SemanticLocalizer::particleCount() const
{
  return impl_->pdf.m_particles.size();
}

bool SemanticLocalizer::converged() const
{
  if (impl_->pdf.m_particles.empty())
    return false;
  const std::array<double, 9> c = covariance();
  // Largest eigenvalue of the 2x2 position covariance.
  const double a = c[0];
  const double b = c[1];
  const double d = c[4];
  const double lmax = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  const double sxy = impl_->config.converged_std_xy;
  const double st = impl_->config.converged_std_theta;
  return lmax < sxy * sxy && c[8] < st * st;
}

double SemanticLocalizer::lastUpdateStamp() const
{
  return impl_->last_stamp;
}

std::size_t SemanticLocalizer::updateCount() const
{
  return impl_->updates;
}

const SemanticLocalizerConfig& SemanticLocalizer::config() const
{
  return impl_->config;
}

const PlaceObservationModel& SemanticLocalizer::observationModel() const
{
  return impl_->model;
}

bool SemanticLocalizer::semanticGridGeometry(int* width, int* height, double* resolution, double* origin_x,
                                             double* origin_y) const
{
  if (!impl_->initialized || !impl_->semantic)
    return false;
  const CSemanticGridMap2D& g = *impl_->semantic;
  *width = g.sizeX();
  *height = g.sizeY();
  *resolution = g.resolution();
  *origin_x = g.xMin();
  *origin_y = g.yMin();
  return true;
}

bool SemanticLocalizer::setSemanticDistributions(const std::vector<int32_t>& cell_distribution,
                                                 const std::vector<double>& distributions, std::string* error)
{
  if (!impl_->initialized || !impl_->semantic)
  {
    if (error)
      *error = "the localizer is not initialised";
    return false;
  }
  if (!impl_->semantic->setDistributions(cell_distribution, distributions))
  {
    if (error)
      *error = "semantic layer: " + std::to_string(cell_distribution.size()) + " cells for a grid of " +
               std::to_string(impl_->semantic->sizeX()) + " x " + std::to_string(impl_->semantic->sizeY()) +
               ", or a distribution row out of range / not a multiple of " +
               std::to_string(impl_->semantic->numClasses()) + " values";
    return false;
  }
  return true;
}

}  // namespace semantic_places
