// Unit tests of the binary AdaBoost trainer (Rottmann et al. 2005, Table 1) and its exact stump search.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "semantic_places/core/adaboost.h"

namespace semantic_places
{
namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();

Dataset makeDataset(std::size_t num_features)
{
  Dataset d;
  for (std::size_t f = 0; f < num_features; ++f)
  {
    d.feature_names.push_back("f" + std::to_string(f));
  }
  d.class_names = {"neg", "pos"};
  return d;
}

BoostingConfig plainConfig(int rounds)
{
  BoostingConfig c;
  c.max_rounds = rounds;
  c.select_rounds_by_validation = false;
  c.calibrate = false;
  c.threads = 1;
  return c;
}

/// Sorted distinct values of v.
std::vector<double> distinctValues(const std::vector<float>& v)
{
  std::set<double> s(v.begin(), v.end());
  return std::vector<double>(s.begin(), s.end());
}

/// r = sum d y h for h given per sample.
template <typename H>
double edgeOf(const std::vector<float>& v, const std::vector<std::int8_t>& y, const std::vector<double>& d, H h)
{
  double r = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    r += d[i] * y[i] * h(static_cast<double>(v[i]));
  }
  return r;
}

/// Best r of Eq. 1 stumps by enumerating every cut between distinct values and both polarities.
double bruteForceThreshold(const std::vector<float>& v, const std::vector<std::int8_t>& y, const std::vector<double>& d)
{
  const std::vector<double> u = distinctValues(v);
  double best = -INF;
  for (std::size_t k = 0; k + 1 < u.size(); ++k)
  {
    const double theta = 0.5 * (u[k] + u[k + 1]);
    for (int p : {1, -1})
    {
      best = std::max(best, edgeOf(v, y, d, [&](double x) { return p * x < p * theta ? 1 : -1; }));
    }
  }
  return best;
}

/// Best r of Eq. 2 stumps: every range of distinct values except the empty and the full one, both polarities.
double bruteForceInterval(const std::vector<float>& v, const std::vector<std::int8_t>& y, const std::vector<double>& d)
{
  const std::vector<double> u = distinctValues(v);
  const std::size_t m = u.size();
  double best = -INF;
  for (std::size_t a = 0; a < m; ++a)
  {
    for (std::size_t b = a; b < m; ++b)
    {
      if (a == 0 && b + 1 == m)
      {
        continue;  // the constant classifier
      }
      const double lo = a == 0 ? -INF : 0.5 * (u[a - 1] + u[a]);
      const double hi = b + 1 == m ? INF : 0.5 * (u[b] + u[b + 1]);
      for (int p : {1, -1})
      {
        best = std::max(best, edgeOf(v, y, d, [&](double x) { return (lo < x && x < hi) ? p : -p; }));
      }
    }
  }
  return best;
}

TEST(AdaBoost, Table1HandComputedTwoRounds)
{
  // One informative feature x = 1..5 with labels + + - + -, and a constant feature that allows no cut.
  // l = 3 positives, m = 2 negatives: D_1 = 1/6 for positives, 1/4 for negatives (sum 1, normalising keeps it).
  // Round 1, signed weights d*y = [1/6, 1/6, -1/4, 1/6, -1/4], R = 0; prefix sums at the cuts 1.5, 2.5, 3.5, 4.5:
  //   S = 1/6, 1/3, 1/12, 1/4, so r(p=+1) = 2S - R = 1/3, 2/3, 1/6, 1/2 and r(p=-1) = -r(p=+1).
  //   Best: theta = 2.5, p = +1 (h = +1 for x < 2.5), r_1 = 2/3, alpha_1 = 1/2 ln(5/3 / 1/3) = 1/2 ln 5.
  //   h_1 misclassifies only x = 4. Update: correct * e^-alpha = 1/sqrt5, wrong * sqrt5; sum = sqrt5/3, so
  //   D_2 = [1/10, 1/10, 3/20, 1/2, 3/20] (the misclassified weight becomes 1/2).
  // Round 2, d*y = [0.1, 0.1, -0.15, 0.5, -0.15], R = 0.4, S = 0.1, 0.2, 0.05, 0.55:
  //   r(p=+1) = -0.2, 0, -0.3, 0.7; r(p=-1) = 0.2, 0, 0.3, -0.7. Best: theta = 4.5, p = +1, r_2 = 0.7,
  //   alpha_2 = 1/2 ln(1.7/0.3) = 1/2 ln(17/3).
  // H after two rounds: F(3) = -alpha_1 + alpha_2 > 0 is the only error (x = 3 is negative): error 1/5.
  Dataset d = makeDataset(2);
  const float xs[5] = {1, 2, 3, 4, 5};
  const int labels[5] = {1, 1, 0, 1, 0};
  for (int i = 0; i < 5; ++i)
  {
    const float row[2] = {7.0f, xs[i]};
    d.add(row, labels[i]);
  }
  SortedFeatures sorted(d);
  const BinaryBooster b = BinaryBooster::train(sorted, makeBinaryProblem(d, {1}, {0}, nullptr), plainConfig(2));
  ASSERT_EQ(b.rounds(), 2u);
  const WeakClassifier& h1 = b.stumps()[0];
  EXPECT_EQ(h1.feature, 1);
  EXPECT_EQ(h1.kind, WeakLearnerKind::THRESHOLD);
  EXPECT_EQ(h1.polarity, 1);
  EXPECT_DOUBLE_EQ(h1.theta, 2.5);
  EXPECT_NEAR(h1.alpha, 0.5 * std::log(5.0), 1e-12);
  EXPECT_NEAR(b.record().edge[0], 2.0 / 3.0, 1e-12);
  const WeakClassifier& h2 = b.stumps()[1];
  EXPECT_EQ(h2.feature, 1);
  EXPECT_EQ(h2.polarity, 1);
  EXPECT_DOUBLE_EQ(h2.theta, 4.5);
  EXPECT_NEAR(b.record().edge[1], 0.7, 1e-12);
  EXPECT_NEAR(h2.alpha, 0.5 * std::log(17.0 / 3.0), 1e-12);
  EXPECT_NEAR(b.record().training_error[0], 0.2, 1e-12);
  EXPECT_NEAR(b.record().training_error[1], 0.2, 1e-12);
  const float x3[2] = {7.0f, 3.0f};
  EXPECT_NEAR(b.margin(x3), -0.5 * std::log(5.0) + 0.5 * std::log(17.0 / 3.0), 1e-12);
  EXPECT_EQ(b.classify(x3), 1);
  const float x5[2] = {7.0f, 5.0f};
  EXPECT_EQ(b.classify(x5), -1);
  // Uncalibrated probability is the papers' 1/(1+exp(-2F)).
  EXPECT_NEAR(b.probability(x5, false),
              1.0 / (1.0 + std::exp(2.0 * (0.5 * std::log(5.0) + 0.5 * std::log(17.0 / 3.0)))), 1e-12);
}

