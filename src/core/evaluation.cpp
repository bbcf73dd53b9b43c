#include "semantic_places/core/evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace semantic_places
{
namespace
{
constexpr double NOT_DEFINED = std::numeric_limits<double>::quiet_NaN();

double ratio(std::size_t num, std::size_t den)
{
  return den == 0 ? NOT_DEFINED : static_cast<double>(num) / static_cast<double>(den);
}

double meanOfDefined(const std::vector<double>& values)
{
  double sum = 0.0;
  std::size_t n = 0;
  for (const double v : values)
  {
    if (!std::isnan(v))
    {
      sum += v;
      ++n;
    }
  }
  return n == 0 ? NOT_DEFINED : sum / static_cast<double>(n);
}

/// Mean and unbiased variance (n - 1 in the denominator), two-pass for accuracy.
void meanVariance(const std::vector<double>& x, double* mean, double* variance)
{
  double sum = 0.0;
  for (const double v : x)
  {
    sum += v;
  }
  *mean = x.empty() ? NOT_DEFINED : sum / static_cast<double>(x.size());
  double ss = 0.0;
  for (const double v : x)
  {
    ss += (v - *mean) * (v - *mean);
  }
  *variance = x.size() < 2 ? NOT_DEFINED : ss / static_cast<double>(x.size() - 1);
}

/// Continued fraction of I_x(a, b) (DLMF 8.17.22), evaluated with the modified Lentz method.
double betaContinuedFraction(double a, double b, double x)
{
  constexpr double TINY = 1e-300;
  constexpr double EPS = 1e-15;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < TINY)
  {
    d = TINY;
  }
  d = 1.0 / d;
  double f = d;
  for (int m = 1; m <= 10000; ++m)
  {
    const double md = static_cast<double>(m);
    // Even step: d_{2m} = m (b - m) x / ((a + 2m - 1)(a + 2m)).
    double num = md * (b - md) * x / ((a + 2.0 * md - 1.0) * (a + 2.0 * md));
    d = 1.0 + num * d;
    d = std::fabs(d) < TINY ? TINY : d;
    c = 1.0 + num / c;
    c = std::fabs(c) < TINY ? TINY : c;
    d = 1.0 / d;
    f *= d * c;
    // Odd step: d_{2m+1} = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)).
    num = -(a + md) * (a + b + md) * x / ((a + 2.0 * md) * (a + 2.0 * md + 1.0));
    d = 1.0 + num * d;
    d = std::fabs(d) < TINY ? TINY : d;
    c = 1.0 + num / c;
    c = std::fabs(c) < TINY ? TINY : c;
    d = 1.0 / d;
    const double delta = d * c;
    f *= delta;
    if (std::fabs(delta - 1.0) < EPS)
    {
      break;
    }
  }
  return f;
}

SignificanceTest tResult(double t, double dof)
{
  SignificanceTest r;
  r.statistic = t;
  r.dof = dof;
  r.p_value = studentTwoSidedP(t, dof);
  r.valid = std::isfinite(t) && dof > 0.0;
  return r;
}

std::string fixed(double v, int width, int decimals)
{
  char buf[64];
  if (std::isnan(v))
  {
    std::snprintf(buf, sizeof(buf), "%*s", width, "-");
  }
  else
  {
    std::snprintf(buf, sizeof(buf), "%*.*f", width, decimals, v);
  }
  return buf;
}

std::string padded(const std::string& s, std::size_t width)
{
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

std::string rightAligned(const std::string& s, std::size_t width)
{
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}
}  // namespace

ConfusionMatrix::ConfusionMatrix(const std::vector<std::string>& class_names)
    : class_names_(class_names), counts_(class_names.size() * class_names.size(), 0)
{
}

bool ConfusionMatrix::add(int truth, int predicted, std::size_t count)
{
  const int k = static_cast<int>(numClasses());
  if (truth < 0 || predicted < 0 || truth >= k || predicted >= k)
  {
    return false;
  }
  counts_[static_cast<std::size_t>(truth) * numClasses() + static_cast<std::size_t>(predicted)] += count;
  return true;
}

int ConfusionMatrix::indexOf(const std::string& name) const
{
  const auto it = std::find(class_names_.begin(), class_names_.end(), name);
  return it == class_names_.end() ? -1 : static_cast<int>(it - class_names_.begin());
}

bool ConfusionMatrix::add(const std::string& truth, const std::string& predicted)
{
  const int t = indexOf(truth);
  const int p = indexOf(predicted);
  if (t < 0 || p < 0)
  {
    ++skipped_unknown_class_;
    return false;
  }
  return add(t, p);
}

std::size_t ConfusionMatrix::total() const
{
  std::size_t n = 0;
  for (const std::size_t c : counts_)
  {
    n += c;
  }
  return n;
}

std::size_t ConfusionMatrix::support(std::size_t k) const
{
  std::size_t n = 0;
  for (std::size_t j = 0; j < numClasses(); ++j)
  {
    n += count(k, j);
  }
  return n;
}

std::size_t ConfusionMatrix::predictedCount(std::size_t k) const
{
  std::size_t n = 0;
  for (std::size_t i = 0; i < numClasses(); ++i)
  {
    n += count(i, k);
  }
  return n;
}

double ConfusionMatrix::accuracy() const
{
  std::size_t correct = 0;
  for (std::size_t k = 0; k < numClasses(); ++k)
  {
    correct += count(k, k);
  }
  return ratio(correct, total());
}

double ConfusionMatrix::precision(std::size_t k) const
{
  return ratio(count(k, k), predictedCount(k));
}

double ConfusionMatrix::recall(std::size_t k) const
{
  return ratio(count(k, k), support(k));
}

double ConfusionMatrix::f1(std::size_t k) const
{
  const std::size_t tp = count(k, k);
  const std::size_t fp = predictedCount(k) - tp;
  const std::size_t fn = support(k) - tp;
  return ratio(2 * tp, 2 * tp + fp + fn);
}

double ConfusionMatrix::macroPrecision() const
{
  std::vector<double> v;
  for (std::size_t k = 0; k < numClasses(); ++k)
  {
    v.push_back(precision(k));
  }
  return meanOfDefined(v);
}

double ConfusionMatrix::macroRecall() const
{
  std::vector<double> v;
  for (std::size_t k = 0; k < numClasses(); ++k)
  {
    v.push_back(recall(k));
  }
  return meanOfDefined(v);
}

double ConfusionMatrix::macroF1() const
{
  std::vector<double> v;
  for (std::size_t k = 0; k < numClasses(); ++k)
  {
    v.push_back(f1(k));
  }
  return meanOfDefined(v);
}

bool ConfusionMatrix::merge(const ConfusionMatrix& other)
{
  if (other.class_names_ != class_names_)
  {
    return false;
  }
  for (std::size_t i = 0; i < counts_.size(); ++i)
  {
    counts_[i] += other.counts_[i];
  }
  skipped_unlabelled_ += other.skipped_unlabelled_;
  skipped_unknown_class_ += other.skipped_unknown_class_;
  return true;
}

std::string toJson(const ConfusionMatrix& matrix, int indent)
{
  using nlohmann::ordered_json;
  // nlohmann writes NaN as null, which is how undefined metrics are reported.
  ordered_json j;
  j["accuracy"] = matrix.accuracy();
  j["n"] = matrix.total();
  j["classes"] = matrix.classes();
  ordered_json per_class = ordered_json::object();
  for (std::size_t k = 0; k < matrix.numClasses(); ++k)
  {
    ordered_json c;
    c["precision"] = matrix.precision(k);
    c["recall"] = matrix.recall(k);
    c["f1"] = matrix.f1(k);
    c["support"] = matrix.support(k);
    per_class[matrix.classes()[k]] = c;
  }
  j["per_class"] = per_class;
  j["macro"] = {{"precision", matrix.macroPrecision()}, {"recall", matrix.macroRecall()}, {"f1", matrix.macroF1()}};
  ordered_json confusion = ordered_json::array();
  for (std::size_t i = 0; i < matrix.numClasses(); ++i)
  {
    ordered_json row = ordered_json::array();
    for (std::size_t k = 0; k < matrix.numClasses(); ++k)
    {
      row.push_back(matrix.count(i, k));
    }
    confusion.push_back(row);
  }
  j["confusion"] = confusion;
  j["skipped"] = {{"unlabelled", matrix.skippedUnlabelled()}, {"unknown_class", matrix.skippedUnknownClass()}};
  return j.dump(indent, ' ', false, ordered_json::error_handler_t::replace);
}

std::string formatTable(const ConfusionMatrix& matrix)
{
  std::size_t name_width = 8;
  for (const std::string& name : matrix.classes())
  {
    name_width = std::max(name_width, name.size());
  }
  name_width += 2;
  std::ostringstream out;
  out << padded("class", name_width) << "precision    recall        f1   support\n";
  for (std::size_t k = 0; k < matrix.numClasses(); ++k)
  {
    out << padded(matrix.classes()[k], name_width) << fixed(matrix.precision(k), 9, 3) << fixed(matrix.recall(k), 10, 3)
        << fixed(matrix.f1(k), 10, 3) << rightAligned(std::to_string(matrix.support(k)), 10) << "\n";
  }
  out << padded("macro", name_width) << fixed(matrix.macroPrecision(), 9, 3) << fixed(matrix.macroRecall(), 10, 3)
      << fixed(matrix.macroF1(), 10, 3) << rightAligned(std::to_string(matrix.total()), 10) << "\n";
  out << "accuracy " << fixed(matrix.accuracy(), 0, 4) << " (n = " << matrix.total()
      << "; skipped: " << matrix.skippedUnlabelled() << " unlabelled, " << matrix.skippedUnknownClass()
      << " unknown class)\n";
  out << "confusion (rows truth, columns predicted):\n";
  std::size_t cell = 6;
  for (const std::string& name : matrix.classes())
  {
    cell = std::max(cell, name.size() + 1);
  }
  for (std::size_t i = 0; i < matrix.numClasses(); ++i)
  {
    for (std::size_t k = 0; k < matrix.numClasses(); ++k)
    {
      cell = std::max(cell, std::to_string(matrix.count(i, k)).size() + 1);
    }
  }
  out << padded("", name_width);
  for (const std::string& name : matrix.classes())
  {
    out << rightAligned(name, cell);
  }
  out << "\n";
  for (std::size_t i = 0; i < matrix.numClasses(); ++i)
  {
    out << padded(matrix.classes()[i], name_width);
    for (std::size_t k = 0; k < matrix.numClasses(); ++k)
    {
      out << rightAligned(std::to_string(matrix.count(i, k)), cell);
    }
    out << "\n";
  }
  return out.str();
}

void printTable(const ConfusionMatrix& matrix, std::ostream& out)
{
  out << formatTable(matrix);
}

double regularizedIncompleteBeta(double a, double b, double x)
{
  if (!(a > 0.0) || !(b > 0.0) || std::isnan(x))
  {
    return NOT_DEFINED;
  }
  if (x <= 0.0)
  {
    return 0.0;
  }
  if (x >= 1.0)
  {
    return 1.0;
  }
  // x^a (1-x)^b / (a B(a, b)) times the continued fraction; the symmetry I_x(a,b) = 1 - I_{1-x}(b,a) keeps
  // the fraction in its fast-converging region x < (a + 1) / (a + b + 2).
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0))
  {
    return std::exp(log_front) * betaContinuedFraction(a, b, x) / a;
  }
  return 1.0 - std::exp(log_front) * betaContinuedFraction(b, a, 1.0 - x) / b;
}

