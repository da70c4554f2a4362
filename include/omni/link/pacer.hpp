#pragma once
// Real time for a simulated robot: the wall-clock instants its firmware ticks fall on. The period
// may change from one tick to the next (a reset to another case, a period update), and the pace
// follows it from the tick it changes, as the hardware's timer would.

#include <chrono>

namespace omni::link {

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