TEST(AdaBoost, ThresholdSearchEqualsBruteForceWithTies)
{
  std::mt19937_64 rng(11);
  for (int c = 0; c < 400; ++c)
  {
    const std::size_t n = 2 + rng() % 13;
    const bool ties = c % 2 == 0;
    std::vector<float> v(n);
    std::vector<std::int8_t> y(n);
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      v[i] = ties ? static_cast<float>(rng() % 4) : std::uniform_real_distribution<float>(-3.0f, 3.0f)(rng);
      y[i] = (rng() % 2) != 0 ? 1 : -1;
      d[i] = std::uniform_real_distribution<double>(0.01, 1.0)(rng);
    }
    double r = 0.0;
    const WeakClassifier w = fitStump(v.data(), y.data(), d.data(), n, WeakLearnerKind::THRESHOLD, &r);
    const double expected = bruteForceThreshold(v, y, d);
    if (expected == -INF)
    {
      EXPECT_EQ(r, -INF) << "case " << c;
      continue;
    }
    ASSERT_NEAR(r, expected, 1e-12) << "case " << c;
    EXPECT_EQ(w.kind, WeakLearnerKind::THRESHOLD);
    // The returned stump really has that edge.
    EXPECT_NEAR(edgeOf(v, y, d, [&](double x) { return w.polarity * x < w.polarity * w.theta ? 1 : -1; }), expected,
                1e-12);
  }
}

TEST(AdaBoost, IntervalSearchEqualsBruteForceWithTies)
{
  std::mt19937_64 rng(12);
  for (int c = 0; c < 400; ++c)
  {
    const std::size_t n = 2 + rng() % 13;
    const bool ties = c % 2 == 0;
    std::vector<float> v(n);
    std::vector<std::int8_t> y(n);
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      v[i] = ties ? static_cast<float>(rng() % 5) : std::uniform_real_distribution<float>(-3.0f, 3.0f)(rng);
      y[i] = (rng() % 2) != 0 ? 1 : -1;
      d[i] = std::uniform_real_distribution<double>(0.01, 1.0)(rng);
    }
    double r = 0.0;
    const WeakClassifier w = fitStump(v.data(), y.data(), d.data(), n, WeakLearnerKind::INTERVAL, &r);
    const double expected = bruteForceInterval(v, y, d);
    if (expected == -INF)
    {
      EXPECT_EQ(r, -INF) << "case " << c;
      continue;
    }
    ASSERT_NEAR(r, expected, 1e-12) << "case " << c;
    double own = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      own += d[i] * y[i] * w.evaluate(&v[i]);
    }
    EXPECT_NEAR(own, expected, 1e-12) << "case " << c;
    // Never worse than the best threshold stump (Eq. 2 includes Eq. 1).
    EXPECT_GE(r, bruteForceThreshold(v, y, d) - 1e-12);
    if (w.kind == WeakLearnerKind::INTERVAL)
    {
      EXPECT_LT(w.theta_lo, w.theta_hi);
    }
  }
}

TEST(AdaBoost, IntervalStumpFindsABandAThresholdCannot)
{
  // Positives only at 4, 5, 6 of 1..9.
  std::vector<float> v;
  std::vector<std::int8_t> y;
  for (int i = 1; i <= 9; ++i)
  {
    v.push_back(static_cast<float>(i));
    y.push_back(i >= 4 && i <= 6 ? 1 : -1);
  }
  const std::vector<double> d(9, 1.0 / 9.0);
  double r_threshold = 0.0;
  fitStump(v.data(), y.data(), d.data(), 9, WeakLearnerKind::THRESHOLD, &r_threshold);
  double r_interval = 0.0;
  const WeakClassifier band = fitStump(v.data(), y.data(), d.data(), 9, WeakLearnerKind::INTERVAL, &r_interval);
  EXPECT_NEAR(r_interval, 1.0, 1e-12);
  EXPECT_LT(r_threshold, 0.5);
  EXPECT_EQ(band.kind, WeakLearnerKind::INTERVAL);
  EXPECT_EQ(band.polarity, 1);
  EXPECT_DOUBLE_EQ(band.theta_lo, 3.5);
  EXPECT_DOUBLE_EQ(band.theta_hi, 6.5);

  // The trainer with the interval mask separates it in one round and stops (r_t = 1).
  Dataset data = makeDataset(1);
  for (int i = 0; i < 9; ++i)
  {
    data.add(&v[static_cast<std::size_t>(i)], y[static_cast<std::size_t>(i)] > 0 ? 1 : 0);
  }
  SortedFeatures sorted(data);
  BoostingConfig config = plainConfig(50);
  config.interval_features = {1};
  const BinaryBooster b = BinaryBooster::train(sorted, makeBinaryProblem(data, {1}, {0}, nullptr), config);
  ASSERT_EQ(b.rounds(), 1u);
  EXPECT_EQ(b.stumps()[0].kind, WeakLearnerKind::INTERVAL);
  EXPECT_EQ(b.record().training_error[0], 0.0);
  EXPECT_NE(b.record().stop_reason.find("r_t = 1"), std::string::npos);
}

