#include "omni/plant/robot_config.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/LU>

#include "omni/core/checks.hpp"
#include "omni/core/random.hpp"
#include "omni/firmware/firmware_core.hpp"
#include "firmware_bridge.hpp"

namespace omni::plant {
namespace {

std::string indexed(const char* name, std::size_t i) {
  std::ostringstream text;
  text << name << '[' << i << ']';
  return text.str();
}

void check_per_wheel(const char* name, const PerWheel& values, double lo, double hi,
                     const char* unit) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    check_in_range(indexed(name, i), values[i], lo, hi, unit);
  }
}

// Normal loads N_i at the wheel contacts that balance m g with the centre of mass at c:
// sum N_i = m g, sum N_i p_i = m g c (three equations, three unknowns).
PerWheel normal_loads(const OmniGeometry& g, const ChassisConfig& chassis) {
  Eigen::Matrix3d statics;
  for (int i = 0; i < kNumWheels; ++i) {
    const double a = g.wheel_angles_rad[static_cast<std::size_t>(i)];
    statics.col(i) << 1.0, g.base_radius_m * std::cos(a), g.base_radius_m * std::sin(a);
  }
  const double weight = chassis.mass_kg * kGravity;
  const Eigen::Vector3d rhs(weight, weight * chassis.com_offset_m[0],
                            weight * chassis.com_offset_m[1]);
  const Eigen::Vector3d n = statics.partialPivLu().solve(rhs);
  return {n(0), n(1), n(2)};
}

}  // namespace

int RobotConfig::steps_per_tick() const noexcept {
  return static_cast<int>(std::lround(firmware.period_s / sim.physics_dt_s));
}

