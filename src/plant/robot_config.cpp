#include "omni/plant/robot_config.hpp"

#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/LU>

#include "omni/core/checks.hpp"
#include "omni/core/random.hpp"
#include "omni/firmware/firmware_core.hpp"
#include "omni/plant/controllers.hpp"
#include "omni/plant/robot_config_fields.hpp"
#include "firmware_bridge.hpp"

namespace omni::plant {
namespace {

std::string indexed(const std::string& name, std::size_t i) {
  std::ostringstream text;
  text << name << '[' << i << ']';
  return text.str();
}

template <typename T>
struct IsVector : std::false_type {};
template <typename T>
struct IsVector<std::vector<T>> : std::true_type {};

template <typename S>
void check_fields(const std::string& path, const S& s);

// One member's range from its table line (a nested map or list: its own table).
template <typename S, typename T>
void check_member(const std::string& name, const RobotField<S>& f, const T& value) {
  if constexpr (std::is_same_v<T, Pose2>) {
    check_fields(name, value);
  } else if constexpr (IsVector<T>::value) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      check_fields(indexed(name, i), value[i]);
    }
  } else if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int> ||
                       std::is_same_v<T, std::optional<double>> ||
                       std::is_same_v<T, PerWheel> || std::is_same_v<T, std::array<double, 2>>) {
    const auto check = [&f](const std::string& at, double v) { check_bounds(at, v, f); };
    if constexpr (std::is_same_v<T, std::optional<double>>) {
      if (value) {
        check(name, *value);
      }
    } else if constexpr (std::is_arithmetic_v<T>) {
      check(name, static_cast<double>(value));
    } else {
      for (std::size_t i = 0; i < value.size(); ++i) {
        check(indexed(name, i), value[i]);
      }
    }
  }
}

// Every range of a struct's table, its members named path.<member>.
template <typename S>
void check_fields(const std::string& path, const S& s) {
  for (const RobotField<S>& f : fields_of<S>()) {
    const std::string name = path + "." + f.member_name();
    std::visit([&](auto member) { check_member(name, f, s.*member); }, f.member);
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

const char* to_string(ZeroPwm mode) noexcept {
  return mode == ZeroPwm::kCoast ? "coast" : "brake";
}

bool parse_zero_pwm(const std::string& text, ZeroPwm& out) noexcept {
  for (ZeroPwm mode : {ZeroPwm::kBrake, ZeroPwm::kCoast}) {
    if (text == to_string(mode)) {
      out = mode;
      return true;
    }
  }
  return false;
}

int RobotConfig::steps_per_tick() const noexcept {
  return static_cast<int>(std::lround(firmware.period_s / sim.physics_dt_s));
}

void validate(const RobotConfig& c) {
  validate(c.geometry);  // core's rules, which the geometry table states
  for_each_section([&c](const auto& section) { check_fields(section.key, c.*section.member); });
  if (c.kicker) {
    check_fields(kKickerSectionKey, *c.kicker);
  }

  // Rules across fields.
  for (std::size_t i = 0; i < c.chassis.com_offset_m.size(); ++i) {
    check_in_range(indexed("chassis.com_offset_m", i), c.chassis.com_offset_m[i],
                   -c.geometry.base_radius_m, c.geometry.base_radius_m, "m");
  }
  const double dt_us = c.sim.physics_dt_s * 1e6;
  if (std::abs(dt_us - std::round(dt_us)) > 1e-6) {
    refuse("sim.physics_dt_s", c.sim.physics_dt_s, "must be a whole number of microseconds");
  }

  check_controllers(c);  // the names registered, the parameters theirs and in range

  // The firmware's own rules, in the firmware's words.
  check_firmware_config(make_firmware_config(c, OmniKinematics(c.geometry)), c.firmware);

  const double ratio = c.firmware.period_s / c.sim.physics_dt_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    std::ostringstream why;
    why << "must be a whole multiple of sim.physics_dt_s = " << format_value(c.sim.physics_dt_s)
        << " s (it is " << format_value(ratio) << " steps)";
    refuse("firmware.period_s", c.firmware.period_s, why.str());
  }

  for (const auto& [key, gain] : {std::pair{"motion.k_position_per_s", c.motion.k_position_per_s},
                                  std::pair{"motion.k_heading_per_s", c.motion.k_heading_per_s}}) {
    if (gain * c.firmware.period_s > 1.0) {
      refuse(key, gain,
             "times firmware.period_s = " + format_value(c.firmware.period_s) +
                 " s must be at most 1 (a larger gain overcorrects within one tick), so at most " +
                 format_value(1.0 / c.firmware.period_s) + " 1/s");
    }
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

void validate(const MotorDatasheet& d) {
  check_fields("motor", d);
  std::string missing;
  for (const auto& [key, given] : {std::pair{"rated_voltage_v", d.rated_voltage_v.has_value()},
                                   std::pair{"no_load_speed_rad_s", d.no_load_speed_rad_s.has_value()},
                                   std::pair{"stall_current_a or stall_torque_nm",
                                             d.stall_current_a || d.stall_torque_nm}}) {
    if (!given) {
      missing += (missing.empty() ? "" : ", ") + std::string(key);
    }
  }
  if (!missing.empty()) {
    refuse("motor",
           "the datasheet numbers need rated_voltage_v, no_load_speed_rad_s and one of "
           "stall_current_a or stall_torque_nm; missing: " + missing);
  }
  if (d.stall_current_a && d.stall_torque_nm) {
    refuse("motor.stall_torque_nm", "give stall_current_a or stall_torque_nm, not both");
  }
}

MotorConstants motor_constants(const MotorDatasheet& d, double efficiency) {
  validate(d);
  const double v = *d.rated_voltage_v;
  MotorConfig m;
  m.torque_constant_nm_per_a = v / *d.no_load_speed_rad_s;
  m.resistance_ohm = d.stall_current_a ? v / *d.stall_current_a
                                       : efficiency * m.torque_constant_nm_per_a * v / *d.stall_torque_nm;
  check_fields("motor", m);  // the rest of m is the defaults, which are valid
  return {m.torque_constant_nm_per_a, m.resistance_ohm};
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
  out.geometry.base_radius_m = c.geometry.base_radius_m * t.base_radius_scale;
  validate(out.geometry);  // an extreme draw can leave the allowed ranges
  out.normal_load_n = normal_loads(out.geometry, c.chassis);
  return out;
}

}  // namespace omni::plant