TEST(AdaBoost, EveryRoundPicksTheBestStumpOverAllFeatures)
{
  // Features 0-3: distinct values (a block of four); 4: a few ties (the upper-bound path); 5 and 8: distinct values
  // with interval stumps (a pair); 6 and 7: counts 0..4 (many ties) with interval stumps. Replays the weights from
  // the trained stumps and checks each r_t against brute force over all features.
  const std::size_t n = 120;
  const std::size_t num_features = 9;
  Dataset d = makeDataset(num_features);
  std::mt19937_64 rng(5);
  std::normal_distribution<float> g;
  for (std::size_t i = 0; i < n; ++i)
  {
    const int cls = (rng() % 3) == 0 ? 1 : 0;
    float row[num_features];
    for (std::size_t f = 0; f < 4; ++f)
    {
      row[f] = g(rng) + (cls != 0 ? 0.3f * static_cast<float>(f) : 0.0f);
    }
    row[4] = i % 50 == 7 ? 0.25f : g(rng) - (cls != 0 ? 1.2f : 0.0f);
    row[5] = std::fabs(g(rng)) * (cls != 0 ? 0.6f : 1.0f);
    row[6] = static_cast<float>(cls != 0 ? (rng() % 3) + 1 : (rng() % 5));
    row[7] = static_cast<float>(cls != 0 ? (rng() % 2) + 2 : (rng() % 5));
    row[8] = g(rng) * (cls != 0 ? 0.5f : 1.0f);
    d.add(row, cls);
  }
  SortedFeatures sorted(d);
  BoostingConfig config = plainConfig(40);
  config.interval_features = {0, 0, 0, 0, 0, 1, 1, 1, 1};
  const BinaryProblem problem = makeBinaryProblem(d, {1}, {0}, nullptr);
  const BinaryBooster b = BinaryBooster::train(sorted, problem, config);
  ASSERT_EQ(b.rounds(), 40u);

  std::vector<std::int8_t> y(problem.labels);
  double l = 0;
  double m = 0;
  for (std::int8_t v : y)
  {
    (v > 0 ? l : m) += 1;
  }
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    w[i] = y[i] > 0 ? 1.0 / (2 * l) : 1.0 / (2 * m);
  }
  std::vector<std::vector<float>> cols(num_features, std::vector<float>(n));
  for (std::size_t i = 0; i < n; ++i)
  {
    for (std::size_t f = 0; f < num_features; ++f)
    {
      cols[f][i] = d.value(i, f);
    }
  }
  std::set<int> chosen;
  for (std::size_t t = 0; t < b.rounds(); ++t)
  {
    double sum = 0;
    for (double v : w)
    {
      sum += v;
    }
    for (double& v : w)
    {
      v /= sum;
    }
    double best = -INF;
    for (std::size_t f = 0; f < num_features; ++f)
    {
      best = std::max(best,
                      config.usesInterval(f) ? bruteForceInterval(cols[f], y, w) : bruteForceThreshold(cols[f], y, w));
    }
    const WeakClassifier& h = b.stumps()[t];
    chosen.insert(h.feature);
    ASSERT_NEAR(b.record().edge[t], best, 1e-9) << "round " << t + 1;
    double own = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      own += w[i] * y[i] * h.evaluate(d.row(i));
    }
    ASSERT_NEAR(own, best, 1e-9) << "round " << t + 1;
    EXPECT_NEAR(h.alpha, 0.5 * std::log((1 + own) / (1 - own)), 1e-9);
    for (std::size_t i = 0; i < n; ++i)
    {
      w[i] *= std::exp(-h.alpha * y[i] * h.evaluate(d.row(i)));
    }
  }
  EXPECT_GE(chosen.size(), 4u) << "the test should exercise several feature kinds";
  EXPECT_EQ(chosen.count(4), 1u) << "the feature with a few ties should win a round";
}

TEST(AdaBoost, EvaluationAgreesWithEquationsAtThresholdsAndInfinities)
{
  std::vector<WeakClassifier> stumps(3);
  stumps[0].feature = 0;
  stumps[0].polarity = 1;
  stumps[0].theta = 1.5;
  stumps[0].alpha = 0.5;
  stumps[1].feature = 1;
  stumps[1].polarity = -1;
  stumps[1].theta = -2.0;
  stumps[1].alpha = 0.25;
  stumps[2].feature = 0;
  stumps[2].kind = WeakLearnerKind::INTERVAL;
  stumps[2].polarity = -1;
  stumps[2].theta_lo = 0.0;
  stumps[2].theta_hi = 1.5;
  stumps[2].alpha = 0.125;
  const BinaryBooster b(stumps);
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> probes = {-inf, -2.0f, -1.0f, 0.0f, 1.0f, 1.5f, 2.0f, inf};
  for (float x0 : probes)
  {
    for (float x1 : probes)
    {
      const float x[2] = {x0, x1};
      double expected = 0.0;
      for (const WeakClassifier& w : stumps)
      {
        expected += w.alpha * w.evaluate(x);
      }
      EXPECT_EQ(b.margin(x), expected) << x0 << " " << x1;
    }
  }
  // Spot checks of Eq. 1 / Eq. 2 themselves: f = theta is "otherwise" in both polarities; inside is strict.
  const float at[2] = {1.5f, -2.0f};
  EXPECT_EQ(stumps[0].evaluate(at), -1);
  EXPECT_EQ(stumps[1].evaluate(at), -1);
  EXPECT_EQ(stumps[2].evaluate(at), 1);
  const float inside[2] = {1.0f, -3.0f};
  EXPECT_EQ(stumps[2].evaluate(inside), -1);
}

