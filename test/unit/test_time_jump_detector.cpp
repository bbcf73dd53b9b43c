// Unit tests of TimeJumpDetector (time going backwards, messages far in the future), against hand-computed stamps.
#include <gtest/gtest.h>
#include <semantic_places/core/time_jump_detector.h>

#include <cmath>
#include <limits>
#include <string>

namespace semantic_places
{
namespace
{
TimeJumpDetector detector(double tolerance = 1.0, double max_future = 10.0)
{
  TimeJumpConfig c;
  c.jump_tolerance = tolerance;
  c.max_future = max_future;
  return TimeJumpDetector(c);
}

TEST(TimeJumpConfig, RefusesNonPositiveOrNonFiniteTolerancesNamingTheParameter)
{
  TimeJumpConfig c;
  std::string error;
  EXPECT_TRUE(c.validate(&error));
  c.jump_tolerance = 0.0;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("~time_jump_tolerance"), std::string::npos) << error;
  c.jump_tolerance = 1.0;
  c.max_future = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("~max_future"), std::string::npos) << error;
  c.max_future = -1.0;
  EXPECT_FALSE(c.validate(nullptr));
}

TEST(TimeJumpDetector, InOrderStampsAreOkAndTheNewestIsKept)
{
  TimeJumpDetector d = detector();
  EXPECT_FALSE(d.hasLastStamp());
  EXPECT_EQ(d.check(100.0, 100.0), StampVerdict::OK);
  EXPECT_EQ(d.check(100.1, 100.1), StampVerdict::OK);
  EXPECT_EQ(d.check(100.1, 100.2), StampVerdict::OK);  // an equal stamp is in order
  EXPECT_TRUE(d.hasLastStamp());
  EXPECT_DOUBLE_EQ(d.lastStamp(), 100.1);
  EXPECT_EQ(d.jumps(), 0u);
  EXPECT_EQ(d.late(), 0u);
}

TEST(TimeJumpDetector, SmallReorderingIsLateAndDoesNotMoveTheNewestStamp)
{
  TimeJumpDetector d = detector(1.0);
  d.check(100.0, 0.0);
  EXPECT_EQ(d.check(99.5, 0.0), StampVerdict::LATE);  // 0.5 s back < 1 s tolerance
  EXPECT_EQ(d.check(99.0, 0.0), StampVerdict::LATE);  // exactly the tolerance: still late
  EXPECT_DOUBLE_EQ(d.lastStamp(), 100.0);
  EXPECT_EQ(d.late(), 2u);
  EXPECT_EQ(d.jumps(), 0u);
}

TEST(TimeJumpDetector, StampOlderThanTheToleranceIsAJumpBackAndStartsANewRun)
{
  TimeJumpDetector d = detector(1.0);
  d.check(160.0, 0.0);
  EXPECT_EQ(d.check(158.9, 0.0), StampVerdict::JUMP_BACK);  // 1.1 s back
  EXPECT_DOUBLE_EQ(d.jumpedFrom(), 160.0);
  EXPECT_DOUBLE_EQ(d.lastStamp(), 158.9);
  EXPECT_EQ(d.check(159.0, 0.0), StampVerdict::OK);  // the new run continues from there
  EXPECT_EQ(d.jumps(), 1u);
}

TEST(TimeJumpDetector, BagLoopUnderSimTimeIsOneJumpWhicheverComesFirstClockOrStamp)
{
  // Clock first: /clock is back at 100 s when the first scan of the second loop (stamp 100.05) arrives.
  TimeJumpDetector clock_first = detector();
  for (int k = 0; k < 600; ++k)  // 100.0 .. 159.9 s at 10 Hz
  {
    const double t = 100.0 + 0.1 * k;
    ASSERT_NE(clock_first.check(t, t + 0.01), StampVerdict::JUMP_BACK);
  }
  EXPECT_EQ(clock_first.check(100.05, 100.06), StampVerdict::JUMP_BACK);
  EXPECT_NEAR(clock_first.jumpedFrom(), 159.91, 1e-6);
  EXPECT_EQ(clock_first.check(100.15, 100.16), StampVerdict::OK);
  EXPECT_EQ(clock_first.jumps(), 1u);

  // Stamp first: the scan arrives while the clock still shows the end of the first loop, /clock follows.
  TimeJumpDetector stamp_first = detector();
  for (int k = 0; k < 600; ++k)
  {
    const double t = 100.0 + 0.1 * k;
    stamp_first.check(t, t + 0.01);
  }
  EXPECT_EQ(stamp_first.check(100.05, 159.95), StampVerdict::JUMP_BACK);
  EXPECT_EQ(stamp_first.check(100.15, 100.16), StampVerdict::OK);  // the clock's own jump is the same jump
  EXPECT_EQ(stamp_first.check(100.25, 100.26), StampVerdict::OK);
  EXPECT_EQ(stamp_first.jumps(), 1u);
}

