/**
 * @file door_evaluation.cpp
 * @brief Frame-by-frame door matching and scores (door_evaluation.h).
 */
#include "semantic_places/core/door_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace semantic_places
{
double DoorScores::precision() const
{
  const std::size_t n = true_positives + false_positives;
  return n == 0 ? 1.0 : static_cast<double>(true_positives) / static_cast<double>(n);
}

double DoorScores::recall() const
{
  const std::size_t n = true_positives + false_negatives;
  return n == 0 ? 1.0 : static_cast<double>(true_positives) / static_cast<double>(n);
}

double DoorScores::stateAccuracy() const
{
  return true_positives == 0 ? 1.0 : static_cast<double>(state_correct) / static_cast<double>(true_positives);
}

double DoorScores::observableStateAccuracy() const
{
  return observable == 0 ? 1.0 : static_cast<double>(observable_correct) / static_cast<double>(observable);
}

double DoorScores::centreErrorQuantile(double q) const
{
  if (centre_errors.empty())
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  std::vector<double> e = centre_errors;
  std::sort(e.begin(), e.end());
  const double pos = std::min(1.0, std::max(0.0, q)) * static_cast<double>(e.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(e.size() - 1, lo + 1);
  return e[lo] + (pos - static_cast<double>(lo)) * (e[hi] - e[lo]);
}

void scoreDoorFrame(const std::vector<DoorPoint>& detections, const std::vector<DoorPoint>& truth, double max_distance,
                    DoorScores* scores)
{
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < detections.size(); ++i)
  {
    for (std::size_t j = 0; j < truth.size(); ++j)
    {
      const double d = std::hypot(detections[i].x - truth[j].x, detections[i].y - truth[j].y);
      if (d <= max_distance)
      {
        pairs.emplace_back(d, i, j);
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> det_used(detections.size(), false), truth_used(truth.size(), false);
  for (const auto& [d, i, j] : pairs)
  {
    if (det_used[i] || truth_used[j])
    {
      continue;
    }
    det_used[i] = true;
    truth_used[j] = true;
    if (!truth[j].expected)
    {
      ++scores->ignored;
      continue;
    }
    ++scores->true_positives;
    scores->centre_errors.push_back(d);
    const auto ts = static_cast<std::size_t>(truth[j].state);
    const auto ds = static_cast<std::size_t>(detections[i].state);
    if (ts < 4 && ds < 4)
    {
      ++scores->confusion[ts][ds];
    }
    const bool correct = truth[j].state == detections[i].state;
    scores->state_correct += correct ? 1 : 0;
    if (truth[j].state_observable)
    {
      ++scores->observable;
      scores->observable_correct += correct ? 1 : 0;
    }
  }
  for (std::size_t i = 0; i < detections.size(); ++i)
  {
    if (!det_used[i])
    {
      ++scores->false_positives;
    }
  }
  for (std::size_t j = 0; j < truth.size(); ++j)
  {
    if (!truth_used[j] && truth[j].expected)
    {
      ++scores->false_negatives;
    }
  }
}

}  // namespace semantic_places