TEST(AdaBoost, InfiniteValuesAreCutCorrectly)
{
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> v = {-inf, 1.0f, 2.0f, inf};
  std::vector<std::int8_t> y = {1, -1, -1, -1};
  const std::vector<double> d(4, 0.25);
  double r = 0;
  const WeakClassifier w = fitStump(v.data(), y.data(), d.data(), 4, WeakLearnerKind::THRESHOLD, &r);
  EXPECT_NEAR(r, 1.0, 1e-12);
  for (std::size_t i = 0; i < 4; ++i)
  {
    EXPECT_EQ(w.evaluate(&v[i]), y[i]);
  }
  y = {-1, -1, -1, 1};
  const WeakClassifier w2 = fitStump(v.data(), y.data(), d.data(), 4, WeakLearnerKind::INTERVAL, &r);
  EXPECT_NEAR(r, 1.0, 1e-12);
  for (std::size_t i = 0; i < 4; ++i)
  {
    EXPECT_EQ(w2.evaluate(&v[i]), y[i]);
  }
  // -0 and +0 are one value: no cut between them.
  std::vector<float> zeros = {-0.0f, 0.0f};
  std::vector<std::int8_t> yz = {1, -1};
  fitStump(zeros.data(), yz.data(), d.data(), 2, WeakLearnerKind::THRESHOLD, &r);
  EXPECT_EQ(r, -INF);
}

/// Noisy two-class data: the positive class shifts the first 5 features; labels flip with probability noise.
Dataset noisyData(std::size_t n, std::size_t num_features, double noise, std::uint64_t seed)
{
  Dataset d = makeDataset(num_features);
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g;
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<float> row(num_features);
  for (std::size_t i = 0; i < n; ++i)
  {
    int cls = static_cast<int>(rng() % 2);
    for (std::size_t f = 0; f < num_features; ++f)
    {
      row[f] = g(rng) + (f < 5 && cls == 1 ? 0.4f : 0.0f);
    }
    if (u(rng) < noise)
    {
      cls = 1 - cls;
    }
    d.add(row.data(), cls);
  }
  return d;
}

TEST(AdaBoost, RoundsAreChosenAtTheFirstValidationMinimum)
{
  const Dataset train = noisyData(600, 20, 0.2, 1);
  const Dataset validation = noisyData(400, 20, 0.2, 2);
  SortedFeatures sorted(train);
  BoostingConfig config;
  config.max_rounds = 200;
  config.threads = 1;
  const BinaryBooster b = BinaryBooster::train(sorted, makeBinaryProblem(train, {1}, {0}, &validation), config);
  const BinaryTrainingRecord& rec = b.record();
  ASSERT_EQ(rec.rounds_trained, 200);
  ASSERT_EQ(rec.validation_error.size(), 200u);
  const double best = *std::min_element(rec.validation_error.begin(), rec.validation_error.end());
  ASSERT_GT(rec.rounds_selected, 0);
  ASSERT_LT(rec.rounds_selected, 200) << "noisy data should overfit before 200 rounds";
  EXPECT_EQ(b.rounds(), static_cast<std::size_t>(rec.rounds_selected));
  EXPECT_EQ(rec.validation_error[b.rounds() - 1], best);
  for (std::size_t t = 0; t + 1 < b.rounds(); ++t)
  {
    EXPECT_GT(rec.validation_error[t], best) << "an earlier round ties the minimum";
  }
  // The recorded curve is the error of the truncated classifier itself.
  std::size_t errors = 0;
  for (std::size_t i = 0; i < validation.size(); ++i)
  {
    errors += (b.classify(validation.row(i)) > 0) != (validation.labels[i] == 1) ? 1 : 0;
  }
  EXPECT_DOUBLE_EQ(static_cast<double>(errors) / static_cast<double>(validation.size()), best);
  EXPECT_EQ(rec.selectedValidationError(), best);

  // A fixed T: all rounds kept.
  config.select_rounds_by_validation = false;
  const BinaryBooster fixed = BinaryBooster::train(sorted, makeBinaryProblem(train, {1}, {0}, &validation), config);
  EXPECT_EQ(fixed.rounds(), 200u);
}

TEST(AdaBoost, PlattScalingRecoversAKnownSigmoid)
{
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> margins;
  std::vector<std::int8_t> labels;
  for (int i = 0; i < 20000; ++i)
  {
    const double f = -2.0 + 4.0 * u(rng);
    const double p = 1.0 / (1.0 + std::exp(-2.0 * (0.5 * f + 0.2)));
    margins.push_back(f);
    labels.push_back(u(rng) < p ? 1 : -1);
  }
  double a = 0;
  double b = 0;
  ASSERT_TRUE(fitPlattScaling(margins, labels, &a, &b));
  EXPECT_NEAR(a, 0.5, 0.05);
  EXPECT_NEAR(b, 0.2, 0.05);
  // Anti-correlated margins are refused (a <= 0) and leave the uncalibrated form.
  for (std::int8_t& l : labels)
  {
    l = static_cast<std::int8_t>(-l);
  }
  EXPECT_FALSE(fitPlattScaling(margins, labels, &a, &b));
  EXPECT_EQ(a, 1.0);
  EXPECT_EQ(b, 0.0);
}

