#pragma once
// Real time for a simulated robot: the wall-clock instants its firmware ticks fall on. The period
// may change from one tick to the next (a reset to another case, a period update), and the pace
// follows it from the tick it changes, as the hardware's timer would.

#include <chrono>
#include <string>

namespace omni::link {

/// Sleeps until the instant t of RealTimePacer::Clock (CLOCK_MONOTONIC), as an absolute deadline
/// (clock_nanosleep with TIMER_ABSTIME): a wake-up that comes late makes no later deadline later.
void sleep_until(std::chrono::steady_clock::time_point t) noexcept;

/// Puts the calling thread in the real-time scheduling class (SCHED_FIFO at priority, 1..99) and
/// its timer slack to 1 ns, where the user may (root, CAP_SYS_NICE or an rtprio limit); priority 0
/// leaves the scheduler alone. Says what the thread got, for a start line: "SCHED_FIFO priority
/// 10", or the default class and why (the error the kernel gave).
[[nodiscard]] std::string use_realtime_scheduling(int priority);

class RealTimePacer {
 public:
  using Clock = std::chrono::steady_clock;

  /// The first tick falls one period_s after start.
  explicit RealTimePacer(double period_s, Clock::time_point start = Clock::now())
      : next_(start + duration(period_s)) {}

  /// When the next tick is due.
  [[nodiscard]] Clock::time_point next_tick() const noexcept { return next_; }
  [[nodiscard]] bool due(Clock::time_point now) const noexcept { return now >= next_; }
  /// The due tick ran; the one after it is due period_s (the robot's period now) later. A loop that
  /// fell behind catches up tick by tick, so that robot time keeps to wall time on average.
  void ticked(double period_s) noexcept { next_ += duration(period_s); }

 private:
  static Clock::duration duration(double seconds) noexcept {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }
  Clock::time_point next_;
};

}  // namespace omni::link
