// Unit tests of the semantic observation model (Rottmann et al. 2005, Eq. 5), its MRPT registration and the
// SemanticLocalizer facade. Hand-computed values; the synthetic check of mrpt_extension.md, section 7.
#include <gtest/gtest.h>
#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/maps/CMultiMetricMap.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <map>
#include <random>

#include "semantic_places/core/hmm_filter.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/observation_place_class.h"
#include "semantic_places/core/scan_simulator.h"
#include "semantic_places/core/semantic_grid_map.h"
#include "semantic_places/core/semantic_localizer.h"

using namespace semantic_places;

namespace
{
/// A 2-cell-wide strip: cell (0, 0) class 0, cell (1, 0) class 1, cell (2, 0) unlabelled, 1 m cells.
CSemanticGridMap2D threeCells()
{
  CSemanticGridMap2D m(0.0, 3.0, 0.0, 1.0, 1.0, 2);
  m.setCellClass(0, 0, 0);
  m.setCellClass(1, 0, 1);
  m.likelihoodOptions.confusion = {0.8, 0.2, 0.3, 0.7};  // P(z = j | c), rows c
  m.likelihoodOptions.epsilon = 0.1;
  m.likelihoodOptions.alpha = 1.0;
  m.likelihoodOptions.occupancy_prior = false;
  return m;
}

CObservationPlaceClass label(int j)
{
  CObservationPlaceClass z;
  z.label = j;
  return z;
}

/// Two equal halves (x < 10: class 0 "a", x >= 10: class 1 "b") of an all-free 20 x 10 m world, 0.1 m cells.
LabelledMap twoHalves()
{
  cv::Mat states(100, 200, CV_8UC1, cv::Scalar(static_cast<int>(CellState::FREE)));
  cv::Mat labels(100, 200, CV_8UC1, cv::Scalar(1));
  labels.colRange(100, 200).setTo(2);
  LabelledMap map;
  std::string error;
  EXPECT_TRUE(LabelledMap::create(states, labels, 0.1, 0.0, 0.0, 0.0, {{1, "a"}, {2, "b"}}, &map, &error)) << error;
  return map;
}

double massLeft(const SemanticLocalizer& loc)
{
  const auto poses = loc.particlePoses();
  const auto w = loc.particleWeights();
  double m = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i)
    if (poses[i].x < 10.0)
      m += w[i];
  return m;
}
}  // namespace

TEST(SemanticGridMap, HardLabelLikelihoodIsTheFlooredConfusionEntry)
{
  const CSemanticGridMap2D m = threeCells();
  // Eq. 5 with the floor: log(eps + (1 - eps) P(z | xi)).
  EXPECT_NEAR(m.logLikelihoodAt(label(0), 0.5, 0.5), std::log(0.1 + 0.9 * 0.8), 1e-12);
  EXPECT_NEAR(m.logLikelihoodAt(label(0), 1.5, 0.5), std::log(0.1 + 0.9 * 0.3), 1e-12);
  EXPECT_NEAR(m.logLikelihoodAt(label(1), 1.5, 0.5), std::log(0.1 + 0.9 * 0.7), 1e-12);
  // Unlabelled cell and outside the grid: the class-averaged likelihood (0.8 + 0.3) / 2 = 0.55.
  EXPECT_NEAR(m.logLikelihoodAt(label(0), 2.5, 0.5), std::log(0.1 + 0.9 * 0.55), 1e-12);
  EXPECT_NEAR(m.logLikelihoodAt(label(0), -4.0, 0.5), std::log(0.1 + 0.9 * 0.55), 1e-12);
}

TEST(SemanticGridMap, ProbabilityVectorUsesTheExpectedConfusion)
{
  const CSemanticGridMap2D m = threeCells();
  CObservationPlaceClass z;
  z.probabilities = {0.6, 0.4};
  // class 0: 0.8 * 0.6 + 0.2 * 0.4 = 0.56; class 1: 0.3 * 0.6 + 0.7 * 0.4 = 0.46.
  EXPECT_NEAR(m.classLikelihood(z, 0, 0), 0.56, 1e-12);
  EXPECT_NEAR(m.classLikelihood(z, 1, 0), 0.46, 1e-12);
  EXPECT_NEAR(m.logLikelihoodAt(z, 0.5, 0.5), std::log(0.1 + 0.9 * 0.56), 1e-12);
  // A one-hot vector equals the hard label.
  z.probabilities = {0.0, 1.0};
  EXPECT_NEAR(m.logLikelihoodAt(z, 0.5, 0.5), m.logLikelihoodAt(label(1), 0.5, 0.5), 1e-12);
}

TEST(SemanticGridMap, TemperingScalesTheClassTermOnly)
{
  CSemanticGridMap2D m = threeCells();
  m.likelihoodOptions.alpha = 0.5;
  m.likelihoodOptions.occupancy_prior = true;
  m.setCellFree(0, 0, 0.25f);
  EXPECT_NEAR(m.logLikelihoodAt(label(0), 0.5, 0.5), 0.5 * std::log(0.82) + std::log(0.25), 1e-6);
}

TEST(SemanticGridMap, FloorKeepsEveryLogLikelihoodFinite)
{
  CSemanticGridMap2D m = threeCells();
  m.likelihoodOptions.confusion = {1.0, 0.0, 0.0, 1.0};  // a "perfect" classifier
  // One misclassification costs log(eps) = log(0.1), not -inf.
  EXPECT_NEAR(m.logLikelihoodAt(label(1), 0.5, 0.5), std::log(0.1), 1e-12);
  m.likelihoodOptions.epsilon = 0.0;
  const double ll = m.logLikelihoodAt(label(1), 0.5, 0.5);
  EXPECT_TRUE(std::isfinite(ll));
  EXPECT_DOUBLE_EQ(ll, CSemanticGridMap2D::MIN_LOG_LIKELIHOOD);
  // Occupied cell with the prior: log(floor), finite.
  m.likelihoodOptions.occupancy_prior = true;
  m.likelihoodOptions.occupancy_prior_floor = 1e-3;
  m.setCellFree(0, 0, 0.0f);
  EXPECT_NEAR(m.logLikelihoodAt(label(0), 0.5, 0.5), std::log(1e-3), 1e-9);
  CObservationPlaceClass bad;
  bad.probabilities = {std::nan(""), -1.0};
  EXPECT_TRUE(std::isfinite(m.logLikelihoodAt(bad, 0.5, 0.5)));
}