TEST(AdaBoost, CalibratedProbabilityUsesFittedSigmoid)
{
  const Dataset train = noisyData(500, 10, 0.1, 4);
  const Dataset validation = noisyData(500, 10, 0.1, 5);
  SortedFeatures sorted(train);
  BoostingConfig config;
  config.max_rounds = 40;
  config.threads = 1;
  const BinaryBooster b = BinaryBooster::train(sorted, makeBinaryProblem(train, {1}, {0}, &validation), config);
  EXPECT_GT(b.calibrationA(), 0.0);
  EXPECT_NE(b.calibrationA(), 1.0);
  const float* x = validation.row(0);
  const double f = b.margin(x);
  EXPECT_DOUBLE_EQ(b.probability(x), 1.0 / (1.0 + std::exp(-2.0 * (b.calibrationA() * f + b.calibrationB()))));
  EXPECT_DOUBLE_EQ(b.probability(x, false), 1.0 / (1.0 + std::exp(-2.0 * f)));
}

bool sameStumps(const BinaryBooster& a, const BinaryBooster& b)
{
  if (a.rounds() != b.rounds())
  {
    return false;
  }
  for (std::size_t t = 0; t < a.rounds(); ++t)
  {
    const WeakClassifier& x = a.stumps()[t];
    const WeakClassifier& y = b.stumps()[t];
    if (x.feature != y.feature || x.kind != y.kind || x.polarity != y.polarity ||
        std::memcmp(&x.theta, &y.theta, sizeof(double)) != 0 ||
        std::memcmp(&x.theta_lo, &y.theta_lo, sizeof(double)) != 0 ||
        std::memcmp(&x.theta_hi, &y.theta_hi, sizeof(double)) != 0 ||
        std::memcmp(&x.alpha, &y.alpha, sizeof(double)) != 0)
    {
      return false;
    }
  }
  return true;
}

TEST(AdaBoost, DeterministicAndIndependentOfThreadCount)
{
  Dataset train = noisyData(3000, 23, 0.1, 6);
  // Some count features with ties, searched with interval stumps.
  for (std::size_t i = 0; i < train.size(); ++i)
  {
    train.values[i * 23 + 20] = static_cast<float>(i % 4);
    train.values[i * 23 + 21] = static_cast<float>((i * 7) % 3 + train.labels[i]);
  }
  const Dataset validation = noisyData(500, 23, 0.1, 7);
  SortedFeatures sorted(train, 2);
  BoostingConfig config;
  config.max_rounds = 60;
  config.threads = 1;
  config.interval_features.assign(23, 0);
  config.interval_features[20] = 1;
  config.interval_features[21] = 1;
  const BinaryProblem problem = makeBinaryProblem(train, {1}, {0}, &validation);
  const BinaryBooster one = BinaryBooster::train(sorted, problem, config);
  const BinaryBooster again = BinaryBooster::train(sorted, problem, config);
  config.threads = 2;
  const BinaryBooster two = BinaryBooster::train(sorted, problem, config);
  EXPECT_TRUE(sameStumps(one, again));
  EXPECT_TRUE(sameStumps(one, two));
  EXPECT_EQ(one.calibrationA(), two.calibrationA());
  EXPECT_EQ(one.calibrationB(), two.calibrationB());
  // A SortedFeatures built with another thread count gives the same result.
  SortedFeatures sorted1(train, 1);
  EXPECT_TRUE(sameStumps(one, BinaryBooster::train(sorted1, problem, config)));
}

TEST(AdaBoost, SubsetTrainingEqualsTrainingOnACopy)
{
  // Training on a subset of rows (derived presorting) equals training on a dataset holding only those rows.
  Dataset all = noisyData(800, 8, 0.1, 8);
  for (std::size_t i = 0; i < all.size(); ++i)
  {
    all.values[i * 8 + 7] = static_cast<float>(i % 5);  // ties
  }
  all.class_names = {"a", "b", "c"};
  for (std::size_t i = 0; i < all.size(); i += 3)
  {
    all.labels[i] = 2;  // rows of class c are left out
  }
  Dataset copy = makeDataset(8);
  for (std::size_t i = 0; i < all.size(); ++i)
  {
    if (all.labels[i] != 2)
    {
      copy.add(all.row(i), all.labels[i]);
    }
  }
  BoostingConfig config = plainConfig(30);
  config.interval_features = {0, 0, 0, 0, 0, 0, 0, 1};
  SortedFeatures sorted_all(all);
  SortedFeatures sorted_copy(copy);
  const BinaryBooster a = BinaryBooster::train(sorted_all, makeBinaryProblem(all, {1}, {0}, nullptr), config);
  const BinaryBooster b = BinaryBooster::train(sorted_copy, makeBinaryProblem(copy, {1}, {0}, nullptr), config);
  EXPECT_TRUE(sameStumps(a, b));
}

// ---- Histogram variant (BoostingConfig::histogram_bins, boosting.md section 3)

/// Bitwise equality of the parameters of two weak classifiers (alpha excluded).
bool sameStump(const WeakClassifier& a, const WeakClassifier& b)
{
  return a.feature == b.feature && a.kind == b.kind && a.polarity == b.polarity &&
         std::memcmp(&a.theta, &b.theta, sizeof(double)) == 0 &&
         std::memcmp(&a.theta_lo, &b.theta_lo, sizeof(double)) == 0 &&
         std::memcmp(&a.theta_hi, &b.theta_hi, sizeof(double)) == 0;
}

