#pragma once
// Plausibility warnings for a scenario on a robot: what the robot will not do as the scenario asks.
// Here, where both are seen (the bench knows no robot config, the plant no scenario).

#include <vector>

#include "omni/bench/scenario.hpp"
#include "omni/plant/robot_config.hpp"
#include "omni/plant/robot_warnings.hpp"

namespace omni::config {

/// Each wheel_speeds, body_twist or world_twist segment (of the sequence and of every case's own)
/// whose wheel speeds exceed the robot's firmware.max_wheel_speed_rad_s: the firmware scales all
/// three back together, so the robot runs slower than asked. Wheel speeds come from the inverse
/// kinematics of the robot's nominal geometry (core's OmniKinematics); a world twist is taken at
/// its worst heading (the one that asks most of some wheel), since the heading when it runs
/// depends on the run. Fields are named as the scenario file has them ("sequence[2].values").
/// Also: a robot whose firmware.body_controller is one of one's own, on a scenario (or a case) whose
/// motion segments are tracked on the bench, which does not use it ("tracker").
/// Precondition: both validated.
[[nodiscard]] std::vector<plant::ConfigWarning> scenario_warnings(const bench::Scenario& scenario,
                                                                  const plant::RobotConfig& robot);

}  // namespace omni::config