TEST(SemanticGridMap, NoClassInformationAppliesOnlyThePrior)
{
  CSemanticGridMap2D m = threeCells();
  m.likelihoodOptions.occupancy_prior = true;
  m.setCellFree(1, 0, 0.5f);
  CObservationPlaceClass none;
  EXPECT_NEAR(m.logLikelihoodAt(none, 0.5, 0.5), 0.0, 1e-12);
  EXPECT_NEAR(m.logLikelihoodAt(none, 1.5, 0.5), std::log(0.5), 1e-7);
}

TEST(SemanticGridMap, OtherObservationClassesAreNeutral)
{
  CSemanticGridMap2D m = threeCells();
  mrpt::obs::CObservation2DRangeScan scan;
  scan.resizeScan(3);
  EXPECT_DOUBLE_EQ(m.computeObservationLikelihood(scan, mrpt::poses::CPose3D(0.5, 0.5, 0, 0, 0, 0)), 0.0);
  EXPECT_FALSE(m.canComputeObservationLikelihood(scan));
  const CObservationPlaceClass z = label(0);
  EXPECT_NEAR(m.computeObservationLikelihood(z, mrpt::poses::CPose3D(1.5, 0.5, 0, 0, 0, 0)), std::log(0.37), 1e-12);
}

TEST(SemanticGridMap, CellDistributionMixesTheClasses)
{
  CSemanticGridMap2D m = threeCells();
  m.setCellDistribution(2, 0, {1.0, 3.0});  // normalised to 0.25 / 0.75
  EXPECT_NEAR(m.classLikelihood(label(0), 2, 0), 0.25 * 0.8 + 0.75 * 0.3, 1e-12);
  EXPECT_NEAR(m.logLikelihoodAt(label(0), 2.5, 0.5), std::log(0.1 + 0.9 * 0.425), 1e-12);
}

TEST(SemanticGridMap, IniSectionCreatesTheMapThroughTheRegistry)
{
  const std::string ini = R"(
[MetricMap]
occupancyGrid_count=1
semanticGrid_count=1
[MetricMap_occupancyGrid_00_creationOpts]
min_x=-10
max_x=10
min_y=-5
max_y=5
resolution=0.1
[MetricMap_semanticGrid_00_creationOpts]
min_x=-10
max_x=10
min_y=-5
max_y=5
resolution=0.1
num_classes=3
[MetricMap_semanticGrid_00_likelihoodOpts]
epsilon=0.2
alpha=0.5
accuracy=0.7
)";
  mrpt::config::CConfigFileMemory cfg(ini);
  mrpt::maps::TSetOfMetricMapInitializers inits;
  inits.loadFromConfigFile(cfg, "MetricMap");
  mrpt::maps::CMultiMetricMap mm(inits);
  ASSERT_EQ(mm.countMapsByClass<CSemanticGridMap2D>(), 1u);
  const auto sg = mm.mapByClass<CSemanticGridMap2D>();
  ASSERT_TRUE(sg);
  EXPECT_EQ(sg->numClasses(), 3u);
  EXPECT_EQ(sg->sizeX(), 200);
  EXPECT_EQ(sg->sizeY(), 100);
  EXPECT_DOUBLE_EQ(sg->likelihoodOptions.epsilon, 0.2);
  EXPECT_DOUBLE_EQ(sg->likelihoodOptions.alpha, 0.5);
  ASSERT_EQ(sg->likelihoodOptions.confusion.size(), 9u);
  EXPECT_DOUBLE_EQ(sg->likelihoodOptions.confusion[0], 0.7);
  EXPECT_DOUBLE_EQ(sg->likelihoodOptions.confusion[1], 0.15);
  // The multi-map sums its maps: the grid scores a place observation 0, the semantic grid alpha * log(...).
  sg->setCellClass(100, 50, 1);
  const CObservationPlaceClass z = label(1);
  EXPECT_NEAR(mm.computeObservationLikelihood(z, mrpt::poses::CPose3D(0.05, 0.05, 0, 0, 0, 0)),
              0.5 * std::log(0.2 + 0.8 * 0.7), 1e-9);
}

TEST(SemanticGridMap, ObservationSerialisesThroughAnArchive)
{
  CObservationPlaceClass z;
  z.label = 2;
  z.probabilities = {0.1, 0.2, 0.7};
  z.sensorPose = mrpt::poses::CPose3D(0.1, 0.0, 0.3, 0.0, 0.0, 0.0);
  mrpt::io::CMemoryStream buf;
  auto arch = mrpt::serialization::archiveFrom(buf);
  arch << z;
  buf.Seek(0);
  auto obj = arch.ReadObject();
  auto back = std::dynamic_pointer_cast<CObservationPlaceClass>(obj);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->label, 2);
  EXPECT_EQ(back->probabilities, z.probabilities);
  EXPECT_NEAR(back->sensorPose.z(), 0.3, 1e-12);
}

