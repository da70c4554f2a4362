#include "omni/view/playback.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace omni::view {
namespace {

double checked_speed(double speed) {
  if (!(speed > 0.0 && speed <= 1000.0)) {
    throw std::invalid_argument("playback speed " + std::to_string(speed) +
                                ": must be in (0, 1000] times real time");
  }
  return speed;
}

}  // namespace

Playback::Playback(double speed) : speed_(checked_speed(speed)) {}

Playback::Clock::time_point Playback::on_tick(std::uint64_t robot_time_us, Clock::time_point now) {
  const double gap_s = (static_cast<double>(robot_time_us) - static_cast<double>(last_time_us_)) * 1e-6;
  last_time_us_ = robot_time_us;
  if (paused_) {
    if (steps_ > 0) {
      --steps_;
    }
    restart_ = true;  // playing again starts from where the steps left the robot
    return now;
  }
  if (!restart_ && pacer_ && gap_s > 0.0 && gap_s <= kMaxTickGapS) {
    pacer_->ticked(gap_s / speed_);
    const auto lag = std::chrono::duration<double>(now - pacer_->next_tick()).count();
    if (lag <= kMaxLagS) {
      return pacer_->next_tick();
    }
  }
  restart_ = false;
  pacer_.emplace(0.0, now);  // this tick is due now; the next one its gap / speed later
  return now;
}

void Playback::set_paused(bool paused) noexcept {
  if (paused_ != paused) {
    restart_ = true;
    steps_ = 0;
  }
  paused_ = paused;
}

void Playback::step_once() noexcept {
  if (paused_) {
    ++steps_;
  }
}

void Playback::set_speed(double speed) {
  speed_ = checked_speed(speed);
  restart_ = true;
}

}  // namespace omni::view
