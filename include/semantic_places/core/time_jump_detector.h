/**
 * @file time_jump_detector.h
 * @brief Detects time going backwards (a bag loop, a clock reset) and messages stamped far in the future.
 *
 * One detector watches one time-ordered input stream of a nodelet (its scans, its place messages, ...) together
 * with the clock the nodelet runs on (ROS time: /clock under /use_sim_time, else the wall clock). Every input
 * message is passed through check() with its header stamp and the current time, both in seconds, and the verdict
 * says what to do with it:
 *
 * - StampVerdict::FUTURE: the stamp is more than max_future ahead of a valid clock: skip the message. Nothing else
 *   changes (the "last stamp" is not moved, so a single bad stamp never poisons the detector).
 * - StampVerdict::JUMP_BACK: the stamp is older than the newest one seen by more than jump_tolerance, or the clock
 *   itself went back by more than jump_tolerance since the previous check: the time of the stream jumped back.
 *   Reset the temporal state, then process the message (it is the first of the new run). Reported once per jump:
 *   after a clock jump, the stamps are compared against the new run only.
 * - StampVerdict::LATE: older than the newest stamp, but by no more than jump_tolerance (a small reordering):
 *   process it as usual; the newest stamp is kept.
 * - StampVerdict::OK: in order.
 *
 * A clock value <= 0 or not finite means "no valid clock" (ROS time before the first /clock message): then only
 * the stamps are compared. The clock counts as jumped back only when it is also behind the newest stamp by more
 * than jump_tolerance, so a bag loop whose first new message arrives before the new /clock value is one jump, not
 * two. A stamp <= 0 or not finite (an unstamped message) is OK and neither compared nor recorded. ROS-free: the
 * nodelets convert ros::Time with toSec().
 */
#ifndef SEMANTIC_PLACES_CORE_TIME_JUMP_DETECTOR_H
#define SEMANTIC_PLACES_CORE_TIME_JUMP_DETECTOR_H

#include <cstddef>
#include <string>

namespace semantic_places
{
/// Tolerances of a TimeJumpDetector, in seconds.
struct TimeJumpConfig
{
  double jump_tolerance = 1.0;  ///< s; a stamp (or the clock) this much older than the newest one is a jump back
  double max_future = 10.0;     ///< s; a stamp this much ahead of a valid clock is skipped

  /// True when both are finite and > 0; else false with a message naming the parameter in *error.
  bool validate(std::string* error) const;
};

/// What to do with one input message (see the file comment).
enum class StampVerdict
{
  OK,         ///< in order: process
  LATE,       ///< slightly out of order (within jump_tolerance): process, the newest stamp is kept
  JUMP_BACK,  ///< time jumped back: reset the temporal state, then process
  FUTURE      ///< more than max_future ahead of the clock: skip, nothing else changes
};

/// "ok", "late", "jump_back" or "future".
const char* toString(StampVerdict verdict);

/// Watches the stamps of one input stream and the clock (see the file comment). Not thread-safe: guard it.
class TimeJumpDetector
{
public:
  /// Uses the default TimeJumpConfig.
  TimeJumpDetector() = default;
  /// config must be valid (TimeJumpConfig::validate()).
  explicit TimeJumpDetector(const TimeJumpConfig& config);

  /**
   * Classifies the message stamped stamp (s) at clock time now (s; <= 0 or not finite: no valid clock) and
   * updates the newest stamp, the last clock value and the counters.
   */
  StampVerdict check(double stamp, double now);

  /**
   * Only the future test, for a secondary input of the nodelet whose stamps are not compared with the stream:
   * true (and counted in future()) when stamp is more than max_future ahead of a valid clock now. Changes nothing
   * else.
   */
  bool isFuture(double stamp, double now);

  /// Forgets the newest stamp and the last clock value (e.g. after the nodelet's own reset service); keeps counts.
  void forget();

  /// True once a message has been accepted since construction, a jump or forget().
  bool hasLastStamp() const
  {
    return has_last_;
  }
  /// The newest accepted stamp (s); meaningful when hasLastStamp().
  double lastStamp() const
  {
    return last_stamp_;
  }
  /// The stamp (s) the time jumped back from at the last JUMP_BACK (the newest stamp or clock value before it).
  double jumpedFrom() const
  {
    return jumped_from_;
  }
  /// Jumps back reported so far.
  std::size_t jumps() const
  {
    return jumps_;
  }
  /// Messages found too far in the future so far (check() and isFuture()).
  std::size_t future() const
  {
    return future_;
  }
  /// Messages slightly out of order so far.
  std::size_t late() const
  {
    return late_;
  }
  const TimeJumpConfig& config() const
  {
    return config_;
  }

private:
  TimeJumpConfig config_;
  bool has_last_ = false;
  double last_stamp_ = 0.0;
  bool has_clock_ = false;
  double last_clock_ = 0.0;
  bool clock_jumped_ = false;  ///< the clock went back; the next accepted message reports the jump
  double jumped_from_ = 0.0;
  std::size_t jumps_ = 0;
  std::size_t future_ = 0;
  std::size_t late_ = 0;
};

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_TIME_JUMP_DETECTOR_H
