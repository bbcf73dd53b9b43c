/**
 * @file hmm_filter.h
 * @brief The HMM that filters the place classifier's output over time (Rottmann et al. 2005, "Probabilistic Place
 *        Recognition", Eq. 4): Bel(xi_t) = alpha P(z_t | xi_t) sum_{xi_{t-1}} P(xi_t | xi_{t-1}, u_{t-1})
 * Bel(xi_{t-1}), with a uniform Bel(xi_0), an observation model from the classifier's confusion statistics and
 * transition models for the two actions MOVE and STAY estimated by simulation on labelled maps.
 */
#ifndef SEMANTIC_PLACES_CORE_HMM_FILTER_H
#define SEMANTIC_PLACES_CORE_HMM_FILTER_H

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace semantic_places
{
class ClassMap;
class LabelledMap;
class ScanSimulator;

/// The action u_{t-1} between two updates (Rottmann et al. consider only these two).
enum class HmmAction
{
  MOVE,
  STAY
};

/// Floor applied to every likelihood and predicted probability so that one impossible observation (or a zero in a
/// matrix) cannot zero the belief for ever; the belief is renormalised after flooring.
constexpr double HMM_PROBABILITY_FLOOR = 1e-9;
/// Tolerance on row sums of the stochastic matrices.
constexpr double HMM_ROW_SUM_TOLERANCE = 1e-6;

/// The three components of the HMM, stored with the model (the `hmm` section of the model file).
struct HmmModel
{
  std::vector<std::string> classes;     ///< state / observation order; equals the model's classes
  std::vector<double> observation;      ///< K*K row-major, P(z = j | xi = i); rows sum to 1
  std::vector<double> transition_move;  ///< K*K row-major, P(xi_t = j | xi_{t-1} = i, MOVE)
  std::vector<double> transition_stay;  ///< K*K row-major, P(xi_t = j | xi_{t-1} = i, STAY)
  double move_threshold_m = 0.05;       ///< translation (m) above which the step counts as MOVE
  double move_threshold_rad = 0.05;     ///< rotation (rad) above which the step counts as MOVE
  /// 0: one MOVE per update whose motion exceeds a threshold (Rottmann et al.). > 0 (ours): one MOVE per
  /// move_step_m metres of travel, accumulated over updates, so the transition model (estimated for steps of this
  /// mean length) fits any scan rate: several MOVEs for a long step, STAY until a full step has been travelled.
  double move_step_m = 0.0;

  /// K, the number of classes.
  std::size_t size() const
  {
    return classes.size();
  }
  /**
   * Checks K >= 2, unique non-empty class names, three K*K matrices with finite entries >= 0 whose rows sum to 1
   * within HMM_ROW_SUM_TOLERANCE, and finite thresholds >= 0.
   * @return false with the first problem ("observation row 1 sums to 0.9, not 1") in *error (if not null).
   */
  bool validate(std::string* error) const;
};

/// The forward filter of Eq. 4 over the K classes of an HmmModel.
class HmmFilter
{
public:
  HmmFilter() = default;
  /// Takes a copy of model (which should validate()); the belief starts uniform.
  explicit HmmFilter(const HmmModel& model);

  /// Back to the uniform Bel(xi_0) = 1/K (Rottmann et al.: "we choose a uniform distribution").
  void reset();
  /**
   * One step of Eq. 4 with the classifier's hard label z_t = observed_label (class index): predict with the
   * transition matrix of action, weight by P(z_t | xi_t), floor at HMM_PROBABILITY_FLOOR, renormalise. An
   * out-of-range label (e.g. -1, an invalid scan) applies the prediction only.
   */
  void update(HmmAction action, int observed_label);
  /**
   * Eq. 4 with the classifier's probability vector p (K values, class order) instead of a hard label (ours): the
   * likelihood of state i is the expected observation likelihood sum_j P(z = j | xi = i) p_j, i.e. the hard label
   * is treated as drawn from p. A one-hot p equals update() with that label. Negative or non-finite p_j count as 0;
   * an all-zero p (or nullptr) applies the prediction only.
   */
  void updateSoft(HmmAction action, const double* probabilities);
  /**
   * How many MOVE predictions the next update makes after the robot moved by (dx, dy, dtheta) since the previous
   * one. With model().move_step_m == 0 (Rottmann et al.): 1 if actionFromMotion() says MOVE, else 0 (STAY). With
   * move_step_m > 0: the translation is added to the distance travelled since the last MOVE, and one MOVE is due
   * per whole move_step_m of it (the remainder is kept; turning on the spot does not change the place). Non-finite
   * motion (unknown) gives 1. Updates the travelled distance; reset() clears it.
   */
  std::size_t movesFromMotion(double dx, double dy, double dtheta);
  /// update() with `moves` MOVE predictions in a row (0: one STAY prediction), then the hard-label correction.
  void updateSteps(std::size_t moves, int observed_label);
  /// updateSoft() with `moves` MOVE predictions in a row (0: one STAY prediction).
  void updateSoftSteps(std::size_t moves, const double* probabilities);

  /**
   * Changes how motion becomes MOVE predictions (the model's move_threshold_m, move_threshold_rad, move_step_m; see
   * HmmModel) without touching the belief. False, and nothing changed, unless all three are finite and >= 0.
   */
  bool setMotion(double move_threshold_m, double move_threshold_rad, double move_step_m);

  /// Bel(xi_t), K values summing to 1 (empty when not valid()).
  const std::vector<double>& belief() const
  {
    return belief_;
  }
  /// argmax of the belief (the lowest index on ties); -1 when not valid().
  int mostLikely() const;
  /// True when constructed from a model with K >= 2 and K*K matrices.
  bool valid() const
  {
    return valid_;
  }
  const HmmModel& model() const
  {
    return model_;
  }

private:
  HmmModel model_;
  std::vector<double> belief_;
  std::vector<double> predicted_;  ///< scratch: sum_{xi_{t-1}} P(xi_t | xi_{t-1}, u) Bel(xi_{t-1})
  double travelled_ = 0.0;         ///< m since the last MOVE (move_step_m > 0)
  bool valid_ = false;

  void predict(HmmAction action);
  /// `moves` MOVE predictions, or one STAY when moves == 0; the result is in predicted_.
  void predictSteps(std::size_t moves);
  std::vector<double> hardLikelihood(int observed_label) const;
  std::vector<double> softLikelihood(const double* probabilities) const;
  void correct(const std::vector<double>& likelihood);
};

/// MOVE when the odometry step moved more than model.move_threshold_m or turned more than move_threshold_rad.
HmmAction actionFromMotion(double dx, double dy, double dtheta, const HmmModel& model);

/**
 * Row-normalises a K x K count matrix after adding pseudocount to every cell (Laplace smoothing; a row without
 * counts and pseudocount 0 becomes uniform).
 */
std::vector<double> rowNormalised(const std::vector<double>& counts, std::size_t k, double pseudocount);

/// The STAY model (ours; the paper does not give it): 1 - leak on the diagonal, leak / (K - 1) elsewhere.
std::vector<double> stayTransition(std::size_t k, double leak);

/// Settings of the MOVE-transition simulation (Rottmann et al.: 1,000 runs, 20-50 cm forward).
struct TransitionSimulation
{
  std::size_t runs = 1000;     ///< successful runs per map (simulateMoveTransitions) / paths per map (simulatePath...)
  double min_step = 0.20;      ///< m
  double max_step = 0.50;      ///< m
  double robot_radius = 0.35;  ///< m; clearance needed at the start and at the end pose
};

/**
 * Adds to *counts (K x K, row-major, class order of classes) the class -> class transitions of settings.runs
 * simulated MOVE steps on one map: a start pose drawn uniformly over the FREE cells whose class (after class_map)
 * is one of classes and whose clearance is >= robot_radius, a uniform heading in [-pi, pi), a distance uniform in
 * [min_step, max_step]; the step is kept when the ray along the heading is free for the distance and the end pose
 * has the same clearance and a class in classes, else a new start is drawn (at most 100 runs tries).
 * @return false with a reason when the map has no candidate start or too many steps are rejected.
 */
bool simulateMoveTransitions(const LabelledMap& map, const ScanSimulator& simulator, const ClassMap& class_map,
                             const std::vector<std::string>& classes, const TransitionSimulation& settings,
                             std::mt19937_64* rng, std::vector<double>* counts, std::string* error);

/**
 * The MOVE transitions along simulated robot paths (ours; the paper samples independent steps from random poses,
 * simulateMoveTransitions()). Per run: a start and a goal cell drawn uniformly over the candidate cells of
 * simulateMoveTransitions() (FREE, labelled with one of classes, clearance >= robot_radius), the shortest
 * 8-connected path between them through such cells (A*), and along it positions every min_step..max_step metres
 * (uniform); each pair of consecutive positions adds one class -> class count. A robot that drives from place to
 * place crosses doorways and enters rooms as often as its route does, which random poses in large rooms do not
 * reflect. Runs whose goal is not reachable are redrawn (at most 20 * runs tries).
 * @return false with a reason when the map has no candidate cell or no path could be found.
 */
bool simulatePathTransitions(const LabelledMap& map, const ScanSimulator& simulator, const ClassMap& class_map,
                             const std::vector<std::string>& classes, const TransitionSimulation& settings,
                             std::mt19937_64* rng, std::vector<double>* counts, std::string* error);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_HMM_FILTER_H