TEST(SemanticLocalizer, ConfigAndModelValidationNameTheField)
{
  SemanticLocalizerConfig c;
  std::string error;
  EXPECT_TRUE(c.validate(&error)) << error;
  c.semantic_epsilon = 1.0;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("semantic_epsilon"), std::string::npos) << error;
  c = SemanticLocalizerConfig();
  c.semantic_alpha = 0.0;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("semantic_alpha"), std::string::npos) << error;
  c = SemanticLocalizerConfig();
  c.laser_alpha = 1.5;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("laser_alpha"), std::string::npos) << error;
  PlaceObservationModel m = PlaceObservationModel::symmetric({"a", "b"}, 0.8);
  EXPECT_TRUE(m.validate(&error)) << error;
  m.confusion[1] = 0.5;
  EXPECT_FALSE(m.validate(&error));
  EXPECT_NE(error.find("row 0"), std::string::npos) << error;
  LocalizationMode mode;
  EXPECT_TRUE(parseLocalizationMode("semantic_laser", &mode));
  EXPECT_EQ(mode, LocalizationMode::SEMANTIC_LASER);
  EXPECT_FALSE(parseLocalizationMode("amcl", &mode));
}

// mrpt_extension.md, section 7: mass on the correct half 0.75 / 0.90 / 0.96 after 1 / 2 / 3 observations
// (closed form: odds ((eps + (1 - eps) p) / (eps + (1 - eps)(1 - p)))^k = 2.93^k).
TEST(SemanticLocalizer, TwoHalvesSyntheticCheck)
{
  const LabelledMap map = twoHalves();
  SemanticLocalizerConfig c;
  c.mode = LocalizationMode::SEMANTIC;
  c.particles = 10000;
  c.semantic_epsilon = 0.1;
  c.resample_ess = 0.0;  // never resample: the mass is then exactly the weight sum
  c.seed = 7;
  SemanticLocalizer loc;
  std::string error;
  ASSERT_TRUE(loc.init(map, PlaceObservationModel::symmetric({"a", "b"}, 0.8), c, &error)) << error;
  loc.resetUniformFreeSpace();
  ASSERT_EQ(loc.particleCount(), 10000u);
  EXPECT_NEAR(massLeft(loc), 0.5, 0.02);
  const double odds = (0.1 + 0.9 * 0.8) / (0.1 + 0.9 * 0.2);
  PlaceObservation z;
  z.label = 0;  // "a": the robot is in the left half
  for (int k = 1; k <= 3; ++k)
  {
    const LocalizerUpdate u = loc.update(Pose2D{}, nullptr, Pose2D{}, &z, k, true);
    ASSERT_TRUE(u.updated);
    const double expected = std::pow(odds, k) / (1.0 + std::pow(odds, k));
    EXPECT_NEAR(massLeft(loc), expected, 0.02) << "after " << k << " observations";
  }
  EXPECT_NEAR(massLeft(loc), 0.96, 0.02);
  EXPECT_EQ(loc.updateCount(), 3u);
  EXPECT_DOUBLE_EQ(loc.lastUpdateStamp(), 3.0);
}

TEST(SemanticLocalizer, OdometryModeIgnoresPlaceObservations)
{
  const LabelledMap map = twoHalves();
  SemanticLocalizerConfig c;
  c.mode = LocalizationMode::ODOMETRY;
  c.particles = 10000;
  c.resample_ess = 0.0;
  SemanticLocalizer loc;
  std::string error;
  ASSERT_TRUE(loc.init(map, PlaceObservationModel::symmetric({"a", "b"}, 0.8), c, &error)) << error;
  loc.resetUniformFreeSpace();
  PlaceObservation z;
  z.label = 0;
  for (int k = 0; k < 3; ++k)
    loc.update(Pose2D{}, nullptr, Pose2D{}, &z, k, true);
  EXPECT_NEAR(massLeft(loc), 0.5, 0.03);
}

TEST(SemanticLocalizer, UpdatesOnlyAfterEnoughMotion)
{
  const LabelledMap map = twoHalves();
  SemanticLocalizerConfig c;
  c.particles = 500;
  c.update_min_d = 0.2;
  SemanticLocalizer loc;
  std::string error;
  ASSERT_TRUE(loc.init(map, PlaceObservationModel::symmetric({"a", "b"}, 0.8), c, &error)) << error;
  loc.resetGaussian(Pose2D{5.0, 5.0, 0.0}, {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.001});
  EXPECT_FALSE(loc.update(Pose2D{0.1, 0.0, 0.0}, nullptr, Pose2D{}, nullptr, 1.0).updated);
  EXPECT_TRUE(std::isnan(loc.lastUpdateStamp()));
  EXPECT_TRUE(loc.update(Pose2D{0.15, 0.0, 0.0}, nullptr, Pose2D{}, nullptr, 2.0).updated);
  // The accumulated 0.25 m moved the cloud.
  EXPECT_NEAR(loc.meanPose().x, 5.25, 0.05);
  EXPECT_NEAR(loc.meanPose().y, 5.0, 0.05);
  EXPECT_TRUE(loc.converged());
}

TEST(SemanticLocalizer, LaserModeWithoutScanStillPredicts)
{
  const LabelledMap map = twoHalves();
  SemanticLocalizerConfig c;
  c.mode = LocalizationMode::LASER;
  c.particles = 500;
  SemanticLocalizer loc;
  std::string error;
  ASSERT_TRUE(loc.init(map, PlaceObservationModel::symmetric({"a", "b"}, 0.8), c, &error)) << error;
  loc.resetGaussian(Pose2D{5.0, 5.0, 1.5707963}, {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.001});
  EXPECT_TRUE(loc.update(Pose2D{0.5, 0.0, 0.0}, nullptr, Pose2D{}, nullptr, 1.0).updated);
  // Heading +90 deg: 0.5 m forward is +y in the map.
  EXPECT_NEAR(loc.meanPose().x, 5.0, 0.05);
  EXPECT_NEAR(loc.meanPose().y, 5.5, 0.05);
}

