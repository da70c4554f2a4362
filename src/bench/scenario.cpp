#include "omni/bench/scenario.hpp"

#include "omni/bench/expectations.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <sstream>
#include <type_traits>
#include <utility>
#include <variant>

#include "omni/bench/scenario_fields.hpp"
#include "omni/core/checks.hpp"
#include "omni/firmware/firmware_core.hpp"

namespace omni::bench {
namespace {

std::string at(const std::string& base, std::size_t i) {
  std::ostringstream text;
  text << base << '[' << i << ']';
  return text.str();
}

// Every range of a table (numbers only: a scenario table holds numbers, flags and text).
template <typename S>
void check_fields(const std::string& path, const S& s, std::span<const ScenarioField<S>> fields) {
  for (const ScenarioField<S>& f : fields) {
    std::visit(
        [&](auto member) {
          const auto& value = s.*member;
          if constexpr (std::is_arithmetic_v<std::remove_cvref_t<decltype(value)>>) {
            check_bounds(path.empty() ? f.key : path + "." + f.key, static_cast<double>(value), f);
          }
        },
        f.member);
  }
}

// The fields of what the motion command asks, and the rules across them.
void check_motion(const std::string& here, CommandKind command, const MotionSpec& m) {
  check_fields(here + ".tolerance", m.tolerance, table(kToleranceFields));
  const std::string key = here + "." + to_string(command);
  switch (command) {
    case CommandKind::kGoto:
      check_fields(key, m, table(kGotoFields));
      break;
    case CommandKind::kPath: {
      const auto n = static_cast<double>(m.waypoints.size());
      if (m.waypoints.empty() || m.waypoints.size() > static_cast<std::size_t>(kMaxWaypoints)) {
        refuse(key + ".waypoints", n,
               "must hold 1 to " + std::to_string(kMaxWaypoints) + " points [x_m, y_m]");
      }
      for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
        for (std::size_t k = 0; k < 2; ++k) {
          check_in_range(at(at(key + ".waypoints", i), k), m.waypoints[i][k], -1e4, 1e4, "m");
        }
      }
      check_fields(key, m, table(kPathFields));
      if (m.corner_speed_mps > m.speed_mps) {
        refuse(key + ".corner_speed_mps", m.corner_speed_mps,
               "must be at most speed_mps = " + format_value(m.speed_mps) + " m/s");
      }
      break;
    }
    case CommandKind::kCircle:
      check_fields(key, m, table(kCircleFields));
      break;
    case CommandKind::kFigureEight:
      check_fields(key, m, table(kFigureEightFields));
      break;
    case CommandKind::kIntercept: {
      const TargetSpec& t = m.target;
      check_fields(key + ".target", t, table(kTargetFields));
      if (t.bounded) {
        const std::string b = key + ".target.bounds";
        check_fields(b, t, table(kTargetBoundsFields));
        check_in_range(b + ".x_max_m", t.x_max_m, t.x_min_m, 1e4, "m", true);
        check_in_range(b + ".y_max_m", t.y_max_m, t.y_min_m, 1e4, "m", true);
        check_in_range(key + ".target.x_m", t.x_m, t.x_min_m, t.x_max_m, "m");
        check_in_range(key + ".target.y_m", t.y_m, t.y_min_m, t.y_max_m, "m");
      }
      break;
    }
    default:
      break;
  }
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
        if (is_motion(s.command)) {
          refuse(here + ".until.settled",
                 std::string("cannot end a motion command (") + to_string(s.command) +
                     "): its wheel setpoints are its tracker's, which change every tick and are 0 "
                     "at its goal, so they never settle (a goto so ended ran to its 60 s timeout); "
                     "end it by reaching its goal (no until), or by duration_s, distance_m, x_m or y_m");
        }
        break;
      case EndKind::kTurned:
        check_in_range(here + ".until.theta_deg", u.value, -36000.0, 36000.0, "deg");
        if (u.value == 0.0) {
          refuse(here + ".until.theta_deg", u.value, "must not be 0 (its sign is the direction of the turn)");
        }
        if (is_motion(s.command)) {
          refuse(here + ".until.theta_deg",
                 std::string("cannot end a motion command (") + to_string(s.command) +
                     "): it steers its own heading (a goto to its theta_deg, a path or "
                     "curve held, an intercept's as it starts), so a turn would end it part way or "
                     "never; end it by reaching its goal (no until), or by duration_s, distance_m, "
                     "x_m or y_m");
        }
        break;
      case EndKind::kReached:
        if (!is_motion(s.command)) {
          refuse(here + ".until",
                 "must give one of duration_s, distance_m, x_m, y_m, settled, theta_deg (only a motion "
                 "command ends by itself, when it reaches its goal)");
        }
        break;
    }
    // After the condition: a file's timeout defaults to a longer duration_s, checked first.
    check_in_range(here + ".until.timeout_s", u.timeout_s, 0.0, 86400.0, "s", true);
    if (is_motion(s.command)) {
      check_motion(here, s.command, s.motion);
    }
  }
}