TEST(AdaBoost, HistogramSearchEqualsExactSearchOnFewDistinctValues)
{
  // Counts 0..k-1 (k = 1..6) with at least k bins: every distinct value gets its own bin, so the histogram search
  // sees every cut of the exact search and must return the same stump (thresholds bit for bit).
  std::mt19937_64 rng(21);
  int compared = 0;
  for (int c = 0; c < 600; ++c)
  {
    const std::size_t n = 2 + rng() % 60;
    const int k = 1 + static_cast<int>(rng() % 6);
    const int bins = std::max(2, k + static_cast<int>(rng() % 3)) + (c % 7 == 0 ? 250 - k : 0);
    const WeakLearnerKind kind = c % 2 == 0 ? WeakLearnerKind::THRESHOLD : WeakLearnerKind::INTERVAL;
    std::vector<float> v(n);
    std::vector<std::int8_t> y(n);
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      v[i] = static_cast<float>(rng() % static_cast<std::uint64_t>(k));
      y[i] = (rng() % 2) != 0 ? 1 : -1;
      d[i] = std::uniform_real_distribution<double>(0.01, 1.0)(rng);
    }
    double r_exact = 0.0;
    const WeakClassifier exact = fitStump(v.data(), y.data(), d.data(), n, kind, &r_exact);
    double r_hist = 0.0;
    const WeakClassifier hist = fitHistogramStump(v.data(), y.data(), d.data(), n, kind, bins, &r_hist);
    if (r_exact == -INF)
    {
      EXPECT_EQ(r_hist, -INF) << "case " << c;
      continue;
    }
    ++compared;
    ASSERT_NEAR(r_hist, r_exact, 1e-12) << "case " << c << " k " << k << " bins " << bins;
    EXPECT_TRUE(sameStump(hist, exact)) << "case " << c << " k " << k << " bins " << bins;
    const double expected =
        kind == WeakLearnerKind::INTERVAL ? bruteForceInterval(v, y, d) : bruteForceThreshold(v, y, d);
    EXPECT_NEAR(r_hist, expected, 1e-12) << "case " << c;
  }
  EXPECT_GT(compared, 450);
}

TEST(AdaBoost, HistogramSearchOnContinuousValuesIsWithinBinResolution)
{
  // Without ties a bin holds at most ceil(n / bins) rows. Moving a cut of the exact optimum to the nearest bin edge
  // changes the prefix sum by at most the weight W of one bin: r drops by at most 2 W (Eq. 1, one cut) or 4 W
  // (Eq. 2, two cuts), and it can never exceed the exact r (bin edges are a subset of the cuts).
  std::mt19937_64 rng(22);
  double worst_gap = 0.0;
  for (int c = 0; c < 400; ++c)
  {
    const std::size_t n = 40 + rng() % 300;
    const int bins = 4 << (rng() % 4);  // 4, 8, 16, 32
    const WeakLearnerKind kind = c % 2 == 0 ? WeakLearnerKind::THRESHOLD : WeakLearnerKind::INTERVAL;
    std::vector<float> v(n);
    std::vector<std::int8_t> y(n);
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      v[i] = std::uniform_real_distribution<float>(-3.0f, 3.0f)(rng);
      y[i] = (v[i] > 0.5f) != ((rng() % 4) == 0) ? 1 : -1;
      d[i] = std::uniform_real_distribution<double>(0.01, 1.0)(rng);
    }
    double total = 0.0;
    for (double w : d)
    {
      total += w;
    }
    for (double& w : d)
    {
      w /= total;
    }
    std::vector<double> sorted_d(d);
    std::sort(sorted_d.begin(), sorted_d.end(), [](double a, double b) { return a > b; });
    const std::size_t per_bin = (n + static_cast<std::size_t>(bins) - 1) / static_cast<std::size_t>(bins);
    double bin_weight = 0.0;
    for (std::size_t i = 0; i < per_bin; ++i)
    {
      bin_weight += sorted_d[i];
    }
    double r_exact = 0.0;
    fitStump(v.data(), y.data(), d.data(), n, kind, &r_exact);
    double r_hist = 0.0;
    const WeakClassifier hist = fitHistogramStump(v.data(), y.data(), d.data(), n, kind, bins, &r_hist);
    ASSERT_LE(r_hist, r_exact + 1e-12) << "case " << c;
    const double allowed = (kind == WeakLearnerKind::INTERVAL ? 4.0 : 2.0) * bin_weight;
    ASSERT_GE(r_hist, r_exact - allowed - 1e-12) << "case " << c << " n " << n << " bins " << bins;
    worst_gap = std::max(worst_gap, r_exact - r_hist);
    // The returned stump has the reported edge.
    double own = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      own += d[i] * y[i] * hist.evaluate(&v[i]);
    }
    EXPECT_NEAR(own, r_hist, 1e-12) << "case " << c;
  }
  EXPECT_GT(worst_gap, 0.0) << "coarse bins should lose something on continuous data";
}