TEST(TimeJumpDetector, ClockJumpIsReportedByTheNextAcceptedMessageNotByAStaleOne)
{
  TimeJumpDetector d = detector(1.0, 10.0);
  d.check(150.0, 150.0);
  // /clock reset to 100 s; a scan of the old run (150.1) is still queued: 50 s in the future, skipped.
  EXPECT_EQ(d.check(150.1, 100.0), StampVerdict::FUTURE);
  EXPECT_EQ(d.jumps(), 0u);
  EXPECT_EQ(d.check(100.1, 100.1), StampVerdict::JUMP_BACK);
  EXPECT_DOUBLE_EQ(d.jumpedFrom(), 150.0);
  EXPECT_EQ(d.check(100.2, 100.2), StampVerdict::OK);
  EXPECT_EQ(d.jumps(), 1u);
  EXPECT_EQ(d.future(), 1u);
}

TEST(TimeJumpDetector, ClockGoingBackWithoutMessagesIsOneJump)
{
  TimeJumpDetector d = detector();
  d.check(100.0, 100.0);
  d.check(0.0, 50.0);  // an unstamped message at clock 50: the clock went back 50 s
  d.check(0.0, 49.0);  // still the same jump
  EXPECT_EQ(d.jumps(), 0u);
  EXPECT_EQ(d.check(49.5, 49.5), StampVerdict::JUMP_BACK);
  EXPECT_EQ(d.jumps(), 1u);
}

TEST(TimeJumpDetector, FutureStampIsSkippedAndNeverPoisonsTheLastStamp)
{
  TimeJumpDetector d = detector(1.0, 10.0);
  EXPECT_EQ(d.check(1000.0, 1000.0), StampVerdict::OK);
  EXPECT_EQ(d.check(1000.0 + 3600.0, 1000.1), StampVerdict::FUTURE);  // one hour ahead
  EXPECT_EQ(d.check(1010.1, 1000.1), StampVerdict::OK);               // exactly 10 s ahead: accepted
  EXPECT_DOUBLE_EQ(d.lastStamp(), 1010.1);
  EXPECT_EQ(d.check(1010.2, 1000.2), StampVerdict::OK);  // not compared with the skipped one
  EXPECT_EQ(d.future(), 1u);
  EXPECT_EQ(d.jumps(), 0u);
}

TEST(TimeJumpDetector, WithoutAValidClockOnlyStampsAreCompared)
{
  TimeJumpDetector d = detector();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(d.check(5000.0, 0.0), StampVerdict::OK);  // sim time before /clock: no future test
  EXPECT_EQ(d.check(5001.0, nan), StampVerdict::OK);
  EXPECT_FALSE(d.isFuture(1e9, 0.0));
  EXPECT_EQ(d.check(10.0, -1.0), StampVerdict::JUMP_BACK);
  EXPECT_EQ(d.future(), 0u);
}

TEST(TimeJumpDetector, UnstampedMessagesAreNeitherComparedNorRecorded)
{
  TimeJumpDetector d = detector();
  d.check(100.0, 0.0);
  EXPECT_EQ(d.check(0.0, 0.0), StampVerdict::OK);
  EXPECT_EQ(d.check(std::numeric_limits<double>::infinity(), 0.0), StampVerdict::OK);
  EXPECT_DOUBLE_EQ(d.lastStamp(), 100.0);
  EXPECT_EQ(d.check(100.1, 0.0), StampVerdict::OK);
  EXPECT_EQ(d.jumps(), 0u);
}

TEST(TimeJumpDetector, IsFutureCountsWithoutTouchingTheStream)
{
  TimeJumpDetector d = detector(1.0, 10.0);
  d.check(100.0, 100.0);
  EXPECT_TRUE(d.isFuture(200.0, 100.0));
  EXPECT_FALSE(d.isFuture(105.0, 100.0));
  EXPECT_EQ(d.future(), 1u);
  EXPECT_DOUBLE_EQ(d.lastStamp(), 100.0);
  EXPECT_EQ(d.check(100.1, 100.1), StampVerdict::OK);
}

TEST(TimeJumpDetector, ForgetStartsAfreshButKeepsTheCounts)
{
  TimeJumpDetector d = detector();
  d.check(100.0, 100.0);
  d.check(50.0, 100.0);
  ASSERT_EQ(d.jumps(), 1u);
  d.forget();
  EXPECT_FALSE(d.hasLastStamp());
  EXPECT_EQ(d.check(10.0, 10.0), StampVerdict::OK);  // no comparison with the forgotten stamp or clock
  EXPECT_EQ(d.jumps(), 1u);
}

TEST(StampVerdict, HasStableNames)
{
  EXPECT_STREQ(toString(StampVerdict::OK), "ok");
  EXPECT_STREQ(toString(StampVerdict::LATE), "late");
  EXPECT_STREQ(toString(StampVerdict::JUMP_BACK), "jump_back");
  EXPECT_STREQ(toString(StampVerdict::FUTURE), "future");
}

}  // namespace
}  // namespace semantic_places
