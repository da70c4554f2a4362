#include "omni/plant/sim_robot.hpp"

#include <cmath>

#include "firmware_bridge.hpp"

namespace omni::plant {
namespace {

RobotConfig validated(const RobotConfig& config) {
  validate(config);
  return config;
}

}  // namespace

SimRobot::SimRobot(const RobotConfig& config) : SimRobot(config, nullptr) {}

SimRobot::SimRobot(const RobotConfig& config, PlantWorld& world) : SimRobot(config, &world) {}

SimRobot::SimRobot(const RobotConfig& config, PlantWorld* world)
    : config_(validated(config)),
      instance_(resolve_instance(config_)),
      nominal_(config_.geometry),
      plant_(world != nullptr ? std::make_unique<OmniPlant>(config_, instance_, *world)
                              : std::make_unique<OmniPlant>(config_, instance_)),
      dt_us_(static_cast<std::uint64_t>(std::llround(config_.sim.physics_dt_s * 1e6))),
      steps_per_tick_(config_.steps_per_tick()) {
  controllers_ = make_controllers(config_);
  firmware_ = std::make_unique<Firmware>(make_firmware_config(config_, nominal_), hal_,
                                         controllers_.wheels.get(), controllers_.body.get());
  firmware_->tick();
  ticks_ = 1;
}

SimRobot::~SimRobot() = default;

firmware::CommandStatus SimRobot::send(const Command& command) noexcept {
  return firmware_->on_command(command);
}

bool SimRobot::set_pose(double x_m, double y_m, double theta_rad) noexcept {
  return firmware_->set_pose(x_m, y_m, theta_rad);
}

bool SimRobot::on_waypoints(std::uint8_t first, std::uint8_t count, const double (*xy)[2],
                            std::uint8_t n) noexcept {
  return firmware_->on_waypoints(first, count, xy, n);
}

bool SimRobot::set_gains(double kp, double ki) noexcept { return firmware_->set_gains(kp, ki); }

bool SimRobot::set_period(double period_s) noexcept {
  const double dt = config_.sim.physics_dt_s;
  const double steps = std::round(period_s / dt);
  if (!std::isfinite(period_s) || steps < 1.0 || std::abs(steps * dt - period_s) > 1e-6 ||
      !firmware_->set_period(steps * dt)) {
    return false;
  }
  steps_per_tick_ = static_cast<int>(steps);
  config_.firmware.period_s = steps * dt;
  return true;
}

void SimRobot::step() noexcept {
  plant_->step();
  (void)finish_step();
}

bool SimRobot::finish_step() noexcept {
  ++steps_;
  const bool ticked = ++steps_since_tick_ >= steps_per_tick_;
  if (ticked) {
    steps_since_tick_ = 0;
    firmware_->tick();
    ++ticks_;
  }
  if (step_observer_) {
    step_observer_(*this, ticked);
  }
  return ticked;
}

void SimRobot::advance_tick() noexcept {
  const std::uint64_t target = ticks_ + 1;
  while (ticks_ < target) {
    step();
  }
}

std::uint64_t SimRobot::time_us() const noexcept {
  return static_cast<std::uint64_t>(steps_) * dt_us_;
}

const SimRobot::Telemetry& SimRobot::telemetry() const noexcept { return firmware_->telemetry(); }

GroundTruth SimRobot::ground_truth() const noexcept { return plant_->ground_truth(time_us()); }

void SimRobot::Hal::read_counts(int32_t counts[3]) noexcept {
  for (int i = 0; i < 3; ++i) {
    // The firmware's counters are 32 bits and wrap; the plant's never do.
    counts[i] = static_cast<int32_t>(static_cast<uint32_t>(robot->plant_->counts(i)));
  }
}

void SimRobot::Hal::write_pwm(const int16_t pwm[3]) noexcept {
  robot->plant_->set_pwm({pwm[0], pwm[1], pwm[2]});
}

uint32_t SimRobot::Hal::micros() noexcept { return static_cast<uint32_t>(robot->time_us()); }

double SimRobot::Hal::battery_v() noexcept { return robot->plant_->battery_v(); }

}  // namespace omni::plant