TEST(SemanticLocalizer, ResetGaussianHasTheRequestedMoments)
{
  const LabelledMap map = twoHalves();
  SemanticLocalizerConfig c;
  c.particles = 20000;
  SemanticLocalizer loc;
  std::string error;
  ASSERT_TRUE(loc.init(map, PlaceObservationModel::symmetric({"a", "b"}, 0.8), c, &error)) << error;
  loc.resetGaussian(Pose2D{4.0, 6.0, 1.0}, {0.25, 0.1, 0, 0.1, 0.16, 0, 0, 0, 0.04});
  const Pose2D m = loc.meanPose();
  EXPECT_NEAR(m.x, 4.0, 0.02);
  EXPECT_NEAR(m.y, 6.0, 0.02);
  EXPECT_NEAR(m.theta, 1.0, 0.01);
  const auto cov = loc.covariance();
  EXPECT_NEAR(cov[0], 0.25, 0.015);
  EXPECT_NEAR(cov[1], 0.1, 0.01);
  EXPECT_NEAR(cov[4], 0.16, 0.01);
  EXPECT_NEAR(cov[8], 0.04, 0.003);
  EXPECT_FALSE(loc.converged());  // position std 0.6 m > 0.5 m
}

// The laser model: a scan simulated at a known pose in a room pulls a cloud started 0.3 m off back to the truth.
TEST(SemanticLocalizer, LaserModeRecoversAnOffsetPose)
{
  cv::Mat states(80, 120, CV_8UC1, cv::Scalar(static_cast<int>(CellState::FREE)));
  states.row(0).setTo(static_cast<int>(CellState::OCCUPIED));
  states.row(79).setTo(static_cast<int>(CellState::OCCUPIED));
  states.col(0).setTo(static_cast<int>(CellState::OCCUPIED));
  states.col(119).setTo(static_cast<int>(CellState::OCCUPIED));
  states(cv::Rect(30, 20, 10, 30)).setTo(static_cast<int>(CellState::OCCUPIED));  // a pillar breaks the symmetry
  cv::Mat labels(80, 120, CV_8UC1, cv::Scalar(1));
  LabelledMap map;
  std::string error;
  ASSERT_TRUE(LabelledMap::create(states, labels, 0.05, 0.0, 0.0, 0.0, {{1, "room"}}, &map, &error)) << error;
  ScanSimulatorConfig sc;
  sc.beams = 360;
  sc.max_range = 10.0;
  sc.angle_min = -1.5;  // not centred: checks the beam-angle conversion
  sc.fov = 4.0;
  sc.angle_increment = 4.0 / 359.0;
  ScanSimulator sim;
  ASSERT_TRUE(sim.setup(map, sc, &error)) << error;
  std::mt19937_64 rng(3);
  LaserScan scan;
  const double tx = 4.0;
  const double ty = 2.0;
  const double tt = 0.4;
  sim.simulate(tx, ty, tt, &rng, &scan);
  SemanticLocalizerConfig c;
  c.mode = LocalizationMode::LASER;
  c.particles = 3000;
  c.laser_decimation = 5;
  SemanticLocalizer loc;
  ASSERT_TRUE(loc.init(map, PlaceObservationModel::symmetric({"room", "corridor"}, 0.8), c, &error)) << error;
  loc.resetGaussian(Pose2D{tx + 0.3, ty - 0.2, tt + 0.1}, {0.09, 0, 0, 0, 0.09, 0, 0, 0, 0.03});
  for (int k = 0; k < 8; ++k)
    loc.update(Pose2D{}, &scan, Pose2D{}, nullptr, k, true);
  const Pose2D m = loc.meanPose();
  EXPECT_NEAR(m.x, tx, 0.1);
  EXPECT_NEAR(m.y, ty, 0.1);
  EXPECT_NEAR(m.theta, tt, 0.05);
}

// Laser tempering (laser_alpha < 1) keeps more of the cloud after one scan: a larger posterior spread.
TEST(SemanticLocalizer, LaserTemperingFlattensTheLaserTerm)
{
  cv::Mat states(80, 120, CV_8UC1, cv::Scalar(static_cast<int>(CellState::FREE)));
  states.row(0).setTo(static_cast<int>(CellState::OCCUPIED));
  states.row(79).setTo(static_cast<int>(CellState::OCCUPIED));
  states.col(0).setTo(static_cast<int>(CellState::OCCUPIED));
  states.col(119).setTo(static_cast<int>(CellState::OCCUPIED));
  cv::Mat labels(80, 120, CV_8UC1, cv::Scalar(1));
  LabelledMap map;
  std::string error;
  ASSERT_TRUE(LabelledMap::create(states, labels, 0.05, 0.0, 0.0, 0.0, {{1, "room"}}, &map, &error)) << error;
  ScanSimulatorConfig sc;
  sc.max_range = 10.0;
  ScanSimulator sim;
  ASSERT_TRUE(sim.setup(map, sc, &error)) << error;
  std::mt19937_64 rng(3);
  LaserScan scan;
  sim.simulate(3.0, 2.0, 0.2, &rng, &scan);
  double spread[2] = {0.0, 0.0};
  const double alphas[2] = {1.0, 0.2};
  for (int k = 0; k < 2; ++k)
  {
    SemanticLocalizerConfig c;
    c.mode = LocalizationMode::LASER;
    c.particles = 3000;
    c.laser_alpha = alphas[k];
    c.resample_ess = 0.0;
    c.seed = 11;
    SemanticLocalizer loc;
    ASSERT_TRUE(loc.init(map, PlaceObservationModel::symmetric({"room", "corridor"}, 0.8), c, &error)) << error;
    loc.resetGaussian(Pose2D{3.0, 2.0, 0.2}, {0.09, 0, 0, 0, 0.09, 0, 0, 0, 0.01});
    loc.update(Pose2D{}, &scan, Pose2D{}, nullptr, 0.0, true);
    const auto cov = loc.covariance();
    spread[k] = cov[0] + cov[4];
  }
  EXPECT_GT(spread[1], 2.0 * spread[0]) << spread[0] << " vs " << spread[1];
}

