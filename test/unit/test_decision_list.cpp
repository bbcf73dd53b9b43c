// Unit tests of the sequential multi-class classifier (decision list of binary AdaBoost stages).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "semantic_places/core/decision_list.h"

namespace semantic_places
{
namespace
{
/// K Gaussian classes in F dimensions: class c is shifted by `shift` along feature c (the others are noise).
Dataset blobs(int num_classes, std::size_t per_class, std::size_t num_features, float shift, std::uint64_t seed)
{
  Dataset d;
  for (std::size_t f = 0; f < num_features; ++f)
  {
    d.feature_names.push_back("f" + std::to_string(f));
  }
  for (int c = 0; c < num_classes; ++c)
  {
    d.class_names.push_back("class" + std::to_string(c));
  }
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g;
  std::vector<float> row(num_features);
  for (std::size_t i = 0; i < per_class; ++i)
  {
    for (int c = 0; c < num_classes; ++c)
    {
      for (std::size_t f = 0; f < num_features; ++f)
      {
        row[f] = g(rng) + (static_cast<int>(f) == c ? shift : 0.0f);
      }
      d.add(row.data(), c);
    }
  }
  return d;
}

DecisionListConfig smallConfig(int rounds)
{
  DecisionListConfig c;
  c.boosting.max_rounds = rounds;
  c.boosting.threads = 1;
  return c;
}

double accuracy(const DecisionList& list, const Dataset& d)
{
  std::size_t correct = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
  {
    correct += list.classify(d.row(i)) == d.labels[i] ? 1 : 0;
  }
  return static_cast<double>(correct) / static_cast<double>(d.size());
}

TEST(DecisionList, SeparatesThreeAndFourClasses)
{
  for (int k : {3, 4})
  {
    const Dataset train = blobs(k, 150, 6, 6.0f, 1);
    const Dataset validation = blobs(k, 60, 6, 6.0f, 2);
    const Dataset test = blobs(k, 100, 6, 6.0f, 3);
    DecisionListReport report;
    const DecisionList list = DecisionList::train(train, validation, smallConfig(50), ProgressCallback(), &report);
    ASSERT_EQ(list.numClasses(), static_cast<std::size_t>(k));
    ASSERT_EQ(list.stages().size(), static_cast<std::size_t>(k - 1));
    EXPECT_GE(accuracy(list, test), 0.99) << k << " classes";
    EXPECT_GE(report.validation_accuracy, 0.99);
    EXPECT_EQ(report.order, list.order());
    EXPECT_EQ(report.binaries_trained, static_cast<std::size_t>(2 * k - 2));  // K one-vs-rest + K-2 later stages
    EXPECT_EQ(report.one_vs_rest_error.size(), static_cast<std::size_t>(k));
    // Stage k is trained on its own classes only and lists the later classes as negatives.
    for (std::size_t s = 0; s < list.stages().size(); ++s)
    {
      EXPECT_EQ(list.stages()[s].positive, list.order()[s]);
      EXPECT_EQ(list.stages()[s].negatives.size(), static_cast<std::size_t>(k) - 1 - s);
      EXPECT_EQ(list.stages()[s].booster.record().num_positives, 150u);
      EXPECT_EQ(list.stages()[s].booster.record().num_negatives, 150u * (static_cast<std::size_t>(k) - 1 - s));
    }
  }
}

TEST(DecisionList, HeuristicOrderSortsByOneVsRestError)
{
  // Class 2 is the hardest (small shift), class 0 the easiest.
  Dataset train = blobs(3, 200, 3, 0.0f, 4);
  Dataset validation = blobs(3, 200, 3, 0.0f, 5);
  for (Dataset* d : {&train, &validation})
  {
    for (std::size_t i = 0; i < d->size(); ++i)
    {
      const int c = d->labels[i];
      d->values[i * 3 + static_cast<std::size_t>(c)] += c == 0 ? 5.0f : (c == 1 ? 2.0f : 1.0f);
    }
  }
  DecisionListReport report;
  const DecisionList list = DecisionList::train(train, validation, smallConfig(30), ProgressCallback(), &report);
  ASSERT_EQ(report.one_vs_rest_error.size(), 3u);
  for (std::size_t k = 0; k + 1 < list.order().size(); ++k)
  {
    EXPECT_LE(report.one_vs_rest_error[static_cast<std::size_t>(list.order()[k])],
              report.one_vs_rest_error[static_cast<std::size_t>(list.order()[k + 1])]);
  }
  EXPECT_EQ(list.order().front(), 0);
}

TEST(DecisionList, HeuristicOrderIsNotFooledByARareClass)
{
  // Class 2 is rare (3 %) and hard (its feature overlaps the others by half); class 0 is common and easy. The plain
  // one-vs-rest error rate of the rare class is tiny just because it is rare; the balanced error ranks it last.
  Dataset train, validation;
  for (Dataset* d : {&train, &validation})
  {
    d->feature_names = {"f0", "f1"};
    d->class_names = {"common_easy", "common", "rare_hard"};
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (Dataset* d : {&train, &validation})
  {
    for (int i = 0; i < 2000; ++i)
    {
      const int c = i % 100 < 3 ? 2 : (i % 2 == 0 ? 0 : 1);
      float x[2] = {u(rng) + (c == 0 ? 0.95f : 0.0f), u(rng) + (c == 2 ? 0.0f : 0.5f)};
      d->add(x, c);
    }
  }
  DecisionListReport report;
  const DecisionList list = DecisionList::train(train, validation, smallConfig(20), ProgressCallback(), &report);
  EXPECT_EQ(list.order().front(), 0);
  EXPECT_GT(report.one_vs_rest_error[2], report.one_vs_rest_error[0]);
}

TEST(DecisionList, ProbabilitiesFollowTheListFormulaAndSumToOne)
{
  const Dataset train = blobs(4, 80, 5, 1.5f, 6);
  const Dataset validation = blobs(4, 40, 5, 1.5f, 7);
  const DecisionList list = DecisionList::train(train, validation, smallConfig(30));
  const Dataset probe = blobs(4, 25, 5, 1.5f, 8);
  std::vector<double> p(4);
  for (std::size_t i = 0; i < probe.size(); ++i)
  {
    const float* x = probe.row(i);
    for (bool calibrated : {true, false})
    {
      list.probabilities(x, p.data(), calibrated);
      double sum = 0.0;
      for (double v : p)
      {
        EXPECT_GE(v, 0.0);
        sum += v;
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);
      // P(c_k|x) = P_k(x) prod_{j<k} (1 - P_j(x)), the last class the remainder.
      double rest = 1.0;
      for (std::size_t k = 0; k < list.stages().size(); ++k)
      {
        const double pk = list.stages()[k].booster.probability(x, calibrated);
        EXPECT_NEAR(p[static_cast<std::size_t>(list.order()[k])], rest * pk, 1e-12);
        rest *= 1.0 - pk;
      }
      EXPECT_NEAR(p[static_cast<std::size_t>(list.order().back())], rest, 1e-12);
    }
    // Hard label: the first stage with F > 0, else the last class.
    int expected = list.order().back();
    for (std::size_t k = 0; k < list.stages().size(); ++k)
    {
      if (list.stages()[k].booster.margin(x) > 0.0)
      {
        expected = list.order()[k];
        break;
      }
    }
    EXPECT_EQ(list.classify(x), expected);
  }
}

TEST(DecisionList, ExhaustiveOrderIsTheBestOfAllGivenOrders)
{
  // Overlapping classes, so that the order matters.
  const Dataset train = blobs(3, 120, 4, 1.2f, 9);
  const Dataset validation = blobs(3, 120, 4, 1.2f, 10);
  DecisionListConfig config = smallConfig(25);
  config.order_selection = OrderSelection::EXHAUSTIVE;
  DecisionListReport exhaustive;
  const DecisionList best = DecisionList::train(train, validation, config, ProgressCallback(), &exhaustive);
  EXPECT_EQ(exhaustive.orders_evaluated, 6u);
  EXPECT_EQ(exhaustive.binaries_trained, 9u);  // K 2^(K-1) - K

  config.order_selection = OrderSelection::HEURISTIC;
  DecisionListReport heuristic;
  DecisionList::train(train, validation, config, ProgressCallback(), &heuristic);
  EXPECT_GE(exhaustive.validation_accuracy, heuristic.validation_accuracy);

  // Every order by hand: the exhaustive result is the first one with the highest validation accuracy.
  std::vector<int> perm = {0, 1, 2};
  double top = -1.0;
  std::vector<int> top_order;
  std::vector<double> scores;
  do
  {
    config.order_selection = OrderSelection::GIVEN;
    config.order.clear();
    for (int c : perm)
    {
      config.order.push_back(train.class_names[static_cast<std::size_t>(c)]);
    }
    DecisionListReport given;
    const DecisionList list = DecisionList::train(train, validation, config, ProgressCallback(), &given);
    EXPECT_EQ(list.order(), perm);
    scores.push_back(given.validation_accuracy);
    if (given.validation_accuracy > top)
    {
      top = given.validation_accuracy;
      top_order = perm;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  EXPECT_EQ(exhaustive.order, top_order);
  EXPECT_DOUBLE_EQ(exhaustive.validation_accuracy, top);
  EXPECT_GT(*std::max_element(scores.begin(), scores.end()), *std::min_element(scores.begin(), scores.end()))
      << "the data should make the order matter";
}

TEST(DecisionList, GivenOrderMayOmitTheLastClass)
{
  const Dataset train = blobs(3, 50, 3, 4.0f, 11);
  DecisionListConfig config = smallConfig(10);
  config.order_selection = OrderSelection::GIVEN;
  config.order = {"class2", "class0"};
  const DecisionList list = DecisionList::train(train, Dataset(), config);
  EXPECT_EQ(list.order(), (std::vector<int>{2, 0, 1}));
  config.order = {"class2", "nope"};
  EXPECT_THROW(DecisionList::train(train, Dataset(), config), std::invalid_argument);
  config.order = {"class2", "class2"};
  EXPECT_THROW(DecisionList::train(train, Dataset(), config), std::invalid_argument);
}

bool sameModel(const DecisionList& a, const DecisionList& b)
{
  if (a.order() != b.order())
  {
    return false;
  }
  for (std::size_t k = 0; k < a.stages().size(); ++k)
  {
    const BinaryBooster& x = a.stages()[k].booster;
    const BinaryBooster& y = b.stages()[k].booster;
    if (x.rounds() != y.rounds() || x.calibrationA() != y.calibrationA() || x.calibrationB() != y.calibrationB())
    {
      return false;
    }
    for (std::size_t t = 0; t < x.rounds(); ++t)
    {
      const WeakClassifier& u = x.stumps()[t];
      const WeakClassifier& v = y.stumps()[t];
      if (u.feature != v.feature || u.kind != v.kind || u.polarity != v.polarity || u.theta != v.theta ||
          u.theta_lo != v.theta_lo || u.theta_hi != v.theta_hi || u.alpha != v.alpha)
      {
        return false;
      }
    }
  }
  return true;
}

TEST(DecisionList, SameSeedSameModel)
{
  const Dataset train = blobs(3, 100, 4, 1.0f, 12);
  DecisionListConfig config = smallConfig(30);
  config.boosting.validation_fraction = 0.3;
  config.boosting.seed = 42;
  DecisionListReport report;
  const DecisionList a = DecisionList::train(train, Dataset(), config, ProgressCallback(), &report);
  const DecisionList b = DecisionList::train(train, Dataset(), config);
  EXPECT_TRUE(sameModel(a, b));
  // Stratified hold-out: 30 of 100 rows of each class.
  EXPECT_EQ(report.num_validation, 90u);
  EXPECT_EQ(report.num_training, 210u);
  EXPECT_FALSE(report.scored_on_training_data);
  config.boosting.threads = 2;
  EXPECT_TRUE(sameModel(a, DecisionList::train(train, Dataset(), config)));
  config.boosting.seed = 43;
  EXPECT_FALSE(sameModel(a, DecisionList::train(train, Dataset(), config)));
}

TEST(DecisionList, WithoutValidationKeepsAllRounds)
{
  const Dataset train = blobs(3, 60, 4, 1.0f, 13);
  DecisionListConfig config = smallConfig(15);
  config.boosting.validation_fraction = 0.0;
  DecisionListReport report;
  const DecisionList list = DecisionList::train(train, Dataset(), config, ProgressCallback(), &report);
  EXPECT_TRUE(report.scored_on_training_data);
  EXPECT_EQ(report.num_validation, 0u);
  for (const DecisionStage& s : list.stages())
  {
    EXPECT_EQ(s.booster.rounds(), 15u);
    EXPECT_EQ(s.booster.calibrationA(), 1.0);
    EXPECT_EQ(s.booster.calibrationB(), 0.0);
  }
}

TEST(DecisionList, ReportsProgress)
{
  const Dataset train = blobs(3, 40, 3, 3.0f, 14);
  DecisionListConfig config = smallConfig(20);
  config.boosting.progress_every = 10;
  std::vector<std::string> lines;
  DecisionList::train(train, Dataset(), config, [&](const std::string& line) { lines.push_back(line); });
  const auto has = [&](const std::string& text)
  {
    return std::any_of(lines.begin(), lines.end(),
                       [&](const std::string& l) { return l.find(text) != std::string::npos; });
  };
  EXPECT_TRUE(has("round 10/20"));
  EXPECT_TRUE(has("kept T="));
  EXPECT_TRUE(has("decision list: order"));
}

TEST(DecisionList, RejectsBadInput)
{
  Dataset train = blobs(3, 20, 3, 3.0f, 15);
  train.class_names.push_back("empty");
  EXPECT_THROW(DecisionList::train(train, Dataset(), smallConfig(5)), std::invalid_argument);
  const Dataset ok = blobs(3, 20, 3, 3.0f, 15);
  Dataset other = blobs(3, 20, 4, 3.0f, 16);
  EXPECT_THROW(DecisionList::train(ok, other, smallConfig(5)), std::invalid_argument);
  DecisionListConfig config = smallConfig(5);
  config.order_selection = OrderSelection::EXHAUSTIVE;
  config.max_exhaustive_classes = 2;
  EXPECT_THROW(DecisionList::train(ok, Dataset(), config), std::invalid_argument);

  // Stages that do not form a list.
  std::vector<DecisionStage> stages(2);
  stages[0].positive = 0;
  stages[0].negatives = {1, 2};
  stages[1].positive = 2;
  stages[1].negatives = {1, 0};
  EXPECT_THROW(DecisionList({"a", "b", "c"}, stages), std::invalid_argument);
  stages[1].negatives = {1};
  stages[0].negatives = {2, 1};
  EXPECT_NO_THROW(DecisionList({"a", "b", "c"}, stages));
  stages[1].positive = 0;
  EXPECT_THROW(DecisionList({"a", "b", "c"}, stages), std::invalid_argument);
  EXPECT_THROW(DecisionList({"a", "a", "c"}, stages), std::invalid_argument);
}

TEST(DecisionList, ClassifiesFiveStagesOfFiveHundredStumpsQuickly)
{
  // 6 classes, 5 stages x 500 stumps over 400 features (the size of the papers' models).
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<DecisionStage> stages(5);
  for (int k = 0; k < 5; ++k)
  {
    std::vector<WeakClassifier> stumps(500);
    for (WeakClassifier& w : stumps)
    {
      w.feature = static_cast<int>(rng() % 400);
      w.kind = (rng() % 4) == 0 ? WeakLearnerKind::INTERVAL : WeakLearnerKind::THRESHOLD;
      w.polarity = (rng() % 2) != 0 ? 1 : -1;
      w.theta = u(rng);
      w.theta_lo = u(rng) - 1.0;
      w.theta_hi = w.theta_lo + 1.0;
      w.alpha = 0.01 + std::fabs(u(rng));
    }
    stages[static_cast<std::size_t>(k)].positive = k;
    for (int j = k + 1; j < 6; ++j)
    {
      stages[static_cast<std::size_t>(k)].negatives.push_back(j);
    }
    stages[static_cast<std::size_t>(k)].booster = BinaryBooster(stumps);
  }
  const DecisionList list({"a", "b", "c", "d", "e", "f"}, stages);
  std::vector<float> xs(1000 * 400);
  for (float& v : xs)
  {
    v = static_cast<float>(u(rng));
  }
  std::vector<double> p(6);
  double checksum = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int rep = 0; rep < 5; ++rep)
  {
    for (std::size_t i = 0; i < 1000; ++i)
    {
      list.probabilities(xs.data() + i * 400, p.data());
      checksum += p[0] + list.classify(xs.data() + i * 400);
    }
  }
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() / 5000;
  std::printf("probabilities + classify of a 5 x 500 stump list: %.2f us per scan (checksum %g)\n", us, checksum);
  // Generous bound for loaded or unoptimised builds; the target is <= 10 us in a release build. Under ASan/UBSan
  // (`make sanitize`, -O1 and a check on every access) the same loop runs about 10x slower, and on a loaded 2-core
  // machine it measured 100-164 us: there the bound only catches a pathological slowdown, speed is the release
  // build's test.
#if defined(__SANITIZE_ADDRESS__)
  constexpr double bound_us = 1000.0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
  constexpr double bound_us = 1000.0;
#else
  constexpr double bound_us = 100.0;
#endif
#else
  constexpr double bound_us = 100.0;
#endif
  EXPECT_LT(us, bound_us);
}

}  // namespace
}  // namespace semantic_places
