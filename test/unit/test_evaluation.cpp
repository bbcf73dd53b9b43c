#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "semantic_places/core/evaluation.h"

namespace sp = semantic_places;

namespace
{
/// truth \ predicted:  corridor doorway room
///   corridor              5       1      0
///   doorway               2       3      1
///   room                  0       0      4
sp::ConfusionMatrix handMatrix()
{
  sp::ConfusionMatrix m({"corridor", "doorway", "room"});
  EXPECT_TRUE(m.add(0, 0, 5));
  EXPECT_TRUE(m.add(0, 1));
  EXPECT_TRUE(m.add(1, 0, 2));
  EXPECT_TRUE(m.add(1, 1, 3));
  EXPECT_TRUE(m.add(1, 2));
  EXPECT_TRUE(m.add("room", "room"));
  EXPECT_TRUE(m.add(2, 2, 3));
  return m;
}
}  // namespace

TEST(Evaluation, MetricsMatchAHandComputedMatrix)
{
  const sp::ConfusionMatrix m = handMatrix();
  EXPECT_EQ(m.total(), 16u);
  EXPECT_DOUBLE_EQ(m.accuracy(), 12.0 / 16.0);
  EXPECT_EQ(m.support(1), 6u);
  EXPECT_EQ(m.predictedCount(0), 7u);
  EXPECT_DOUBLE_EQ(m.precision(0), 5.0 / 7.0);
  EXPECT_DOUBLE_EQ(m.precision(1), 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(m.precision(2), 4.0 / 5.0);
  EXPECT_DOUBLE_EQ(m.recall(0), 5.0 / 6.0);
  EXPECT_DOUBLE_EQ(m.recall(1), 0.5);
  EXPECT_DOUBLE_EQ(m.recall(2), 1.0);
  // F1 = 2 TP / (2 TP + FP + FN): 10/13, 6/10, 8/9.
  EXPECT_DOUBLE_EQ(m.f1(0), 10.0 / 13.0);
  EXPECT_DOUBLE_EQ(m.f1(1), 0.6);
  EXPECT_DOUBLE_EQ(m.f1(2), 8.0 / 9.0);
  EXPECT_NEAR(m.f1(0), 2 * m.precision(0) * m.recall(0) / (m.precision(0) + m.recall(0)), 1e-15);
  EXPECT_DOUBLE_EQ(m.macroF1(), (10.0 / 13.0 + 0.6 + 8.0 / 9.0) / 3.0);
  EXPECT_DOUBLE_EQ(m.macroRecall(), (5.0 / 6.0 + 0.5 + 1.0) / 3.0);
}

TEST(Evaluation, UndefinedMetricsAreNaNAndOutOfRangeIsRejected)
{
  sp::ConfusionMatrix m({"corridor", "doorway", "stairs"});
  EXPECT_TRUE(std::isnan(m.accuracy()));
  m.add(0, 0, 3);
  m.add(1, 0, 1);  // doorway occurs but is never predicted: precision undefined, recall 0, F1 0
  EXPECT_TRUE(std::isnan(m.precision(1)));
  EXPECT_DOUBLE_EQ(m.recall(1), 0.0);
  EXPECT_DOUBLE_EQ(m.f1(1), 0.0);
  EXPECT_TRUE(std::isnan(m.precision(2)));  // stairs neither occurs nor is predicted
  EXPECT_TRUE(std::isnan(m.recall(2)));
  EXPECT_TRUE(std::isnan(m.f1(2)));
  EXPECT_DOUBLE_EQ(m.macroPrecision(), 0.75);  // only corridor's 3/4 is defined
  EXPECT_FALSE(m.add(3, 0));
  EXPECT_FALSE(m.add(0, -1));
  EXPECT_FALSE(m.add("corridor", "kitchen"));
  EXPECT_EQ(m.skippedUnknownClass(), 1u);
  EXPECT_EQ(m.total(), 4u);
}

TEST(Evaluation, JsonHasTheDocumentedKeys)
{
  sp::ConfusionMatrix m = handMatrix();
  m.addSkippedUnlabelled(84);
  m.addSkippedUnknownClass(2);
  const nlohmann::json j = nlohmann::json::parse(sp::toJson(m));
  EXPECT_DOUBLE_EQ(j.at("accuracy").get<double>(), 0.75);
  EXPECT_EQ(j.at("n").get<int>(), 16);
  EXPECT_EQ(j.at("classes"), nlohmann::json({"corridor", "doorway", "room"}));
  EXPECT_DOUBLE_EQ(j.at("per_class").at("doorway").at("recall").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j.at("per_class").at("corridor").at("precision").get<double>(), 5.0 / 7.0);
  EXPECT_DOUBLE_EQ(j.at("per_class").at("room").at("f1").get<double>(), 8.0 / 9.0);
  EXPECT_EQ(j.at("per_class").at("doorway").at("support").get<int>(), 6);
  EXPECT_EQ(j.at("confusion"), nlohmann::json::parse("[[5,1,0],[2,3,1],[0,0,4]]"));
  EXPECT_EQ(j.at("skipped").at("unlabelled").get<int>(), 84);
  EXPECT_EQ(j.at("skipped").at("unknown_class").get<int>(), 2);
  EXPECT_TRUE(j.contains("macro"));
  // Undefined values are null, and a one-line form exists.
  sp::ConfusionMatrix empty({"a"});
  const nlohmann::json e = nlohmann::json::parse(sp::toJson(empty, -1));
  EXPECT_TRUE(e.at("accuracy").is_null());
  EXPECT_TRUE(e.at("per_class").at("a").at("precision").is_null());
  EXPECT_EQ(sp::toJson(empty, -1).find('\n'), std::string::npos);
}

TEST(Evaluation, TableShowsMetricsAndMatrix)
{
  sp::ConfusionMatrix m = handMatrix();
  m.addSkippedUnlabelled(3);
  const std::string table = sp::formatTable(m);
  EXPECT_NE(table.find("accuracy 0.7500 (n = 16; skipped: 3 unlabelled, 0 unknown class)"), std::string::npos) << table;
  EXPECT_NE(table.find("doorway       0.750     0.500     0.600         6"), std::string::npos) << table;
  EXPECT_NE(table.find("rows truth, columns predicted"), std::string::npos);
  std::ostringstream out;
  sp::printTable(m, out);
  EXPECT_EQ(out.str(), table);
}

TEST(Evaluation, MergeAddsCountsOfTheSameClasses)
{
  sp::ConfusionMatrix a = handMatrix();
  const sp::ConfusionMatrix b = handMatrix();
  ASSERT_TRUE(a.merge(b));
  EXPECT_EQ(a.total(), 32u);
  EXPECT_EQ(a.count(1, 0), 4u);
  EXPECT_FALSE(a.merge(sp::ConfusionMatrix({"x"})));
}

TEST(Evaluation, McNemarMatchesHandComputedValues)
{
  // b = 10, c = 2: corrected chi^2 = (|10 - 2| - 1)^2 / 12 = 49 / 12, p = erfc(sqrt(49 / 24)) = 0.0433081.
  sp::SignificanceTest r = sp::mcNemarTest(10, 2);
  EXPECT_DOUBLE_EQ(r.statistic, 49.0 / 12.0);
  EXPECT_NEAR(r.p_value, 0.04330814281079198, 1e-12);
  EXPECT_DOUBLE_EQ(r.dof, 1.0);
  EXPECT_TRUE(r.valid);
  // Uncorrected: 64 / 12, p = 0.0209213.
  r = sp::mcNemarTest(10, 2, false);
  EXPECT_DOUBLE_EQ(r.statistic, 64.0 / 12.0);
  EXPECT_NEAR(r.p_value, 0.020921335337794028, 1e-12);
  // Exact: 2 (C(12,0) + C(12,1) + C(12,2)) / 2^12 = 158 / 4096.
  r = sp::mcNemarExactTest(10, 2);
  EXPECT_NEAR(r.p_value, 158.0 / 4096.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.statistic, 2.0);
  EXPECT_DOUBLE_EQ(sp::mcNemarExactTest(2, 10).p_value, r.p_value);
  EXPECT_DOUBLE_EQ(sp::mcNemarExactTest(5, 5).p_value, 1.0);
  // No discordant pairs: nothing to test.
  EXPECT_DOUBLE_EQ(sp::mcNemarTest(0, 0).p_value, 1.0);
  EXPECT_DOUBLE_EQ(sp::mcNemarTest(3, 2).statistic, 0.0);  // |b - c| - 1 = 0
  // From per-example correctness: A right / B wrong twice, the reverse once.
  const std::vector<uint8_t> a = {1, 1, 1, 0, 0, 1};
  const std::vector<uint8_t> b = {1, 0, 0, 1, 0, 1};
  r = sp::mcNemarTest(a, b, false);
  EXPECT_DOUBLE_EQ(r.statistic, 1.0 / 3.0);
  EXPECT_FALSE(sp::mcNemarTest(a, std::vector<uint8_t>(2, 1)).valid);
}

TEST(Evaluation, StudentTDistributionTails)
{
  // Closed forms: dof 1 (Cauchy) P(|T| > 1) = 1/2; dof 2: 1 - t / sqrt(2 + t^2).
  EXPECT_NEAR(sp::studentTwoSidedP(1.0, 1.0), 0.5, 1e-12);
  EXPECT_NEAR(sp::studentTwoSidedP(2.0, 2.0), 1.0 - 2.0 / std::sqrt(6.0), 1e-12);
  // Table values: t_{0.975, 10} = 2.228138852, t_{0.995, 10} = 3.169272673.
  EXPECT_NEAR(sp::studentTwoSidedP(2.228138851986, 10.0), 0.05, 1e-9);
  EXPECT_NEAR(sp::studentTwoSidedP(-3.169272672617, 10.0), 0.01, 1e-9);
  EXPECT_DOUBLE_EQ(sp::studentTwoSidedP(0.0, 5.0), 1.0);
  EXPECT_NEAR(sp::studentTwoSidedP(1.959963984540054, 1e7), 0.05, 1e-6);  // tends to the normal
  EXPECT_NEAR(sp::chiSquare1UpperP(3.841458820694124), 0.05, 1e-12);
  // I_x(1, 1) = x, I_x(a, 1) = x^a, I_{1/2}(a, a) = 1/2.
  EXPECT_NEAR(sp::regularizedIncompleteBeta(1.0, 1.0, 0.3), 0.3, 1e-14);
  EXPECT_NEAR(sp::regularizedIncompleteBeta(3.0, 1.0, 0.7), 0.343, 1e-14);
  EXPECT_NEAR(sp::regularizedIncompleteBeta(40.0, 40.0, 0.5), 0.5, 1e-12);
}

TEST(Evaluation, TwoSampleTTestsMatchHandComputedValues)
{
  // Student (pooled), the test Rottmann et al. report: a = {1, 3}, b = {4, 6}: means 2 and 5, variances 2,
  // pooled 2, se = sqrt(2 (1/2 + 1/2)) = sqrt 2, t = -3 / sqrt 2, dof 2, p = 1 - |t| / sqrt(2 + t^2).
  sp::SignificanceTest r = sp::studentTTest({1.0, 3.0}, {4.0, 6.0});
  EXPECT_NEAR(r.statistic, -3.0 / std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(r.dof, 2.0);
  EXPECT_NEAR(r.p_value, 0.1679497056621564, 1e-12);
  EXPECT_TRUE(r.valid);
  // Welch: a = {1, 3} (var 2), b = {2, 6, 10} (var 16): t = -4 / sqrt(1 + 16/3) = -1.5894388,
  // dof = (19/3)^2 / (1 + (16/3)^2 / 2) = 2.6350365; p = 0.2224540 by Simpson integration of the t density.
  r = sp::welchTTest({1.0, 3.0}, {2.0, 6.0, 10.0});
  EXPECT_NEAR(r.statistic, -1.5894388284780527, 1e-12);
  EXPECT_NEAR(r.dof, 2.6350364963503647, 1e-12);
  EXPECT_NEAR(r.p_value, 0.22245403656630103, 1e-8);
  // Paired: d = {1, 0, 2, 3}: mean 1.5, sd sqrt(5/3), t = 2.3237900, dof 3;
  // p = 1 - (2/pi)(atan(t/sqrt 3) + (t/sqrt 3) / (1 + t^2/3)) = 0.1027281.
  r = sp::pairedTTest({5.0, 6.0, 7.0, 8.0}, {4.0, 6.0, 5.0, 5.0});
  EXPECT_NEAR(r.statistic, 2.32379000772445, 1e-12);
  EXPECT_DOUBLE_EQ(r.dof, 3.0);
  EXPECT_NEAR(r.p_value, 0.10272807885839885, 1e-12);
  // Degenerate inputs are flagged, not given a fake p.
  EXPECT_FALSE(sp::studentTTest({1.0}, {2.0}).valid);
  EXPECT_FALSE(sp::studentTTest({1.0, 1.0}, {1.0, 1.0}).valid);
  EXPECT_FALSE(sp::welchTTest({1.0}, {2.0, 3.0}).valid);
  EXPECT_FALSE(sp::pairedTTest({1.0, 2.0}, {1.0}).valid);
  EXPECT_FALSE(sp::pairedTTest({1.0, 2.0}, {0.0, 1.0}).valid);  // constant differences
}