// ------------------------------------------------------------------------------------------------------------------
// Recovery from wrong modes (augmented MCL, Probabilistic Robotics Table 8.3) and semantic sensor resetting.

namespace
{
SemanticLocalizerConfig recoveryConfig(RecoveryMode recovery)
{
  SemanticLocalizerConfig c;
  c.mode = LocalizationMode::SEMANTIC;
  c.particles = 2000;
  c.semantic_epsilon = 0.1;
  c.recovery = recovery;
  c.recovery_alpha_slow = 0.01;
  c.recovery_alpha_fast = 0.5;
  c.recovery_max_fraction = 1.0;
  c.seed = 3;
  return c;
}

const std::array<double, 9> SMALL_COV = {0.04, 0, 0, 0, 0.04, 0, 0, 0, 0.01};
}  // namespace

TEST(SemanticLocalizerRecovery, ValidationAndNames)
{
  SemanticLocalizerConfig c = recoveryConfig(RecoveryMode::UNIFORM);
  std::string error;
  EXPECT_TRUE(c.validate(&error)) << error;
  c.recovery_alpha_fast = 0.005;  // must exceed alpha_slow
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("recovery_alpha_fast"), std::string::npos) << error;
  c = recoveryConfig(RecoveryMode::UNIFORM);
  c.recovery_alpha_slow = 1.5;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("recovery_alpha_slow"), std::string::npos) << error;
  c = recoveryConfig(RecoveryMode::UNIFORM);
  c.recovery_max_fraction = -0.1;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("recovery_max_fraction"), std::string::npos) << error;
  RecoveryMode r = RecoveryMode::NONE;
  EXPECT_TRUE(parseRecoveryMode("semantic", &r));
  EXPECT_EQ(r, RecoveryMode::SEMANTIC);
  EXPECT_EQ(toString(RecoveryMode::UNIFORM), "uniform");
  EXPECT_FALSE(parseRecoveryMode("random", &r));
  EXPECT_TRUE(SemanticLocalizerConfig().recovery == RecoveryMode::NONE);  // off by default
}

TEST(SemanticLocalizerRecovery, NoInjectionWhileTheObservationsAgreeWithTheCloud)
{
  SemanticLocalizer loc;
  std::string error;
  ASSERT_TRUE(loc.init(twoHalves(), PlaceObservationModel::symmetric({"a", "b"}, 0.8),
                       recoveryConfig(RecoveryMode::UNIFORM), &error))
      << error;
  loc.resetGaussian(Pose2D{5.0, 5.0, 0.0}, SMALL_COV);
  PlaceObservation z;
  z.label = 0;  // "a", where the cloud is
  for (int k = 0; k < 10; ++k)
  {
    const LocalizerUpdate u = loc.update(Pose2D{}, nullptr, Pose2D{}, &z, k, true);
    ASSERT_TRUE(u.updated);
    // Every particle is in a class-a cell of an all-free map: w_avg = eps + (1 - eps) 0.8 = 0.82 exactly.
    EXPECT_NEAR(u.log_w_avg, std::log(0.82), 1e-9);
    EXPECT_EQ(u.injected, 0u);
    EXPECT_DOUBLE_EQ(loc.recoveryProbability(), 0.0);
  }
  EXPECT_NEAR(loc.recoveryLogWSlow(), std::log(0.82), 1e-9);
  EXPECT_NEAR(loc.recoveryLogWFast(), std::log(0.82), 1e-9);
}

TEST(SemanticLocalizerRecovery, InjectionTriggersWhenTheShortTermLikelihoodDrops)
{
  SemanticLocalizer loc;
  std::string error;
  ASSERT_TRUE(loc.init(twoHalves(), PlaceObservationModel::symmetric({"a", "b"}, 0.8),
                       recoveryConfig(RecoveryMode::UNIFORM), &error))
      << error;
  loc.resetGaussian(Pose2D{5.0, 5.0, 0.0}, SMALL_COV);
  PlaceObservation a;
  a.label = 0;
  PlaceObservation b;
  b.label = 1;  // contradicts the cloud
  EXPECT_EQ(loc.update(Pose2D{}, nullptr, Pose2D{}, &a, 0.0, true).injected, 0u);
  const LocalizerUpdate u = loc.update(Pose2D{}, nullptr, Pose2D{}, &b, 1.0, true);
  EXPECT_NEAR(u.log_w_avg, std::log(0.28), 1e-9);  // eps + (1 - eps) 0.2
  // w_slow = 0.82 + 0.01 (0.28 - 0.82) = 0.8146, w_fast = 0.82 + 0.5 (0.28 - 0.82) = 0.55.
  const double p = 1.0 - 0.55 / 0.8146;
  EXPECT_NEAR(loc.recoveryProbability(), p, 1e-9);
  // Bernoulli(p) per particle: 2000 p = 650, sd 21.
  EXPECT_NEAR(static_cast<double>(u.injected), 2000.0 * p, 100.0);
  EXPECT_EQ(loc.particleCount(), 2000u);
  // The averages restart after an injection (amcl).
  EXPECT_TRUE(std::isnan(loc.recoveryLogWSlow()));
  // Uniform injection: about half of the injected particles are in the right half now.
  const auto poses = loc.particlePoses();
  std::size_t right = 0;
  for (const auto& q : poses)
    right += q.x >= 10.0 ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(right), 0.5 * static_cast<double>(u.injected), 60.0);
}

