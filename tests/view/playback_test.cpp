// Playback: when the view shows each tick of a robot it advances, on made-up wall-clock instants.

#include "omni/view/playback.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace omni::view {
namespace {

using Clock = Playback::Clock;
using std::chrono::microseconds;

constexpr std::uint64_t kPeriodUs = 15000;  // the paper robot's T

TEST(PlaybackTest, TheFirstTickIsShownAtOnce) {
  Playback dut(1.0);
  const Clock::time_point now{};
  EXPECT_EQ(dut.on_tick(kPeriodUs, now), now);
}

TEST(PlaybackTest, EachTickIsDueItsRobotTimeGapOverTheSpeedAfterTheOneBefore) {
  Playback dut(2.0);
  const Clock::time_point start{};
  (void)dut.on_tick(0, start);
  // Twice real time: a 15 ms tick every 7.5 ms of wall time, however early the loop asks.
  EXPECT_EQ(dut.on_tick(kPeriodUs, start) - start, microseconds(7500));
  EXPECT_EQ(dut.on_tick(2 * kPeriodUs, start + microseconds(1000)) - start, microseconds(15000));
}

TEST(PlaybackTest, ThePaceFollowsThePeriodFromTheTickItChanges) {
  Playback dut(1.0);
  const Clock::time_point start{};
  (void)dut.on_tick(0, start);
  EXPECT_EQ(dut.on_tick(15000, start) - start, microseconds(15000));
  // The robot's period is now 30 ms (an update, a reset to a 30 ms case): 15 + 30 ms.
  EXPECT_EQ(dut.on_tick(45000, start) - start, microseconds(45000));
}

TEST(PlaybackTest, APausedRobotAdvancesOnlyByItsSteps) {
  Playback dut(1.0);
  const Clock::time_point start{};
  (void)dut.on_tick(0, start);
  dut.set_paused(true);
  EXPECT_FALSE(dut.may_advance());
  dut.step_once();
  dut.step_once();
  EXPECT_TRUE(dut.may_advance());
  const Clock::time_point now = start + microseconds(500000);
  EXPECT_EQ(dut.on_tick(kPeriodUs, now), now);  // a step is shown at once
  EXPECT_TRUE(dut.may_advance());               // one step left
  (void)dut.on_tick(2 * kPeriodUs, now);
  EXPECT_FALSE(dut.may_advance());
}

TEST(PlaybackTest, ResumingStartsThePaceAfreshFromTheResume) {
  Playback dut(1.0);
  const Clock::time_point start{};
  (void)dut.on_tick(0, start);
  dut.set_paused(true);
  dut.set_paused(false);
  // 10 s later: shown at once (not 15 ms after the tick before the pause, nor a burst to catch up).
  const Clock::time_point later = start + std::chrono::seconds(10);
  EXPECT_EQ(dut.on_tick(kPeriodUs, later), later);
  EXPECT_EQ(dut.on_tick(2 * kPeriodUs, later) - later, microseconds(15000));
}

TEST(PlaybackTest, ARobotClockThatGoesBackStartsThePaceAfresh) {
  Playback dut(1.0);
  const Clock::time_point start{};
  (void)dut.on_tick(3000000, start);
  (void)dut.on_tick(3015000, start);  // due at 15 ms
  const Clock::time_point now = start + microseconds(16000);
  EXPECT_EQ(dut.on_tick(0, now), now);  // a reset: robot time 0 again
  EXPECT_EQ(dut.on_tick(kPeriodUs, now) - now, microseconds(15000));
}

TEST(PlaybackTest, ATickFarBehindTheClockStartsThePaceAfreshInsteadOfBursting) {
  Playback dut(1.0);
  const Clock::time_point start{};
  (void)dut.on_tick(0, start);
  // Due at 15 ms, found at 2 s (a stalled machine): more than kMaxLagS late.
  const Clock::time_point late = start + std::chrono::seconds(2);
  EXPECT_EQ(dut.on_tick(kPeriodUs, late), late);
  EXPECT_EQ(dut.on_tick(2 * kPeriodUs, late) - late, microseconds(15000));
}

TEST(PlaybackTest, AFewTicksBehindCatchUpTickByTick) {
  Playback dut(1.0);
  const Clock::time_point start{};
  (void)dut.on_tick(0, start);
  // Found 100 ms in, within kMaxLagS: each keeps its own instant, so robot time keeps to wall time.
  const Clock::time_point now = start + microseconds(100000);
  EXPECT_EQ(dut.on_tick(kPeriodUs, now) - start, microseconds(15000));
  EXPECT_EQ(dut.on_tick(2 * kPeriodUs, now) - start, microseconds(30000));
}

TEST(PlaybackTest, ASpeedOutsideTheRangeIsRefusedWithItsRange) {
  try {
    Playback dut(0.0);
    FAIL() << "speed 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(0, 1000]"), std::string::npos) << e.what();
  }
  Playback dut(1.0);
  EXPECT_THROW(dut.set_speed(1001.0), std::invalid_argument);
  EXPECT_DOUBLE_EQ(dut.speed(), 1.0);
}

}  // namespace
}  // namespace omni::view
