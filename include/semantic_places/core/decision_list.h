/**
 * @file decision_list.h
 * @brief The multi-class sequential classifier of Rottmann et al. 2005 / Martinez Mozos et al. 2005: K - 1 binary
 *        AdaBoost classifiers in a decision list.
 *
 * Stage k separates class order[k] (positive) from the classes after it (negative) and is trained on the samples of
 * those classes only. Hard label: the first stage whose H(x) = sign(F(x)) is positive, else the last class.
 * Probabilities (boosting.md section 1): P(c_k|x) = P_k(x) prod_{j<k} (1 - P_j(x)), the last class gets the
 * remainder prod_{j<K-1} (1 - P_j(x)); they sum to 1.
 *
 * Order selection:
 *  - EXHAUSTIVE (Rottmann: "considering all possible sequences"): every one of the K! orders is scored by its
 *    accuracy on the validation set; the binary classifier of each (positive class, set of remaining classes) is
 *    trained once and shared by all orders that need it (at most K 2^(K-1) - K binaries). Only for K <= 7.
 *  - HEURISTIC (Rottmann: "sorts the classifiers in increasing order according to their classification rate"): one
 *    one-vs-rest classifier per class, sorted by increasing balanced validation error ((FNR + FPR) / 2, so that a
 *    rare class is not ranked first merely for being rare), i.e. the best-recognised class first.
 *    We read the paper this way because its Table 2 lists the binary classifiers in exactly that order (lab 0.99%,
 *    ..., office 7.31%) and because the orders with the hardest class (doorway) first are the worst ones in its
 *    Table 3; the class with the highest one-vs-rest error is therefore last (the default class). Ties: lower
 *    class index first.
 *  - GIVEN: an order named by the user.
 */
#ifndef SEMANTIC_PLACES_CORE_DECISION_LIST_H
#define SEMANTIC_PLACES_CORE_DECISION_LIST_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "semantic_places/core/adaboost.h"
#include "semantic_places/core/dataset.h"

namespace semantic_places
{
/// How DecisionList::train chooses the order of the classes.
enum class OrderSelection
{
  EXHAUSTIVE,  ///< all K! orders, scored on the validation set (K <= max_exhaustive_classes)
  HEURISTIC,   ///< by increasing one-vs-rest validation error
  GIVEN        ///< DecisionListConfig::order
};

/// "exhaustive", "heuristic", "given".
const char* orderSelectionName(OrderSelection selection);
/// Parses the names above; false for anything else.
bool parseOrderSelection(const std::string& name, OrderSelection* selection);

/// Training parameters of a decision list.
struct DecisionListConfig
{
  BoostingConfig boosting;  ///< for every binary stage
  OrderSelection order_selection = OrderSelection::HEURISTIC;
  std::vector<std::string> order;  ///< GIVEN: all K class names, or the first K - 1 (the last one is implied)
  int max_exhaustive_classes = 7;  ///< EXHAUSTIVE refuses more classes than this (K! orders)
};

/// One stage of the list: positive class vs the classes after it.
struct DecisionStage
{
  int positive = 0;            ///< class index
  std::vector<int> negatives;  ///< class indices, in list order
  BinaryBooster booster;
};

/// What DecisionList::train did (for logs and the model file's training section).
struct DecisionListReport
{
  std::vector<int> order;                ///< chosen order of class indices (K entries)
  double validation_accuracy = 0.0;      ///< hard-label accuracy of the chosen list on the scoring set
  bool scored_on_training_data = false;  ///< true when no validation data existed and the training set was used
  std::size_t num_training = 0;          ///< rows used to train
  std::size_t num_validation = 0;        ///< rows used to validate (0: none)
  std::size_t binaries_trained = 0;      ///< distinct binary classifiers trained
  std::size_t orders_evaluated = 0;      ///< orders scored (EXHAUSTIVE: K!)
  std::vector<double>
      one_vs_rest_error;  ///< HEURISTIC: balanced validation error of "class c vs all others", per class
  double seconds = 0.0;   ///< wall time of train()
};

/**
 * A trained decision list. classify() and probabilities() use one flat array of all stumps (no virtual calls, no
 * allocation).
 */
class DecisionList
{
public:
  DecisionList() = default;

  /**
   * Assembles a list from stages (e.g. read from a model file). Stage k's negatives must be the positives of the
   * later stages followed by the last class, every class must appear exactly once as a positive or as the last
   * class, and K = stages + 1 = classes.size() >= 2.
   * @throws std::invalid_argument naming the inconsistency.
   */
  DecisionList(std::vector<std::string> classes, std::vector<DecisionStage> stages);

  /**
   * Trains the list on train (all of its classes, each of which needs at least one training row). When validation
   * is empty, config.boosting.validation_fraction of each class is held out of train (seeded by
   * config.boosting.seed); with a fraction of 0 the list is trained without validation (T = max_rounds, no
   * calibration, orders scored on the training data).
   * @throws std::invalid_argument for inconsistent input (feature or class mismatch between train and validation,
   *         a class without training rows, fewer than 2 classes, a bad GIVEN order, EXHAUSTIVE with too many classes).
   */
  static DecisionList train(const Dataset& train, const Dataset& validation, const DecisionListConfig& config,
                            const ProgressCallback& progress = ProgressCallback(),
                            DecisionListReport* report = nullptr);

  /// Hard label (class index): the first stage with F(x) > 0, else the last class.
  int classify(const float* x) const;

  /// Writes numClasses() probabilities (class index order) to out; calibrated or the papers' 1/(1+exp(-2F)).
  void probabilities(const float* x, double* out, bool calibrated = true) const;

  /// Margins F_k(x) of the K - 1 stages (list order) into out.
  void margins(const float* x, double* out) const;

  const std::vector<std::string>& classes() const
  {
    return classes_;
  }
  std::size_t numClasses() const
  {
    return classes_.size();
  }
  /// Class indices in list order (K entries; the last one is the default class).
  const std::vector<int>& order() const
  {
    return order_;
  }
  const std::vector<DecisionStage>& stages() const
  {
    return stages_;
  }
  /// Largest feature index used + 1.
  int requiredFeatures() const;
  /// True when the list has at least one stage.
  bool valid() const
  {
    return !stages_.empty();
  }

private:
  void rebuildFlat();

  std::vector<std::string> classes_;
  std::vector<int> order_;
  std::vector<DecisionStage> stages_;
  std::vector<BinaryBooster::FlatStump> flat_;  ///< all stumps, stage after stage
  std::vector<std::size_t> stage_end_;          ///< end of stage k in flat_
  std::vector<double> calib_a_;                 ///< per stage
  std::vector<double> calib_b_;
};

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_DECISION_LIST_H