double studentTwoSidedP(double t, double dof)
{
  if (std::isnan(t) || !(dof > 0.0))
  {
    return NOT_DEFINED;
  }
  if (std::isinf(t))
  {
    return 0.0;
  }
  return regularizedIncompleteBeta(0.5 * dof, 0.5, dof / (dof + t * t));
}

double chiSquare1UpperP(double x)
{
  if (std::isnan(x))
  {
    return NOT_DEFINED;
  }
  if (x <= 0.0)
  {
    return 1.0;
  }
  return std::erfc(std::sqrt(0.5 * x));
}

SignificanceTest mcNemarTest(std::size_t b, std::size_t c, bool continuity_correction)
{
  SignificanceTest r;
  r.dof = 1.0;
  r.valid = true;
  const double n = static_cast<double>(b) + static_cast<double>(c);
  if (n == 0.0)
  {
    r.statistic = 0.0;
    r.p_value = 1.0;
    return r;
  }
  double diff = std::fabs(static_cast<double>(b) - static_cast<double>(c));
  if (continuity_correction)
  {
    diff = std::max(0.0, diff - 1.0);
  }
  r.statistic = diff * diff / n;
  r.p_value = chiSquare1UpperP(r.statistic);
  return r;
}

SignificanceTest mcNemarExactTest(std::size_t b, std::size_t c)
{
  SignificanceTest r;
  r.valid = true;
  const std::size_t n = b + c;
  const std::size_t k = std::min(b, c);
  r.statistic = static_cast<double>(k);
  if (n == 0 || 2 * k == n)
  {
    r.p_value = 1.0;
    return r;
  }
  // P(X <= k) for X ~ Bin(n, 1/2) is I_{1/2}(n - k, k + 1).
  const double tail = regularizedIncompleteBeta(static_cast<double>(n - k), static_cast<double>(k) + 1.0, 0.5);
  r.p_value = std::min(1.0, 2.0 * tail);
  return r;
}

