#include "firmware_bridge.hpp"

#include <cstring>
#include <string>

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
  return fw;
}

void check_firmware_config(const firmware::FirmwareConfig<double>& fw,
                           const FirmwareSettings& s) {
  using E = firmware::FirmwareConfigError;
  const E error = firmware::FirmwareCore<double, NoHal>::check(fw);
  if (error == E::kNone && s.pwm_limit >= 1 && s.pwm_limit <= 32767) {
    return;
  }
  // describe() reads "firmware.<field> must be ...": keep the rule, put the value beside the field.
  const char* rule = firmware::describe(error == E::kNone ? E::kPwmLimit : error);
  const char* space = std::strchr(rule, ' ');
  const std::string field(rule, space);
  const std::string allowed(space + 1);
  double value = 0.0;
  switch (error == E::kNone ? E::kPwmLimit : error) {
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
    case E::kTwistMap:
    case E::kNone:
      refuse(field, allowed);
  }
  refuse(field, value, allowed);
}

}  // namespace omni::plant
