#include "omni/config/robot_file_warnings.hpp"

#include <algorithm>
#include <string>

namespace omni::config {
namespace {

bool defaulted(const RobotFile& file, const std::string& key) {
  return std::find(file.defaulted_keys.begin(), file.defaulted_keys.end(), key) !=
         file.defaulted_keys.end();
}

bool outside_factor(double value, double reference, double factor) {
  return value > reference * factor || value < reference / factor;
}

}  // namespace

std::vector<plant::ConfigWarning> robot_file_warnings(const RobotFile& file) {
  std::vector<plant::ConfigWarning> out = plant::plausibility_warnings(file.config);
  const plant::RobotConfig& c = file.config;
  const plant::RobotConfig paper;  // what the built-in defaults describe
  const auto n = [](double v) { return plant::warning_number(v); };
  const bool own_size = !defaulted(file, "chassis.mass_kg") || !defaulted(file, "geometry.base_radius_m");

  if (own_size && defaulted(file, "chassis.yaw_inertia_kg_m2")) {
    const double disc = c.chassis.mass_kg * c.geometry.base_radius_m * c.geometry.base_radius_m / 2.0;
    if (outside_factor(c.chassis.yaw_inertia_kg_m2, disc, kDefaultMismatchFactor)) {
      out.push_back({"chassis.yaw_inertia_kg_m2",
                     n(c.chassis.yaw_inertia_kg_m2) + " kg m^2 is the built-in default, the paper "
                     "robot's (" + n(paper.chassis.mass_kg) + " kg at R " +
                     n(paper.geometry.base_radius_m) + " m); a disc of this robot's " +
                     n(c.chassis.mass_kg) + " kg and R " + n(c.geometry.base_radius_m) +
                     " m has m R^2 / 2 = " + n(disc) + ": give the robot's own"});
    }
  }
  if (!defaulted(file, "geometry.base_radius_m") && defaulted(file, "chassis.collision_radius_m") &&
      outside_factor(c.chassis.collision_radius_m, c.geometry.base_radius_m * 1.2, 1.4)) {
    out.push_back({"chassis.collision_radius_m",
                   n(c.chassis.collision_radius_m) + " m is the built-in default, the paper "
                   "robot's (wheels at " + n(paper.geometry.base_radius_m) + " m); this robot's "
                   "wheels sit at " + n(c.geometry.base_radius_m) +
                   " m: walls would stop it that far from its centre; give its own"});
  }
  const bool own_motor = !defaulted(file, "motor.torque_constant_nm_per_a") ||
                         !defaulted(file, "motor.resistance_ohm") || file.motor_datasheet.has_value();
  if (own_motor) {
    for (const char* key : {"motor.wheel_inertia_kg_m2", "motor.coulomb_friction_nm",
                            "motor.viscous_friction_nm_s"}) {
      if (defaulted(file, key)) {
        out.push_back({key, "the built-in default, the paper's 12 V gear motor's, beside a motor "
                            "of this file's own: give this motor's (docs/robot-config.md)"});
      }
    }
  }
  const bool own_wheels = !defaulted(file, "geometry.wheel_radius_m") || !defaulted(file, "sim.battery_v");
  if ((own_size || own_motor || own_wheels) && defaulted(file, "motion.top_speed_mps") &&
      defaulted(file, "motion.top_acceleration_mps2") && defaulted(file, "motion.top_turn_rate_rad_s") &&
      defaulted(file, "motion.top_angular_acceleration_rad_s2")) {
    const motion::Settings& m = c.motion;
    out.push_back({"motion", "the top speeds and accelerations are the built-in defaults, the paper robot's "
                             "Table 3 (" + n(m.top_speed_mps) + " m/s, " + n(m.top_acceleration_mps2) +
                             " m/s^2, " + n(m.top_turn_rate_rad_s) + " rad/s, " +
                             n(m.top_angular_acceleration_rad_s2) + " rad/s^2), on a robot of this "
                             "file's own: motion plans may ask more of it than it can do; "
                             "`omni-bench paper --robot-config` measures its own (the table3 rows): "
                             "give them under motion: (docs/motion.md)"});
  }
  if (file.motor_datasheet && file.motor_datasheet->rated_voltage_v &&
      file.motor_datasheet->no_load_speed_rad_s) {
    const plant::MotorConfig& m = c.motor;
    const double v = *file.motor_datasheet->rated_voltage_v;
    const double gain = m.efficiency * m.torque_constant_nm_per_a / m.resistance_ohm;
    const double w0 = (gain * v - m.coulomb_friction_nm) /
                      (gain * m.torque_constant_nm_per_a + m.viscous_friction_nm_s);
    const double want = *file.motor_datasheet->no_load_speed_rad_s;
    if (w0 < want * (1.0 - kNoLoadShortfall)) {
      out.push_back({"motor.no_load_speed_rad_s",
                     "with its gearbox friction (coulomb_friction_nm " + n(m.coulomb_friction_nm) +
                     ", viscous_friction_nm_s " + n(m.viscous_friction_nm_s) +
                     ") the model's motor turns its wheel at " + n(w0) + " rad/s with no load at " +
                     n(v) + " V, " + n(100.0 * (1.0 - w0 / want)) + " % under the datasheet's " +
                     n(want) + ": the datasheet's speed includes the friction; give this "
                     "motor's friction, or K from a measured no-load speed"});
    }
  }
  return out;
}

}  // namespace omni::config