SignificanceTest mcNemarTest(const std::vector<uint8_t>& a_correct, const std::vector<uint8_t>& b_correct,
                             bool continuity_correction)
{
  if (a_correct.size() != b_correct.size())
  {
    SignificanceTest r;
    r.p_value = NOT_DEFINED;
    r.statistic = NOT_DEFINED;
    return r;
  }
  std::size_t b = 0;
  std::size_t c = 0;
  for (std::size_t i = 0; i < a_correct.size(); ++i)
  {
    const bool a_ok = a_correct[i] != 0;
    const bool b_ok = b_correct[i] != 0;
    b += (a_ok && !b_ok) ? 1 : 0;
    c += (!a_ok && b_ok) ? 1 : 0;
  }
  return mcNemarTest(b, c, continuity_correction);
}

SignificanceTest studentTTest(const std::vector<double>& a, const std::vector<double>& b)
{
  SignificanceTest invalid;
  invalid.p_value = NOT_DEFINED;
  invalid.statistic = NOT_DEFINED;
  const std::size_t na = a.size();
  const std::size_t nb = b.size();
  if (na == 0 || nb == 0 || na + nb < 3)
  {
    return invalid;
  }
  double ma = 0.0;
  double va = 0.0;
  double mb = 0.0;
  double vb = 0.0;
  meanVariance(a, &ma, &va);
  meanVariance(b, &mb, &vb);
  const double ssa = na > 1 ? va * static_cast<double>(na - 1) : 0.0;
  const double ssb = nb > 1 ? vb * static_cast<double>(nb - 1) : 0.0;
  const double dof = static_cast<double>(na + nb - 2);
  const double pooled = (ssa + ssb) / dof;
  if (!(pooled > 0.0))
  {
    return invalid;
  }
  const double se = std::sqrt(pooled * (1.0 / static_cast<double>(na) + 1.0 / static_cast<double>(nb)));
  return tResult((ma - mb) / se, dof);
}

