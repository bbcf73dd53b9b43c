/**
 * @file door_evaluation.h
 * @brief Scoring detected doors against ground-truth doors, frame by frame (evaluate_doors).
 *
 * Matching in one frame: every (detection, true door) pair whose centres are at most max_distance apart
 * (horizontal, map frame) is a candidate; pairs are taken greedily by increasing distance, one-to-one. A detection
 * matched to an expected door (one that should be seen in that frame) is a true positive; matched to a door that is
 * not expected (seen only partly, too far, too oblique) it is ignored, neither true nor false; unmatched it is a false
 * positive. An expected door left unmatched is a false negative. The state is scored on the true positives.
 */
#ifndef SEMANTIC_PLACES_CORE_DOOR_EVALUATION_H
#define SEMANTIC_PLACES_CORE_DOOR_EVALUATION_H

#include <array>
#include <cstddef>
#include <vector>

#include "semantic_places/core/door_detector.h"

namespace semantic_places
{
/// A door's centre (m, map frame) and state.
struct DoorPoint
{
  double x = 0.0;
  double y = 0.0;
  DetectedDoorState state = DetectedDoorState::UNKNOWN;
  bool expected = true;  ///< ground truth only: should be detected in this frame
  /// Ground truth only: the state can be seen (false for a half-open door whose leaf is hidden from the camera: it
  /// looks open).
  bool state_observable = true;
};

/// Totals over frames.
struct DoorScores
{
  std::size_t true_positives = 0;
  std::size_t false_positives = 0;
  std::size_t false_negatives = 0;
  std::size_t ignored = 0;             ///< detections of doors not expected in their frame
  std::size_t state_correct = 0;       ///< true positives with the true state
  std::size_t observable = 0;          ///< true positives whose state can be seen
  std::size_t observable_correct = 0;  ///< ... and was detected
  /// confusion[true state][detected state], states indexed by DetectedDoorState (CLOSED, OPEN, HALF_OPEN, UNKNOWN).
  std::array<std::array<std::size_t, 4>, 4> confusion{};
  std::vector<double> centre_errors;  ///< m, per true positive

  double precision() const;      ///< TP / (TP + FP); 1 when nothing was detected
  double recall() const;         ///< TP / (TP + FN); 1 when nothing was expected
  double stateAccuracy() const;  ///< state_correct / TP; 1 without true positives
  /// observable_correct / observable; 1 without such true positives.
  double observableStateAccuracy() const;
  /// The q-quantile (0..1, linear interpolation) of the centre errors; NaN without true positives.
  double centreErrorQuantile(double q) const;
};

/// Scores one frame into *scores (file comment).
void scoreDoorFrame(const std::vector<DoorPoint>& detections, const std::vector<DoorPoint>& truth, double max_distance,
                    DoorScores* scores);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_DOOR_EVALUATION_H