TEST(AdaBoost, HistogramBinsAreQuantilesAndNeverSplitTies)
{
  // 100 distinct values 0..99 in 8 quantile bins: the exact cut at 36.5 is not a bin edge, so the histogram search
  // takes the best edge instead (the midpoint between the neighbouring values there).
  std::vector<float> v;
  std::vector<std::int8_t> y;
  for (int i = 0; i < 100; ++i)
  {
    v.push_back(static_cast<float>(i));
    y.push_back(i < 37 ? 1 : -1);
  }
  const std::vector<double> d(100, 0.01);
  double r = 0.0;
  const WeakClassifier w = fitHistogramStump(v.data(), y.data(), d.data(), 100, WeakLearnerKind::THRESHOLD, 8, &r);
  // Quantile edges of 100 rows in 8 bins: 13, 13, 13, 13, 12, 12, 12, 12 rows -> edges after 12.5, 25.5, 38.5, ...
  // The best edge for "+1 below 37" is 38.5 (2 errors, r = 0.96) ahead of 25.5 (11 errors, r = 0.78).
  EXPECT_EQ(w.kind, WeakLearnerKind::THRESHOLD);
  EXPECT_EQ(w.polarity, 1);
  EXPECT_DOUBLE_EQ(w.theta, 38.5);
  EXPECT_NEAR(r, 0.96, 1e-12);
  // One huge tie group: 60 rows at 5 and 40 distinct values; the tie is never split and takes one bin.
  std::vector<float> t(100);
  for (int i = 0; i < 100; ++i)
  {
    t[static_cast<std::size_t>(i)] = i < 60 ? 5.0f : static_cast<float>(10 + i);
    y[static_cast<std::size_t>(i)] = i < 60 ? 1 : -1;
  }
  const WeakClassifier tw = fitHistogramStump(t.data(), y.data(), d.data(), 100, WeakLearnerKind::THRESHOLD, 4, &r);
  EXPECT_NEAR(r, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(tw.theta, 0.5 * (5.0 + 70.0));
  EXPECT_THROW(fitHistogramStump(t.data(), y.data(), d.data(), 100, WeakLearnerKind::THRESHOLD, 1, &r),
               std::invalid_argument);
  EXPECT_THROW(fitHistogramStump(t.data(), y.data(), d.data(), 100, WeakLearnerKind::THRESHOLD, 257, &r),
               std::invalid_argument);
}

/// Count features 0..5 (two informative) and a binary one, two of them searched with interval stumps.
Dataset countData(std::size_t n, std::uint64_t seed)
{
  Dataset d = makeDataset(6);
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < n; ++i)
  {
    const int cls = static_cast<int>(rng() % 2);
    float row[6];
    row[0] = static_cast<float>(cls != 0 ? rng() % 4 + 2 : rng() % 5);
    row[1] = static_cast<float>(cls != 0 ? rng() % 3 + 1 : rng() % 6);
    row[2] = static_cast<float>(rng() % 6);
    row[3] = static_cast<float>((rng() % 3) == 0 ? cls : rng() % 2);
    row[4] = static_cast<float>(rng() % 2);
    row[5] = static_cast<float>(rng() % 6);
    d.add(row, cls);
  }
  return d;
}

TEST(AdaBoost, HistogramTrainingEqualsExactTrainingOnCountFeatures)
{
  const Dataset train = countData(2000, 31);
  const Dataset validation = countData(500, 32);
  SortedFeatures sorted(train);
  BoostingConfig config;
  config.max_rounds = 60;
  config.threads = 1;
  config.interval_features = {1, 1, 0, 0, 0, 0};
  const BinaryProblem problem = makeBinaryProblem(train, {1}, {0}, &validation);
  const BinaryBooster exact = BinaryBooster::train(sorted, problem, config);
  for (int bins : {6, 256})
  {
    config.histogram_bins = bins;
    const BinaryBooster hist = BinaryBooster::train(sorted, problem, config);
    // Same stumps, same r_t, alpha_t, T and calibration: r_t and the weights come from h_t alone.
    EXPECT_TRUE(sameStumps(exact, hist)) << bins << " bins";
    EXPECT_EQ(exact.record().edge, hist.record().edge);
    EXPECT_EQ(exact.record().validation_error, hist.record().validation_error);
    EXPECT_EQ(exact.calibrationA(), hist.calibrationA());
    EXPECT_EQ(exact.calibrationB(), hist.calibrationB());
  }
  // Fewer bins than the 6 values: thresholds only on the edges of at most 2 bins per feature (one edge).
  config.histogram_bins = 2;
  config.interval_features.clear();
  const BinaryBooster coarse = BinaryBooster::train(sorted, problem, config);
  ASSERT_GT(coarse.rounds(), 0u);
  std::vector<std::set<double>> thetas(6);
  for (const WeakClassifier& w : coarse.stumps())
  {
    EXPECT_EQ(w.kind, WeakLearnerKind::THRESHOLD);
    thetas[static_cast<std::size_t>(w.feature)].insert(w.theta);
  }
  for (const std::set<double>& s : thetas)
  {
    EXPECT_LE(s.size(), 1u);
  }
}