// A case tracked on the robot follows the firmware's odometry, and the firmware cannot see a target.
void check_trackers(const Scenario& s) {
  const std::vector<Case> cases = cases_of(s);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    if (c.overrides.tracker.value_or(s.tracker) != Tracker::kRobot) {
      continue;
    }
    const std::string key = c.overrides.tracker ? at("cases", i) + ".tracker" : std::string("tracker");
    if (c.overrides.pose_source.value_or(s.pose_source) == PoseSource::kCamera) {
      refuse(key, "robot tracks on the firmware's own odometry: it needs pose_source odometry (case " +
                      c.name + " has camera)");
    }
    const std::vector<Segment>& sequence = sequence_of(s, c);
    for (std::size_t j = 0; j < sequence.size(); ++j) {
      if (sequence[j].command == CommandKind::kIntercept) {
        const std::string which = sequence[j].name.empty() ? at("sequence", j) : sequence[j].name;
        refuse(key, "robot cannot run segment " + which +
                        ": an intercept needs the target, which only the bench knows (case " +
                        c.name + ")");
      }
    }
  }
}

}  // namespace

namespace {

// Every band names a metric each case it applies to can give (a board's, with --link avr, are
// taken on trust: they depend on the link).
void check_expectations(const Scenario& s) {
  const std::vector<Case> cases = cases_of(s);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const std::vector<std::string> names = metric_names(s, c);
    const auto check = [&](const Expectation& e, const std::string& where) {
      if (e.metric.rfind("board.", 0) == 0 ||
          std::find(names.begin(), names.end(), e.metric) != names.end()) {
        return;
      }
      // The names of the same family, else all of them.
      const std::string family = e.metric.substr(0, e.metric.find('.'));
      std::string known;
      for (const std::string& n : names) {
        if (n.rfind(family + ".", 0) == 0) {
          known += (known.empty() ? "" : ", ") + n;
        }
      }
      if (known.empty()) {
        for (const std::string& n : names) {
          known += (known.empty() ? "" : ", ") + n;
        }
      }
      refuse(where + (e.statistic.empty() ? "" : e.statistic + ".") + e.metric,
             "not a metric of case " + c.name + " (the scenario's metrics: section says which it gives); it has " +
                 known);
    };
    for (const Expectation& e : s.expect) {
      check(e, "expect.");
    }
    if (!s.cases.empty() || !s.team.empty()) {
      for (const Expectation& e : c.expect) {
        check(e, at(s.team.empty() ? "cases" : "team", i) + ".expect.");
      }
    }
  }
  if (!s.team_expect.empty() && s.team.empty()) {
    refuse("team_expect", "bands for a team's own metrics: only with team:");
  }
  const std::vector<std::string> team_names = team_metric_names(s);
  for (const Expectation& e : s.team_expect) {
    if (std::find(team_names.begin(), team_names.end(), e.metric) == team_names.end()) {
      std::string known;
      for (const std::string& n : team_names) {
        known += (known.empty() ? "" : ", ") + n;
      }
      refuse("team_expect." + (e.statistic.empty() ? "" : e.statistic + ".") + e.metric,
             "not a metric of the team (" + std::string(s.ball ? "" : "no ball: ") + "it has " + known + ")");
    }
  }
}

}  // namespace