SignificanceTest welchTTest(const std::vector<double>& a, const std::vector<double>& b)
{
  SignificanceTest invalid;
  invalid.p_value = NOT_DEFINED;
  invalid.statistic = NOT_DEFINED;
  if (a.size() < 2 || b.size() < 2)
  {
    return invalid;
  }
  double ma = 0.0;
  double va = 0.0;
  double mb = 0.0;
  double vb = 0.0;
  meanVariance(a, &ma, &va);
  meanVariance(b, &mb, &vb);
  const double qa = va / static_cast<double>(a.size());
  const double qb = vb / static_cast<double>(b.size());
  if (!(qa + qb > 0.0))
  {
    return invalid;
  }
  // Welch-Satterthwaite: dof = (qa + qb)^2 / (qa^2 / (na - 1) + qb^2 / (nb - 1)).
  const double dof = (qa + qb) * (qa + qb) /
                     (qa * qa / static_cast<double>(a.size() - 1) + qb * qb / static_cast<double>(b.size() - 1));
  return tResult((ma - mb) / std::sqrt(qa + qb), dof);
}

SignificanceTest pairedTTest(const std::vector<double>& a, const std::vector<double>& b)
{
  SignificanceTest invalid;
  invalid.p_value = NOT_DEFINED;
  invalid.statistic = NOT_DEFINED;
  if (a.size() != b.size() || a.size() < 2)
  {
    return invalid;
  }
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    d[i] = a[i] - b[i];
  }
  double md = 0.0;
  double vd = 0.0;
  meanVariance(d, &md, &vd);
  if (!(vd > 0.0))
  {
    return invalid;
  }
  return tResult(md / std::sqrt(vd / static_cast<double>(d.size())), static_cast<double>(d.size() - 1));
}

}  // namespace semantic_places
