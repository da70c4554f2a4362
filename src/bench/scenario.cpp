#include "omni/bench/scenario.hpp"

#include <cmath>
#include <sstream>

#include "omni/core/checks.hpp"
#include "omni/firmware/firmware_core.hpp"

namespace omni::bench {
namespace {

std::string at(const std::string& base, std::size_t i) {
  std::ostringstream text;
  text << base << '[' << i << ']';
  return text.str();
}

void check_sequence(const std::string& path, const std::vector<Segment>& sequence) {
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    const Segment& s = sequence[i];
    const std::string here = at(path, i);
    for (std::size_t k = 0; k < 3; ++k) {
      const double limit = s.command == CommandKind::kRawPwm ? 32767.0 : 1000.0;
      check_in_range(at(here + ".values", k), s.values[k], -limit, limit, "");
    }
    const EndCondition& u = s.until;
    check_in_range(here + ".until.timeout_s", u.timeout_s, 0.0, 86400.0, "s", true);
    switch (u.kind) {
      case EndKind::kDuration:
        check_in_range(here + ".until.duration_s", u.value, 0.0, 86400.0, "s");
        break;
      case EndKind::kDistance:
        check_in_range(here + ".until.distance_m", u.value, 0.0, 1e5, "m", true);
        break;
      case EndKind::kPositionX:
        check_in_range(here + ".until.x_m", u.value, -1e5, 1e5, "m");
        break;
      case EndKind::kPositionY:
        check_in_range(here + ".until.y_m", u.value, -1e5, 1e5, "m");
        break;
      case EndKind::kSettled:
        check_in_range(here + ".until.settle_band_pct", u.settle_band_pct, 0.0, 100.0, "%", true);
        check_in_range(here + ".until.hold_s", u.hold_s, 0.0, 3600.0, "s");
        break;
    }
  }
}

}  // namespace

void validate(const Scenario& s) {
  if (s.name.empty()) {
    refuse("name", "must not be empty");
  }
  check_in_range("cycles", s.cycles, 1.0, 10000.0, "");
  check_in_range("variation.battery_sd_v", s.variation.battery_sd_v, 0.0, 2.0, "V");
  check_in_range("variation.rolling_resistance_sd", s.variation.rolling_resistance_sd, 0.0, 0.5,
                 "");
  const Faults& f = s.faults;
  for (const auto& [name, value] :
       {std::pair{"faults.command_loss_pct", f.command_loss_pct},
        std::pair{"faults.telemetry_loss_pct", f.telemetry_loss_pct},
        std::pair{"faults.duplicate_pct", f.duplicate_pct},
        std::pair{"faults.reorder_pct", f.reorder_pct}}) {
    check_in_range(name, value, 0.0, 100.0, "%");
  }
  check_in_range("faults.delay_s", f.delay_s, 0.0, 10.0, "s");
  check_in_range("faults.jitter_s", f.jitter_s, 0.0, 10.0, "s");
  check_in_range("faults.cut.at_s", f.cut_at_s, 0.0, 86400.0, "s");
  check_in_range("faults.cut.duration_s", f.cut_s, 0.0, 86400.0, "s");
  for (const auto& [name, w] : {std::pair{"faults.motor_open.wheel", f.motor_open.wheel},
                                std::pair{"faults.encoder_stuck.wheel", f.encoder_stuck.wheel}}) {
    if (w < 0 || w > 3) {
      refuse(name, w, "must be 1, 2 or 3 (0 or absent: no fault)");
    }
  }
  check_in_range("faults.motor_open.at_s", f.motor_open.at_s, 0.0, 86400.0, "s");
  check_in_range("faults.encoder_stuck.at_s", f.encoder_stuck.at_s, 0.0, 86400.0, "s");
  check_in_range("faults.battery_sag.at_s", f.battery_sag_at_s, 0.0, 86400.0, "s");
  check_in_range("faults.battery_sag.volts_per_s", f.battery_sag_v_per_s, 0.0, 100.0, "V/s");
  check_in_range("faults.battery_sag.min_v", f.battery_min_v, 0.0, 50.0, "V");
  if (!s.kinematics_check && s.sequence.empty()) {
    bool all_have_own = !s.cases.empty();
    for (const Case& c : s.cases) {
      all_have_own = all_have_own && !c.sequence.empty();
    }
    if (!all_have_own) {
      refuse("sequence", "must hold at least one segment (or every case its own sequence)");
    }
  }
  check_sequence("sequence", s.sequence);
  for (std::size_t i = 0; i < s.cases.size(); ++i) {
    const Case& c = s.cases[i];
    const std::string here = at("cases", i);
    if (c.name.empty()) {
      refuse(here + ".name", "must not be empty");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (s.cases[j].name == c.name) {
        refuse(here + ".name", "'" + c.name + "' names two cases");
      }
    }
    check_sequence(here + ".sequence", c.sequence);
    // The firmware's own rules, named as the scenario file has them.
    const auto check_rule = [&here](const char* key, const std::optional<double>& value,
                                    const firmware::FieldRule& rule) {
      if (value) {
        check_in_range(here + "." + key, *value, rule.lo, rule.hi, rule.unit, rule.lo_open);
      }
    };
    check_rule("kp", c.overrides.kp, firmware::kKpRule);
    check_rule("ki", c.overrides.ki, firmware::kKiRule);
    check_rule("period_s", c.overrides.period_s, firmware::kPeriodRule);
  }
  if (s.metrics.step_response) {
    check_in_range("metrics.step_response.wheel", s.metrics.step_response->wheel, 1.0, 3.0, "");
    check_in_range("metrics.step_response.settle_band_pct",
                   s.metrics.step_response->settle_band_pct, 0.0, 100.0, "%", true);
  }
  if (s.metrics.drift) {
    check_in_range("metrics.drift.at_distance_m", s.metrics.drift->at_distance_m, 0.0, 1e4, "m",
                   true);
  }
  if (s.metrics.direction) {
    check_in_range("metrics.direction.at_x_m", s.metrics.direction->at_x_m, -1e4, 1e4, "m");
  }
  if (s.kinematics_check) {
    check_in_range("kinematics_check.vx", s.kinematics_check->vx, -100.0, 100.0, "m/s");
    check_in_range("kinematics_check.vy", s.kinematics_check->vy, -100.0, 100.0, "m/s");
    check_in_range("kinematics_check.omega", s.kinematics_check->omega, -1000.0, 1000.0, "rad/s");
    check_in_range("kinematics_check.theta_deg", s.kinematics_check->theta_deg, -3600.0, 3600.0,
                   "deg");
  }
}

std::vector<Case> cases_of(const Scenario& s) {
  if (!s.cases.empty()) {
    return s.cases;
  }
  return {Case{"default", {}, {}}};
}

const char* to_string(CommandKind kind) noexcept {
  switch (kind) {
    case CommandKind::kStop:
      return "stop";
    case CommandKind::kWheelSpeeds:
      return "wheel_speeds";
    case CommandKind::kBodyTwist:
      return "body_twist";
    case CommandKind::kWorldTwist:
      return "world_twist";
    case CommandKind::kRawPwm:
      return "raw_pwm";
  }
  return "unknown";
}

const char* to_string(EndKind kind) noexcept {
  switch (kind) {
    case EndKind::kDuration:
      return "duration_s";
    case EndKind::kDistance:
      return "distance_m";
    case EndKind::kPositionX:
      return "x_m";
    case EndKind::kPositionY:
      return "y_m";
    case EndKind::kSettled:
      return "settled";
  }
  return "unknown";
}

}  // namespace omni::bench
