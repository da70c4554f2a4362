#include "omni/bench/fault_link.hpp"

#include <algorithm>

#include "omni/core/random.hpp"

namespace omni::bench {

FaultLink::FaultLink(std::unique_ptr<link::RobotLink> inner, const Faults& faults,
                     std::uint64_t seed, double timeout_s)
    : inner_(std::move(inner)),
      faults_(faults),
      timeout_s_(timeout_s),
      rng_(make_rng(seed, RandomStream::kFaults, 0)) {
  base_.battery_v = inner_->info().battery_v;
  applied_ = base_;
}

bool FaultLink::chance(double pct) {
  if (pct <= 0.0) {
    return false;
  }
  return uniform(rng_, 0.0, 100.0) < pct;
}

double FaultLink::now_s() const {
  const std::uint64_t t = inner_us_;
  return start_us_ && t >= *start_us_ ? static_cast<double>(t - *start_us_) * 1e-6 : 0.0;
}

bool FaultLink::in_cut(double t_s) const {
  return faults_.cut_s > 0.0 && t_s >= faults_.cut_at_s && t_s < faults_.cut_at_s + faults_.cut_s;
}

link::LinkStatus FaultLink::send(const link::Command& command) {
  const double t = now_s();
  if (in_cut(t) || chance(faults_.command_loss_pct)) {
    ++counts_.commands_lost;
    return link::LinkStatus::kOk;  // the sender cannot tell
  }
  if (faults_.delay_s <= 0.0 && faults_.jitter_s <= 0.0) {
    return inner_->send(command);
  }
  const double jitter =
      faults_.jitter_s > 0.0 ? uniform(rng_, 0.0, faults_.jitter_s) : 0.0;
  queue_.push_back({t + faults_.delay_s + jitter, command});
  ++counts_.commands_delayed;
  return link::LinkStatus::kOk;
}

void FaultLink::apply_robot_faults(double t_s) {
  if (!info().simulated) {
    return;
  }
  link::Conditions c = base_;
  const auto wheel_fault = [t_s](const WheelFault& f, std::array<bool, kNumWheels>& flags) {
    if (f.wheel >= 1 && f.wheel <= kNumWheels && t_s >= f.at_s) {
      flags[static_cast<std::size_t>(f.wheel - 1)] = true;
    }
  };
  wheel_fault(faults_.motor_open, c.motor_open);
  wheel_fault(faults_.encoder_stuck, c.encoder_stuck);
  if (faults_.battery_sag_v_per_s > 0.0 && t_s >= faults_.battery_sag_at_s) {
    c.battery_v = std::max(faults_.battery_min_v,
                           c.battery_v - faults_.battery_sag_v_per_s * (t_s - faults_.battery_sag_at_s));
  }
  if (c.motor_open != applied_.motor_open || c.encoder_stuck != applied_.encoder_stuck ||
      c.battery_v != applied_.battery_v || c.rolling_resistance_scale != applied_.rolling_resistance_scale) {
    (void)inner_->set_conditions(c);
    applied_ = c;
  }
}

bool FaultLink::set_conditions(const link::Conditions& conditions) {
  base_ = conditions;
  if (!info().simulated) {
    return false;
  }
  apply_robot_faults(now_s());
  return true;
}

link::LinkStatus FaultLink::fetch(link::TickSample& out) {
  const double last_delivered = now_s();
  for (;;) {
    // The commands whose time has come reach the robot before its next tick.
    const double tick_s = now_s() + info().period_s;
    while (!queue_.empty() && queue_.front().release_s <= tick_s + 1e-9) {
      (void)inner_->send(queue_.front().command);
      queue_.pop_front();
    }
    link::TickSample t;
    const link::LinkStatus status = inner_->next(t);
    if (status != link::LinkStatus::kOk) {
      return status;
    }
    inner_us_ = t.utime_us;
    if (!start_us_) {
      start_us_ = t.utime_us;
    }
    const double now = now_s();
    apply_robot_faults(now);
    if (in_cut(now) || chance(faults_.telemetry_loss_pct)) {
      ++counts_.telemetry_lost;
      if (now - last_delivered > timeout_s_) {
        return link::LinkStatus::kLost;  // as the bench's link timeout would
      }
      continue;
    }
    out = t;
    return link::LinkStatus::kOk;
  }
}

link::LinkStatus FaultLink::next(link::TickSample& tick) {
  if (held_) {
    tick = *held_;
    held_.reset();
    return link::LinkStatus::kOk;
  }
  link::TickSample s;
  if (const link::LinkStatus status = fetch(s); status != link::LinkStatus::kOk) {
    return status;
  }
  if (chance(faults_.duplicate_pct)) {
    held_ = s;  // the same message once more
    ++counts_.telemetry_duplicated;
  } else if (chance(faults_.reorder_pct)) {
    link::TickSample later;
    if (fetch(later) == link::LinkStatus::kOk) {
      held_ = s;  // the older one comes second
      s = later;
      ++counts_.telemetry_reordered;
    }
  }
  tick = s;
  return link::LinkStatus::kOk;
}

}  // namespace omni::bench
