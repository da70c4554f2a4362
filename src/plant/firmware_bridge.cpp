#include "firmware_bridge.hpp"

#include <charconv>
#include <numbers>
#include <string>
#include <system_error>

#include "omni/core/checks.hpp"

namespace omni::plant {
namespace {

// A HAL type with nothing behind it: check() is static and needs none.
struct NoHal {
  void read_counts(int32_t* /*counts*/) {}
  void write_pwm(const int16_t* /*pwm*/) {}
  uint32_t micros() { return 0; }
  double battery_v() { return 0.0; }
};

// A bound as the firmware's rules were always written: 0.0005, not 5e-04.
std::string bound_text(double value) {
  char text[32];
  const auto fixed = std::to_chars(text, text + sizeof text, value, std::chars_format::fixed);
  if (fixed.ec == std::errc() && fixed.ptr - text <= 6) {
    return std::string(text, fixed.ptr);
  }
  return format_value(value);
}

}  // namespace

firmware::FirmwareConfig<double> make_firmware_config(const RobotConfig& c,
                                                      const OmniKinematics& nominal) {
  firmware::FirmwareConfig<double> fw;
  fw.period_s = c.firmware.period_s;
  fw.kp = c.firmware.kp;
  fw.ki = c.firmware.ki;
  fw.cut_at_zero_setpoint = c.firmware.cut_at_zero_setpoint;
  fw.pwm_limit = static_cast<int16_t>(
      c.firmware.pwm_limit < 0 ? 0 : (c.firmware.pwm_limit > 32767 ? 32767 : c.firmware.pwm_limit));
  fw.counts_per_rev = c.counts_per_rev();
  fw.command_timeout_s = c.firmware.command_timeout_s;
  fw.max_wheel_speed_rad_s = c.firmware.max_wheel_speed_rad_s;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      fw.twist_map.m[i][j] = nominal.inverse_matrix()(i, j);
    }
  }
  // As omni::Odometry scales its matrix, so that the firmware's odometry is the bench's.
  const double radians_per_count = 2.0 * std::numbers::pi / fw.counts_per_rev;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      fw.odometry_map.m[i][j] = nominal.forward_matrix()(i, j) * radians_per_count;
    }
  }
  fw.motion = c.motion.follower<double>(fw.period_s);
  fw.kick_recharge_s = c.kicker ? c.kicker->recharge_s : 0.0;
  return fw;
}

std::string allowed_by(const firmware::FieldRule& rule) {
  if (rule.kind == firmware::RuleKind::kOther) {
    return rule.note;
  }
  std::string text = rule.kind == firmware::RuleKind::kWholeNumber ? "must be a whole number in "
                                                                   : "must be finite and in ";
  text += rule.lo_open ? "(" : "[";
  text += bound_text(rule.lo) + ", " + bound_text(rule.hi) + "]";
  if (*rule.unit != '\0') {
    text += std::string(" ") + rule.unit;
  }
  if (*rule.note != '\0') {
    text += std::string(" (") + rule.note + ")";
  }
  return text;
}

void check_firmware_config(const firmware::FirmwareConfig<double>& fw,
                           const FirmwareSettings& s) {
  using E = firmware::FirmwareConfigError;
  // FirmwareConfig holds the limit as int16_t: the robot's int is checked before it is narrowed.
  E error = firmware::obeys(firmware::kPwmLimitRule, static_cast<double>(s.pwm_limit))
                ? firmware::FirmwareCore<double, NoHal>::check(fw)
                : E::kPwmLimit;
  if (error == E::kNone) {
    return;
  }
  const firmware::FieldRule rule = firmware::rule_of(error);
  double value = 0.0;
  switch (error) {
    case E::kPeriod:
      value = s.period_s;
      break;
    case E::kKp:
      value = s.kp;
      break;
    case E::kKi:
      value = s.ki;
      break;
    case E::kPwmLimit:
      value = s.pwm_limit;
      break;
    case E::kCountsPerRev:
      value = fw.counts_per_rev;
      break;
    case E::kCommandTimeout:
      value = s.command_timeout_s;
      break;
    case E::kMaxWheelSpeed:
      value = s.max_wheel_speed_rad_s;
      break;
    case E::kKickRecharge:
      value = fw.kick_recharge_s;  // the robot file's kicker.recharge_s, checked there first
      break;
    case E::kTwistMap:
    case E::kOdometryMap:
    case E::kMotion:
    case E::kNone:
      refuse(rule.field, allowed_by(rule));
  }
  refuse(rule.field, value, allowed_by(rule));
}

}  // namespace omni::plant