TEST(SemanticLocalizerRecovery, CappedByTheMaximumFraction)
{
  SemanticLocalizerConfig c = recoveryConfig(RecoveryMode::UNIFORM);
  c.recovery_max_fraction = 0.1;
  SemanticLocalizer loc;
  std::string error;
  ASSERT_TRUE(loc.init(twoHalves(), PlaceObservationModel::symmetric({"a", "b"}, 0.8), c, &error)) << error;
  loc.resetGaussian(Pose2D{5.0, 5.0, 0.0}, SMALL_COV);
  PlaceObservation a;
  a.label = 0;
  PlaceObservation b;
  b.label = 1;
  loc.update(Pose2D{}, nullptr, Pose2D{}, &a, 0.0, true);
  const LocalizerUpdate u = loc.update(Pose2D{}, nullptr, Pose2D{}, &b, 1.0, true);
  EXPECT_DOUBLE_EQ(loc.recoveryProbability(), 0.1);
  EXPECT_NEAR(static_cast<double>(u.injected), 200.0, 60.0);
}

TEST(SemanticLocalizerRecovery, SemanticProposalFollowsTheObservedClass)
{
  SemanticLocalizer loc;
  std::string error;
  ASSERT_TRUE(loc.init(twoHalves(), PlaceObservationModel::symmetric({"a", "b"}, 0.8),
                       recoveryConfig(RecoveryMode::SEMANTIC), &error))
      << error;
  PlaceObservation b;
  b.label = 1;
  const auto poses = loc.sampleRecoveryPoses(20000, &b);
  ASSERT_EQ(poses.size(), 20000u);
  double right = 0.0;
  for (const auto& q : poses)
  {
    ASSERT_TRUE(q.x >= 0.0 && q.x <= 20.0 && q.y >= 0.0 && q.y <= 10.0);
    ASSERT_TRUE(q.theta >= -M_PI && q.theta <= M_PI);
    right += q.x >= 10.0 ? 1.0 : 0.0;
  }
  // Equal areas: P(right) = 0.82 / (0.82 + 0.28).
  EXPECT_NEAR(right / 20000.0, 0.82 / 1.10, 0.015);
  // Without a place observation the proposal is uniform over free space.
  const auto uniform = loc.sampleRecoveryPoses(20000, nullptr);
  right = 0.0;
  for (const auto& q : uniform)
    right += q.x >= 10.0 ? 1.0 : 0.0;
  EXPECT_NEAR(right / 20000.0, 0.5, 0.015);
}

TEST(SemanticLocalizerRecovery, SemanticResettingRevivesTheTrueHalf)
{
  // The cloud sits in the left half and agrees with three "a" observations; then the robot is in the right half
  // (kidnapped: every later observation says "b"). Without recovery no particle is ever in the right half; with
  // semantic resetting most of the mass moves there. (A cloud that never agreed gives no drop, so no injection.)
  PlaceObservation a;
  a.label = 0;
  PlaceObservation b;
  b.label = 1;
  std::map<RecoveryMode, double> right_mass;
  for (RecoveryMode r : {RecoveryMode::NONE, RecoveryMode::SEMANTIC})
  {
    SemanticLocalizer loc;
    std::string error;
    ASSERT_TRUE(loc.init(twoHalves(), PlaceObservationModel::symmetric({"a", "b"}, 0.8), recoveryConfig(r), &error))
        << error;
    loc.resetGaussian(Pose2D{5.0, 5.0, 0.0}, SMALL_COV);
    std::size_t injected = 0;
    for (int k = 0; k < 15; ++k)
      injected += loc.update(Pose2D{}, nullptr, Pose2D{}, k < 3 ? &a : &b, k, true).injected;
    if (r == RecoveryMode::NONE)
      EXPECT_EQ(injected, 0u);
    else
      EXPECT_GT(injected, 0u);
    right_mass[r] = 1.0 - massLeft(loc);
  }
  EXPECT_LT(right_mass[RecoveryMode::NONE], 0.01);
  EXPECT_GT(right_mass[RecoveryMode::SEMANTIC], 0.6);
}

TEST(SemanticLocalizer, KldAdaptiveSamplingRunsAndBoundsTheSetSize)
{
  SemanticLocalizerConfig c;
  c.mode = LocalizationMode::SEMANTIC;
  c.kld_adaptive = true;
  c.particles = 5000;
  c.min_particles = 100;
  c.max_particles = 5000;
  SemanticLocalizer loc;
  std::string error;
  ASSERT_TRUE(loc.init(twoHalves(), PlaceObservationModel::symmetric({"a", "b"}, 0.8), c, &error)) << error;
  loc.resetGaussian(Pose2D{5.0, 5.0, 0.0}, {0.0025, 0, 0, 0, 0.0025, 0, 0, 0, 0.0003});
  PlaceObservation a;
  a.label = 0;
  for (int k = 0; k < 3; ++k)
  {
    LocalizerUpdate u;
    ASSERT_NO_THROW(u = loc.update(Pose2D{0.3, 0.0, 0.0}, nullptr, Pose2D{}, &a, k, true));
    ASSERT_TRUE(u.updated);
    EXPECT_TRUE(std::isfinite(u.log_w_avg));
    // A cloud of 0.05 m std falls into a few KLD bins: far fewer than 5000 particles, at least the minimum.
    EXPECT_GE(u.particles, 100u);
    EXPECT_LT(u.particles, 2000u);
  }
  EXPECT_NEAR(loc.meanPose().x, 5.9, 0.1);
}

// ------------------------------------------------------------------------------------------------------------------
// The lean semantic-only step (semantic_fast_path) against MRPT's CMonteCarloLocalization2D step.

