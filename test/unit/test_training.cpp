// The dataset builders that feed the trainer: labelled maps through the simulator, and labelled sequences.
#include <gtest/gtest.h>
#include <semantic_places/core/training.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <random>
#include <string>

#include "semantic_places/core/labelled_map.h"

namespace semantic_places
{
namespace
{
// A 12 x 6 m building at 0.05 m: a 2 m wide corridor along the bottom (class 1), a room above (class 4, office)
// joined by a 1 m doorway (class 2).
std::string writeTestMap(const std::string& dir)
{
  const int w = 240, h = 120;
  cv::Mat states(h, w, CV_8UC1, cv::Scalar(static_cast<int>(CellState::OCCUPIED)));
  cv::Mat labels(h, w, CV_8UC1, cv::Scalar(0));
  // Rows count from the top: the corridor is at the bottom (rows 80..118), the room at the top (rows 2..70).
  states(cv::Rect(2, 80, 236, 38)).setTo(static_cast<int>(CellState::FREE));
  labels(cv::Rect(2, 80, 236, 38)).setTo(1);
  states(cv::Rect(2, 2, 236, 70)).setTo(static_cast<int>(CellState::FREE));
  labels(cv::Rect(2, 2, 236, 70)).setTo(4);
  states(cv::Rect(110, 72, 20, 8)).setTo(static_cast<int>(CellState::FREE));
  labels(cv::Rect(110, 66, 20, 20)).setTo(2);
  LabelledMap map;
  std::string err;
  EXPECT_TRUE(LabelledMap::create(states, labels, 0.05, 0.0, 0.0, 0.0, {{1, "corridor"}, {2, "doorway"}, {4, "office"}},
                                  &map, &err))
      << err;
  EXPECT_TRUE(map.save(dir, &err)) << err;
  return dir + "/map.yaml";
}

LabelledMap makeTestMap()
{
  LabelledMap map;
  std::string err;
  const std::string path = writeTestMap(testing::TempDir() + "training_aug");
  EXPECT_TRUE(LabelledMap::load(path, &map, &err)) << err;
  return map;
}

int countState(const cv::Mat& states, CellState s)
{
  return cv::countNonZero(states == static_cast<int>(s));
}

TEST(Training, AugmentationIsOffByDefault)
{
  const AugmentationOptions aug;
  EXPECT_EQ(aug.clutter_density, 0.0);
  EXPECT_EQ(aug.dropout, 0.0);
  EXPECT_EQ(aug.clutter_realisations, 1);
  EXPECT_EQ(aug.clutter_classes, (std::vector<std::string>{"room"}));
  std::string err;
  EXPECT_TRUE(aug.validate(&err)) << err;
  EXPECT_EQ(MapSamplingSettings().augmentation.clutter_density, 0.0);
}

TEST(Training, AugmentationValidateRejectsOutOfRangeValues)
{
  std::string err;
  AugmentationOptions a;
  a.clutter_density = -0.1;
  EXPECT_FALSE(a.validate(&err));
  a = AugmentationOptions();
  a.clutter_min_size = 0.7;  // above max 0.6
  EXPECT_FALSE(a.validate(&err));
  a = AugmentationOptions();
  a.clutter_min_size = 0.0;
  EXPECT_FALSE(a.validate(&err));
  a = AugmentationOptions();
  a.dropout = 1.0;
  EXPECT_FALSE(a.validate(&err));
  a = AugmentationOptions();
  a.clutter_realisations = 0;
  EXPECT_FALSE(a.validate(&err));
}

TEST(Training, AddClutterBlocksOnlyFreeCellsOfTheAllowedClasses)
{
  const LabelledMap map = makeTestMap();
  AugmentationOptions aug;
  aug.clutter_density = 1.0;  // per m^2
  std::mt19937_64 rng(3);
  LabelledMap out;
  std::size_t placed = 0;
  std::string err;
  ASSERT_TRUE(addClutter(map, {4}, aug, &rng, &out, &placed, &err)) << err;
  // The room has 236 x 70 free cells of 0.05 m: 41.3 m^2, so round(1.0 * 41.3) = 41 obstacles.
  EXPECT_EQ(placed, 41u);
  const cv::Mat changed = map.states() != out.states();
  const int n_changed = cv::countNonZero(changed);
  // Each obstacle covers at least one cell (>= 0.1 m = 2 cells a side) and at most a 0.6 x 0.6 m square turned
  // by 45 degrees: (0.6 * sqrt(2) / 0.05 + 2)^2 < 300 cells.
  EXPECT_GT(n_changed, 41);
  EXPECT_LT(n_changed, 41 * 300);
  for (int r = 0; r < map.height(); ++r)
  {
    for (int c = 0; c < map.width(); ++c)
    {
      if (changed.at<uint8_t>(r, c))
      {
        ASSERT_EQ(map.classId(c, r), 4) << "clutter outside the room at " << c << "," << r;
        ASSERT_EQ(map.state(c, r), CellState::FREE);
        ASSERT_EQ(out.state(c, r), CellState::OCCUPIED);
      }
    }
  }
  EXPECT_EQ(countState(out.states(), CellState::OCCUPIED), countState(map.states(), CellState::OCCUPIED) + n_changed);
  EXPECT_EQ(cv::countNonZero(map.labels() != out.labels()), 0) << "labels are unchanged";
  EXPECT_EQ(out.resolution(), map.resolution());
  EXPECT_EQ(out.classes(), map.classes());
}

TEST(Training, AddClutterIsDeterministicAndOffAtZeroDensity)
{
  const LabelledMap map = makeTestMap();
  AugmentationOptions aug;
  aug.clutter_density = 0.5;
  LabelledMap a, b, c, none;
  std::string err;
  std::mt19937_64 rng_a(5), rng_b(5), rng_c(6), rng_n(5);
  ASSERT_TRUE(addClutter(map, {1, 4}, aug, &rng_a, &a, nullptr, &err)) << err;
  ASSERT_TRUE(addClutter(map, {1, 4}, aug, &rng_b, &b, nullptr, &err)) << err;
  ASSERT_TRUE(addClutter(map, {1, 4}, aug, &rng_c, &c, nullptr, &err)) << err;
  EXPECT_EQ(cv::countNonZero(a.states() != b.states()), 0);
  EXPECT_GT(cv::countNonZero(a.states() != c.states()), 0);
  // The corridor (class 1) gets clutter too when listed; the doorway (2) never when not listed.
  bool corridor_hit = false;
  for (int r = 80; r < 118; ++r)
  {
    for (int col = 2; col < 238; ++col)
    {
      corridor_hit = corridor_hit || (map.classId(col, r) == 1 && a.state(col, r) == CellState::OCCUPIED);
    }
  }
  EXPECT_TRUE(corridor_hit);
  for (int r = 72; r < 80; ++r)
  {
    for (int col = 110; col < 130; ++col)
    {
      EXPECT_EQ(a.state(col, r), CellState::FREE);
    }
  }
  aug.clutter_density = 0.0;
  std::size_t placed = 7;
  ASSERT_TRUE(addClutter(map, {4}, aug, &rng_n, &none, &placed, &err)) << err;
  EXPECT_EQ(placed, 0u);
  EXPECT_EQ(cv::countNonZero(map.states() != none.states()), 0);
}

TEST(Training, ApplyDropoutReplacesTheExpectedShareOfBeams)
{
  LaserScan scan;
  scan.angle_min = -M_PI / 2;
  scan.angle_increment = M_PI / 180;
  scan.range_max = 20.0;
  scan.ranges.assign(20000, 3.0f);
  std::mt19937_64 rng(1);
  LaserScan same = scan;
  applyDropout(0.0, NoReturnEncoding::POSITIVE_INFINITY, &rng, &same);
  EXPECT_EQ(same.ranges, scan.ranges);
  LaserScan inf = scan;
  applyDropout(0.1, NoReturnEncoding::POSITIVE_INFINITY, &rng, &inf);
  const auto n_inf = std::count_if(inf.ranges.begin(), inf.ranges.end(), [](float r) { return std::isinf(r); });
  // Binomial(20000, 0.1): mean 2000, sd 42; 5 sd either side.
  EXPECT_NEAR(static_cast<double>(n_inf), 2000.0, 212.0);
  EXPECT_EQ(std::count(inf.ranges.begin(), inf.ranges.end(), 3.0f) + n_inf, 20000);
  LaserScan sick = scan;
  applyDropout(0.5, NoReturnEncoding::RANGE_MAX_PLUS_1_83, &rng, &sick);
  EXPECT_NE(std::find(sick.ranges.begin(), sick.ranges.end(), static_cast<float>(20.0 + 1.83)), sick.ranges.end());
}

TEST(Training, DatasetFromMapsWithClutterShortensRoomScansDeterministically)
{
  const std::string path = writeTestMap(testing::TempDir() + "training_clutter");
  MapSamplingSettings settings;
  settings.sensor.fov = M_PI;
  settings.sensor.beams = 90;
  settings.sensor.max_range = 10.0;
  settings.samples = 200;
  settings.sampling.robot_radius = 0.15;
  LaserFeatureExtractor extractor;
  ScanPolicy policy;
  policy.max_range = 10.0;
  ClassMap cm;
  std::string err;
  ASSERT_TRUE(ClassMap::parse("office=room", &cm, &err)) << err;
  const std::size_t b5 = extractor.indexOf("B5_mean_length");
  ASSERT_LT(b5, extractor.size());

  auto build = [&](double density, double dropout, int threads, Dataset* d)
  {
    settings.augmentation.clutter_density = density;
    settings.augmentation.clutter_realisations = 2;
    settings.augmentation.dropout = dropout;
    settings.threads = threads;
    d->class_names = {"corridor", "doorway", "room"};
    SkipCounts skipped;
    ASSERT_TRUE(datasetFromMaps({path}, cm, settings, extractor, policy, 11, d, &skipped, &err)) << err;
  };
  auto mean_room_b5 = [&](const Dataset& d)
  {
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < d.size(); ++i)
    {
      if (d.labels[i] == 2)
      {
        sum += d.values[i * d.feature_names.size() + b5];
        ++n;
      }
    }
    return n > 0 ? sum / n : 0.0;
  };
  Dataset plain, plain_again, clutter1, clutter2, dropped;
  build(0.0, 0.0, 1, &plain);
  build(0.0, 0.0, 2, &plain_again);
  EXPECT_EQ(plain.values, plain_again.values) << "realisations are ignored when there is no clutter";
  build(1.0, 0.0, 1, &clutter1);
  build(1.0, 0.0, 2, &clutter2);
  ASSERT_EQ(clutter1.size(), 200u);
  EXPECT_EQ(clutter1.values, clutter2.values);
  EXPECT_EQ(clutter1.labels, clutter2.labels);
  // Obstacles in the 12 x 3.5 m room stop beams that reached the far wall: the mean beam length drops.
  EXPECT_LT(mean_room_b5(clutter1), mean_room_b5(plain) - 0.1);
  // Dropout turns beams into max-range beams (10 m): the mean beam length grows.
  build(0.0, 0.2, 1, &dropped);
  EXPECT_GT(mean_room_b5(dropped), mean_room_b5(plain) + 0.5);
}

TEST(Training, MaskFeaturesZeroesTheColumnsWithTheGivenPrefixes)
{
  Dataset d;
  d.class_names = {"a", "b"};
  d.feature_names = {"B8_fraction", "S_hough_ok", "B80", "P1_area"};
  const float r0[] = {1.f, 2.f, 3.f, 4.f};
  const float r1[] = {5.f, 6.f, 7.f, 8.f};
  d.add(r0, 0);
  d.add(r1, 1);
  // "B8_" matches only the first column (not "B80"); "S_" the second; "" is ignored; "X" matches nothing.
  EXPECT_EQ(maskFeatures({"B8_", "S_", "", "X"}, &d), 2u);
  EXPECT_EQ(d.values, (std::vector<float>{0.f, 0.f, 3.f, 4.f, 0.f, 0.f, 7.f, 8.f}));
  EXPECT_EQ(maskFeatures({}, &d), 0u);
  EXPECT_EQ(d.labels, (std::vector<int>{0, 1}));
}

TEST(Training, ClassesOfMapsAppliesTheClassMap)
{
  const std::string path = writeTestMap(testing::TempDir() + "training_classes");
  ClassMap cm;
  std::string err;
  ASSERT_TRUE(ClassMap::parse("office=room", &cm, &err)) << err;
  std::vector<std::string> classes;
  ASSERT_TRUE(classesOfMaps({path}, cm, &classes, &err)) << err;
  EXPECT_EQ(classes, (std::vector<std::string>{"corridor", "doorway", "room"}));
}

TEST(Training, DatasetFromMapsIsDeterministicAndThreadIndependent)
{
  const std::string path = writeTestMap(testing::TempDir() + "training_det");
  MapSamplingSettings settings;
  settings.sensor.fov = 2 * M_PI;
  settings.sensor.beams = 90;
  settings.sensor.max_range = 10.0;
  settings.samples = 300;
  settings.sampling.robot_radius = 0.15;
  LaserFeatureExtractor extractor;
  ScanPolicy policy;
  policy.max_range = 10.0;
  ClassMap identity;

  Dataset a, b;
  a.class_names = b.class_names = {"corridor", "doorway", "office"};
  SkipCounts skipped_a, skipped_b;
  std::string err;
  settings.threads = 1;
  ASSERT_TRUE(datasetFromMaps({path}, identity, settings, extractor, policy, 7, &a, &skipped_a, &err)) << err;
  settings.threads = 2;
  ASSERT_TRUE(datasetFromMaps({path}, identity, settings, extractor, policy, 7, &b, &skipped_b, &err)) << err;
  ASSERT_EQ(a.size(), 300u);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(skipped_a.invalid_scan, 0u);
  // Area-proportional sampling: the room (236 x 70 cells) gets more samples than the corridor (236 x 38).
  std::map<int, int> counts;
  for (int l : a.labels)
  {
    ++counts[l];
  }
  EXPECT_GT(counts[2], counts[0]);
  EXPECT_GT(counts[1], 0) << "doorway cells must be sampled";

  Dataset c;
  c.class_names = a.class_names;
  ASSERT_TRUE(datasetFromMaps({path}, identity, settings, extractor, policy, 8, &c, &skipped_b, &err)) << err;
  EXPECT_NE(a.values, c.values) << "another seed must give other samples";
}

TEST(Training, DatasetFromMapsDropsClassesNotRequested)
{
  const std::string path = writeTestMap(testing::TempDir() + "training_drop");
  MapSamplingSettings settings;
  settings.sensor.beams = 60;
  settings.sensor.max_range = 10.0;
  settings.samples = 100;
  settings.sampling.robot_radius = 0.15;
  LaserFeatureExtractor extractor;
  Dataset d;
  d.class_names = {"corridor"};
  SkipCounts skipped;
  std::string err;
  ASSERT_TRUE(datasetFromMaps({path}, ClassMap(), settings, extractor, ScanPolicy(), 1, &d, &skipped, &err)) << err;
  ASSERT_EQ(d.size(), 100u);
  for (int l : d.labels)
  {
    EXPECT_EQ(l, 0);
  }
}

TEST(Training, MissingMapIsAnErrorNamingTheFile)
{
  Dataset d;
  d.class_names = {"corridor"};
  SkipCounts skipped;
  std::string err;
  EXPECT_FALSE(datasetFromMaps({"/nonexistent/map.yaml"}, ClassMap(), MapSamplingSettings(), LaserFeatureExtractor(),
                               ScanPolicy(), 1, &d, &skipped, &err));
  EXPECT_NE(err.find("/nonexistent/map.yaml"), std::string::npos) << err;
}

TEST(Training, DatasetFromSequenceCountsWhatItSkips)
{
  ScanSequence seq;
  for (int i = 0; i < 6; ++i)
  {
    ScanEntry e;
    e.scan.angle_min = -M_PI;
    e.scan.angle_increment = 2 * M_PI / 90;
    e.scan.range_min = 0.05;
    e.scan.range_max = 20.0;
    e.scan.ranges.assign(90, 2.0f + static_cast<float>(i));
    e.label = i < 3 ? "corridor" : (i == 3 ? "unlabelled" : (i == 4 ? "kitchen" : "office"));
    seq.entries.push_back(e);
  }
  seq.entries[1].scan.ranges.assign(90, std::nanf(""));  // no valid beam
  ClassMap cm;
  std::string err;
  ASSERT_TRUE(ClassMap::parse("office=room", &cm, &err));
  Dataset d;
  d.class_names = {"corridor", "room"};
  SkipCounts skipped;
  ASSERT_TRUE(datasetFromSequence(seq, cm, LaserFeatureExtractor(), ScanPolicy(), &d, &skipped, &err)) << err;
  EXPECT_EQ(d.size(), 3u);  // corridor x2 (one invalid), room x1
  EXPECT_EQ(skipped.unlabelled, 1u);
  EXPECT_EQ(skipped.unknown_class, 1u);
  EXPECT_EQ(skipped.invalid_scan, 1u);
  EXPECT_EQ(d.labels.back(), 1);
}

}  // namespace
}  // namespace semantic_places
