#pragma once
// Real time for a simulated robot: the wall-clock instants its firmware ticks fall on. The period
// may change from one tick to the next (a reset to another case, a period update), and the pace
// follows it from the tick it changes, as the hardware's timer would.

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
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

/// A real-time loop leaves the bus's wait this long before a tick and sleeps to the tick's absolute
/// instant (sleep_until), so that a late return from select or a handler makes no tick late.
inline constexpr auto kWakeEarly = std::chrono::microseconds(300);

/// How late a real-time loop's ticks began after their instants, over the last 8192 of them.
class Lateness {
 public:
  struct Summary {
    std::int64_t count = 0;  ///< ticks the figures are over (0: none yet)
    double p50_us = 0.0;
    double p99_us = 0.0;
    double max_us = 0.0;
  };
  void record(float late_us) noexcept { us_[count_++ % us_.size()] = late_us; }
  [[nodiscard]] Summary summary() const;

 private:
  std::array<float, 8192> us_{};  // a ring
  std::size_t count_ = 0;
};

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