namespace
{
/// Three class bands (x < 5 "a", 5 <= x < 10 "b", x >= 10 "c") of an all-free 20 x 10 m map with an occupied
/// block (x 15..16, y 4..5) and an unknown block (x 17..18, y 4..5), so the occupancy prior takes three values.
LabelledMap bandsMap()
{
  cv::Mat states(100, 200, CV_8UC1, cv::Scalar(static_cast<int>(CellState::FREE)));
  // Row 0 is the top (y = 10 m): y in [4, 5) is rows 50..59.
  states(cv::Rect(150, 50, 10, 10)).setTo(static_cast<int>(CellState::OCCUPIED));
  states(cv::Rect(170, 50, 10, 10)).setTo(static_cast<int>(CellState::UNKNOWN));
  cv::Mat labels(100, 200, CV_8UC1, cv::Scalar(1));
  labels.colRange(50, 100).setTo(2);
  labels.colRange(100, 200).setTo(3);
  LabelledMap map;
  std::string error;
  EXPECT_TRUE(LabelledMap::create(states, labels, 0.1, 0.0, 0.0, 0.0, {{1, "a"}, {2, "b"}, {3, "c"}}, &map, &error))
      << error;
  return map;
}
}  // namespace

TEST(SemanticLocalizerFastPath, PerParticleLogLikelihoodEqualsTheMrptPath)
{
  // Near-zero motion noise and no resampling: both paths keep the same particles, so the weights after one step
  // are exp(Eq. 5 term) of the same cells; hand-computed for a cloud spread over every band and both blocks.
  const PlaceObservationModel model = PlaceObservationModel::fromHmm(
      []
      {
        HmmModel h;
        h.classes = {"a", "b", "c"};
        h.observation = {0.7, 0.2, 0.1, 0.25, 0.5, 0.25, 0.1, 0.3, 0.6};
        return h;
      }());
  for (int label : {0, 1, 2})
  {
    std::vector<std::vector<double>> weights;
    std::vector<std::vector<Pose2D>> poses;
    for (bool fast : {false, true})
    {
      SemanticLocalizerConfig c;
      c.mode = LocalizationMode::SEMANTIC;
      c.particles = 3000;
      c.resample_ess = 0.0;
      c.odom_alpha1 = c.odom_alpha2 = c.odom_alpha3 = c.odom_alpha4 = 0.0;
      c.odom_additional_std_xy = 1e-9;
      c.odom_additional_std_phi = 1e-9;
      c.semantic_alpha = 0.7;
      c.semantic_fast_path = fast;
      c.seed = 11;
      SemanticLocalizer loc;
      std::string error;
      ASSERT_TRUE(loc.init(bandsMap(), model, c, &error)) << error;
      loc.resetGaussian(Pose2D{10.0, 4.5, 0.0}, {25.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0});
      PlaceObservation z;
      z.label = label;
      const LocalizerUpdate u = loc.update(Pose2D{}, nullptr, Pose2D{}, &z, 0.0, true);
      ASSERT_TRUE(u.updated);
      EXPECT_EQ(u.fast_path, fast);
      EXPECT_TRUE(std::isfinite(u.log_w_avg));
      weights.push_back(loc.particleWeights());
      poses.push_back(loc.particlePoses());
    }
    ASSERT_EQ(weights[0].size(), weights[1].size());
    // Hand-computed expected weight per particle: alpha log(eps + (1 - eps) P(z | class)) + log(max(1e-3, P(free))).
    std::vector<double> expected(poses[0].size());
    double sum = 0.0;
    for (std::size_t i = 0; i < poses[0].size(); ++i)
    {
      const Pose2D& q = poses[0][i];
      EXPECT_NEAR(q.x, poses[1][i].x, 1e-6);
      EXPECT_NEAR(q.y, poses[1][i].y, 1e-6);
      double ll;
      if (q.x < 0.0 || q.x >= 20.0 || q.y < 0.0 || q.y >= 10.0)
      {
        const double mean_l = (model.confusion[label] + model.confusion[3 + label] + model.confusion[6 + label]) / 3;
        ll = 0.7 * std::log(0.1 + 0.9 * mean_l) + std::log(1e-3);  // outside: unlabelled, P(free) 0 (floored)
      }
      else
      {
        const int cls = q.x < 5.0 ? 0 : (q.x < 10.0 ? 1 : 2);
        ll = 0.7 * std::log(0.1 + 0.9 * model.confusion[static_cast<std::size_t>(cls * 3 + label)]);
        const bool in_y = q.y >= 4.0 && q.y < 5.0;
        if (in_y && q.x >= 15.0 && q.x < 16.0)
          ll += std::log(1e-3);  // occupied: P(free) 0, floored
        else if (in_y && q.x >= 17.0 && q.x < 18.0)
          ll += std::log(0.5);  // unknown
      }
      expected[i] = std::exp(ll);
      sum += expected[i];
    }
    for (std::size_t i = 0; i < expected.size(); ++i)
    {
      // Skip the few particles within 1e-6 m of a cell border (the two paths' increments differ by ~1e-9 m).
      const Pose2D& q = poses[0][i];
      const double fx = q.x * 10.0 - std::floor(q.x * 10.0);
      const double fy = q.y * 10.0 - std::floor(q.y * 10.0);
      if (fx < 1e-4 || fx > 1.0 - 1e-4 || fy < 1e-4 || fy > 1.0 - 1e-4)
        continue;
      EXPECT_NEAR(weights[0][i], expected[i] / sum, 1e-9) << "MRPT path, particle " << i;
      EXPECT_NEAR(weights[1][i], expected[i] / sum, 1e-9) << "fast path, particle " << i;
    }
  }
}

