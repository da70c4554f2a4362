#include "omni/link/sim_link.hpp"

#include <utility>

#include "omni/plant/sim_robot.hpp"
#include "omni/plant/sim_world.hpp"

namespace omni::link {

RobotInfo robot_info(const plant::RobotConfig& config) {
  RobotInfo info;
  info.name = config.name;
  info.geometry = config.geometry;
  info.counts_per_rev = config.counts_per_rev();
  info.period_s = config.firmware.period_s;
  info.simulated = true;
  info.battery_v = config.sim.battery_v;
  return info;
}

plant::RobotConfig configured(const plant::RobotConfig& base, const RobotSetup& setup) {
  plant::RobotConfig config = base;
  config.sim.seed = setup.seed;
  if (setup.lifted) {
    config.sim.lifted = *setup.lifted;
  }
  if (setup.period_s) {
    config.firmware.period_s = *setup.period_s;
  }
  if (setup.kp) {
    config.firmware.kp = *setup.kp;
  }
  if (setup.ki) {
    config.firmware.ki = *setup.ki;
  }
  plant::validate(config);
  return config;
}

SimLink::SimLink(const plant::RobotConfig& config)
    : own_(std::make_unique<plant::SimRobot>(config)), robot_(own_.get()), info_(robot_info(config)) {}

SimLink::SimLink(const plant::RobotConfig& config, plant::SimWorld& world)
    : world_(&world), info_(robot_info(config)) {
  robot_ = &world.add(config, [this] {
    gate_.ready = true;
    if (const std::coroutine_handle<> waiting = std::exchange(gate_.waiting, nullptr)) {
      waiting.resume();
    }
  });
}

SimLink::~SimLink() {
  if (world_ != nullptr) {
    world_->remove(*robot_);
  }
}

TickGate* SimLink::tick_gate() noexcept { return world_ != nullptr ? &gate_ : nullptr; }

LinkStatus SimLink::send(const Command& command) {
  (void)robot_->send(command);  // rejections are counted in the telemetry
  return LinkStatus::kOk;
}

void SimLink::advance() noexcept {
  if (world_ == nullptr) {
    robot_->advance_tick();
  }
}

LinkStatus SimLink::next(TickSample& tick) {
  if (world_ == nullptr) {
    robot_->advance_tick();
  } else if (!gate_.ready) {
    return LinkStatus::kLost;  // the world has not made the tick: only its runs may wait for it
  }
  gate_.ready = false;
  tick.telemetry = robot_->telemetry();
  tick.utime_us = robot_->time_us();
  tick.truth = robot_->ground_truth();
  return LinkStatus::kOk;
}

bool SimLink::set_gains(double kp, double ki) { return robot_->set_gains(kp, ki); }

bool SimLink::set_pose(const Pose2& X_WB) { return robot_->set_pose(X_WB.x, X_WB.y, X_WB.theta); }

bool SimLink::send_waypoints(const std::vector<std::array<double, 2>>& xy) {
  if (xy.empty() || xy.size() > static_cast<std::size_t>(firmware::kMaxPathPoints)) {
    return false;
  }
  double points[firmware::kMaxPathPoints][2];
  for (std::size_t i = 0; i < xy.size(); ++i) {
    points[i][0] = xy[i][0];
    points[i][1] = xy[i][1];
  }
  const auto n = static_cast<std::uint8_t>(xy.size());
  return robot_->on_waypoints(0, n, points, n);
}

bool SimLink::set_period(double period_s) {
  if (!robot_->set_period(period_s)) {
    return false;
  }
  info_.period_s = robot_->config().firmware.period_s;
  return true;
}

std::optional<TickSample> SimLink::current() const {
  TickSample tick;
  tick.telemetry = robot_->telemetry();
  tick.utime_us = robot_->time_us();
  tick.truth = robot_->ground_truth();
  return tick;
}

std::uint64_t SimLink::time_us() const { return robot_->time_us(); }

TruthSample SimLink::ground_truth() const { return robot_->ground_truth(); }

bool SimLink::set_conditions(const Conditions& conditions) {
  robot_->plant().set_battery_voltage(conditions.battery_v);
  for (int i = 0; i < kNumWheels; ++i) {
    const auto w = static_cast<std::size_t>(i);
    robot_->plant().set_rolling_resistance_scale(i, conditions.rolling_resistance_scale[w]);
    robot_->plant().set_motor_open(i, conditions.motor_open[w]);
    robot_->plant().set_encoder_stuck(i, conditions.encoder_stuck[w]);
  }
  return true;
}

}  // namespace omni::link
