// Unit tests of the YAML place model file: round trip, corrupt files, feature compatibility.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "semantic_places/core/place_model.h"

namespace semantic_places
{
namespace
{
std::string tempPath(const std::string& name)
{
  return ::testing::TempDir() + "place_model_" + std::to_string(::getpid()) + "_" + name;
}

void writeText(const std::string& path, const std::string& text)
{
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string readText(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A hand-made model: 3 classes, 6 features, stage 0 with a threshold and an interval stump.
PlaceModel handModel()
{
  PlaceModel m;
  m.created_by = "test_place_model";
  m.classes = {"corridor", "doorway", "room"};
  m.feature_set_id = "laser_features";
  m.feature_version = 3;
  m.feature_names = {"area", "perimeter", "gaps", "mean_range", "n_monitors", "compactness"};
  m.feature_config = {{"max_range", 30.0}, {"gap_threshold", 0.1}};
  m.scanner = {{"max_range", "30"}, {"fov", "6.283185307179586"}, {"beams", "360"}};
  m.training = {{"data", "world_a.bag, world_b.bag"}, {"seed", "7"}};
  WeakClassifier t;
  t.feature = 0;
  t.polarity = -1;
  t.theta = 12.25;
  t.alpha = 0.75;
  WeakClassifier iv;
  iv.feature = 4;
  iv.kind = WeakLearnerKind::INTERVAL;
  iv.polarity = 1;
  iv.theta_lo = 0.5;
  iv.theta_hi = 2.5;
  iv.alpha = 0.1 + 0.2;  // not exactly representable in short decimal
  WeakClassifier t2;
  t2.feature = 2;
  t2.polarity = 1;
  t2.theta = 1.0 / 3.0;
  t2.alpha = 1e-300;
  std::vector<DecisionStage> stages(2);
  stages[0].positive = 2;
  stages[0].negatives = {0, 1};
  stages[0].booster = BinaryBooster({t, iv}, 0.8, -0.125);
  stages[1].positive = 0;
  stages[1].negatives = {1};
  stages[1].booster = BinaryBooster({t2});
  m.classifier = DecisionList(m.classes, stages);
  return m;
}

std::string handYaml()
{
  std::string yaml;
  std::string error;
  EXPECT_TRUE(placeModelToYaml(handModel(), &yaml, &error)) << error;
  return yaml;
}

/// Replaces the first occurrence of from in text (the test fails when it is absent).
std::string replaced(std::string text, const std::string& from, const std::string& to)
{
  const std::size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "'" << from << "' not in the model text";
  if (pos != std::string::npos)
  {
    text.replace(pos, from.size(), to);
  }
  return text;
}

TEST(PlaceModel, FileIsHumanReadableYaml)
{
  const std::string yaml = handYaml();
  EXPECT_NE(yaml.find("format: semantic_places/place_model"), std::string::npos);
  EXPECT_NE(yaml.find("format_version: 1"), std::string::npos);
  EXPECT_NE(yaml.find("classes: [corridor, doorway, room]"), std::string::npos);
  EXPECT_NE(yaml.find("order: [room, corridor, doorway]"), std::string::npos);
  EXPECT_NE(yaml.find("{feature: 0, name: area, kind: threshold, polarity: -1, theta: 12.25, alpha: 0.75}"),
            std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("kind: interval, polarity: 1, theta_lo: 0.5, theta_hi: 2.5, alpha: 0.30000000000000004"),
            std::string::npos)
      << yaml;
  EXPECT_NE(yaml.find("calibration: {a: 0.8, b: -0.125}"), std::string::npos);
  EXPECT_NE(yaml.find("count: 6"), std::string::npos);
}

TEST(PlaceModel, HandModelRoundTripKeepsEveryField)
{
  const std::string path = tempPath("hand.yaml");
  std::string error;
  ASSERT_TRUE(savePlaceModel(path, handModel(), &error)) << error;
  PlaceModel m;
  ASSERT_TRUE(loadPlaceModel(path, &m, &error)) << error;
  const PlaceModel h = handModel();
  EXPECT_EQ(m.created_by, h.created_by);
  EXPECT_EQ(m.classes, h.classes);
  EXPECT_EQ(m.feature_set_id, h.feature_set_id);
  EXPECT_EQ(m.feature_version, 3);
  EXPECT_EQ(m.feature_names, h.feature_names);
  EXPECT_EQ(m.feature_config, h.feature_config);
  EXPECT_EQ(m.scanner, h.scanner);
  EXPECT_EQ(m.training, h.training);
  EXPECT_EQ(m.classifier.order(), h.classifier.order());
  const WeakClassifier& iv = m.classifier.stages()[0].booster.stumps()[1];
  EXPECT_EQ(iv.kind, WeakLearnerKind::INTERVAL);
  EXPECT_EQ(iv.alpha, 0.1 + 0.2);
  EXPECT_EQ(m.classifier.stages()[1].booster.stumps()[0].theta, 1.0 / 3.0);
  EXPECT_EQ(m.classifier.stages()[1].booster.stumps()[0].alpha, 1e-300);
  EXPECT_EQ(m.classifier.stages()[0].booster.calibrationB(), -0.125);
  // Saving the loaded model again writes the same text.
  std::string again;
  ASSERT_TRUE(placeModelToYaml(m, &again, &error));
  EXPECT_EQ(again, readText(path));
  std::remove(path.c_str());
}

/// K Gaussian classes with class c shifted along feature c; feature 5 is a small count.
Dataset blobs(std::size_t per_class, std::uint64_t seed)
{
  Dataset d;
  for (int f = 0; f < 6; ++f)
  {
    d.feature_names.push_back("f" + std::to_string(f));
  }
  d.class_names = {"a", "b", "c"};
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g;
  for (std::size_t i = 0; i < per_class; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      float row[6];
      for (int f = 0; f < 5; ++f)
      {
        row[f] = g(rng) + (f == c ? 1.0f : 0.0f);
      }
      row[5] = static_cast<float>((rng() % 3) + static_cast<unsigned>(c == 1 ? 1 : 0));
      d.add(row, c);
    }
  }
  return d;
}

TEST(PlaceModel, TrainedModelReloadsBitIdentical)
{
  const Dataset train = blobs(120, 1);
  DecisionListConfig config;
  config.boosting.max_rounds = 60;
  config.boosting.threads = 1;
  config.boosting.interval_features = {0, 0, 0, 0, 0, 1};
  PlaceModel model;
  model.classes = train.class_names;
  model.feature_set_id = "test";
  model.feature_version = 1;
  model.feature_names = train.feature_names;
  model.classifier = DecisionList::train(train, Dataset(), config);
  const std::string path = tempPath("trained.yaml");
  std::string error;
  ASSERT_TRUE(savePlaceModel(path, model, &error)) << error;
  PlaceModel loaded;
  ASSERT_TRUE(loadPlaceModel(path, &loaded, &error)) << error;

  const Dataset probe = blobs(300, 2);
  std::vector<double> m1(2);
  std::vector<double> m2(2);
  std::vector<double> p1(3);
  std::vector<double> p2(3);
  for (std::size_t i = 0; i < probe.size(); ++i)
  {
    const float* x = probe.row(i);
    model.classifier.margins(x, m1.data());
    loaded.classifier.margins(x, m2.data());
    ASSERT_EQ(std::memcmp(m1.data(), m2.data(), sizeof(double) * 2), 0) << "row " << i;
    model.classifier.probabilities(x, p1.data());
    loaded.classifier.probabilities(x, p2.data());
    ASSERT_EQ(std::memcmp(p1.data(), p2.data(), sizeof(double) * 3), 0) << "row " << i;
    ASSERT_EQ(model.classifier.classify(x), loaded.classifier.classify(x));
  }
  for (std::size_t k = 0; k < 2; ++k)
  {
    const BinaryBooster& a = model.classifier.stages()[k].booster;
    const BinaryBooster& b = loaded.classifier.stages()[k].booster;
    ASSERT_EQ(a.rounds(), b.rounds());
    EXPECT_EQ(a.calibrationA(), b.calibrationA());
    EXPECT_EQ(a.record().selectedValidationError(), b.record().selectedValidationError());
    for (std::size_t t = 0; t < a.rounds(); ++t)
    {
      EXPECT_EQ(std::memcmp(&a.stumps()[t].alpha, &b.stumps()[t].alpha, sizeof(double)), 0);
      EXPECT_EQ(a.stumps()[t].theta, b.stumps()[t].theta);
      EXPECT_EQ(a.stumps()[t].theta_lo, b.stumps()[t].theta_lo);
    }
  }
  std::remove(path.c_str());
}

/// Loads text written to a file and expects failure with the path and `expected` in the message.
void expectRejected(const std::string& name, const std::string& text, const std::string& expected)
{
  const std::string path = tempPath(name);
  writeText(path, text);
  PlaceModel m = handModel();
  m.feature_set_id = "untouched";
  std::string error;
  EXPECT_FALSE(loadPlaceModel(path, &m, &error)) << name;
  EXPECT_NE(error.find(path), std::string::npos) << name << ": " << error;
  EXPECT_NE(error.find(expected), std::string::npos) << name << ": " << error;
  EXPECT_EQ(m.feature_set_id, "untouched") << name << ": the output must stay unchanged";
  std::remove(path.c_str());
}

TEST(PlaceModel, CorruptFilesFailWithMessagesNamingTheFile)
{
  const std::string good = handYaml();
  expectRejected("empty.yaml", "", "empty");
  expectRejected("binary.yaml",
                 std::string("\x7f"
                             "ELF\0\0\x01\x02",
                             8),
                 "not a text");
  expectRejected("not_yaml.yaml", "format: [unclosed\n  - {a: b\n", "not valid YAML");
  expectRejected("scalar.yaml", "just some words\n", "not a YAML mapping");
  expectRejected("list.yaml", "- 1\n- 2\n", "not a YAML mapping");
  expectRejected("format.yaml", replaced(good, "format: semantic_places/place_model", "format: opencv_boost"),
                 "not a place model");
  expectRejected("version.yaml", replaced(good, "format_version: 1", "format_version: 2"), "unsupported version 2");
  expectRejected("version_text.yaml", replaced(good, "format_version: 1", "format_version: one"), "not an integer");
  expectRejected("index.yaml", replaced(good, "{feature: 0, name: area", "{feature: 6, name: area"),
                 "6 is out of range [0, 6)");
  expectRejected("negative_index.yaml", replaced(good, "{feature: 0, name: area", "{feature: -1, name: area"),
                 "out of range");
  expectRejected("count.yaml", replaced(good, "count: 6", "count: 7"), "has 6 names but features.count is 7");
  expectRejected("positive.yaml", replaced(good, "positive: room", "positive: kitchen"), "unknown class 'kitchen'");
  expectRejected("negatives.yaml", replaced(good, "negatives: [corridor, doorway]", "negatives: [doorway, corridor]"),
                 "negatives");
  expectRejected("order.yaml", replaced(good, "order: [room, corridor, doorway]", "order: [room, corridor, room]"),
                 "every class exactly once");
  expectRejected("alpha_nan.yaml", replaced(good, "alpha: 0.75", "alpha: .nan"), "not a finite number");
  expectRejected("alpha_inf.yaml", replaced(good, "alpha: 0.75", "alpha: .inf"), "not a finite number");
  expectRejected("alpha_text.yaml", replaced(good, "alpha: 0.75", "alpha: big"), "not a number");
  expectRejected("alpha_negative.yaml", replaced(good, "alpha: 0.75", "alpha: -0.75"), "must be >= 0");
  expectRejected("polarity.yaml", replaced(good, "polarity: -1", "polarity: 0"), "not +1 or -1");
  expectRejected("kind.yaml", replaced(good, "kind: threshold", "kind: banana"), "neither 'threshold'");
  expectRejected("interval.yaml", replaced(good, "theta_lo: 0.5", "theta_lo: 3.5"), "theta_lo must be < theta_hi");
  expectRejected("theta_missing.yaml", replaced(good, "theta: 12.25, ", ""), "theta: missing");
  expectRejected("rounds.yaml", replaced(good, "rounds: 2", "rounds: 3"), "does not match the 2 stumps");
  expectRejected("calibration.yaml", replaced(good, "a: 0.8", "a: 0"), "must be > 0");
  expectRejected("name.yaml", replaced(good, "name: area", "name: volume"), "'volume' but feature 0 is 'area'");
  expectRejected("classes.yaml",
                 replaced(good, "classes: [corridor, doorway, room]", "classes: [corridor, corridor, room]"),
                 "listed twice");
  expectRejected("stages_missing.yaml", good.substr(0, good.find("  stages:")), "decision_list.stages: missing");
  expectRejected("duplicate_key.yaml", replaced(good, "  beams: 360", "  beams: 360\n  beams: 180"), "duplicate key");
  {
    const std::size_t begin = good.find("{feature: 2");
    const std::size_t end = good.find('}', begin);
    std::string text = good;
    text.replace(begin, end - begin + 1, "7");
    expectRejected("stump_scalar.yaml", text, "stumps[0] (line 46): must be a mapping");
  }
  // Missing file.
  PlaceModel m;
  std::string error;
  const std::string missing = tempPath("does_not_exist.yaml");
  EXPECT_FALSE(loadPlaceModel(missing, &m, &error));
  EXPECT_NE(error.find(missing), std::string::npos);
  EXPECT_NE(error.find("cannot open"), std::string::npos);
}

TEST(PlaceModel, EveryTruncationIsRejected)
{
  const std::string good = handYaml();
  // Cut after every line but the last: each prefix misses something required (or mismatches rounds / stages).
  std::size_t cuts = 0;
  for (std::size_t pos = good.find('\n'); pos != std::string::npos && pos + 1 < good.size();
       pos = good.find('\n', pos + 1))
  {
    PlaceModel m;
    std::string error;
    EXPECT_FALSE(placeModelFromYaml(good.substr(0, pos + 1), "cut.yaml", &m, &error)) << "cut at " << pos;
    EXPECT_EQ(error.rfind("cut.yaml: ", 0), 0u) << error;
    ++cuts;
  }
  EXPECT_GT(cuts, 20u);
  // And in the middle of lines.
  for (std::size_t pos = 1; pos + 2 < good.size(); pos += 13)
  {
    PlaceModel m;
    std::string error;
    EXPECT_FALSE(placeModelFromYaml(good.substr(0, pos), "cut.yaml", &m, &error)) << "cut at " << pos;
  }
}

TEST(PlaceModel, SaveRefusesInconsistentModelsAndBadPaths)
{
  std::string error;
  PlaceModel m = handModel();
  m.classes = {"corridor", "room", "doorway"};
  const std::string path = tempPath("refused.yaml");
  EXPECT_FALSE(savePlaceModel(path, m, &error));
  EXPECT_NE(error.find(path), std::string::npos);
  EXPECT_NE(error.find("classes differ"), std::string::npos);
  EXPECT_FALSE(std::ifstream(path).good()) << "nothing may be written";
  m = handModel();
  m.feature_names.resize(3);  // stage 0 uses feature 4
  EXPECT_FALSE(savePlaceModel(path, m, &error));
  EXPECT_NE(error.find("uses feature 4"), std::string::npos) << error;
  m = handModel();
  m.scanner.emplace_back("fov", "1.0");
  EXPECT_FALSE(savePlaceModel(path, m, &error));
  EXPECT_NE(error.find("repeated"), std::string::npos) << error;
  EXPECT_FALSE(savePlaceModel(path, PlaceModel(), &error));
  const std::string bad_dir = tempPath("no_such_dir") + "/model.yaml";
  EXPECT_FALSE(savePlaceModel(bad_dir, handModel(), &error));
  EXPECT_NE(error.find(bad_dir), std::string::npos) << error;
}

TEST(PlaceModel, SaveReplacesAnExistingFile)
{
  const std::string path = tempPath("replace.yaml");
  writeText(path, "old contents\n");
  std::string error;
  ASSERT_TRUE(savePlaceModel(path, handModel(), &error)) << error;
  EXPECT_EQ(readText(path), handYaml());
  std::remove(path.c_str());
}

TEST(PlaceModel, FeatureCompatibilityNamesTheMismatch)
{
  const PlaceModel m = handModel();
  std::string error;
  EXPECT_TRUE(checkFeatureCompatibility(m, "laser_features", m.feature_names, &error)) << error;
  EXPECT_FALSE(checkFeatureCompatibility(m, "vision_features", m.feature_names, &error));
  EXPECT_NE(error.find("'laser_features'"), std::string::npos);
  std::vector<std::string> fewer(m.feature_names.begin(), m.feature_names.end() - 1);
  EXPECT_FALSE(checkFeatureCompatibility(m, "laser_features", fewer, &error));
  EXPECT_NE(error.find("expects 6 features"), std::string::npos);
  std::vector<std::string> renamed = m.feature_names;
  renamed[3] = "median_range";
  EXPECT_FALSE(checkFeatureCompatibility(m, "laser_features", renamed, &error));
  EXPECT_NE(error.find("feature 3 is 'mean_range' in the model but 'median_range'"), std::string::npos) << error;
}

}  // namespace
}  // namespace semantic_places
