#include "omni/config/robot_file.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "omni/core/checks.hpp"
#include "yaml_reader.hpp"

namespace omni::config {
namespace {

using plant::RobotConfig;
using detail::Reader;

void read_config(Reader& r, const YAML::Node& root, RobotConfig& c) {
  r.expect_map(root, "",
               {"name", "geometry", "chassis", "motor", "traction", "encoder", "firmware",
                "tolerances", "sim", "arena"});
  r.text(root, "", "name", c.name);

  if (const YAML::Node g = root["geometry"]) {
    r.expect_map(g, "geometry", {"wheel_radius_m", "base_radius_m", "wheel_angles_deg"});
    r.number(g, "geometry", "wheel_radius_m", c.geometry.wheel_radius_m);
    r.number(g, "geometry", "base_radius_m", c.geometry.base_radius_m);
    r.numbers(g, "geometry", "wheel_angles_deg", c.geometry.wheel_angles_rad,
              "geometry.wheel_angles_rad", deg_to_rad(1.0));
  }
  if (const YAML::Node n = root["chassis"]) {
    r.expect_map(n, "chassis",
                 {"mass_kg", "yaw_inertia_kg_m2", "com_offset_m", "collision_radius_m"});
    r.number(n, "chassis", "mass_kg", c.chassis.mass_kg);
    r.number(n, "chassis", "yaw_inertia_kg_m2", c.chassis.yaw_inertia_kg_m2);
    r.numbers(n, "chassis", "com_offset_m", c.chassis.com_offset_m);
    r.number(n, "chassis", "collision_radius_m", c.chassis.collision_radius_m);
  }
  if (const YAML::Node n = root["motor"]) {
    r.expect_map(n, "motor",
                 {"torque_constant_nm_per_a", "resistance_ohm", "gear_ratio", "efficiency",
                  "coulomb_friction_nm", "viscous_friction_nm_s", "wheel_inertia_kg_m2",
                  "current_limit_a", "driver_drop_v", "pwm_full_scale", "zero_pwm"});
    plant::MotorConfig& m = c.motor;
    r.number(n, "motor", "torque_constant_nm_per_a", m.torque_constant_nm_per_a);
    r.number(n, "motor", "resistance_ohm", m.resistance_ohm);
    r.number(n, "motor", "gear_ratio", m.gear_ratio);
    r.number(n, "motor", "efficiency", m.efficiency);
    r.number(n, "motor", "coulomb_friction_nm", m.coulomb_friction_nm);
    r.number(n, "motor", "viscous_friction_nm_s", m.viscous_friction_nm_s);
    r.number(n, "motor", "wheel_inertia_kg_m2", m.wheel_inertia_kg_m2);
    r.number(n, "motor", "current_limit_a", m.current_limit_a);
    r.number(n, "motor", "driver_drop_v", m.driver_drop_v);
    r.number(n, "motor", "pwm_full_scale", m.pwm_full_scale);
    std::string zero_pwm = m.zero_pwm == plant::ZeroPwm::kCoast ? "coast" : "brake";
    r.text(n, "motor", "zero_pwm", zero_pwm);
    if (zero_pwm == "brake") {
      m.zero_pwm = plant::ZeroPwm::kBrake;
    } else if (zero_pwm == "coast") {
      m.zero_pwm = plant::ZeroPwm::kCoast;
    } else {
      r.fail(n["zero_pwm"].Mark(), "motor.zero_pwm", "'" + zero_pwm + "': allowed brake, coast");
    }
  }
  if (const YAML::Node n = root["traction"]) {
    r.expect_map(n, "traction", {"mu", "rolling_resistance", "roller_resistance"});
    r.number(n, "traction", "mu", c.traction.mu);
    r.number(n, "traction", "rolling_resistance", c.traction.rolling_resistance);
    r.number(n, "traction", "roller_resistance", c.traction.roller_resistance);
  }
  if (const YAML::Node n = root["encoder"]) {
    r.expect_map(n, "encoder",
                 {"pulses_per_motor_rev", "quadrature", "missed_edge_probability",
                  "spurious_edge_probability"});
    r.integer(n, "encoder", "pulses_per_motor_rev", c.encoder.pulses_per_motor_rev);
    r.remember("firmware.counts_per_rev", n["pulses_per_motor_rev"] ? n["pulses_per_motor_rev"].Mark()
                                                                    : n.Mark());
    r.boolean(n, "encoder", "quadrature", c.encoder.quadrature);
    r.number(n, "encoder", "missed_edge_probability", c.encoder.missed_edge_probability);
    r.number(n, "encoder", "spurious_edge_probability", c.encoder.spurious_edge_probability);
  }
  if (const YAML::Node n = root["firmware"]) {
    r.expect_map(n, "firmware",
                 {"period_s", "kp", "ki", "cut_at_zero_setpoint", "pwm_limit", "command_timeout_s",
                  "max_wheel_speed_rad_s"});
    plant::FirmwareSettings& f = c.firmware;
    r.number(n, "firmware", "period_s", f.period_s);
    r.number(n, "firmware", "kp", f.kp);
    r.number(n, "firmware", "ki", f.ki);
    r.boolean(n, "firmware", "cut_at_zero_setpoint", f.cut_at_zero_setpoint);
    r.integer(n, "firmware", "pwm_limit", f.pwm_limit);
    r.number(n, "firmware", "command_timeout_s", f.command_timeout_s);
    r.number(n, "firmware", "max_wheel_speed_rad_s", f.max_wheel_speed_rad_s);
  }
  if (const YAML::Node n = root["tolerances"]) {
    r.expect_map(n, "tolerances",
                 {"wheel_radius_scale", "motor_constant_scale", "resistance_scale",
                  "mount_offset_deg", "wheel_radius_sd", "motor_constant_sd", "resistance_sd",
                  "mount_offset_sd_deg"});
    plant::ToleranceConfig& t = c.tolerances;
    r.numbers(n, "tolerances", "wheel_radius_scale", t.wheel_radius_scale);
    r.numbers(n, "tolerances", "motor_constant_scale", t.motor_constant_scale);
    r.numbers(n, "tolerances", "resistance_scale", t.resistance_scale);
    r.numbers(n, "tolerances", "mount_offset_deg", t.mount_offset_rad, "tolerances.mount_offset_rad",
              deg_to_rad(1.0));
    r.number(n, "tolerances", "wheel_radius_sd", t.wheel_radius_sd);
    r.number(n, "tolerances", "motor_constant_sd", t.motor_constant_sd);
    r.number(n, "tolerances", "resistance_sd", t.resistance_sd);
    r.degrees(n, "tolerances", "mount_offset_sd_deg", t.mount_offset_sd_rad,
              "tolerances.mount_offset_sd_rad");
  }
  if (const YAML::Node n = root["sim"]) {
    r.expect_map(n, "sim", {"physics_dt_s", "battery_v", "lifted", "seed", "start_pose"});
    r.number(n, "sim", "physics_dt_s", c.sim.physics_dt_s);
    r.number(n, "sim", "battery_v", c.sim.battery_v);
    r.boolean(n, "sim", "lifted", c.sim.lifted);
    r.seed(n, "sim", "seed", c.sim.seed);
    if (const YAML::Node p = n["start_pose"]) {
      r.expect_map(p, "sim.start_pose", {"x_m", "y_m", "theta_deg"});
      r.number(p, "sim.start_pose", "x_m", c.sim.start_pose.x, "sim.start_pose.x");
      r.number(p, "sim.start_pose", "y_m", c.sim.start_pose.y, "sim.start_pose.y");
      r.degrees(p, "sim.start_pose", "theta_deg", c.sim.start_pose.theta, "sim.start_pose.theta");
    }
  }
  if (const YAML::Node n = root["arena"]) {
    r.expect_map(n, "arena", {"boxes", "circles"});
    if (const YAML::Node boxes = n["boxes"]) {
      if (!boxes.IsSequence()) {
        r.fail(boxes.Mark(), "arena.boxes", "expected a list of boxes");
      }
      for (std::size_t i = 0; i < boxes.size(); ++i) {
        const std::string at = "arena.boxes[" + std::to_string(i) + "]";
        r.expect_map(boxes[i], at, {"x_m", "y_m", "half_width_m", "half_height_m", "angle_deg"});
        plant::StaticBox b;
        r.number(boxes[i], at, "x_m", b.x_m);
        r.number(boxes[i], at, "y_m", b.y_m);
        r.number(boxes[i], at, "half_width_m", b.half_width_m);
        r.number(boxes[i], at, "half_height_m", b.half_height_m);
        r.degrees(boxes[i], at, "angle_deg", b.angle_rad, at + ".angle_rad");
        c.arena.boxes.push_back(b);
      }
    }
    if (const YAML::Node circles = n["circles"]) {
      if (!circles.IsSequence()) {
        r.fail(circles.Mark(), "arena.circles", "expected a list of circles");
      }
      for (std::size_t i = 0; i < circles.size(); ++i) {
        const std::string at = "arena.circles[" + std::to_string(i) + "]";
        r.expect_map(circles[i], at, {"x_m", "y_m", "radius_m"});
        plant::StaticCircle s;
        r.number(circles[i], at, "x_m", s.x_m);
        r.number(circles[i], at, "y_m", s.y_m);
        r.number(circles[i], at, "radius_m", s.radius_m);
        c.arena.circles.push_back(s);
      }
    }
  }
}

// Numbers as the shortest text that reads back the same; angles to degrees with 15 significant
// digits, so that 120 deg is written as 120.
std::string num(double value) { return format_value(value); }
std::string deg(double rad) {
  std::ostringstream text;
  text.precision(15);
  text << rad_to_deg(rad);
  return text.str();
}
template <std::size_t N>
std::string list(const std::array<double, N>& values, bool in_degrees = false) {
  std::string out = "[";
  for (std::size_t i = 0; i < N; ++i) {
    out += (i ? ", " : "") + (in_degrees ? deg(values[i]) : num(values[i]));
  }
  return out + "]";
}

}  // namespace

plant::RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& source) {
  return detail::parse_document<RobotConfig>(
      yaml_text, source, true, read_config, [](const RobotConfig& c) { plant::validate(c); });
}

