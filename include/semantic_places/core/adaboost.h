/**
 * @file adaboost.h
 * @brief Binary discrete AdaBoost exactly as Table 1 of Rottmann et al. (AAAI 2005), with an exact presorted
 *        stump trainer (O(N) per feature and round), validation-selected T and Platt-calibrated probabilities.
 *
 * Weak classifiers (Rottmann et al. 2005):
 *  - Eq. 1 threshold stump:  h(x) = +1 if p f(x) < p theta, else -1;
 *  - Eq. 2 interval stump:   h(x) = p if theta_lo < f(x) < theta_hi, else -p.
 * Both are trained optimally in every round (boosting.md section 2): one sweep over the presorted values of each
 * feature, cutting only between distinct values at the midpoint; the interval stump is a maximum/minimum
 * contiguous sum (Kadane) over the tied-value groups. An interval that touches an end of the value range is an
 * Eq. 1 stump and is stored as one. Constant classifiers (no cut) are not weak classifiers here.
 *
 * Decisions: H(x) = sign(F(x)) with the margin F(x) = sum_t alpha_t h_t(x); F(x) > 0 is positive (sign(0) = 0 is
 * not a positive vote). Probability: P(y=+1|x) = 1 / (1 + exp(-2 (a F(x) + b))) (boosting.md section 1; a = 1,
 * b = 0 is the papers' uncalibrated form, (a, b) from Platt scaling on the validation set is the calibrated one).
 *
 * BoostingConfig::histogram_bins > 0 selects a faster histogram variant of the search instead (thresholds on
 * quantile-bin edges only; exact for features with few distinct values such as object counts).
 *
 * The input must be NaN-free (the caller guarantees it); +-Inf feature values are handled exactly.
 */
#ifndef SEMANTIC_PLACES_CORE_ADABOOST_H
#define SEMANTIC_PLACES_CORE_ADABOOST_H

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "semantic_places/core/dataset.h"

namespace semantic_places
{
/// Receives human-readable progress lines (the tools print them).
using ProgressCallback = std::function<void(const std::string&)>;

/// The two weak-classifier families of Rottmann et al. 2005.
enum class WeakLearnerKind : std::uint8_t
{
  THRESHOLD = 0,  ///< Eq. 1
  INTERVAL = 1    ///< Eq. 2
};

/// "threshold" or "interval" (the spelling used in model files).
const char* weakLearnerKindName(WeakLearnerKind kind);

/// Parses "threshold" / "interval"; false for anything else.
bool parseWeakLearnerKind(const std::string& name, WeakLearnerKind* kind);

/// One weak classifier h_t with its weight alpha_t.
struct WeakClassifier
{
  int feature = 0;                                    ///< index of the feature f_j in the feature vector
  WeakLearnerKind kind = WeakLearnerKind::THRESHOLD;  ///< Eq. 1 or Eq. 2
  int polarity = 1;                                   ///< p_j, +1 or -1
  double theta = 0.0;                                 ///< Eq. 1 threshold theta_j (THRESHOLD only)
  double theta_lo = 0.0;                              ///< Eq. 2 theta_j^1 (INTERVAL only)
  double theta_hi = 0.0;                              ///< Eq. 2 theta_j^2 (INTERVAL only), > theta_lo
  double alpha = 0.0;                                 ///< alpha_t = 1/2 log((1 + r_t) / (1 - r_t)), >= 0

  /// h(x) in {-1, +1} by Eq. 1 or Eq. 2 (literal form); x holds at least feature + 1 values.
  int evaluate(const float* x) const;
};

/// Training parameters of one binary booster.
struct BoostingConfig
{
  int max_rounds = 500;                     ///< T_max (Rottmann: "up to 500 weak classifiers")
  bool select_rounds_by_validation = true;  ///< T = argmin of the validation error (else T = rounds trained)
  bool interval_all_features = false;       ///< search Eq. 2 stumps on every feature
  /// Per-feature mask (size F, or empty = none): 1 = search Eq. 2 interval stumps (which include the Eq. 1 ones)
  /// on this feature; the paper uses them for the vision (object count) features only.
  std::vector<std::uint8_t> interval_features;
  int threads = 2;  ///< worker threads over features (1 = single-threaded); results do not depend on it
  double validation_fraction = 0.25;  ///< held out per class by DecisionList::train when no validation set is given
  std::uint64_t seed = 1;             ///< seeds that split (the only randomness)
  bool calibrate = true;              ///< fit (a, b) by Platt scaling on the validation set (else a = 1, b = 0)
  int progress_every = 50;            ///< rounds between progress lines (<= 0: none)
  /// Stump search (boosting.md section 3): 0 = the exact presorted search (the paper's optimal stumps); 2..256 =
  /// the histogram variant: each feature is quantised once per problem into at most this many quantile bins
  /// (uint8 codes; a bin never splits equal values) and thresholds lie on bin edges only. Exact for features with
  /// at most this many distinct values; otherwise r_t can only be lower. The result is an ordinary model.
  int histogram_bins = 0;

