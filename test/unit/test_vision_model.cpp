// Laser + vision place models (Rottmann et al. 2005: object counts of a panorama as extra features): the model file
// records the vision types, a reloaded model classifies with the counts, laser-only models are unchanged.
#include <gtest/gtest.h>
#include <semantic_places/core/place_classifier.h>

#include <cmath>

#include "semantic_places/core/decision_list.h"
#include "semantic_places/core/place_model.h"

namespace semantic_places
{
namespace
{
LaserScan roundRoom(float r)
{
  LaserScan s;
  s.angle_min = -M_PI;
  s.angle_increment = 2 * M_PI / 90;
  s.range_min = 0.05;
  s.range_max = 30.0;
  for (int b = 0; b < 90; ++b)
  {
    s.ranges.push_back(r * (1.0f + 0.1f * std::sin(0.3f * static_cast<float>(b))));
  }
  return s;
}

// Two classes that a laser cannot tell apart (same room) and one vision stump: lab when 2 or more monitors.
PlaceModel visionModel()
{
  LaserFeatureExtractor extractor;
  PlaceModel model;
  model.feature_set_id = extractor.featureSetId();
  model.feature_version = LaserFeatureExtractor::VERSION;
  model.feature_names = extractor.names();
  model.feature_config = extractor.config().toKeyValues();
  model.vision_types = {"monitor", "coffee_machine"};
  model.feature_names.push_back(visionFeatureName("monitor"));
  model.feature_names.push_back(visionFeatureName("coffee_machine"));
  WeakClassifier w;
  w.feature = static_cast<int>(extractor.size());  // vision_count_monitor
  w.kind = WeakLearnerKind::INTERVAL;              // Eq. 2: +1 inside (1.5, 100)
  w.polarity = 1;
  w.theta_lo = 1.5;
  w.theta_hi = 100.0;
  w.alpha = 1.0;
  DecisionStage stage;
  stage.positive = 0;
  stage.negatives = {1};
  stage.booster = BinaryBooster({w});
  model.classifier = DecisionList({"lab", "office"}, {stage});
  model.classes = model.classifier.classes();
  ScanSimulatorConfig sensor;
  sensor.fov = 2 * M_PI;
  sensor.beams = 90;
  model.scanner = scannerToModel(sensor, 0.25);
  return model;
}

TEST(VisionModel, RoundTripsTheVisionTypes)
{
  std::string yaml;
  std::string err;
  ASSERT_TRUE(placeModelToYaml(visionModel(), &yaml, &err)) << err;
  EXPECT_NE(yaml.find("vision:"), std::string::npos);
  PlaceModel back;
  ASSERT_TRUE(placeModelFromYaml(yaml, "<mem>", &back, &err)) << err;
  EXPECT_EQ(back.vision_types, (std::vector<std::string>{"monitor", "coffee_machine"}));
  EXPECT_EQ(back.feature_names.back(), "vision_count_coffee_machine");
}

TEST(VisionModel, LaserOnlyModelsHaveNoVisionSection)
{
  PlaceModel m = visionModel();
  m.vision_types.clear();
  std::string yaml;
  std::string err;
  ASSERT_TRUE(placeModelToYaml(m, &yaml, &err)) << err;
  EXPECT_EQ(yaml.find("vision:"), std::string::npos);
  PlaceModel back;
  ASSERT_TRUE(placeModelFromYaml(yaml, "<mem>", &back, &err)) << err;
  EXPECT_TRUE(back.vision_types.empty());
}

TEST(VisionModel, RefusesVisionTypesThatDoNotMatchTheFeatureNames)
{
  PlaceModel m = visionModel();
  m.vision_types = {"coffee_machine", "monitor"};  // wrong order
  std::string yaml;
  std::string err;
  EXPECT_FALSE(placeModelToYaml(m, &yaml, &err));
  EXPECT_NE(err.find("vision"), std::string::npos) << err;

  ASSERT_TRUE(placeModelToYaml(visionModel(), &yaml, &err)) << err;
  const std::string bad_yaml = yaml.replace(yaml.find("[monitor, coffee_machine]"), 25, "[monitor, sink]");
  PlaceModel back;
  EXPECT_FALSE(placeModelFromYaml(bad_yaml, "m.yaml", &back, &err));
  EXPECT_NE(err.find("m.yaml"), std::string::npos) << err;
  EXPECT_NE(err.find("vision_count_sink"), std::string::npos) << err;
}

TEST(VisionModel, ClassifiesWithTheVisionCounts)
{
  PlaceClassifier clf;
  std::string err;
  ASSERT_TRUE(PlaceClassifier::fromModel(visionModel(), &clf, &err)) << err;
  EXPECT_TRUE(clf.usesVision());
  const LaserScan scan = roundRoom(2.0f);
  PlaceEstimate est;
  EXPECT_FALSE(clf.classify(scan, &est, &err)) << "a vision model needs the counts";
  EXPECT_NE(err.find("vision"), std::string::npos);
  ASSERT_TRUE(clf.classify(scan, {3.0f, 0.0f}, &est, &err)) << err;
  EXPECT_EQ(clf.classes()[static_cast<std::size_t>(est.label)], "lab");
  ASSERT_TRUE(clf.classify(scan, {1.0f, 0.0f}, &est, &err)) << err;
  EXPECT_EQ(clf.classes()[static_cast<std::size_t>(est.label)], "office");
  EXPECT_FALSE(clf.classify(scan, {1.0f}, &est, &err)) << "wrong count size";
}

TEST(VisionModel, LaserOnlyClassifierStillRefusesExtraFeatures)
{
  PlaceModel m = visionModel();
  m.vision_types.clear();  // names end with vision counts but the model does not say so
  PlaceClassifier clf;
  std::string err;
  EXPECT_FALSE(PlaceClassifier::fromModel(m, &clf, &err));
}

}  // namespace
}  // namespace semantic_places