TEST(SemanticLocalizerFastPath, MatchesTheClosedFormLikeTheMrptPath)
{
  // The two-halves check (mrpt_extension.md, section 7) through the fast path, with motion noise and resampling.
  const LabelledMap map = twoHalves();
  SemanticLocalizerConfig c;
  c.mode = LocalizationMode::SEMANTIC;
  c.particles = 10000;
  c.resample_ess = 0.0;
  c.semantic_fast_path = true;
  c.seed = 7;
  SemanticLocalizer loc;
  std::string error;
  ASSERT_TRUE(loc.init(map, PlaceObservationModel::symmetric({"a", "b"}, 0.8), c, &error)) << error;
  loc.resetUniformFreeSpace();
  const double odds = (0.1 + 0.9 * 0.8) / (0.1 + 0.9 * 0.2);
  PlaceObservation z;
  z.label = 0;
  for (int k = 1; k <= 3; ++k)
  {
    const LocalizerUpdate u = loc.update(Pose2D{}, nullptr, Pose2D{}, &z, k, true);
    ASSERT_TRUE(u.fast_path);
    EXPECT_NEAR(massLeft(loc), std::pow(odds, k) / (1.0 + std::pow(odds, k)), 0.02) << "after " << k;
  }
}

TEST(SemanticLocalizerFastPath, PredictionHasTheMrptMotionModelMoments)
{
  // 1 m straight ahead from (5, 5, 0): MRPT's Gaussian model gives std_xy = 0.02 + 0.1 * 1 = 0.12 m and
  // std_theta = 0.01 + 0.05 * 1 = 0.06 rad; both paths must give these moments and the same mean, and agree.
  std::vector<std::array<double, 9>> covs;
  std::vector<Pose2D> means;
  for (bool fast : {false, true})
  {
    SemanticLocalizerConfig c;
    c.mode = LocalizationMode::ODOMETRY;
    c.particles = 10000;
    c.resample_ess = 0.0;
    c.semantic_fast_path = fast;
    c.odom_additional_std_xy = 0.02;
    c.odom_additional_std_phi = 0.01;
    SemanticLocalizer loc;
    std::string error;
    ASSERT_TRUE(loc.init(twoHalves(), PlaceObservationModel::symmetric({"a", "b"}, 0.8), c, &error)) << error;
    loc.resetGaussian(Pose2D{5.0, 5.0, 0.0}, {0, 0, 0, 0, 0, 0, 0, 0, 0});
    ASSERT_TRUE(loc.update(Pose2D{1.0, 0.0, 0.0}, nullptr, Pose2D{}, nullptr, 0.0).updated);
    covs.push_back(loc.covariance());
    means.push_back(loc.meanPose());
  }
  for (int p = 0; p < 2; ++p)
  {
    EXPECT_NEAR(means[p].x, 6.0, 0.01);
    EXPECT_NEAR(means[p].y, 5.0, 0.01);
    EXPECT_NEAR(std::sqrt(covs[p][0]), 0.12, 0.006) << "path " << p;
    // Lateral: MRPT's model also carries the heading noise over the travelled metre, sqrt(0.12^2 + 0.06^2).
    EXPECT_NEAR(std::sqrt(covs[p][4]), std::hypot(0.12, 0.06), 0.006) << "path " << p;
    EXPECT_NEAR(std::sqrt(covs[p][8]), 0.06, 0.003) << "path " << p;
  }
  for (std::size_t k : {0u, 4u, 8u})
    EXPECT_NEAR(std::sqrt(covs[0][k]), std::sqrt(covs[1][k]), 0.006) << "covariance entry " << k;
}

TEST(SemanticLocalizerFastPath, GradedOccupancyPriorMatchesTheMrptPath)
{
  // A ROS-style grid with every occupancy value 0..100 and -1 (102 distinct priors) and three classes: the lean
  // step's per-cell tables must give the MRPT path's weights particle by particle.
  OccupancyClassGrid g;
  g.width = 120;
  g.height = 40;
  g.resolution = 0.25;
  g.classes = {{1, "a"}, {2, "b"}, {3, "c"}};
  g.occupancy.resize(static_cast<std::size_t>(g.width * g.height));
  g.class_ids.resize(g.occupancy.size());
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
    {
      const std::size_t i = static_cast<std::size_t>(y * g.width + x);
      g.occupancy[i] = static_cast<int8_t>((x + 7 * y) % 102 - 1);  // -1 .. 100
      g.class_ids[i] = static_cast<uint8_t>(x % 4);                 // 0 (unlabelled), 1, 2, 3
    }
  std::vector<std::vector<double>> weights;
  for (bool fast : {false, true})
  {
    SemanticLocalizerConfig c;
    c.mode = LocalizationMode::SEMANTIC;
    c.particles = 4000;
    c.resample_ess = 0.0;
    c.odom_alpha1 = c.odom_alpha2 = c.odom_alpha3 = c.odom_alpha4 = 0.0;
    c.odom_additional_std_xy = 1e-9;
    c.odom_additional_std_phi = 1e-9;
    c.semantic_fast_path = fast;
    c.seed = 5;
    SemanticLocalizer loc;
    std::string error;
    ASSERT_TRUE(loc.init(g, PlaceObservationModel::symmetric({"a", "b", "c"}, 0.7), c, &error)) << error;
    loc.resetGaussian(Pose2D{15.0, 5.0, 0.0}, {30.0, 0, 0, 0, 10.0, 0, 0, 0, 1.0});
    PlaceObservation z;
    z.probabilities = {0.2, 0.5, 0.3};  // soft observation
    const LocalizerUpdate u = loc.update(Pose2D{}, nullptr, Pose2D{}, &z, 0.0, true);
    ASSERT_TRUE(std::isfinite(u.log_w_avg));
    weights.push_back(loc.particleWeights());
  }
  ASSERT_EQ(weights[0].size(), weights[1].size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < weights[0].size(); ++i)
    differ += std::abs(weights[0][i] - weights[1][i]) > 1e-9 ? 1 : 0;
  // Only particles within ~1e-9 m of a cell border may fall into another cell in one of the paths.
  EXPECT_LE(differ, 2u);
}