  /// True when feature f is searched with Eq. 2 interval stumps.
  bool usesInterval(std::size_t f) const
  {
    return interval_all_features || (f < interval_features.size() && interval_features[f] != 0);
  }
};

/**
 * Every feature column of a Dataset sorted once (boosting.md section 3): order[f][k] is the row at rank k (uint16
 * when N < 65536, else uint32), distinct[f][k] = 1 when the value at rank k differs from the one at rank k + 1.
 * Keeps a pointer to the dataset, which must outlive this object and stay unchanged. The trainer derives the
 * presorted layout of any subset of rows from it in O(N F), without sorting again.
 */
class SortedFeatures
{
public:
  /// Sorts all columns (LSD radix sort, stable: ties keep row order) using up to threads threads.
  explicit SortedFeatures(const Dataset& data, int threads = 1);

  const Dataset& data() const
  {
    return *data_;
  }
  std::size_t numFeatures() const
  {
    return num_features_;
  }
  std::size_t size() const
  {
    return num_rows_;
  }
  /// True when the order is stored as uint16 (N < 65536).
  bool compact() const
  {
    return compact_;
  }
  /// Row at rank k of feature f.
  std::uint32_t row(std::size_t f, std::size_t k) const
  {
    return compact() ? order16_[f * num_rows_ + k] : order32_[f * num_rows_ + k];
  }
  /// 1 when the value at rank k of feature f differs from the value at rank k + 1 (0 at the last rank).
  std::uint8_t distinctFromNext(std::size_t f, std::size_t k) const
  {
    return distinct_[f * num_rows_ + k];
  }
  /// Ranks of feature f as uint16 (only when compact()).
  const std::uint16_t* compactOrder(std::size_t f) const
  {
    return order16_.data() + f * num_rows_;
  }
  /// Ranks of feature f as uint32 (only when !compact()).
  const std::uint32_t* wideOrder(std::size_t f) const
  {
    return order32_.data() + f * num_rows_;
  }
  /// The N distinct-from-next flags of feature f.
  const std::uint8_t* distinct(std::size_t f) const
  {
    return distinct_.data() + f * num_rows_;
  }
  /// Seconds spent sorting (for benchmarks).
  double sortSeconds() const
  {
    return sort_seconds_;
  }

private:
  const Dataset* data_;
  std::size_t num_rows_ = 0;
  std::size_t num_features_ = 0;
  bool compact_ = true;
  std::vector<std::uint16_t> order16_;
  std::vector<std::uint32_t> order32_;
  std::vector<std::uint8_t> distinct_;
  double sort_seconds_ = 0.0;
};

/// One binary problem: training rows of a SortedFeatures' dataset and optional validation rows of any dataset.
struct BinaryProblem
{
  std::vector<std::uint32_t> rows;      ///< training rows (into SortedFeatures::data())
  std::vector<std::int8_t> labels;      ///< y_n in {-1, +1}, one per training row
  const Dataset* validation = nullptr;  ///< dataset of the validation rows (may be the training dataset)
  std::vector<std::uint32_t> validation_rows;
  std::vector<std::int8_t> validation_labels;  ///< in {-1, +1}
  std::string name;                            ///< prefix of progress lines, e.g. "office vs corridor,doorway"
};

/**
 * Builds a BinaryProblem: rows of train whose class is in positives get +1, rows in negatives get -1, others are
 * left out; likewise for validation (may be null or empty).
 */
BinaryProblem makeBinaryProblem(const Dataset& train, const std::vector<int>& positives,
                                const std::vector<int>& negatives, const Dataset* validation);

/// What happened while training one binary booster (not stored in model files, except the two errors).
struct BinaryTrainingRecord
{
  int rounds_trained = 0;                ///< rounds run (<= max_rounds; fewer when training stopped early)
  int rounds_selected = 0;               ///< T kept after truncation
  std::vector<double> edge;              ///< r_t of every round (Table 1 step 4), after the polarity fold
  std::vector<double> training_error;    ///< error rate of H on the training rows after every round
  std::vector<double> validation_error;  ///< error rate of H on the validation rows after every round (or empty)
  std::string stop_reason;               ///< why training ended
  std::size_t num_positives = 0;         ///< l
  std::size_t num_negatives = 0;         ///< m
  std::size_t num_validation = 0;
  double prepare_seconds = 0.0;  ///< deriving the presorted subset
  double boost_seconds = 0.0;    ///< the boosting rounds (including validation bookkeeping)

  /// Training error at T (NaN when nothing was trained).
  double selectedTrainingError() const;
  /// Validation error at T (NaN without validation).
  double selectedValidationError() const;
};

/**
 * A strong binary classifier H(x) = sign(sum_t alpha_t h_t(x)) (Table 1), with margin and probability.
 * Evaluation uses a flat copy of the stumps (no virtual calls, no allocation).
 */
class BinaryBooster
{
public:
  BinaryBooster() = default;
  /// Wraps given weak classifiers (e.g. read from a model file) and calibration P = 1/(1+exp(-2(aF+b))).
  explicit BinaryBooster(std::vector<WeakClassifier> stumps, double calibration_a = 1.0, double calibration_b = 0.0);

