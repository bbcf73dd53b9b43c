/**
 * @file evaluation.h
 * @brief Classification metrics (confusion matrix, accuracy, per-class precision / recall / F1) and the
 *        significance tests used to compare two classifiers (raw vs HMM-filtered labels).
 *
 * Conventions: rows are the true class, columns the predicted class. A metric whose denominator is zero is
 * undefined: the functions return NaN and toJson() writes null (no silent 0). F1 is computed as
 * 2 TP / (2 TP + FP + FN), which equals 2 P R / (P + R) where both are defined and is 0 for a class that occurs
 * but is never predicted correctly.
 */
#ifndef SEMANTIC_PLACES_CORE_EVALUATION_H
#define SEMANTIC_PLACES_CORE_EVALUATION_H

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace semantic_places
{
/// A K x K count matrix over named classes, plus counts of examples left out of it.
class ConfusionMatrix
{
public:
  ConfusionMatrix() = default;
  explicit ConfusionMatrix(const std::vector<std::string>& class_names);

  /// Adds count examples of true class truth predicted as predicted; false (and nothing added) if out of range.
  bool add(int truth, int predicted, std::size_t count = 1);
  /// Adds by class name; an unknown name counts as skipped (unknown_class) and returns false.
  bool add(const std::string& truth, const std::string& predicted);
  /// Index of a class name, -1 when absent.
  int indexOf(const std::string& name) const;

  /// Examples not counted because their truth was "unlabelled".
  void addSkippedUnlabelled(std::size_t count = 1)
  {
    skipped_unlabelled_ += count;
  }
  /// Examples not counted because a class was not one of the K classes.
  void addSkippedUnknownClass(std::size_t count = 1)
  {
    skipped_unknown_class_ += count;
  }
  std::size_t skippedUnlabelled() const
  {
    return skipped_unlabelled_;
  }
  std::size_t skippedUnknownClass() const
  {
    return skipped_unknown_class_;
  }

  std::size_t numClasses() const
  {
    return class_names_.size();
  }
  const std::vector<std::string>& classes() const
  {
    return class_names_;
  }
  std::size_t count(std::size_t truth, std::size_t predicted) const
  {
    return counts_[truth * numClasses() + predicted];
  }
  /// Number of counted examples.
  std::size_t total() const;
  /// Row sum: examples whose true class is k.
  std::size_t support(std::size_t k) const;
  /// Column sum: examples predicted as k.
  std::size_t predictedCount(std::size_t k) const;

  /// Trace / total; NaN when empty.
  double accuracy() const;
  /// TP / (TP + FP); NaN when k was never predicted.
  double precision(std::size_t k) const;
  /// TP / (TP + FN); NaN when k never occurs.
  double recall(std::size_t k) const;
  /// 2 TP / (2 TP + FP + FN); NaN when k neither occurs nor is predicted.
  double f1(std::size_t k) const;
  /// Unweighted mean of the defined per-class values (NaN when none is defined).
  double macroPrecision() const;
  double macroRecall() const;
  double macroF1() const;

  /// Adds every count of other (same classes required); false otherwise.
  bool merge(const ConfusionMatrix& other);

private:
  std::vector<std::string> class_names_;
  std::vector<std::size_t> counts_;
  std::size_t skipped_unlabelled_ = 0;
  std::size_t skipped_unknown_class_ = 0;
};

/**
 * One JSON object: {"accuracy", "n", "classes": [...], "per_class": {name: {precision, recall, f1, support}},
 * "macro": {precision, recall, f1}, "confusion": K x K rows truth / cols predicted, "skipped": {unlabelled,
 * unknown_class}}. Undefined metrics are null. indent < 0 gives one line.
 */
std::string toJson(const ConfusionMatrix& matrix, int indent = 2);

/// A fixed-width table: per-class metrics, accuracy, then the confusion matrix.
std::string formatTable(const ConfusionMatrix& matrix);
/// Writes formatTable() to out.
void printTable(const ConfusionMatrix& matrix, std::ostream& out);

/// Result of a significance test. p_value is two-sided.
struct SignificanceTest
{
  double statistic = 0.0;  ///< chi^2 (McNemar), t (t tests), or the smaller discordant count (exact McNemar)
  double p_value = 1.0;
  double dof = 0.0;    ///< degrees of freedom (0 where not applicable)
  bool valid = false;  ///< false when the test is undefined for the input (too few samples, zero variance)
};

/**
 * McNemar's test on paired predictions: b = examples A got right and B wrong, c = the reverse.
 * chi^2 = (|b - c| - 1)^2 / (b + c) with Edwards' continuity correction (or (b - c)^2 / (b + c) without),
 * 1 degree of freedom, p = P(chi^2_1 >= statistic) = erfc(sqrt(statistic / 2)). b + c == 0 gives statistic 0,
 * p 1. With the correction the statistic is 0 when |b - c| <= 1.
 */
SignificanceTest mcNemarTest(std::size_t b, std::size_t c, bool continuity_correction = true);
/// Exact (binomial) McNemar: p = min(1, 2 P(X <= min(b, c))), X ~ Binomial(b + c, 1/2). Use when b + c < 25.
SignificanceTest mcNemarExactTest(std::size_t b, std::size_t c);
/// McNemar from per-example correctness of two classifiers (same length; false/invalid otherwise).
SignificanceTest mcNemarTest(const std::vector<uint8_t>& a_correct, const std::vector<uint8_t>& b_correct,
                             bool continuity_correction = true);

/**
 * Two-sample Student t test with pooled variance (the "two-sample t test" of Rottmann et al. 2005, Sec. 6):
 * t = (mean_a - mean_b) / sqrt(s_p^2 (1/n_a + 1/n_b)), s_p^2 = ((n_a-1) s_a^2 + (n_b-1) s_b^2) / (n_a+n_b-2),
 * dof = n_a + n_b - 2. Needs n_a + n_b >= 3 and s_p > 0.
 */
SignificanceTest studentTTest(const std::vector<double>& a, const std::vector<double>& b);
/// Welch's unequal-variance t test; dof by Welch-Satterthwaite. Needs n_a, n_b >= 2 and a non-zero variance.
SignificanceTest welchTTest(const std::vector<double>& a, const std::vector<double>& b);
/// Paired t test on d_i = a_i - b_i: t = mean(d) / (sd(d) / sqrt(n)), dof = n - 1. Needs n >= 2, sd(d) > 0.
SignificanceTest pairedTTest(const std::vector<double>& a, const std::vector<double>& b);

/// Two-sided tail of Student's t: P(|T| >= |t|) for dof degrees of freedom (= I_{dof/(dof+t^2)}(dof/2, 1/2)).
double studentTwoSidedP(double t, double dof);
/// Upper tail of chi^2 with one degree of freedom.
double chiSquare1UpperP(double x);
/// Regularised incomplete beta function I_x(a, b), a, b > 0, x in [0, 1] (continued fraction, DLMF 8.17.22).
double regularizedIncompleteBeta(double a, double b, double x);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_EVALUATION_H
