#include <semantic_places/core/time_jump_detector.h>

#include <algorithm>
#include <cmath>

namespace semantic_places
{
bool TimeJumpConfig::validate(std::string* error) const
{
  if (!std::isfinite(jump_tolerance) || jump_tolerance <= 0.0)
  {
    if (error != nullptr)
    {
      *error = "~time_jump_tolerance must be a finite time > 0 s, got " + std::to_string(jump_tolerance);
    }
    return false;
  }
  if (!std::isfinite(max_future) || max_future <= 0.0)
  {
    if (error != nullptr)
    {
      *error = "~max_future must be a finite time > 0 s, got " + std::to_string(max_future);
    }
    return false;
  }
  return true;
}

const char* toString(StampVerdict verdict)
{
  switch (verdict)
  {
    case StampVerdict::OK:
      return "ok";
    case StampVerdict::LATE:
      return "late";
    case StampVerdict::JUMP_BACK:
      return "jump_back";
    case StampVerdict::FUTURE:
      return "future";
  }
  return "?";
}

TimeJumpDetector::TimeJumpDetector(const TimeJumpConfig& config) : config_(config)
{
}

StampVerdict TimeJumpDetector::check(double stamp, double now)
{
  const bool clock_valid = std::isfinite(now) && now > 0.0;
  if (clock_valid)
  {
    // The clock went back, and is behind the newest stamp too (else the stamps have already reported the jump).
    const bool clock_back = has_clock_ && now < last_clock_ - config_.jump_tolerance &&
                            (!has_last_ || now < last_stamp_ - config_.jump_tolerance);
    if (clock_back && !clock_jumped_)
    {
      clock_jumped_ = true;
      jumped_from_ = has_last_ ? std::max(last_clock_, last_stamp_) : last_clock_;
      has_last_ = false;
    }
    has_clock_ = true;
    last_clock_ = now;
  }
  if (!std::isfinite(stamp) || stamp <= 0.0)
  {
    return StampVerdict::OK;  // unstamped: neither compared nor recorded
  }
  if (clock_valid && stamp > now + config_.max_future)
  {
    ++future_;
    return StampVerdict::FUTURE;
  }
  if (clock_jumped_)
  {
    clock_jumped_ = false;
    ++jumps_;
    has_last_ = true;
    last_stamp_ = stamp;
    return StampVerdict::JUMP_BACK;
  }
  if (has_last_ && stamp < last_stamp_ - config_.jump_tolerance)
  {
    jumped_from_ = last_stamp_;
    ++jumps_;
    last_stamp_ = stamp;
    return StampVerdict::JUMP_BACK;
  }
  if (has_last_ && stamp < last_stamp_)
  {
    ++late_;
    return StampVerdict::LATE;
  }
  has_last_ = true;
  last_stamp_ = stamp;
  return StampVerdict::OK;
}

bool TimeJumpDetector::isFuture(double stamp, double now)
{
  const bool future = std::isfinite(now) && now > 0.0 && std::isfinite(stamp) && stamp > now + config_.max_future;
  if (future)
  {
    ++future_;
  }
  return future;
}

void TimeJumpDetector::forget()
{
  has_last_ = false;
  has_clock_ = false;
  clock_jumped_ = false;
}

}  // namespace semantic_places