  /**
   * Table 1 on problem.rows with the presorted values of sorted. Trains up to config.max_rounds rounds while
   * recording the validation error after each (running margins), then keeps the first T with the minimum
   * validation error (when config.select_rounds_by_validation and validation rows exist) and fits (a, b) by Platt
   * scaling on the validation margins (when config.calibrate).
   * @throws std::invalid_argument when there are no positives or no negatives, labels are not +-1, a row or a
   *         mask is out of range, or the validation dataset has another feature count.
   */
  static BinaryBooster train(const SortedFeatures& sorted, const BinaryProblem& problem, const BoostingConfig& config,
                             const ProgressCallback& progress = ProgressCallback());

  /// F(x) = sum_t alpha_t h_t(x), summed in round order.
  double margin(const float* x) const;
  /// +1 when F(x) > 0, else -1 (Table 1, H(x) = sign(F(x))).
  int classify(const float* x) const
  {
    return margin(x) > 0.0 ? 1 : -1;
  }
  /// P(y=+1|x) = 1/(1+exp(-2(aF+b))); with calibrated = false, a = 1 and b = 0.
  double probability(const float* x, bool calibrated = true) const;
  /// The same from a margin.
  double probabilityFromMargin(double margin, bool calibrated = true) const;

  const std::vector<WeakClassifier>& stumps() const
  {
    return stumps_;
  }
  std::size_t rounds() const
  {
    return stumps_.size();
  }
  double calibrationA() const
  {
    return calibration_a_;
  }
  double calibrationB() const
  {
    return calibration_b_;
  }
  void setCalibration(double a, double b)
  {
    calibration_a_ = a;
    calibration_b_ = b;
  }
  /// Keeps the first t weak classifiers.
  void truncate(std::size_t t);
  /// Largest feature index used + 1 (0 when empty).
  int requiredFeatures() const;

  const BinaryTrainingRecord& record() const
  {
    return record_;
  }
  BinaryTrainingRecord* mutableRecord()
  {
    return &record_;
  }

  /// Flat stump as evaluated: inside = !(f >= hi) && !(f <= lo) (NaN = unbounded side); the vote alpha_t h_t(x)
  /// is vote[inside] (a table lookup instead of a data-dependent branch).
  struct FlatStump
  {
    double lo;
    double hi;
    double vote[2];  ///< {alpha * value outside, alpha * value inside}
    std::int32_t feature;
  };
  /// Flat form of one weak classifier (shared with DecisionList).
  static FlatStump flatten(const WeakClassifier& w);
  /// Margin of a range of flat stumps (the single evaluation routine of the library).
  static double flatMargin(const FlatStump* begin, const FlatStump* end, const float* x)
  {
    double f = 0.0;
    for (const FlatStump* s = begin; s != end; ++s)
    {
      const double v = x[s->feature];
      const int inside = static_cast<int>(!(v >= s->hi)) & static_cast<int>(!(v <= s->lo));
      f += s->vote[inside];
    }
    return f;
  }

private:
  void rebuildFlat();

  std::vector<WeakClassifier> stumps_;
  std::vector<FlatStump> flat_;
  double calibration_a_ = 1.0;
  double calibration_b_ = 0.0;
  BinaryTrainingRecord record_;
};

/**
 * Fits (a, b) of P = 1/(1+exp(-2(aF+b))) to margins and labels (+-1) by Platt scaling with Platt's smoothed
 * targets and the Newton method of Lin, Lin & Weng (2007). Returns false (and a = 1, b = 0) when the fit fails or
 * gives a <= 0.
 */
bool fitPlattScaling(const std::vector<double>& margins, const std::vector<std::int8_t>& labels, double* a, double* b);

/**
 * The optimal weak classifier of one feature under weights d (Table 1 step 2), by the same presorted O(N) search
 * the trainer uses; exposed for tests and tools. values, labels (+-1) and d hold n entries; alpha of the result is 0.
 * @param[out] r the edge r = sum_i d_i y_i h(x_i) of the result as the sweep computes it (-Inf when no cut exists:
 *             all values equal).
 * @return the stump with feature index 0.
 */
WeakClassifier fitStump(const float* values, const std::int8_t* labels, const double* d, std::size_t n,
                        WeakLearnerKind kind, double* r);

/**
 * The best weak classifier of one feature by the histogram search of the trainer (BoostingConfig::histogram_bins):
 * values quantised into at most bins (2..256) quantile bins, thresholds on bin edges only. Equals fitStump when the
 * values have at most bins distinct values. Arguments as fitStump.
 * @throws std::invalid_argument when bins is outside 2..256.
 */
WeakClassifier fitHistogramStump(const float* values, const std::int8_t* labels, const double* d, std::size_t n,
                                 WeakLearnerKind kind, int bins, double* r);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_ADABOOST_H
