// RealTimePacer: the wall-clock instants of a simulated robot's ticks, following its period.

#include "omni/link/pacer.hpp"

#include <chrono>

#include <gtest/gtest.h>

namespace omni::link {
namespace {

using Clock = RealTimePacer::Clock;
using std::chrono::microseconds;

TEST(RealTimePacerTest, TheFirstTickFallsOnePeriodAfterTheStart) {
  const Clock::time_point start{};
  RealTimePacer dut(0.015, start);
  EXPECT_EQ(dut.next_tick() - start, microseconds(15000));
  EXPECT_FALSE(dut.due(start + microseconds(14999)));
  EXPECT_TRUE(dut.due(start + microseconds(15000)));
}

TEST(RealTimePacerTest, ThePaceFollowsThePeriodFromTheTickItChanges) {
  // Found from outside: a case with period_s 0.03 over LCM played 2.01 s of robot time in 1.03 s,
  // the pace fixed at the start-up period of 15 ms.
  const Clock::time_point start{};
  RealTimePacer dut(0.015, start);
  dut.ticked(0.015);  // tick 1 at 15 ms; the next at 30 ms
  EXPECT_EQ(dut.next_tick() - start, microseconds(30000));
  for (int k = 0; k < 100; ++k) {
    dut.ticked(0.030);  // a reset to a 30 ms case: 100 ticks of 30 ms
  }
  EXPECT_EQ(dut.next_tick() - start, microseconds(30000 + 100 * 30000));  // 3.03 s
}

TEST(RealTimePacerTest, ALoopThatFellBehindCatchesUpTickByTick) {
  const Clock::time_point start{};
  RealTimePacer dut(0.01, start);
  const Clock::time_point late = start + microseconds(55000);  // 5.5 periods in
  int ticks = 0;
  while (dut.due(late)) {
    dut.ticked(0.01);
    ++ticks;
  }
  EXPECT_EQ(ticks, 5);  // 10, 20, 30, 40, 50 ms: robot time keeps to wall time
}

}  // namespace
}  // namespace omni::link
