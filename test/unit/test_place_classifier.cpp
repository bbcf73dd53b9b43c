// The run-time classifier: scanner section round trip, refusing models whose features this build does not extract,
// and classification of raw scans through the model's beam rules.
#include <gtest/gtest.h>
#include <semantic_places/core/place_classifier.h>

#include <cmath>
#include <fstream>

#include "semantic_places/core/decision_list.h"

namespace semantic_places
{
namespace
{
// A 360-degree scan of a slightly irregular round room of radius r (phase varies the wall ripple).
LaserScan roomScan(float r, int phase)
{
  LaserScan s;
  s.angle_min = -M_PI;
  s.angle_increment = 2 * M_PI / 90;
  s.range_min = 0.05;
  s.range_max = 30.0;
  for (int b = 0; b < 90; ++b)
  {
    s.ranges.push_back(r * (1.0f + 0.1f * std::sin(0.3f * static_cast<float>(b + phase))));
  }
  return s;
}

// A tiny but real model: two classes separated by the mean beam length (small room vs large hall).
PlaceModel trainTinyModel()
{
  LaserFeatureExtractor extractor;
  Dataset data;
  data.feature_names = extractor.names();
  data.class_names = {"small", "large"};
  std::vector<float> x(extractor.size());
  std::string err;
  for (int i = 0; i < 80; ++i)
  {
    const bool large = i % 2 == 1;
    const LaserScan s = roomScan((large ? 8.0f : 1.5f) + 0.05f * static_cast<float>(i % 7), i);
    EXPECT_TRUE(extractor.extract(s, ScanPolicy(), x.data(), &err)) << err;
    data.add(x.data(), large ? 1 : 0);
  }
  DecisionListConfig config;
  config.boosting.max_rounds = 10;
  config.boosting.threads = 1;
  config.boosting.progress_every = 0;
  PlaceModel model;
  model.classifier = DecisionList::train(data, Dataset(), config);
  model.classes = model.classifier.classes();
  model.feature_set_id = extractor.featureSetId();
  model.feature_version = LaserFeatureExtractor::VERSION;
  model.feature_names = extractor.names();
  model.feature_config = extractor.config().toKeyValues();
  ScanSimulatorConfig sensor;
  sensor.fov = 2 * M_PI;
  sensor.beams = 90;
  sensor.max_range = 12.0;
  model.scanner = scannerToModel(sensor, 0.25);
  return model;
}

TEST(PlaceClassifier, ScannerSectionRoundTrips)
{
  ScanSimulatorConfig sensor;
  sensor.fov = M_PI;
  sensor.beams = 181;
  sensor.max_range = 8.5;
  sensor.range_noise_sigma = 0.02;
  ScanSimulatorConfig back;
  double radius = 0.0;
  std::string err;
  ASSERT_TRUE(scannerFromModel(scannerToModel(sensor, 0.3), &back, &radius, &err)) << err;
  EXPECT_DOUBLE_EQ(back.fov, M_PI);
  EXPECT_EQ(back.beams, 181);
  EXPECT_DOUBLE_EQ(back.max_range, 8.5);
  EXPECT_DOUBLE_EQ(back.range_noise_sigma, 0.02);
  EXPECT_DOUBLE_EQ(back.effectiveAngleMin(), sensor.effectiveAngleMin());
  EXPECT_DOUBLE_EQ(radius, 0.3);
}

TEST(PlaceClassifier, BadScannerValueIsNamed)
{
  ScanSimulatorConfig sensor;
  double radius = 0.0;
  std::string err;
  EXPECT_FALSE(scannerFromModel({{"max_range", "far"}}, &sensor, &radius, &err));
  EXPECT_NE(err.find("scanner.max_range"), std::string::npos) << err;
}

TEST(PlaceClassifier, ClassifiesRawScansWithTheModelsMaxRange)
{
  PlaceClassifier clf;
  std::string err;
  ASSERT_TRUE(PlaceClassifier::fromModel(trainTinyModel(), &clf, &err)) << err;
  EXPECT_DOUBLE_EQ(clf.policy().max_range, 12.0);
  EXPECT_DOUBLE_EQ(clf.robotRadius(), 0.25);
  LaserScan s = roomScan(1.6f, 1000);
  PlaceEstimate est;
  ASSERT_TRUE(clf.classify(s, &est, &err)) << err;
  EXPECT_EQ(clf.classes()[static_cast<std::size_t>(est.label)], "small");
  ASSERT_EQ(est.probabilities.size(), 2u);
  EXPECT_NEAR(est.probabilities[0] + est.probabilities[1], 1.0, 1e-9);
  EXPECT_GT(est.probabilities[static_cast<std::size_t>(est.label)], 0.5);
  s = roomScan(8.2f, 1001);
  ASSERT_TRUE(clf.classify(s, &est, &err)) << err;
  EXPECT_EQ(clf.classes()[static_cast<std::size_t>(est.label)], "large");
  s.ranges.assign(90, std::nanf(""));
  EXPECT_FALSE(clf.classify(s, &est, &err)) << "a scan without a valid beam has no class";
}

TEST(PlaceClassifier, RefusesAModelOfAnotherFeatureSet)
{
  PlaceModel model = trainTinyModel();
  model.feature_set_id = "mozos_bp/v0/deadbeef";
  PlaceClassifier clf;
  std::string err;
  EXPECT_FALSE(PlaceClassifier::fromModel(model, &clf, &err));
  EXPECT_FALSE(err.empty());

  model = trainTinyModel();
  model.feature_version = LaserFeatureExtractor::VERSION + 1;
  EXPECT_FALSE(PlaceClassifier::fromModel(model, &clf, &err));
  EXPECT_NE(err.find("retrain"), std::string::npos) << err;
}

TEST(PlaceClassifier, LoadErrorsNameTheFile)
{
  const std::string path = testing::TempDir() + "place_classifier_truncated.yaml";
  std::string yaml, err;
  ASSERT_TRUE(placeModelToYaml(trainTinyModel(), &yaml, &err)) << err;
  std::ofstream(path) << yaml.substr(0, yaml.size() / 2);
  PlaceClassifier clf;
  EXPECT_FALSE(PlaceClassifier::load(path, &clf, &err));
  EXPECT_NE(err.find(path), std::string::npos) << err;

  ASSERT_TRUE(savePlaceModel(path, trainTinyModel(), &err)) << err;
  EXPECT_TRUE(PlaceClassifier::load(path, &clf, &err)) << err;
  std::remove(path.c_str());
}

}  // namespace
}  // namespace semantic_places