TEST(AdaBoost, HistogramTrainingPicksTheBestBinnedStumpEveryRound)
{
  // Continuous and count features; replays the weights and checks each r_t against the per-feature histogram search
  // (fitHistogramStump on the same values) and against the exact optimum (never above it).
  const std::size_t n = 400;
  Dataset train = noisyData(n, 8, 0.1, 33);
  for (std::size_t i = 0; i < n; ++i)
  {
    train.values[i * 8 + 7] = static_cast<float>((i * 13) % 5 + static_cast<std::size_t>(train.labels[i]));
  }
  SortedFeatures sorted(train);
  BoostingConfig config = plainConfig(30);
  config.histogram_bins = 16;
  config.interval_features = {0, 0, 0, 0, 0, 0, 1, 1};
  const BinaryProblem problem = makeBinaryProblem(train, {1}, {0}, nullptr);
  const BinaryBooster b = BinaryBooster::train(sorted, problem, config);
  ASSERT_EQ(b.rounds(), 30u);
  std::vector<std::vector<float>> cols(8, std::vector<float>(n));
  for (std::size_t i = 0; i < n; ++i)
  {
    for (std::size_t f = 0; f < 8; ++f)
    {
      cols[f][i] = train.value(i, f);
    }
  }
  const std::vector<std::int8_t>& y = problem.labels;
  double l = 0;
  double m = 0;
  for (std::int8_t v : y)
  {
    (v > 0 ? l : m) += 1;
  }
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    w[i] = y[i] > 0 ? 1.0 / (2 * l) : 1.0 / (2 * m);
  }
  std::vector<std::set<double>> thetas(8);
  for (std::size_t t = 0; t < b.rounds(); ++t)
  {
    double sum = 0;
    for (double v : w)
    {
      sum += v;
    }
    for (double& v : w)
    {
      v /= sum;
    }
    double best_hist = -INF;
    double best_exact = -INF;
    for (std::size_t f = 0; f < 8; ++f)
    {
      const WeakLearnerKind kind = config.usesInterval(f) ? WeakLearnerKind::INTERVAL : WeakLearnerKind::THRESHOLD;
      double r = 0;
      fitHistogramStump(cols[f].data(), y.data(), w.data(), n, kind, 16, &r);
      best_hist = std::max(best_hist, r);
      fitStump(cols[f].data(), y.data(), w.data(), n, kind, &r);
      best_exact = std::max(best_exact, r);
    }
    const WeakClassifier& h = b.stumps()[t];
    ASSERT_NEAR(b.record().edge[t], best_hist, 1e-9) << "round " << t + 1;
    ASSERT_LE(b.record().edge[t], best_exact + 1e-12) << "round " << t + 1;
    thetas[static_cast<std::size_t>(h.feature)].insert(h.kind == WeakLearnerKind::INTERVAL ? h.theta_lo : h.theta);
    if (h.kind == WeakLearnerKind::INTERVAL)
    {
      thetas[static_cast<std::size_t>(h.feature)].insert(h.theta_hi);
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      w[i] *= std::exp(-h.alpha * y[i] * h.evaluate(train.row(i)));
    }
  }
  for (const std::set<double>& s : thetas)
  {
    EXPECT_LE(s.size(), 15u) << "16 bins have 15 edges";
  }
}

TEST(AdaBoost, HistogramTrainingIsDeterministicAndIndependentOfThreadCount)
{
  Dataset train = noisyData(3000, 23, 0.1, 6);
  for (std::size_t i = 0; i < train.size(); ++i)
  {
    train.values[i * 23 + 20] = static_cast<float>(i % 4);
    train.values[i * 23 + 21] = static_cast<float>((i * 7) % 3 + train.labels[i]);
  }
  const Dataset validation = noisyData(500, 23, 0.1, 7);
  SortedFeatures sorted(train, 2);
  BoostingConfig config;
  config.max_rounds = 60;
  config.threads = 1;
  config.histogram_bins = 64;
  config.interval_features.assign(23, 0);
  config.interval_features[20] = 1;
  config.interval_features[21] = 1;
  const BinaryProblem problem = makeBinaryProblem(train, {1}, {0}, &validation);
  const BinaryBooster one = BinaryBooster::train(sorted, problem, config);
  const BinaryBooster again = BinaryBooster::train(sorted, problem, config);
  config.threads = 2;
  const BinaryBooster two = BinaryBooster::train(sorted, problem, config);
  config.threads = 3;
  const BinaryBooster three = BinaryBooster::train(sorted, problem, config);
  ASSERT_GT(one.rounds(), 0u);
  EXPECT_TRUE(sameStumps(one, again));
  EXPECT_TRUE(sameStumps(one, two));
  EXPECT_TRUE(sameStumps(one, three));
  EXPECT_EQ(one.calibrationA(), two.calibrationA());
  EXPECT_EQ(one.calibrationB(), two.calibrationB());
  // Close to the exact search on this data (64 bins of ~47 rows each).
  config.histogram_bins = 0;
  const BinaryBooster exact = BinaryBooster::train(sorted, problem, config);
  EXPECT_NEAR(one.record().selectedValidationError(), exact.record().selectedValidationError(), 0.03);
}

TEST(AdaBoost, RejectsInvalidHistogramBins)
{
  const Dataset train = countData(50, 34);
  SortedFeatures sorted(train);
  const BinaryProblem problem = makeBinaryProblem(train, {1}, {0}, nullptr);
  for (int bins : {-1, 1, 257})
  {
    BoostingConfig config = plainConfig(3);
    config.histogram_bins = bins;
    EXPECT_THROW(BinaryBooster::train(sorted, problem, config), std::invalid_argument) << bins;
  }
}

TEST(AdaBoost, RejectsProblemsWithoutBothClasses)
{
  Dataset d = makeDataset(1);
  const float x = 1.0f;
  d.add(&x, 1);
  d.add(&x, 1);
  SortedFeatures sorted(d);
  EXPECT_THROW(BinaryBooster::train(sorted, makeBinaryProblem(d, {1}, {0}, nullptr), plainConfig(5)),
               std::invalid_argument);
}

TEST(AdaBoost, StopsWhenNoFeatureCanBeCut)
{
  Dataset d = makeDataset(1);
  const float x = 1.0f;
  d.add(&x, 1);
  d.add(&x, 0);
  SortedFeatures sorted(d);
  const BinaryBooster b = BinaryBooster::train(sorted, makeBinaryProblem(d, {1}, {0}, nullptr), plainConfig(5));
  EXPECT_EQ(b.rounds(), 0u);
  EXPECT_NE(b.record().stop_reason.find("distinct"), std::string::npos);
  EXPECT_EQ(b.margin(&x), 0.0);
}

}  // namespace
}  // namespace semantic_places
