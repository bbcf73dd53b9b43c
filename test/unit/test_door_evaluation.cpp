// Frame-by-frame door matching (core/door_evaluation.h) against hand-computed counts.
#include <gtest/gtest.h>

#include <cmath>

#include "semantic_places/core/door_evaluation.h"

using semantic_places::DetectedDoorState;
using semantic_places::DoorPoint;
using semantic_places::DoorScores;
using semantic_places::scoreDoorFrame;

namespace
{
DoorPoint at(double x, double y, DetectedDoorState s, bool expected = true)
{
  DoorPoint p;
  p.x = x;
  p.y = y;
  p.state = s;
  p.expected = expected;
  return p;
}
}  // namespace

TEST(DoorEvaluation, CountsTruePositivesFalsePositivesMissesAndIgnoredDetections)
{
  const DetectedDoorState C = DetectedDoorState::CLOSED, O = DetectedDoorState::OPEN, H = DetectedDoorState::HALF_OPEN;
  DoorScores s;
  // Frame 1: A closed, B open, C half-open but not expected (cut off); a detection far from every door.
  scoreDoorFrame({at(0.1, 0.0, C), at(5.0, 0.2, H), at(10.05, 0.0, H), at(20.0, 0.0, O)},
                 {at(0.0, 0.0, C), at(5.0, 0.0, O), at(10.0, 0.0, H, false)}, 0.3, &s);
  // Frame 2: A expected, nothing detected.
  scoreDoorFrame({}, {at(0.0, 0.0, C)}, 0.3, &s);
  EXPECT_EQ(s.true_positives, 2u);
  EXPECT_EQ(s.false_positives, 1u);
  EXPECT_EQ(s.false_negatives, 1u);
  EXPECT_EQ(s.ignored, 1u);
  EXPECT_DOUBLE_EQ(s.precision(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.recall(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.stateAccuracy(), 0.5);
  EXPECT_EQ(s.confusion[0][0], 1u);                      // closed -> closed
  EXPECT_EQ(s.confusion[1][2], 1u);                      // open -> half_open
  EXPECT_NEAR(s.centreErrorQuantile(0.5), 0.15, 1e-12);  // errors 0.1 and 0.2
  EXPECT_NEAR(s.centreErrorQuantile(1.0), 0.2, 1e-12);
}

TEST(DoorEvaluation, MatchesOneToOneNearestFirst)
{
  DoorScores s;
  const DetectedDoorState O = DetectedDoorState::OPEN;
  // Two detections of one door: the nearer is the match, the other a false positive; a door 0.31 m away is missed.
  scoreDoorFrame({at(0.2, 0.0, O), at(0.05, 0.0, O), at(3.31, 0.0, O)}, {at(0.0, 0.0, O), at(3.0, 0.0, O)}, 0.3, &s);
  EXPECT_EQ(s.true_positives, 1u);
  EXPECT_EQ(s.false_positives, 2u);
  EXPECT_EQ(s.false_negatives, 1u);
  ASSERT_EQ(s.centre_errors.size(), 1u);
  EXPECT_NEAR(s.centre_errors[0], 0.05, 1e-12);
}

TEST(DoorEvaluation, ScoresTheObservableStatesSeparately)
{
  DoorScores s;
  DoorPoint hidden_leaf = at(0.0, 0.0, DetectedDoorState::HALF_OPEN);
  hidden_leaf.state_observable = false;
  scoreDoorFrame({at(0.0, 0.0, DetectedDoorState::OPEN), at(4.0, 0.0, DetectedDoorState::CLOSED)},
                 {hidden_leaf, at(4.0, 0.0, DetectedDoorState::CLOSED)}, 0.3, &s);
  EXPECT_DOUBLE_EQ(s.stateAccuracy(), 0.5);
  EXPECT_EQ(s.observable, 1u);
  EXPECT_DOUBLE_EQ(s.observableStateAccuracy(), 1.0);
}

TEST(DoorEvaluation, IsPerfectWhenThereIsNothingToFindOrFind)
{
  DoorScores s;
  scoreDoorFrame({}, {at(0.0, 0.0, DetectedDoorState::OPEN, false)}, 0.3, &s);
  EXPECT_DOUBLE_EQ(s.precision(), 1.0);
  EXPECT_DOUBLE_EQ(s.recall(), 1.0);
  EXPECT_TRUE(std::isnan(s.centreErrorQuantile(0.5)));
}
