// RealTimePacer: the wall-clock instants of a simulated robot's ticks, following its period; the
// absolute sleep to them, the real-time scheduling class, and SimNode's record of its ticks' lateness.

#include "omni/link/pacer.hpp"

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "omni/link/sim_node.hpp"
#include "omni/plant/robot_config.hpp"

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

TEST(SleepUntilTest, ItWakesNoEarlierThanTheDeadlineAndADeadlinePastReturnsAtOnce) {
  const Clock::time_point deadline = Clock::now() + microseconds(3000);
  sleep_until(deadline);
  EXPECT_GE(Clock::now(), deadline);  // an absolute deadline: never early
  const Clock::time_point before = Clock::now();
  sleep_until(before - microseconds(1000));
  EXPECT_LT(Clock::now() - before, std::chrono::milliseconds(500));  // did not wait for anything
}

TEST(RealtimeSchedulingTest, PriorityZeroLeavesTheSchedulerAloneAndOtherwiseItSaysWhatItGot) {
  EXPECT_EQ(use_realtime_scheduling(0), "the default scheduler (--rt-priority 0)");
  std::string got;
  std::thread t([&got] { got = use_realtime_scheduling(5); });  // a thread of its own: undone with it
  t.join();
  EXPECT_TRUE(got == "SCHED_FIFO priority 5" ||
              got.rfind("the default scheduler (SCHED_FIFO priority 5 refused: ", 0) == 0)
      << got;
}

TEST(SimNodePacingTest, RealTimeTicksAreCountedWithHowLateTheyBeganNeverEarly) {
  lcm::LCM bus("memq://");
  ASSERT_TRUE(bus.good());
  SimNode node(bus, plant::RobotConfig{}, {"p", false, "test", {}, {}});
  EXPECT_EQ(node.pacing().ticks, 0);
  const std::atomic<bool> never{false};
  node.run(never, 0.2);  // 13 periods of 15 ms
  const SimNode::Pacing p = node.pacing();
  EXPECT_GE(p.ticks, 5);
  EXPECT_LE(p.ticks, 14);
  EXPECT_GE(p.p50_us, 0.0);  // an absolute deadline: a tick never begins before its instant
  EXPECT_LE(p.p50_us, p.p99_us);
  EXPECT_LE(p.p99_us, p.max_us);
}

}  // namespace
}  // namespace omni::link
