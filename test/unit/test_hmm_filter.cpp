// Unit tests of the HMM filter (Rottmann et al. 2005, Eq. 4), its transition simulation and the hmm section of the
// model file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "semantic_places/core/class_map.h"
#include "semantic_places/core/hmm_filter.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/place_model.h"
#include "semantic_places/core/scan_simulator.h"

namespace semantic_places
{
namespace
{
HmmModel twoClass()
{
  HmmModel m;
  m.classes = {"a", "b"};
  m.transition_move = {0.8, 0.2, 0.3, 0.7};
  m.transition_stay = {1.0, 0.0, 0.0, 1.0};
  m.observation = {0.9, 0.1, 0.2, 0.8};
  return m;
}

HmmModel threeClass()
{
  HmmModel m;
  m.classes = {"corridor", "doorway", "room"};
  m.transition_move = {0.7, 0.2, 0.1, 0.1, 0.8, 0.1, 0.25, 0.25, 0.5};
  m.transition_stay = stayTransition(3, 0.0);
  m.observation = {0.6, 0.3, 0.1, 0.2, 0.7, 0.1, 0.1, 0.1, 0.8};
  return m;
}

void expectFiniteDistribution(const std::vector<double>& b)
{
  double sum = 0.0;
  for (double v : b)
  {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GT(v, 0.0);
    sum += v;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(HmmModel, ValidatesShapesAndRowSums)
{
  std::string error;
  EXPECT_TRUE(twoClass().validate(&error)) << error;
  EXPECT_TRUE(threeClass().validate(&error)) << error;
  HmmModel m = twoClass();
  m.observation[1] = 0.1 + 2e-6;
  EXPECT_FALSE(m.validate(&error));
  EXPECT_NE(error.find("observation row 0 sums to"), std::string::npos) << error;
  m = twoClass();
  m.transition_move = {1.2, -0.2, 0.3, 0.7};
  EXPECT_FALSE(m.validate(&error));
  EXPECT_NE(error.find("transition_move row 0 column 1"), std::string::npos) << error;
  m = twoClass();
  m.transition_stay = {1.0, 0.0, 0.0};
  EXPECT_FALSE(m.validate(&error));
  EXPECT_NE(error.find("transition_stay has 3 entries"), std::string::npos) << error;
  m = twoClass();
  m.classes = {"a"};
  EXPECT_FALSE(m.validate(&error));
}

TEST(HmmFilter, StartsUniform)
{
  HmmFilter f(threeClass());
  ASSERT_TRUE(f.valid());
  ASSERT_EQ(f.belief().size(), 3u);
  for (double b : f.belief())
  {
    EXPECT_DOUBLE_EQ(b, 1.0 / 3.0);
  }
  EXPECT_EQ(f.mostLikely(), 0);  // ties: lowest index
  f.update(HmmAction::MOVE, 2);
  f.reset();
  EXPECT_DOUBLE_EQ(f.belief()[2], 1.0 / 3.0);
  EXPECT_FALSE(HmmFilter().valid());
  EXPECT_EQ(HmmFilter().mostLikely(), -1);
}

TEST(HmmFilter, TwoClassUpdatesMatchEq4ByHand)
{
  HmmFilter f(twoClass());
  // predicted = (0.8*0.5 + 0.3*0.5, 0.2*0.5 + 0.7*0.5) = (0.55, 0.45); times P(z=0|.) = (0.9, 0.2) -> (11, 2) / 13.
  f.update(HmmAction::MOVE, 0);
  EXPECT_NEAR(f.belief()[0], 11.0 / 13.0, 1e-12);
  EXPECT_NEAR(f.belief()[1], 2.0 / 13.0, 1e-12);
  EXPECT_EQ(f.mostLikely(), 0);
  // predicted = (9.4, 3.6) / 13; times P(z=1|.) = (0.1, 0.8) -> (0.94, 2.88) / 3.82 = (47, 144) / 191.
  f.update(HmmAction::MOVE, 1);
  EXPECT_NEAR(f.belief()[0], 47.0 / 191.0, 1e-12);
  EXPECT_NEAR(f.belief()[1], 144.0 / 191.0, 1e-12);
  EXPECT_EQ(f.mostLikely(), 1);
}

TEST(HmmFilter, ThreeClassUpdateMatchesEq4ByHand)
{
  HmmFilter f(threeClass());
  // predicted = column sums / 3 = (1.05, 1.25, 0.7) / 3; times P(z=2|.) = (0.1, 0.1, 0.8) -> (21, 25, 112) / 158.
  f.update(HmmAction::MOVE, 2);
  EXPECT_NEAR(f.belief()[0], 21.0 / 158.0, 1e-12);
  EXPECT_NEAR(f.belief()[1], 25.0 / 158.0, 1e-12);
  EXPECT_NEAR(f.belief()[2], 112.0 / 158.0, 1e-12);
  // STAY is the identity here: prior (21, 25, 112) times (0.3, 0.7, 0.1) = (6.3, 17.5, 11.2) / 35.
  f.update(HmmAction::STAY, 1);
  EXPECT_NEAR(f.belief()[0], 6.3 / 35.0, 1e-12);
  EXPECT_NEAR(f.belief()[1], 17.5 / 35.0, 1e-12);
  EXPECT_NEAR(f.belief()[2], 11.2 / 35.0, 1e-12);
}

TEST(HmmFilter, StayWithIdentityKeepsThePriorShape)
{
  HmmModel m = threeClass();
  m.observation = std::vector<double>(9, 1.0 / 3.0);  // an uninformative observation
  HmmFilter f(threeClass());
  f.update(HmmAction::MOVE, 2);
  const std::vector<double> prior = f.belief();
  HmmFilter g(m);
  g.update(HmmAction::MOVE, 2);  // uninformative: the belief is the MOVE prediction of the uniform start
  // With the identity STAY and no observation (label -1), the belief is exactly the prior.
  f.update(HmmAction::STAY, -1);
  for (std::size_t i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(f.belief()[i], prior[i], 1e-15);
  }
  // With the uninformative observation, STAY keeps it too.
  const std::vector<double> g_prior = g.belief();
  g.update(HmmAction::STAY, 0);
  for (std::size_t i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(g.belief()[i], g_prior[i], 1e-15);
  }
  // The uniform start under MOVE predicts the column sums / 3: (0.35, 1.25/3, 0.7/3).
  EXPECT_NEAR(g_prior[0], 0.35, 1e-12);
  EXPECT_NEAR(g_prior[2], 0.7 / 3.0, 1e-12);
}

TEST(HmmFilter, SoftUpdateWithOneHotEqualsHardUpdate)
{
  HmmFilter hard(threeClass());
  HmmFilter soft(threeClass());
  const int labels[] = {2, 2, 0, 1, 1, 2};
  for (int z : labels)
  {
    double p[3] = {0.0, 0.0, 0.0};
    p[z] = 1.0;
    hard.update(HmmAction::MOVE, z);
    soft.updateSoft(HmmAction::MOVE, p);
    for (std::size_t i = 0; i < 3; ++i)
    {
      EXPECT_NEAR(soft.belief()[i], hard.belief()[i], 1e-14);
    }
  }
}

TEST(HmmFilter, SoftUpdateMixesTheObservationColumns)
{
  HmmFilter f(twoClass());
  // likelihood = O (0.25, 0.75)^T = (0.9*0.25 + 0.1*0.75, 0.2*0.25 + 0.8*0.75) = (0.3, 0.65);
  // predicted (0.55, 0.45) -> (0.165, 0.2925) / 0.4575.
  const double p[2] = {0.5, 1.5};  // not normalised: treated as (0.25, 0.75)
  f.updateSoft(HmmAction::MOVE, p);
  EXPECT_NEAR(f.belief()[0], 0.165 / 0.4575, 1e-12);
  EXPECT_NEAR(f.belief()[1], 0.2925 / 0.4575, 1e-12);
}

TEST(HmmFilter, RobustToZerosAndNaN)
{
  HmmModel m = twoClass();
  m.observation = {1.0, 0.0, 1.0, 0.0};  // label 1 impossible for every state: the likelihood is all zero
  m.transition_move = {1.0, 0.0, 0.0, 1.0};
  HmmFilter f(m);
  f.update(HmmAction::MOVE, 1);
  expectFiniteDistribution(f.belief());
  EXPECT_NEAR(f.belief()[0], 0.5, 1e-12);

  // One impossible observation does not kill a state for ever.
  HmmModel z = twoClass();
  z.observation = {1.0, 0.0, 0.5, 0.5};
  z.transition_move = {1.0, 0.0, 0.0, 1.0};
  HmmFilter g(z);
  g.update(HmmAction::MOVE, 1);  // impossible in state a
  expectFiniteDistribution(g.belief());
  EXPECT_GT(g.belief()[0], 0.0);
  for (int i = 0; i < 60; ++i)
  {
    g.update(HmmAction::MOVE, 0);  // a gains by a factor 2 per step and recovers
  }
  EXPECT_EQ(g.mostLikely(), 0);

  // Thousands of identical observations: no underflow to 0, no NaN.
  HmmFilter h(twoClass());
  for (int i = 0; i < 5000; ++i)
  {
    h.update(HmmAction::STAY, 0);
  }
  expectFiniteDistribution(h.belief());

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double bad[2] = {nan, -1.0};
  h.updateSoft(HmmAction::MOVE, bad);  // nothing usable: prediction only
  expectFiniteDistribution(h.belief());
  h.updateSoft(HmmAction::MOVE, nullptr);
  expectFiniteDistribution(h.belief());
  h.update(HmmAction::MOVE, 7);  // out of range label: prediction only
  expectFiniteDistribution(h.belief());
}

TEST(HmmFilter, ActionFromMotionUsesBothThresholds)
{
  const HmmModel m = twoClass();
  EXPECT_EQ(actionFromMotion(0.0, 0.0, 0.0, m), HmmAction::STAY);
  EXPECT_EQ(actionFromMotion(0.03, 0.03, 0.0, m), HmmAction::STAY);  // 4.2 cm
  EXPECT_EQ(actionFromMotion(0.04, 0.04, 0.0, m), HmmAction::MOVE);  // 5.7 cm
  EXPECT_EQ(actionFromMotion(0.0, 0.0, 0.06, m), HmmAction::MOVE);
  EXPECT_EQ(actionFromMotion(0.0, 0.0, 2.0 * M_PI - 0.01, m), HmmAction::STAY);  // wraps to -0.01
  EXPECT_EQ(actionFromMotion(std::nan(""), 0.0, 0.0, m), HmmAction::MOVE);
}

TEST(HmmEstimation, RowNormalisedAndStay)
{
  const std::vector<double> p = rowNormalised({3.0, 1.0, 0.0, 0.0}, 2, 0.0);
  EXPECT_DOUBLE_EQ(p[0], 0.75);
  EXPECT_DOUBLE_EQ(p[1], 0.25);
  EXPECT_DOUBLE_EQ(p[2], 0.5);  // empty row: uniform
  const std::vector<double> q = rowNormalised({3.0, 1.0, 0.0, 0.0}, 2, 1.0);
  EXPECT_DOUBLE_EQ(q[0], 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(q[3], 0.5);
  const std::vector<double> s = stayTransition(3, 0.02);
  EXPECT_DOUBLE_EQ(s[0], 0.98);
  EXPECT_DOUBLE_EQ(s[1], 0.01);
  EXPECT_DOUBLE_EQ(s[8], 0.98);
}

TEST(HmmEstimation, SimulatedMoveTransitionsOnATwoRoomMap)
{
  // 6 m x 2 m at 5 cm, walls on the border; x < 3 m is "office" (mapped to room), x >= 3 m is "corridor".
  const int w = 120, h = 40;
  cv::Mat states(h, w, CV_8UC1, cv::Scalar(static_cast<int>(CellState::OCCUPIED)));
  states(cv::Rect(1, 1, w - 2, h - 2)).setTo(static_cast<int>(CellState::FREE));
  cv::Mat labels(h, w, CV_8UC1, cv::Scalar(1));
  labels(cv::Rect(w / 2, 0, w / 2, h)).setTo(2);
  LabelledMap map;
  std::string error;
  ASSERT_TRUE(LabelledMap::create(states, labels, 0.05, 0.0, 0.0, 0.0, {{1, "office"}, {2, "corridor"}}, &map, &error))
      << error;
  ScanSimulator sim;
  ScanSimulatorConfig config;
  config.beams = 8;
  ASSERT_TRUE(sim.setup(map, config, &error)) << error;
  ClassMap class_map;
  ASSERT_TRUE(ClassMap::fromArgument("office=room", &class_map, &error)) << error;
  TransitionSimulation settings;
  settings.robot_radius = 0.3;
  std::mt19937_64 rng(5);
  std::vector<double> counts;
  const std::vector<std::string> classes = {"corridor", "room"};
  ASSERT_TRUE(simulateMoveTransitions(map, sim, class_map, classes, settings, &rng, &counts, &error)) << error;
  ASSERT_EQ(counts.size(), 4u);
  EXPECT_DOUBLE_EQ(counts[0] + counts[1] + counts[2] + counts[3], 1000.0);
  // Each half has about 2.7 m of usable length along x; a crossing needs a start within 0.5 m of the border.
  EXPECT_GT(counts[1], 0.0);
  EXPECT_GT(counts[2], 0.0);
  EXPECT_GT(counts[0], 4.0 * counts[1]);
  EXPECT_GT(counts[3], 4.0 * counts[2]);
  // Deterministic for a seed.
  std::mt19937_64 rng2(5);
  std::vector<double> again;
  ASSERT_TRUE(simulateMoveTransitions(map, sim, class_map, classes, settings, &rng2, &again, &error));
  EXPECT_EQ(again, counts);
  // No start cell with that clearance.
  settings.robot_radius = 5.0;
  EXPECT_FALSE(simulateMoveTransitions(map, sim, class_map, classes, settings, &rng, &counts, &error));
  EXPECT_NE(error.find("clearance"), std::string::npos) << error;
}

TEST(HmmFilter, MovesFromMotionPerUpdateIsThePapersAction)
{
  HmmModel m = twoClass();  // move_step_m 0: one MOVE per update above the thresholds (0.05 m, 0.05 rad)
  HmmFilter f(m);
  EXPECT_EQ(f.movesFromMotion(0.01, 0.0, 0.0), 0u);
  EXPECT_EQ(f.movesFromMotion(0.04, 0.04, 0.0), 1u);  // 5.7 cm
  EXPECT_EQ(f.movesFromMotion(3.0, 0.0, 0.0), 1u);    // however far
  EXPECT_EQ(f.movesFromMotion(0.0, 0.0, 0.1), 1u);    // turning counts
  EXPECT_EQ(f.movesFromMotion(std::nan(""), 0.0, 0.0), 1u);
}

TEST(HmmFilter, MovesFromMotionAccumulatesTravelPerStep)
{
  HmmModel m = twoClass();
  m.move_step_m = 0.35;
  HmmFilter f(m);
  // 0.67 m per update (the Intel log's spacing): 1, 2, 2, 1, ... MOVEs; the remainder carries over.
  EXPECT_EQ(f.movesFromMotion(0.67, 0.0, 0.0), 1u);  // 0.32 left
  EXPECT_EQ(f.movesFromMotion(0.0, 0.67, 0.0), 2u);  // 0.99 -> 0.29 left
  EXPECT_EQ(f.movesFromMotion(0.3, 0.4, 0.0), 2u);   // 0.29 + 0.5 = 0.79 -> 0.09 left
  // 5 cm per update (a 40 Hz laser at 2 m/s): STAY until a whole step is travelled (0.09 + 6 * 0.05 = 0.39).
  for (int i = 0; i < 5; ++i)
  {
    EXPECT_EQ(f.movesFromMotion(0.05, 0.0, 0.0), 0u) << i;
  }
  EXPECT_EQ(f.movesFromMotion(0.05, 0.0, 0.0), 1u);
  // Turning on the spot does not change the place; unknown motion is one MOVE.
  EXPECT_EQ(f.movesFromMotion(0.0, 0.0, 1.0), 0u);
  EXPECT_EQ(f.movesFromMotion(std::nan(""), 0.0, 0.0), 1u);
  // A jump of kilometres (a tf reset) is bounded, and reset() forgets the travelled distance.
  EXPECT_EQ(f.movesFromMotion(1e6, 0.0, 0.0), 1000u);
  EXPECT_EQ(f.movesFromMotion(0.34, 0.0, 0.0), 0u);
  f.reset();
  EXPECT_EQ(f.movesFromMotion(0.34, 0.0, 0.0), 0u);
  EXPECT_EQ(f.movesFromMotion(0.01, 0.0, 0.0), 1u);
}

TEST(HmmFilter, SetMotionChangesTheStepRuleOnly)
{
  HmmModel m = twoClass();
  HmmFilter f(m);
  f.update(HmmAction::MOVE, 0);
  const std::vector<double> belief = f.belief();
  EXPECT_FALSE(f.setMotion(0.1, -1.0, 0.5));
  EXPECT_FALSE(f.setMotion(0.1, 0.1, std::nan("")));
  EXPECT_EQ(f.model().move_step_m, 0.0);
  ASSERT_TRUE(f.setMotion(0.1, 0.2, 0.5));
  EXPECT_EQ(f.belief(), belief);
  EXPECT_EQ(f.model().move_threshold_m, 0.1);
  EXPECT_EQ(f.model().move_threshold_rad, 0.2);
  EXPECT_EQ(f.movesFromMotion(0.4, 0.0, 0.0), 0u);
  EXPECT_EQ(f.movesFromMotion(0.6, 0.0, 0.0), 2u);  // 1.0 m = two steps of 0.5 m
  ASSERT_TRUE(f.setMotion(0.1, 0.2, 0.0));          // back to the paper's rule: one MOVE above 0.1 m
  EXPECT_EQ(f.movesFromMotion(0.05, 0.0, 0.0), 0u);
  EXPECT_EQ(f.movesFromMotion(0.6, 0.0, 0.0), 1u);
}

TEST(HmmFilter, UpdateStepsChainsTheMovePredictions)
{
  // Two MOVEs then the observation: the prior is T^T T^T Bel, by hand for the two-class model.
  const HmmModel m = twoClass();
  HmmFilter f(m);
  f.updateSteps(2, 0);
  // Bel0 = (0.5, 0.5); after one MOVE (0.55, 0.45); after two (0.575, 0.425); times P(z=0|.) = (0.9, 0.2).
  const double a = 0.575 * 0.9, b = 0.425 * 0.2;
  ASSERT_EQ(f.belief().size(), 2u);
  EXPECT_NEAR(f.belief()[0], a / (a + b), 1e-12);
  EXPECT_NEAR(f.belief()[1], b / (a + b), 1e-12);
  // 0 moves is one STAY; 1 move equals update(MOVE, z); the soft variant with a one-hot equals the hard one.
  HmmFilter g(m), h(m), s(m);
  g.updateSteps(1, 1);
  h.update(HmmAction::MOVE, 1);
  const double one_hot[2] = {0.0, 1.0};
  s.updateSoftSteps(1, one_hot);
  EXPECT_EQ(g.belief(), h.belief());
  EXPECT_NEAR(s.belief()[0], g.belief()[0], 1e-12);
  HmmFilter stay(m), stay2(m);
  stay.updateSteps(0, 0);
  stay2.update(HmmAction::STAY, 0);
  EXPECT_EQ(stay.belief(), stay2.belief());
}

TEST(HmmModel, RejectsANegativeMoveStep)
{
  HmmModel m = twoClass();
  m.move_step_m = -0.1;
  std::string error;
  EXPECT_FALSE(m.validate(&error));
  EXPECT_NE(error.find("move_step_m"), std::string::npos) << error;
  m.move_step_m = 0.35;
  EXPECT_TRUE(m.validate(&error)) << error;
}

TEST(HmmEstimation, PathTransitionsCrossTheDoorBetweenTwoRooms)
{
  // Two 3 m x 2 m rooms ("office", mapped to room) left and right of a 1 m wide doorway cell band ("doorway") in a
  // 0.1 m wall at x = 3 m; 5 cm cells. Every path between the rooms crosses room -> doorway -> room.
  const int w = 122, h = 40;
  cv::Mat states(h, w, CV_8UC1, cv::Scalar(static_cast<int>(CellState::OCCUPIED)));
  states(cv::Rect(1, 1, w - 2, h - 2)).setTo(static_cast<int>(CellState::FREE));
  states(cv::Rect(60, 0, 2, h)).setTo(static_cast<int>(CellState::OCCUPIED));
  states(cv::Rect(60, 10, 2, 20)).setTo(static_cast<int>(CellState::FREE));  // the 1 m opening
  cv::Mat labels(h, w, CV_8UC1, cv::Scalar(1));
  labels(cv::Rect(56, 0, 10, h)).setTo(2);  // a doorway band 0.5 m wide around the opening
  LabelledMap map;
  std::string error;
  ASSERT_TRUE(LabelledMap::create(states, labels, 0.05, 0.0, 0.0, 0.0, {{1, "office"}, {2, "doorway"}}, &map, &error))
      << error;
  ScanSimulator sim;
  ScanSimulatorConfig config;
  config.beams = 8;
  ASSERT_TRUE(sim.setup(map, config, &error)) << error;
  ClassMap class_map;
  ASSERT_TRUE(ClassMap::fromArgument("office=room", &class_map, &error)) << error;
  TransitionSimulation settings;
  settings.runs = 40;
  settings.robot_radius = 0.3;
  settings.min_step = 0.1;
  settings.max_step = 0.1;  // a position every 10 cm (2 cells), so no step jumps over the 0.5 m doorway band
  const std::vector<std::string> classes = {"doorway", "room"};
  std::mt19937_64 rng(3);
  std::vector<double> counts;
  ASSERT_TRUE(simulatePathTransitions(map, sim, class_map, classes, settings, &rng, &counts, &error)) << error;
  ASSERT_EQ(counts.size(), 4u);
  // Rows from, columns to: [doorway->doorway, doorway->room; room->doorway, room->room].
  // Every path enters the doorway band as often as it leaves it, and about half the paths cross (start and goal
  // drawn independently over the two rooms); no room -> room step can skip the band.
  EXPECT_GT(counts[2], 5.0);
  EXPECT_NEAR(counts[1], counts[2], 1.0);
  EXPECT_GT(counts[0], counts[2]);  // the band is 5 steps deep
  EXPECT_GT(counts[3], 10.0 * counts[2]);
  // Deterministic for a seed.
  std::mt19937_64 rng2(3);
  std::vector<double> again;
  ASSERT_TRUE(simulatePathTransitions(map, sim, class_map, classes, settings, &rng2, &again, &error));
  EXPECT_EQ(again, counts);
  // With the opening closed the rooms are unconnected: the runs that draw start and goal in different rooms are
  // redrawn, so it still succeeds, and no transition involves the doorway (its cells lack the clearance).
  cv::Mat closed = states.clone();
  closed(cv::Rect(60, 0, 2, h)).setTo(static_cast<int>(CellState::OCCUPIED));
  LabelledMap closed_map;
  ASSERT_TRUE(
      LabelledMap::create(closed, labels, 0.05, 0.0, 0.0, 0.0, {{1, "office"}, {2, "doorway"}}, &closed_map, &error));
  ScanSimulator closed_sim;
  ASSERT_TRUE(closed_sim.setup(closed_map, config, &error)) << error;
  std::vector<double> closed_counts;
  ASSERT_TRUE(
      simulatePathTransitions(closed_map, closed_sim, class_map, classes, settings, &rng, &closed_counts, &error))
      << error;
  EXPECT_EQ(closed_counts[1] + closed_counts[2], 0.0);
  // A step range without a positive minimum is refused.
  settings.min_step = 0.0;
  EXPECT_FALSE(simulatePathTransitions(map, sim, class_map, classes, settings, &rng, &counts, &error));
}

// ---- the hmm section of the model file ----

std::string tempPath(const std::string& name)
{
  return ::testing::TempDir() + "hmm_filter_" + std::to_string(::getpid()) + "_" + name;
}

PlaceModel smallModel()
{
  PlaceModel m;
  m.classes = {"corridor", "doorway", "room"};
  m.feature_set_id = "laser_features";
  m.feature_version = 1;
  m.feature_names = {"f0", "f1", "f2"};
  WeakClassifier t;
  t.feature = 0;
  t.polarity = 1;
  t.theta = 0.5;
  t.alpha = 0.25;
  std::vector<DecisionStage> stages(2);
  stages[0].positive = 2;
  stages[0].negatives = {0, 1};
  stages[0].booster = BinaryBooster({t});
  stages[1].positive = 0;
  stages[1].negatives = {1};
  stages[1].booster = BinaryBooster({t});
  m.classifier = DecisionList(m.classes, stages);
  return m;
}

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

TEST(HmmModelFile, RoundTripWithAndWithoutHmm)
{
  std::string error;
  const std::string path = tempPath("plain.yaml");
  PlaceModel plain = smallModel();
  ASSERT_TRUE(savePlaceModel(path, plain, &error)) << error;
  PlaceModel back;
  ASSERT_TRUE(loadPlaceModel(path, &back, &error)) << error;
  EXPECT_FALSE(back.hmm.has_value());

  PlaceModel with = smallModel();
  HmmModel h = threeClass();
  h.transition_stay = stayTransition(3, 0.1 / 3.0);  // not short decimals: must read back bit-identically
  h.move_threshold_m = 0.07;
  h.move_threshold_rad = 0.11;
  with.hmm = h;
  with.hmm_notes = {{"observation", "confusion on 100 fresh scans"}};
  const std::string hpath = tempPath("hmm.yaml");
  ASSERT_TRUE(savePlaceModel(hpath, with, &error)) << error;
  PlaceModel hb;
  ASSERT_TRUE(loadPlaceModel(hpath, &hb, &error)) << error;
  ASSERT_TRUE(hb.hmm.has_value());
  EXPECT_EQ(hb.hmm->classes, h.classes);
  EXPECT_EQ(hb.hmm->observation, h.observation);
  EXPECT_EQ(hb.hmm->transition_move, h.transition_move);
  EXPECT_EQ(hb.hmm->transition_stay, h.transition_stay);
  EXPECT_DOUBLE_EQ(hb.hmm->move_threshold_m, 0.07);
  EXPECT_DOUBLE_EQ(hb.hmm->move_threshold_rad, 0.11);
  ASSERT_EQ(hb.hmm_notes.size(), 1u);
  EXPECT_EQ(hb.hmm_notes[0].second, "confusion on 100 fresh scans");
  std::remove(path.c_str());
  std::remove(hpath.c_str());

  // An inconsistent hmm is refused on save.
  with.hmm->transition_move[0] = 0.5;
  EXPECT_FALSE(savePlaceModel(hpath, with, &error));
  EXPECT_NE(error.find("transition_move row 0"), std::string::npos) << error;
}

TEST(HmmModelFile, CorruptSectionsAreRejectedWithTheFileNamed)
{
  PlaceModel with = smallModel();
  with.hmm = threeClass();
  std::string yaml;
  std::string error;
  ASSERT_TRUE(placeModelToYaml(with, &yaml, &error)) << error;
  const std::string path = tempPath("corrupt.yaml");
  const auto rejects = [&](const std::string& text, const std::string& expected)
  {
    {
      std::ofstream out(path, std::ios::binary);
      out << text;
    }
    PlaceModel m;
    std::string e;
    EXPECT_FALSE(loadPlaceModel(path, &m, &e));
    EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << e;
    EXPECT_NE(e.find(expected), std::string::npos) << e;
  };
  rejects(replaced(yaml, "[0.6, 0.3, 0.1]", "[0.6, 0.3, 0.2]"), "observation row 0 sums to 1.1");
  rejects(replaced(yaml, "[0.6, 0.3, 0.1]", "[0.8, 0.3, -0.1]"), "observation row 0 column 2");
  rejects(replaced(yaml, "[0.6, 0.3, 0.1]", "[0.7, 0.3]"), "hmm.observation[0]");
  rejects(replaced(yaml, "[0.7, 0.2, 0.1]", "[0.7, 0.2, x]"), "not a number");
  rejects(replaced(yaml, "classes: [corridor, doorway, room]\n  move", "classes: [doorway, corridor, room]\n  move"),
          "hmm.classes");
  rejects(replaced(yaml, "  transition_stay:", "  transition_stax:"), "hmm.transition_stay: missing");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace semantic_places
