#pragma once
// The robot-file values a fit may move (`omni-bench fit --free KEYS`, docs/fit.md): each named by
// its robot-file key, `section.key`, and a per-wheel key also as `section.key[w]` for wheel w (1 to
// 3); a per-wheel key without a wheel frees each of the three; a tolerance as `tolerances.key[a~b]`
// frees one value v that wheel a takes while wheel b takes 2 - v (the two wheels off nominal by as
// much, either way: the freedom the paper's robot was fitted by by hand). Their bounds are the ranges
// the robot file enforces (robot_config_fields.hpp), so a fitted robot is always a valid robot file.

#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "omni/core/field_table.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::plant {

/// The keys a fit may free: the robot as built and its physics, not what the user sets (geometry,
/// gains, period, encoder) nor what the record fixes.
inline constexpr std::string_view kFittableKeys[] = {
    "tolerances.motor_constant_scale", "tolerances.wheel_radius_scale", "tolerances.resistance_scale",
    "motor.coulomb_friction_nm",       "motor.viscous_friction_nm_s",   "motor.wheel_inertia_kg_m2",
    "chassis.yaw_inertia_kg_m2",       "chassis.mass_kg",               "traction.rolling_resistance",
    "traction.mu",                     "sim.battery_v",
};

/// One value a fit moves.
struct FreeParameter {
  std::string key;     ///< "tolerances.motor_constant_scale[2]", "chassis.mass_kg", "...[2~3]"
  std::string unit;    ///< the value's unit, "" for none
  Bounds bounds;       ///< what the robot file allows, in unit (for a mirrored pair, both wheels')
  std::function<double(const RobotConfig&)> read;         ///< the value in a configuration
  std::function<void(RobotConfig&, double)> write;        ///< puts it there (both wheels of a pair)

  [[nodiscard]] double get(const RobotConfig& c) const { return read(c); }
  void set(RobotConfig& c, double value) const { write(c, value); }
};

/// The parameters named by keys, in their order (a per-wheel key without a wheel: wheels 1, 2, 3).
/// Refuses (ConfigError naming `field` and the key) an unknown key, a robot-file key a fit may not
/// free, a wheel on a key that has no per-wheel form, a wheel outside 1 to 3, a mirrored pair on a
/// key other than a tolerance or of one wheel with itself, and a value freed twice (a wheel of a
/// pair freed again on its own too).
[[nodiscard]] std::vector<FreeParameter> free_parameters(std::span<const std::string> keys,
                                                         std::string_view field = "--free");

}  // namespace omni::plant