void validate(const Scenario& s) {
  if (s.name.empty()) {
    refuse("name", "must not be empty");
  }
  check_fields("", s, table(kScenarioFields));
  check_fields("variation", s.variation, table(kVariationFields));
  const Faults& f = s.faults;
  check_fields("faults", f, table(kFaultFields));
  check_fields("faults.cut", f, table(kCutFields));
  for (const auto& [name, w] : {std::pair{"faults.motor_open", f.motor_open},
                                std::pair{"faults.encoder_stuck", f.encoder_stuck}}) {
    if (w.wheel < 0 || w.wheel > 3) {
      refuse(std::string(name) + ".wheel", w.wheel, "must be 1, 2 or 3 (0 or absent: no fault)");
    }
    check_fields(name, w, table(kWheelFaultFields));
  }
  check_fields("faults.battery_sag", f, table(kBatterySagFields));
  if (!s.kinematics_check && s.sequence.empty()) {
    bool all_have_own = !s.cases.empty() || !s.team.empty();
    for (const Case& c : s.cases) {
      all_have_own = all_have_own && !c.sequence.empty();
    }
    for (const TeamMember& m : s.team) {
      all_have_own = all_have_own && !m.sequence.empty();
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
      if (case_folder_name(s.cases[j].name) == case_folder_name(c.name)) {
        refuse(here + ".name", "'" + c.name + "' would share the folder '" + case_folder_name(c.name) +
                                   "' with case '" + s.cases[j].name + "' (a run folder's DIR/CASE)");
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
    if (c.overrides.cycles) {
      check_in_range(here + ".cycles", static_cast<double>(*c.overrides.cycles), 1.0, 10000.0, "");
    }
  }
  if (s.metrics.step_response) {
    check_fields("metrics.step_response", *s.metrics.step_response, table(kStepResponseFields));
  }
  if (s.metrics.drift) {
    check_fields("metrics.drift", *s.metrics.drift, table(kDriftFields));
  }
  if (s.metrics.direction) {
    check_fields("metrics.direction", *s.metrics.direction, table(kDirectionFields));
  }
  if (s.kinematics_check) {
    check_fields("kinematics_check", *s.kinematics_check, table(kKinematicsCheckFields));
  }
  if (!s.team.empty()) {
    if (!s.cases.empty()) {
      refuse("team", "a team's robots are its cases: give team: or cases:, not both");
    }
    if (s.kinematics_check) {
      refuse("team", "a kinematics check has no robots to team");
    }
  }
  for (std::size_t i = 0; i < s.team.size(); ++i) {
    const TeamMember& m = s.team[i];
    const std::string here = at("team", i);
    if (m.name.empty()) {
      refuse(here + ".name", "must not be empty");
    }
    if (m.name == "team") {
      refuse(here + ".name", "'team' names the team's own metrics; choose another name");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (s.team[j].name == m.name || case_folder_name(s.team[j].name) == case_folder_name(m.name)) {
        refuse(here + ".name", "'" + m.name + "' names two robots of the team (or their folders)");
      }
    }
    if (m.start_pose) {
      check_fields(here + ".start_pose", *m.start_pose, table(kTeamPoseFields));
    }
    check_sequence(here + ".sequence", m.sequence);
  }
  if (s.ball) {
    if (s.team.empty()) {
      refuse("ball", "only with team: (a ball is on a team's floor)");
    }
    check_fields("ball", *s.ball, table(kBallFields));
  }
  check_fields("camera", s.camera, table(kCameraFields));
  check_trackers(s);
  check_expectations(s);
}

std::vector<Case> cases_of(const Scenario& s) {
  if (!s.cases.empty()) {
    return s.cases;
  }
  if (!s.team.empty()) {
    std::vector<Case> out;
    for (const TeamMember& m : s.team) {
      out.push_back(Case{m.name, {}, m.sequence, m.expect});
    }
    return out;
  }
  return {Case{"default", {}, {}, {}}};
}

std::vector<std::string> result_case_names(const Scenario& s) {
  std::vector<std::string> names;
  for (const Case& c : cases_of(s)) {
    names.push_back(c.name);
  }
  if (!s.team.empty()) {
    names.emplace_back("team");
  }
  return names;
}

const std::vector<Segment>& sequence_of(const Scenario& s, const Case& c) {
  return c.sequence.empty() ? s.sequence : c.sequence;
}

int cycles_of(const Scenario& s, const Case& c) { return c.overrides.cycles.value_or(s.cycles); }

const std::vector<std::string>& sweep_statistics() {
  static const std::vector<std::string> names = {"count", "mean", "sd", "min", "p5", "p50", "p95", "max"};
  return names;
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
    case CommandKind::kGoto:
      return "goto";
    case CommandKind::kPath:
      return "path";
    case CommandKind::kCircle:
      return "circle";
    case CommandKind::kFigureEight:
      return "figure8";
    case CommandKind::kIntercept:
      return "intercept";
  }
  return "unknown";
}

std::string case_folder_name(const std::string& case_name) {
  std::string out = case_name;
  for (char& ch : out) {
    if (ch == '/' || ch == '\\' || static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
      ch = '_';
    }
  }
  return out == "." || out == ".." ? "_" + out : out;
}

const char* to_string(PoseSource source) noexcept {
  return source == PoseSource::kCamera ? "camera" : "odometry";
}

const char* to_string(Tracker tracker) noexcept {
  return tracker == Tracker::kRobot ? "robot" : "bench";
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
    case EndKind::kTurned:
      return "theta_deg";
    case EndKind::kReached:
      return "reached";
  }
  return "unknown";
}

}  // namespace omni::bench
