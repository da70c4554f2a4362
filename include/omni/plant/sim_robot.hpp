#pragma once
// The simulated robot: the plant and the firmware core joined through a simulated HAL, exactly as
// the Arduino sketch joins the same firmware core to its pins. Simulated time is an integer count of
// physics steps; the firmware ticks every steps_per_tick() steps.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>

#include "omni/core/ground_truth.hpp"
#include "omni/core/kinematics.hpp"
#include "omni/core/se2.hpp"
#include "omni/firmware/firmware_core.hpp"
#include "omni/plant/controllers.hpp"
#include "omni/plant/omni_plant.hpp"
#include "omni/plant/plant_world.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::plant {

/// What only a simulator knows, sampled at the same instant as the telemetry beside it
/// (omni/core/ground_truth.hpp: the type the links carry too).
using omni::GroundTruth;

class SimRobot {
 public:
  using Command = firmware::Command<double>;
  using Telemetry = firmware::Telemetry<double>;

  /// Validates the configuration, resolves the robot instance from its seed, builds the plant and
  /// runs the firmware's first tick at t = 0.
  /// @throws omni::ConfigError naming the field and its allowed range.
  explicit SimRobot(const RobotConfig& config);
  /// The same, in a world shared with other robots (SimWorld builds them so): step() is then the
  /// world's, not the robot's.
  SimRobot(const RobotConfig& config, PlantWorld& world);
  ~SimRobot();
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  /// Hands a command to the firmware; it takes effect at the next tick.
  firmware::CommandStatus send(const Command& command) noexcept;

  /// The firmware odometry's pose from now on (FirmwareCore::set_pose).
  bool set_pose(double x_m, double y_m, double theta_rad) noexcept;
  /// A piece of a path for the firmware's path mode (FirmwareCore::on_waypoints).
  bool on_waypoints(std::uint8_t first, std::uint8_t count, const double (*xy)[2], std::uint8_t n) noexcept;

  /// New PI gains from the next tick on (bumpless); false, changing nothing, outside [0, 1000].
  bool set_gains(double kp, double ki) noexcept;
  /// A new firmware period from the next tick on; false, changing nothing, unless it is a whole
  /// number of physics steps (within 1 us) in [0.0005, 1] s.
  bool set_period(double period_s) noexcept;

  /// Advances one physics step; when the step ends on a tick, the firmware runs (reads the counters,
  /// writes the PWM for the next period, updates telemetry()). In a world of its own only; robots
  /// in a shared world step together (SimWorld::step).
  void step() noexcept;
  /// Advances to the next firmware tick and runs it: steps_per_tick() physics steps (own world).
  void advance_tick() noexcept;

  /// Called after every physics step (and the firmware tick it ended on, if any: ticked) with the
  /// robot as it then is: for a bench-side analysis that needs what happens between ticks (the
  /// odometry budget). It reads, never changes, so no number moves. Empty: none. It must not throw.
  using StepObserver = std::function<void(const SimRobot& robot, bool ticked)>;
  void set_step_observer(StepObserver observer) { step_observer_ = std::move(observer); }

  [[nodiscard]] std::int64_t steps() const noexcept { return steps_; }
  [[nodiscard]] std::uint64_t time_us() const noexcept;
  [[nodiscard]] double time_s() const noexcept { return static_cast<double>(time_us()) * 1e-6; }
  /// Firmware ticks run so far (the first, at t = 0, counts).
  [[nodiscard]] std::uint64_t ticks() const noexcept { return ticks_; }
  [[nodiscard]] int steps_per_tick() const noexcept { return steps_per_tick_; }

  /// Telemetry of the last tick.
  [[nodiscard]] const Telemetry& telemetry() const noexcept;
  /// Ground truth now (after the last step).
  [[nodiscard]] GroundTruth ground_truth() const noexcept;

  [[nodiscard]] const RobotConfig& config() const noexcept { return config_; }
  [[nodiscard]] const RobotInstance& instance() const noexcept { return instance_; }
  /// The nominal kinematics the firmware and an odometry use.
  [[nodiscard]] const OmniKinematics& nominal_kinematics() const noexcept { return nominal_; }
  [[nodiscard]] OmniPlant& plant() noexcept { return *plant_; }
  [[nodiscard]] const OmniPlant& plant() const noexcept { return *plant_; }

 private:
  // The HAL the firmware core runs on: counters from the encoders, PWM into the plant, the
  // simulated clock.
  struct Hal {
    SimRobot* robot;
    void read_counts(int32_t counts[3]) noexcept;
    void write_pwm(const int16_t pwm[3]) noexcept;
    uint32_t micros() noexcept;
    double battery_v() noexcept;
  };
  using Firmware = firmware::FirmwareCore<double, Hal>;
  friend class SimWorld;
  SimRobot(const RobotConfig& config, PlantWorld* world);
  // After the plant's step: the step count, the firmware's tick when due, the observer. Whether it
  // ticked.
  bool finish_step() noexcept;

  RobotConfig config_;
  RobotInstance instance_;
  OmniKinematics nominal_;
  std::unique_ptr<OmniPlant> plant_;
  Hal hal_{this};
  MadeControllers controllers_;  // the firmware's own controllers (null: the built-in ones)
  std::unique_ptr<Firmware> firmware_;
  std::int64_t steps_ = 0;
  std::uint64_t ticks_ = 0;
  std::uint64_t dt_us_ = 0;
  int steps_per_tick_ = 1;
  int steps_since_tick_ = 0;  // physics steps since the firmware last ran
  std::uint16_t kicks_struck_ = 0;  // the firmware's kicks the world has acted on (SimWorld::strike)
  StepObserver step_observer_;
};

}  // namespace omni::plant