plant::RobotConfig load_robot_config(const std::string& path) {
  return parse_robot_config(detail::read_text_file(path, "robot file"), path);
}

plant::RobotConfig load_robot_or_default(const std::string& path) {
  return path.empty() ? RobotConfig{} : load_robot_config(path);
}

std::string to_yaml(const plant::RobotConfig& c) {
  std::ostringstream y;
  y << "name: " << YAML::Node(c.name) << "\n";
  y << "geometry:\n"
    << "  wheel_radius_m: " << num(c.geometry.wheel_radius_m) << "\n"
    << "  base_radius_m: " << num(c.geometry.base_radius_m) << "\n"
    << "  wheel_angles_deg: " << list(c.geometry.wheel_angles_rad, true) << "\n";
  y << "chassis:\n"
    << "  mass_kg: " << num(c.chassis.mass_kg) << "\n"
    << "  yaw_inertia_kg_m2: " << num(c.chassis.yaw_inertia_kg_m2) << "\n"
    << "  com_offset_m: " << list(c.chassis.com_offset_m) << "\n"
    << "  collision_radius_m: " << num(c.chassis.collision_radius_m) << "\n";
  const plant::MotorConfig& m = c.motor;
  y << "motor:\n"
    << "  torque_constant_nm_per_a: " << num(m.torque_constant_nm_per_a) << "\n"
    << "  resistance_ohm: " << num(m.resistance_ohm) << "\n"
    << "  gear_ratio: " << num(m.gear_ratio) << "\n"
    << "  efficiency: " << num(m.efficiency) << "\n"
    << "  coulomb_friction_nm: " << num(m.coulomb_friction_nm) << "\n"
    << "  viscous_friction_nm_s: " << num(m.viscous_friction_nm_s) << "\n"
    << "  wheel_inertia_kg_m2: " << num(m.wheel_inertia_kg_m2) << "\n"
    << "  current_limit_a: " << num(m.current_limit_a) << "\n"
    << "  driver_drop_v: " << num(m.driver_drop_v) << "\n"
    << "  pwm_full_scale: " << num(m.pwm_full_scale) << "\n"
    << "  zero_pwm: " << (m.zero_pwm == plant::ZeroPwm::kCoast ? "coast" : "brake") << "\n";
  y << "traction:\n"
    << "  mu: " << num(c.traction.mu) << "\n"
    << "  rolling_resistance: " << num(c.traction.rolling_resistance) << "\n"
    << "  roller_resistance: " << num(c.traction.roller_resistance) << "\n";
  y << "encoder:\n"
    << "  pulses_per_motor_rev: " << c.encoder.pulses_per_motor_rev << "\n"
    << "  quadrature: " << (c.encoder.quadrature ? "true" : "false") << "\n"
    << "  missed_edge_probability: " << num(c.encoder.missed_edge_probability) << "\n"
    << "  spurious_edge_probability: " << num(c.encoder.spurious_edge_probability) << "\n";
  const plant::FirmwareSettings& f = c.firmware;
  y << "firmware:\n"
    << "  period_s: " << num(f.period_s) << "\n"
    << "  kp: " << num(f.kp) << "\n"
    << "  ki: " << num(f.ki) << "\n"
    << "  cut_at_zero_setpoint: " << (f.cut_at_zero_setpoint ? "true" : "false") << "\n"
    << "  pwm_limit: " << f.pwm_limit << "\n"
    << "  command_timeout_s: " << num(f.command_timeout_s) << "\n"
    << "  max_wheel_speed_rad_s: " << num(f.max_wheel_speed_rad_s) << "\n";
  const plant::ToleranceConfig& t = c.tolerances;
  y << "tolerances:\n"
    << "  wheel_radius_scale: " << list(t.wheel_radius_scale) << "\n"
    << "  motor_constant_scale: " << list(t.motor_constant_scale) << "\n"
    << "  resistance_scale: " << list(t.resistance_scale) << "\n"
    << "  mount_offset_deg: " << list(t.mount_offset_rad, true) << "\n"
    << "  wheel_radius_sd: " << num(t.wheel_radius_sd) << "\n"
    << "  motor_constant_sd: " << num(t.motor_constant_sd) << "\n"
    << "  resistance_sd: " << num(t.resistance_sd) << "\n"
    << "  mount_offset_sd_deg: " << deg(t.mount_offset_sd_rad) << "\n";
  y << "sim:\n"
    << "  physics_dt_s: " << num(c.sim.physics_dt_s) << "\n"
    << "  battery_v: " << num(c.sim.battery_v) << "\n"
    << "  lifted: " << (c.sim.lifted ? "true" : "false") << "\n"
    << "  seed: " << c.sim.seed << "\n"
    << "  start_pose: {x_m: " << num(c.sim.start_pose.x) << ", y_m: " << num(c.sim.start_pose.y)
    << ", theta_deg: " << deg(c.sim.start_pose.theta) << "}\n";
  y << "arena:\n  boxes:";
  if (c.arena.boxes.empty()) {
    y << " []";
  }
  y << "\n";
  for (const plant::StaticBox& b : c.arena.boxes) {
    y << "    - {x_m: " << num(b.x_m) << ", y_m: " << num(b.y_m)
      << ", half_width_m: " << num(b.half_width_m) << ", half_height_m: " << num(b.half_height_m)
      << ", angle_deg: " << deg(b.angle_rad) << "}\n";
  }
  y << "  circles:";
  if (c.arena.circles.empty()) {
    y << " []";
  }
  y << "\n";
  for (const plant::StaticCircle& s : c.arena.circles) {
    y << "    - {x_m: " << num(s.x_m) << ", y_m: " << num(s.y_m)
      << ", radius_m: " << num(s.radius_m) << "}\n";
  }
  return y.str();
}

}  // namespace omni::config