void validate(const RobotConfig& c) {
  validate(c.geometry);

  check_in_range("chassis.mass_kg", c.chassis.mass_kg, 0.0, 100.0, "kg", true);
  check_in_range("chassis.yaw_inertia_kg_m2", c.chassis.yaw_inertia_kg_m2, 0.0, 100.0, "kg m^2",
                 true);
  check_in_range("chassis.com_offset_m[0]", c.chassis.com_offset_m[0], -c.geometry.base_radius_m,
                 c.geometry.base_radius_m, "m");
  check_in_range("chassis.com_offset_m[1]", c.chassis.com_offset_m[1], -c.geometry.base_radius_m,
                 c.geometry.base_radius_m, "m");
  check_in_range("chassis.collision_radius_m", c.chassis.collision_radius_m, 0.0, 2.0, "m", true);

  const MotorConfig& m = c.motor;
  check_in_range("motor.torque_constant_nm_per_a", m.torque_constant_nm_per_a, 0.0, 100.0,
                 "N m/A", true);
  check_in_range("motor.resistance_ohm", m.resistance_ohm, 0.0, 1000.0, "ohm", true);
  check_in_range("motor.gear_ratio", m.gear_ratio, 1.0, 1000.0, "");
  check_in_range("motor.efficiency", m.efficiency, 0.0, 1.0, "", true);
  check_in_range("motor.coulomb_friction_nm", m.coulomb_friction_nm, 0.0, 10.0, "N m");
  check_in_range("motor.viscous_friction_nm_s", m.viscous_friction_nm_s, 0.0, 10.0, "N m s/rad");
  check_in_range("motor.wheel_inertia_kg_m2", m.wheel_inertia_kg_m2, 0.0, 1.0, "kg m^2", true);
  check_in_range("motor.current_limit_a", m.current_limit_a, 0.0, 100.0, "A", true);
  check_in_range("motor.driver_drop_v", m.driver_drop_v, 0.0, 10.0, "V");
  check_in_range("motor.pwm_full_scale", m.pwm_full_scale, 1.0, 65535.0, "counts");

  check_in_range("traction.mu", c.traction.mu, 0.0, 2.0, "", true);
  check_in_range("traction.rolling_resistance", c.traction.rolling_resistance, 0.0, 1.0, "");
  check_in_range("traction.roller_resistance", c.traction.roller_resistance, 0.0, 1.0, "");

  check_in_range("encoder.pulses_per_motor_rev", c.encoder.pulses_per_motor_rev, 1.0, 10000.0,
                 "edges");
  check_in_range("encoder.missed_edge_probability", c.encoder.missed_edge_probability, 0.0, 1.0,
                 "");
  check_in_range("encoder.spurious_edge_probability", c.encoder.spurious_edge_probability, 0.0,
                 1.0, "");

  const ToleranceConfig& t = c.tolerances;
  check_per_wheel("tolerances.wheel_radius_scale", t.wheel_radius_scale, 0.8, 1.2, "");
  check_per_wheel("tolerances.motor_constant_scale", t.motor_constant_scale, 0.5, 1.5, "");
  check_per_wheel("tolerances.resistance_scale", t.resistance_scale, 0.5, 1.5, "");
  check_per_wheel("tolerances.mount_offset_rad", t.mount_offset_rad, -0.1745, 0.1745, "rad");
  check_in_range("tolerances.wheel_radius_sd", t.wheel_radius_sd, 0.0, 0.05, "");
  check_in_range("tolerances.motor_constant_sd", t.motor_constant_sd, 0.0, 0.2, "");
  check_in_range("tolerances.resistance_sd", t.resistance_sd, 0.0, 0.2, "");
  check_in_range("tolerances.mount_offset_sd_rad", t.mount_offset_sd_rad, 0.0, 0.05, "rad");

  check_in_range("sim.physics_dt_s", c.sim.physics_dt_s, 1e-4, 1e-2, "s");
  const double dt_us = c.sim.physics_dt_s * 1e6;
  if (std::abs(dt_us - std::round(dt_us)) > 1e-6) {
    refuse("sim.physics_dt_s", c.sim.physics_dt_s, "must be a whole number of microseconds");
  }
  check_in_range("sim.battery_v", c.sim.battery_v, 0.0, 50.0, "V", true);
  check_in_range("sim.start_pose.x", c.sim.start_pose.x, -1e4, 1e4, "m");
  check_in_range("sim.start_pose.y", c.sim.start_pose.y, -1e4, 1e4, "m");
  check_in_range("sim.start_pose.theta", c.sim.start_pose.theta, -1e3, 1e3, "rad");

  for (std::size_t i = 0; i < c.arena.boxes.size(); ++i) {
    const StaticBox& b = c.arena.boxes[i];
    const std::string at = indexed("arena.boxes", i);
    check_in_range(at + ".x_m", b.x_m, -1e4, 1e4, "m");
    check_in_range(at + ".y_m", b.y_m, -1e4, 1e4, "m");
    check_in_range(at + ".half_width_m", b.half_width_m, 0.0, 100.0, "m", true);
    check_in_range(at + ".half_height_m", b.half_height_m, 0.0, 100.0, "m", true);
    check_in_range(at + ".angle_rad", b.angle_rad, -1e3, 1e3, "rad");
  }
  for (std::size_t i = 0; i < c.arena.circles.size(); ++i) {
    const StaticCircle& s = c.arena.circles[i];
    const std::string at = indexed("arena.circles", i);
    check_in_range(at + ".x_m", s.x_m, -1e4, 1e4, "m");
    check_in_range(at + ".y_m", s.y_m, -1e4, 1e4, "m");
    check_in_range(at + ".radius_m", s.radius_m, 0.0, 100.0, "m", true);
  }

  // The firmware's own rules, in the firmware's words.
  check_firmware_config(make_firmware_config(c, OmniKinematics(c.geometry)), c.firmware);

  const double ratio = c.firmware.period_s / c.sim.physics_dt_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    std::ostringstream why;
    why << "must be a whole multiple of sim.physics_dt_s = " << format_value(c.sim.physics_dt_s)
        << " s (it is " << format_value(ratio) << " steps)";
    refuse("firmware.period_s", c.firmware.period_s, why.str());
  }

  const PerWheel loads = normal_loads(c.geometry, c.chassis);
  for (double n : loads) {
    if (!(n > 0.0)) {
      refuse("chassis.com_offset_m",
             "the centre of mass must lie inside the triangle of the wheel contacts (a wheel would "
             "carry no load)");
    }
  }
}

RobotInstance resolve_instance(const RobotConfig& c) {
  RobotInstance out;
  out.geometry = c.geometry;
  std::mt19937_64 rng = make_rng(c.sim.seed, RandomStream::kRobotInstance);
  const ToleranceConfig& t = c.tolerances;
  PerWheel radii{};
  // Draw in a fixed order, whether or not an sd is zero, so that changing one sd does not move the
  // draws of the others.
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const double z_r = standard_normal(rng);
    const double z_k = standard_normal(rng);
    const double z_ra = standard_normal(rng);
    const double z_m = standard_normal(rng);
    radii[i] = c.geometry.radius_of(static_cast<int>(i)) * t.wheel_radius_scale[i] *
               (1.0 + t.wheel_radius_sd * z_r);
    out.torque_constant[i] = c.motor.torque_constant_nm_per_a * t.motor_constant_scale[i] *
                             (1.0 + t.motor_constant_sd * z_k);
    out.resistance_ohm[i] =
        c.motor.resistance_ohm * t.resistance_scale[i] * (1.0 + t.resistance_sd * z_ra);
    out.geometry.mount_offsets_rad[i] =
        c.geometry.mount_offsets_rad[i] + t.mount_offset_rad[i] + t.mount_offset_sd_rad * z_m;
  }
  out.geometry.wheel_radii_m = radii;
  validate(out.geometry);  // an extreme draw can leave the allowed ranges
  out.normal_load_n = normal_loads(c.geometry, c.chassis);
  return out;
}

}  // namespace omni::plant
