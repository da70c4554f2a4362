#pragma once
// When the view shows each tick of a robot it drives: at the wall clock's pace times a speed
// factor, following the robot's own clock (so a period that changes, by a reset or an update,
// changes the pace from the tick it changes), paused and stepped on demand. No threads and no
// clock of its own: the caller passes the wall-clock instant, so tests pass made-up ones.

#include <chrono>
#include <cstdint>
#include <optional>

#include "omni/link/pacer.hpp"

namespace omni::view {

class Playback {
 public:
  /// The wall clock the instants are of.
  using Clock = link::RealTimePacer::Clock;

  /// The gap between two ticks' robot times beyond which the second starts the pace afresh (a
  /// reset's clock going back, a recording's gap), s: the longest firmware period the robot takes.
  static constexpr double kMaxTickGapS = 1.0;
  /// How far the shown ticks may fall behind the wall clock (a stalled machine, a slow link) before
  /// the pace starts afresh instead of catching up tick by tick, s.
  static constexpr double kMaxLagS = 0.5;

  /// @param speed robot seconds per wall-clock second; (0, 1000].
  /// @throws std::invalid_argument for a speed outside that range.
  explicit Playback(double speed = 1.0);

  /// Whether the robot may advance to its next tick now: not paused, or a step asked for.
  [[nodiscard]] bool may_advance() const noexcept { return !paused_ || steps_ > 0; }

  /// A tick of the robot happened, its robot time robot_time_us (RobotLink::time_us()), found at
  /// now: returns the wall-clock instant to show it at. The first tick, the first after a pause, a
  /// speed change or a robot time gap outside (0, kMaxTickGapS], and a tick more than kMaxLagS late
  /// are shown at once and start the pace afresh; each later tick is due its robot-time gap / speed
  /// after the one before (link::RealTimePacer). While paused the tick uses up one step and is
  /// shown at once.
  [[nodiscard]] Clock::time_point on_tick(std::uint64_t robot_time_us, Clock::time_point now);

  /// Pauses (the robot advances only by step_once()) or resumes.
  void set_paused(bool paused) noexcept;
  /// While paused: lets the robot advance by one tick. Ignored while playing.
  void step_once() noexcept;
  /// A new speed, from the next tick on (which starts the pace afresh).
  /// @throws std::invalid_argument for a speed outside (0, 1000].
  void set_speed(double speed);

  /// Whether set_paused(true) holds.
  [[nodiscard]] bool paused() const noexcept { return paused_; }
  /// Robot seconds per wall-clock second.
  [[nodiscard]] double speed() const noexcept { return speed_; }

 private:
  double speed_;
  bool paused_ = false;
  int steps_ = 0;
  bool restart_ = true;  // the next tick starts the pace afresh
  std::optional<link::RealTimePacer> pacer_;
  std::uint64_t last_time_us_ = 0;
};

}  // namespace omni::view
