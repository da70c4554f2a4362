#pragma once
// Plausibility warnings: a robot that validate() accepts but that is most likely a mistake (a
// wheel outside the collision circle, a motor that cannot start its wheels, an encoder too coarse
// for the PI). Not refusals: an app prints them and runs.

#include <string>
#include <vector>

#include "omni/plant/robot_config.hpp"

namespace omni::plant {

/// One warning: the field it is about (a dotted key, as a robot file has it) and what is unlikely.
struct ConfigWarning {
  std::string field;
  std::string text;
};

/// Fewest encoder counts per firmware period at the motor's top speed below which the PI cannot
/// regulate: the speed it sees moves in steps of a third of that speed or more. The paper robot
/// gets 27.
inline constexpr double kMinCountsPerPeriodAtTopSpeed = 3.0;

/// The warnings for a validated config, in file order; empty for a plausible robot (the built-in
/// defaults and robots/paper.yaml give none). Each names its field and the numbers behind it:
///   geometry.wheel_radius_m       larger than geometry.base_radius_m: a unit slip, most likely;
///   traction.mu                   below 0.1 on the floor: the robot drives as on ice;
///   geometry.base_radius_m        the wheel contacts lie outside chassis.collision_radius_m;
///   motor                         the stall torque at full PWM (battery less the bridge drop,
///                                 current-limited) does not beat the gearbox's dry friction plus,
///                                 on the floor, the rolling resistance: the wheels cannot start;
///   encoder                       fewer than kMinCountsPerPeriodAtTopSpeed counts per firmware
///                                 period at the motor's no-load speed with its friction;
///   firmware.pwm_limit            beyond motor.pwm_full_scale: the PWM above it is full duty too;
///   firmware.command_timeout_s    shorter than one firmware period (0, off, is not warned).
[[nodiscard]] std::vector<ConfigWarning> plausibility_warnings(const RobotConfig& config);

/// The wheel speed, rad/s, the motor turns at full PWM (the battery less the bridge drop) against
/// its own gearbox friction alone: no firmware setpoint above it is reached.
[[nodiscard]] double top_wheel_speed(const RobotConfig& config);

/// A number as a warning shows it: four significant digits are what a person compares.
[[nodiscard]] std::string warning_number(double value);

}  // namespace omni::plant
