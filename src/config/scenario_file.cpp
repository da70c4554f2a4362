#include "omni/config/scenario_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <fstream>
#include <optional>
#include <span>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "omni/bench/scenario_fields.hpp"
#include "omni/core/checks.hpp"
#include "omni/paths/data_paths.hpp"

#include "field_io.hpp"
#include "yaml_reader.hpp"

namespace omni::config {
namespace {

using bench::CommandKind;
using bench::EndKind;
using detail::Reader;

constexpr CommandKind kCommands[] = {
    CommandKind::kStop,   CommandKind::kWheelSpeeds, CommandKind::kBodyTwist,
    CommandKind::kWorldTwist, CommandKind::kRawPwm, CommandKind::kGoto,
    CommandKind::kPath,   CommandKind::kCircle,      CommandKind::kFigureEight,
    CommandKind::kIntercept};
constexpr const char* kMotionKeys[] = {"goto", "path", "circle", "figure8", "intercept"};

CommandKind command_kind(Reader& r, const YAML::Node& node, const std::string& name) {
  const std::string text = node.IsScalar() ? node.Scalar() : std::string();
  for (CommandKind k : kCommands) {
    if (text == bench::to_string(k)) {
      return k;
    }
  }
  r.fail(node.Mark(), name,
         "'" + text + "' is not a command; allowed: stop, wheel_speeds, body_twist, world_twist, raw_pwm, "
         "goto, path, circle, figure8, intercept");
}

// A motion command's own key (goto, path, ...), read with its table; the waypoints and the target
// by hand.
void read_motion(Reader& r, const YAML::Node& n, const std::string& here, bench::Segment& seg) {
  bench::MotionSpec& m = seg.motion;
  const std::string key = bench::to_string(seg.command);
  const std::string path = here + "." + key;
  const YAML::Node spec = n[key];
  if (!spec) {
    r.fail(n.Mark(), path, "missing: a " + key + " segment says what to do under " + key + ": {...}");
  }
  // What a command cannot do without: named as missing, not refused as a default of 0.
  const auto required = [&r, &spec, &path](std::initializer_list<const char*> keys) {
    for (const char* name : keys) {
      if (spec.IsMap() && !spec[name]) {
        r.fail(spec.Mark(), path + "." + name, "missing: required");
      }
    }
  };
  switch (seg.command) {
    case CommandKind::kGoto:
      detail::read_fields(r, spec, path, m, bench::table(bench::kGotoFields), nullptr);
      break;
    case CommandKind::kPath: {
      detail::read_fields(r, spec, path, m, bench::table(bench::kPathFields), nullptr, {"waypoints"});
      required({"speed_mps"});
      const YAML::Node points = spec["waypoints"];
      if (!points || !points.IsSequence()) {
        r.fail(points ? points.Mark() : spec.Mark(), path + ".waypoints",
               "expected a list of points [x_m, y_m]");
      }
      r.remember(path + ".waypoints", points.Mark());
      for (std::size_t i = 0; i < points.size(); ++i) {
        std::array<double, 2> xy{};
        const std::string item = path + ".waypoints[" + std::to_string(i) + "]";
        if (!points[i].IsSequence() || points[i].size() != 2) {
          r.fail(points[i].Mark(), item, "expected a point [x_m, y_m]");
        }
        for (std::size_t k = 0; k < 2; ++k) {
          const YAML::Node v = points[i][k];
          double value = 0.0;
          if (!v.IsScalar() || !YAML::convert<double>::decode(v, value)) {
            r.fail(v.Mark(), item + "[" + std::to_string(k) + "]", "expected a number");
          }
          xy[k] = value;
          r.remember(item + "[" + std::to_string(k) + "]", v.Mark());
        }
        m.waypoints.push_back(xy);
      }
      break;
    }
    case CommandKind::kCircle:
      detail::read_fields(r, spec, path, m, bench::table(bench::kCircleFields), nullptr);
      required({"radius_m", "speed_mps"});
      break;
    case CommandKind::kFigureEight:
      detail::read_fields(r, spec, path, m, bench::table(bench::kFigureEightFields), nullptr);
      required({"size_m", "speed_mps"});
      break;
    case CommandKind::kIntercept: {
      r.expect_map(spec, path, {"target"});
      const YAML::Node target = spec["target"];
      if (!target) {
        r.fail(spec.Mark(), path + ".target", "missing: the target {x_m, y_m, vx_mps, vy_mps}");
      }
      detail::read_fields(r, target, path + ".target", m.target, bench::table(bench::kTargetFields),
                          nullptr, {"bounds"});
      if (const YAML::Node bounds = target["bounds"]) {
        m.target.bounded = true;
        detail::read_fields(r, bounds, path + ".target.bounds", m.target,
                            bench::table(bench::kTargetBoundsFields), nullptr);
      }
      break;
    }
    default:
      break;
  }
  if (const YAML::Node tol = n["tolerance"]) {
    detail::read_fields(r, tol, here + ".tolerance", m.tolerance, bench::table(bench::kToleranceFields),
                        nullptr);
  }
}

// A motion command may give only timeout_s (or no until at all): it then ends when it has reached
// its goal.
void read_until(Reader& r, const YAML::Node& node, const std::string& path, bool motion,
                bench::EndCondition& u) {
  if (!node.IsMap()) {
    r.fail(node.Mark(), path, "expected a map: when the segment ends");
  }
  r.expect_map(node, path, {"duration_s", "distance_m", "x_m", "y_m", "settled", "theta_deg", "timeout_s"});
  int given = 0;
  for (const char* key : {"duration_s", "distance_m", "x_m", "y_m", "settled", "theta_deg"}) {
    given += node[key] ? 1 : 0;
  }
  if (given > 1 || (given == 0 && !motion)) {
    r.fail(node.Mark(), path,
           std::string("give exactly one of duration_s, distance_m, x_m, y_m, settled, theta_deg") +
               (motion ? " (or none: a motion command ends when it reaches its goal)" : ""));
  }
  if (given == 0) {
    u.kind = EndKind::kReached;
  } else if (node["theta_deg"]) {
    u.kind = EndKind::kTurned;
    r.number(node, path, "theta_deg", u.value);
  } else if (node["duration_s"]) {
    u.kind = EndKind::kDuration;
    r.number(node, path, "duration_s", u.value);
  } else if (node["distance_m"]) {
    u.kind = EndKind::kDistance;
    r.number(node, path, "distance_m", u.value);
  } else if (node["x_m"]) {
    u.kind = EndKind::kPositionX;
    r.number(node, path, "x_m", u.value);
  } else if (node["y_m"]) {
    u.kind = EndKind::kPositionY;
    r.number(node, path, "y_m", u.value);
  } else {
    u.kind = EndKind::kSettled;
    const YAML::Node s = node["settled"];
    const std::string here = path + ".settled";
    if (!s.IsMap()) {
      r.fail(s.Mark(), here, "expected a map {settle_band_pct, hold_s}");
    }
    r.expect_map(s, here, {"settle_band_pct", "hold_s"});
    r.number(s, here, "settle_band_pct", u.settle_band_pct, path + ".settle_band_pct");
    r.number(s, here, "hold_s", u.hold_s, path + ".hold_s");
  }
  r.number(node, path, "timeout_s", u.timeout_s);
  // A duration ends its segment itself: the default timeout does not cut a longer one short (a
  // timeout given shorter than it is warned of: config::scenario_warnings).
  if (u.kind == EndKind::kDuration && !node["timeout_s"]) {
    u.timeout_s = std::max(u.timeout_s, u.value);
  }
}

std::vector<bench::Segment> read_sequence(Reader& r, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence()) {
    r.fail(node.Mark(), path, "expected a list of segments");
  }
  std::vector<bench::Segment> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node n = node[i];
    const std::string here = path + "[" + std::to_string(i) + "]";
    std::vector<std::string> keys = {"name", "command", "values", "speed_mps", "direction_deg",
                                     "omega_rad_s", "until", "tolerance", "kick"};
    keys.insert(keys.end(), std::begin(kMotionKeys), std::end(kMotionKeys));
    r.expect_map(n, here, keys);
    bench::Segment seg;
    r.text(n, here, "name", seg.name);
    r.boolean(n, here, "kick", seg.kick);
    // A motion key names its command: `goto: {...}` alone is `command: goto` with it.
    const char* motion_key = nullptr;
    for (const char* key : kMotionKeys) {
      if (n[key]) {
        if (motion_key != nullptr) {
          r.fail(Reader::key_mark(n, key), here + "." + key,
                 std::string("a segment does one thing: ") + motion_key + " or " + key + ", not both");
        }
        motion_key = key;
      }
    }
    if (n["command"]) {
      seg.command = command_kind(r, n["command"], here + ".command");
      if (motion_key != nullptr && motion_key != std::string(bench::to_string(seg.command))) {
        r.fail(Reader::key_mark(n, motion_key), here + "." + motion_key,
               std::string("goes with command: ") + motion_key + ", not " + bench::to_string(seg.command));
      }
    } else if (motion_key != nullptr) {
      for (CommandKind k : kCommands) {
        if (motion_key == std::string(bench::to_string(k))) {
          seg.command = k;
        }
      }
    } else {
      r.fail(n.Mark(), here + ".command", "missing: every segment needs a command");
    }
    if (bench::is_motion(seg.command)) {
      if (n["values"] || n["speed_mps"] || n["direction_deg"] || n["omega_rad_s"]) {
        r.fail(n.Mark(), here,
               std::string("a ") + bench::to_string(seg.command) +
                   " segment takes no values, speed_mps, direction_deg or omega_rad_s: the bench "
                   "computes the twist from its plan");
      }
      read_motion(r, n, here, seg);
      if (n["until"]) {
        read_until(r, n["until"], here + ".until", true, seg.until);
      } else {
        seg.until.kind = EndKind::kReached;
      }
      out.push_back(seg);
      continue;
    }
    if (n["tolerance"]) {
      r.fail(Reader::key_mark(n, "tolerance"), here + ".tolerance", "goes with a motion command only");
    }
    const bool polar = n["speed_mps"] || n["direction_deg"] || n["omega_rad_s"];
    if (polar) {
      if (seg.command != CommandKind::kBodyTwist && seg.command != CommandKind::kWorldTwist) {
        r.fail(n.Mark(), here,
               "speed_mps, direction_deg and omega_rad_s go with body_twist or world_twist");
      }
      if (n["values"]) {
        r.fail(n["values"].Mark(), here + ".values",
               "give values or speed_mps/direction_deg/omega_rad_s, not both");
      }
      double speed = 0.0;
      double direction = 0.0;
      double omega = 0.0;
      r.number(n, here, "speed_mps", speed);
      r.number(n, here, "direction_deg", direction);
      r.number(n, here, "omega_rad_s", omega);
      const auto within = [&r, &n, &here](const char* key, double v, double limit, const char* unit) {
        if (!(std::isfinite(v) && std::abs(v) <= limit)) {
          r.fail(n[key].Mark(), here + "." + key,
                 here + "." + key + " = " + format_value(v) + ": must be in [-" +
                     format_value(limit) + ", " + format_value(limit) + "] " + unit);
        }
      };
      within("speed_mps", speed, 100.0, "m/s");
      within("direction_deg", direction, 3600.0, "deg");
      within("omega_rad_s", omega, 1000.0, "rad/s");
      r.remember(here + ".values", n["speed_mps"] ? n["speed_mps"].Mark() : n.Mark());
      const double a = deg_to_rad(direction);
      seg.values = {speed * std::cos(a), speed * std::sin(a), omega};
    } else if (seg.command == CommandKind::kStop) {
      if (n["values"]) {
        r.fail(Reader::key_mark(n, "values"), here + ".values", "stop takes no values");
      }
    } else {
      if (!n["values"]) {
        r.fail(n.Mark(), here + ".values", "missing: a list of 3 numbers");
      }
      r.numbers(n, here, "values", seg.values);
    }
    if (!n["until"]) {
      r.fail(n.Mark(), here + ".until", "missing: when the segment ends");
    }
    read_until(r, n["until"], here + ".until", false, seg.until);
    out.push_back(seg);
  }
  return out;
}

void read_wheel_fault(Reader& r, const YAML::Node& parent, const char* key, bench::WheelFault& w) {
  if (const YAML::Node n = parent[key]) {
    const std::string here = std::string("faults.") + key;
    if (n.IsMap() && !n["wheel"]) {
      r.fail(n.Mark(), here + ".wheel", "missing: which wheel, 1, 2 or 3");
    }
    detail::read_fields(r, n, here, w, bench::table(bench::kWheelFaultFields), nullptr);
  }
}

void read_faults(Reader& r, const YAML::Node& f, bench::Faults& faults) {
  detail::read_fields(r, f, "faults", faults, bench::table(bench::kFaultFields), nullptr,
                      {"cut", "motor_open", "encoder_stuck", "battery_sag"});
  if (const YAML::Node cut = f["cut"]) {
    detail::read_fields(r, cut, "faults.cut", faults, bench::table(bench::kCutFields), nullptr);
  }
  read_wheel_fault(r, f, "motor_open", faults.motor_open);
  read_wheel_fault(r, f, "encoder_stuck", faults.encoder_stuck);
  if (const YAML::Node sag = f["battery_sag"]) {
    detail::read_fields(r, sag, "faults.battery_sag", faults, bench::table(bench::kBatterySagFields),
                        nullptr);
  }
}

// An optional spec, read by its table when the file gives it.
template <typename T>
void read_spec(Reader& r, const YAML::Node& parent, const char* key, const std::string& path,
               std::span<const bench::ScenarioField<T>> fields, std::optional<T>& out) {
  if (const YAML::Node n = parent[key]) {
    T spec;
    detail::read_fields(r, n, path, spec, fields, nullptr);
    out = spec;
  }
}

// One of a few words, each an enum value's to_string(); `what` names the kind in the error.
template <typename Enum>
Enum choice(Reader& r, const YAML::Node& parent, const std::string& path, const char* key,
            std::initializer_list<Enum> options, const char* what) {
  std::string text;
  r.text(parent, path, key, text);
  std::string allowed;
  for (const Enum k : options) {
    if (text == bench::to_string(k)) {
      return k;
    }
    allowed += (allowed.empty() ? "" : ", ") + std::string(bench::to_string(k));
  }
  const std::string name = path.empty() ? std::string(key) : path + "." + key;
  r.fail(parent[key].Mark(), name, "'" + text + "' is not " + what + "; allowed: " + allowed);
}

bench::PoseSource pose_source(Reader& r, const YAML::Node& parent, const std::string& path) {
  return choice(r, parent, path, "pose_source", {bench::PoseSource::kOdometry, bench::PoseSource::kCamera},
                "a pose source");
}

bench::Tracker tracker(Reader& r, const YAML::Node& parent, const std::string& path) {
  return choice(r, parent, path, "tracker", {bench::Tracker::kBench, bench::Tracker::kRobot},
                "a tracker");
}

// expect: {METRIC: [lo, hi], ..., STATISTIC: {METRIC: [lo, hi], ...}} (docs/scenarios.md,
// "Expectations"); each band remembered as PATH.METRIC or PATH.STATISTIC.METRIC.
std::vector<bench::Expectation> read_expect(Reader& r, const YAML::Node& node, const std::string& path) {
  if (!node.IsMap()) {
    r.fail(node.Mark(), path, "expected a map of metric: [lo, hi] (or a sweep statistic: {metric: [lo, hi]})");
  }
  std::vector<bench::Expectation> out;
  const auto band = [&r, &out](const YAML::Node& parent, const std::string& at, const std::string& metric,
                               const std::string& statistic) {
    const std::string key = at + "." + metric;
    const YAML::Node n = parent[metric];
    if (!n.IsSequence() || n.size() != 2) {
      std::string why = "expected [lo, hi]: the band the value must fall in";
      if (n.IsMap() && statistic.empty()) {  // a map where a band goes: a statistic not known
        why += "; " + metric + " is not a sweep statistic (they are";
        for (const std::string& s : bench::sweep_statistics()) {
          why += " " + s;
        }
        why += ")";
      }
      r.fail(n.Mark(), key, why);
    }
    double v[2] = {0.0, 0.0};
    for (std::size_t k = 0; k < 2; ++k) {
      try {
        v[k] = n[k].IsScalar() ? n[k].as<double>() : NAN;
      } catch (const YAML::Exception&) {
        v[k] = NAN;
      }
      if (!std::isfinite(v[k])) {
        r.fail(n[k].Mark(), key, "expected [lo, hi] of two finite numbers");
      }
    }
    if (v[0] > v[1]) {
      r.fail(n.Mark(), key, "expected [lo, hi] with lo <= hi, got [" + n[0].Scalar() + ", " + n[1].Scalar() + "]");
    }
    r.remember(key, n.Mark());
    out.push_back({metric, v[0], v[1], statistic});
  };
  for (const auto& item : node) {
    const std::string name = item.first.Scalar();
    const auto& stats = bench::sweep_statistics();
    if (std::find(stats.begin(), stats.end(), name) != stats.end()) {
      if (!item.second.IsMap()) {
        r.fail(item.second.Mark(), path + "." + name, "expected a map of metric: [lo, hi] (the sweep's " + name + ")");
      }
      for (const auto& inner : item.second) {
        band(item.second, path + "." + name, inner.first.Scalar(), name);
      }
      continue;
    }
    band(node, path, name, "");
  }
  // As written back: a run's bands first, then each statistic's in sweep's order.
  const auto rank = [](const bench::Expectation& e) {
    const auto& stats = bench::sweep_statistics();
    return e.statistic.empty() ? 0 : 1 + (std::find(stats.begin(), stats.end(), e.statistic) - stats.begin());
  };
  std::stable_sort(out.begin(), out.end(),
                   [&rank](const bench::Expectation& a, const bench::Expectation& b) { return rank(a) < rank(b); });
  return out;
}

// A case's or a team member's own sequence and bands, where the map n (at here) gives them.
void read_own_run(Reader& r, const YAML::Node& n, const std::string& here, std::vector<bench::Segment>& sequence,
                  std::vector<bench::Expectation>& expect) {
  if (n["sequence"]) {
    sequence = read_sequence(r, n["sequence"], here + ".sequence");
  }
  if (n["expect"]) {
    expect = read_expect(r, n["expect"], here + ".expect");
  }
}

void read_scenario(Reader& r, const YAML::Node& root, bench::Scenario& s) {
  std::vector<std::string> top = detail::keys_of(bench::table(bench::kScenarioFields));
  top.insert(top.end(),
             {"variation", "faults", "cases", "sequence", "metrics", "kinematics_check", "pose_source",
              "camera", "tracker", "expect", "team", "ball", "team_expect"});
  r.expect_map(root, "", top);
  if (!root["name"]) {
    r.fail(root.Mark(), "name", "missing: the scenario's name (what its results and run folders are called)");
  }
  detail::read_present(r, root, "", s, bench::table(bench::kScenarioFields), nullptr);
  r.remember("name", root["name"].Mark());
  if (const YAML::Node v = root["variation"]) {
    detail::read_fields(r, v, "variation", s.variation, bench::table(bench::kVariationFields), nullptr);
  }
  if (const YAML::Node f = root["faults"]) {
    read_faults(r, f, s.faults);
  }
  if (root["pose_source"]) {
    s.pose_source = pose_source(r, root, "");
  }
  if (root["tracker"]) {
    r.remember("tracker", root["tracker"].Mark());
    s.tracker = tracker(r, root, "");
  }
  if (const YAML::Node camera = root["camera"]) {
    detail::read_fields(r, camera, "camera", s.camera, bench::table(bench::kCameraFields), nullptr);
  }
  if (const YAML::Node seq = root["sequence"]) {
    r.remember("sequence", seq.Mark());
    s.sequence = read_sequence(r, seq, "sequence");
  }
  if (const YAML::Node cases = root["cases"]) {
    if (!cases.IsSequence()) {
      r.fail(cases.Mark(), "cases", "expected a list of cases");
    }
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const YAML::Node n = cases[i];
      const std::string here = "cases[" + std::to_string(i) + "]";
      r.expect_map(n, here, {"name", "kp", "ki", "period_s", "lifted", "pose_source", "tracker",
                          "cycles", "sequence", "expect"});
      bench::Case c;
      r.text(n, here, "name", c.name);
      r.remember(here + ".name", n["name"] ? n["name"].Mark() : n.Mark());
      double value = 0.0;
      if (n["kp"]) {
        r.number(n, here, "kp", value);
        c.overrides.kp = value;
      }
      if (n["ki"]) {
        r.number(n, here, "ki", value);
        c.overrides.ki = value;
      }
      if (n["period_s"]) {
        r.number(n, here, "period_s", value);
        c.overrides.period_s = value;
      }
      if (n["lifted"]) {
        bool lifted = false;
        r.boolean(n, here, "lifted", lifted);
        c.overrides.lifted = lifted;
      }
      if (n["pose_source"]) {
        c.overrides.pose_source = pose_source(r, n, here);
      }
      if (n["tracker"]) {
        r.remember(here + ".tracker", n["tracker"].Mark());
        c.overrides.tracker = tracker(r, n, here);
      }
      if (n["cycles"]) {
        int cycles = 0;
        r.integer(n, here, "cycles", cycles);
        c.overrides.cycles = cycles;
      }
      read_own_run(r, n, here, c.sequence, c.expect);
      s.cases.push_back(c);
    }
  }
  if (const YAML::Node team = root["team"]) {
    r.remember("team", team.Mark());
    if (!team.IsSequence()) {
      r.fail(team.Mark(), "team", "expected a list of the team's robots (name, robot, seed, start_pose, "
                                  "sequence, expect)");
    }
    if (team.size() == 0) {
      r.fail(team.Mark(), "team", "an empty list: a team has at least one robot (name, robot, seed, start_pose, "
                                  "sequence, expect); for a robot alone leave team: out");
    }
    for (std::size_t i = 0; i < team.size(); ++i) {
      const YAML::Node n = team[i];
      const std::string here = "team[" + std::to_string(i) + "]";
      r.expect_map(n, here, {"name", "robot", "seed", "start_pose", "sequence", "expect"});
      bench::TeamMember m;
      r.text(n, here, "name", m.name);
      r.remember(here + ".name", n["name"] ? n["name"].Mark() : n.Mark());
      if (n["robot"]) {
        r.text(n, here, "robot", m.robot);
      }
      if (n["seed"]) {
        std::uint64_t seed = 0;
        r.seed(n, here, "seed", seed);
        m.seed = seed;
      }
      if (const YAML::Node pose = n["start_pose"]) {
        bench::TeamPose p;
        detail::read_fields(r, pose, here + ".start_pose", p, bench::table(bench::kTeamPoseFields), nullptr);
        m.start_pose = p;
      }
      read_own_run(r, n, here, m.sequence, m.expect);
      s.team.push_back(m);
    }
  }
  if (const YAML::Node ball = root["ball"]) {
    bench::BallSpec b;
    detail::read_fields(r, ball, "ball", b, bench::table(bench::kBallFields), nullptr);
    s.ball = b;
  }
  if (const YAML::Node m = root["metrics"]) {
    r.expect_map(m, "metrics",
                 {"step_response", "cycle_error", "return_error", "drift", "direction", "speed_limits"});
    read_spec(r, m, "step_response", "metrics.step_response", bench::table(bench::kStepResponseFields),
              s.metrics.step_response);
    r.boolean(m, "metrics", "cycle_error", s.metrics.cycle_error);
    r.boolean(m, "metrics", "return_error", s.metrics.return_error);
    read_spec(r, m, "drift", "metrics.drift", bench::table(bench::kDriftFields), s.metrics.drift);
    read_spec(r, m, "direction", "metrics.direction", bench::table(bench::kDirectionFields),
              s.metrics.direction);
    r.boolean(m, "metrics", "speed_limits", s.metrics.speed_limits);
  }
  read_spec(r, root, "kinematics_check", "kinematics_check",
            bench::table(bench::kKinematicsCheckFields), s.kinematics_check);
  if (const YAML::Node expect = root["expect"]) {
    s.expect = read_expect(r, expect, "expect");
  }
  if (const YAML::Node expect = root["team_expect"]) {
    s.team_expect = read_expect(r, expect, "team_expect");
  }
}

// Writing: every field, in the order a person reads a scenario.

using detail::num;

template <typename T>
std::string flow(const T& spec, std::span<const bench::ScenarioField<T>> fields) {
  return detail::flow_map(spec, fields);
}

// expect: as read, the run's bands first, then each statistic's (nothing when there are none).
void write_expect(std::ostringstream& y, const std::vector<bench::Expectation>& expect, const std::string& indent,
                  const char* key = "expect") {
  if (expect.empty()) {
    return;
  }
  y << indent << key << ":\n";
  const auto line = [&](const bench::Expectation& e, const std::string& more) {
    y << indent << more << "  " << detail::quoted(e.metric) << ": [" << num(e.lo) << ", " << num(e.hi) << "]\n";
  };
  for (const bench::Expectation& e : expect) {
    if (e.statistic.empty()) {
      line(e, "");
    }
  }
  for (const std::string& statistic : bench::sweep_statistics()) {
    bool any = false;
    for (const bench::Expectation& e : expect) {
      if (e.statistic == statistic) {
        if (!any) {
          y << indent << "  " << statistic << ":\n";
          any = true;
        }
        line(e, "  ");
      }
    }
  }
}

std::string until_text(const bench::EndCondition& u) {
  std::string out = "{";
  if (u.kind == EndKind::kReached) {
    return out + "timeout_s: " + num(u.timeout_s) + "}";
  }
  if (u.kind == EndKind::kSettled) {
    out += "settled: {settle_band_pct: " + num(u.settle_band_pct) + ", hold_s: " + num(u.hold_s) + "}";
  } else {
    out += std::string(bench::to_string(u.kind)) + ": " + num(u.value);
  }
  return out + ", timeout_s: " + num(u.timeout_s) + "}";
}

// A motion command's key and tolerance, every field of its table written.
void write_motion(std::ostream& y, const bench::Segment& seg, const std::string& indent) {
  const bench::MotionSpec& m = seg.motion;
  y << indent << bench::to_string(seg.command) << ": ";
  switch (seg.command) {
    case CommandKind::kGoto:
      y << flow(m, bench::table(bench::kGotoFields));
      break;
    case CommandKind::kPath: {
      std::string points;
      for (const std::array<double, 2>& p : m.waypoints) {
        points += (points.empty() ? "" : ", ") + detail::list(p, false);
      }
      const std::string rest = flow(m, bench::table(bench::kPathFields));
      y << "{waypoints: [" << points << "], " << rest.substr(1);
      break;
    }
    case CommandKind::kCircle:
      y << flow(m, bench::table(bench::kCircleFields));
      break;
    case CommandKind::kFigureEight:
      y << flow(m, bench::table(bench::kFigureEightFields));
      break;
    case CommandKind::kIntercept: {
      std::string target = flow(m.target, bench::table(bench::kTargetFields));
      if (m.target.bounded) {
        target.pop_back();
        target += ", bounds: " + flow(m.target, bench::table(bench::kTargetBoundsFields)) + "}";
      }
      y << "{target: " << target << "}";
      break;
    }
    default:
      break;
  }
  y << "\n" << indent << "tolerance: " << flow(m.tolerance, bench::table(bench::kToleranceFields)) << "\n";
}

void write_sequence(std::ostream& y, const std::vector<bench::Segment>& sequence,
                    const std::string& indent) {
  for (const bench::Segment& seg : sequence) {
    const std::string more = indent + "  ";
    y << indent << "- ";
    if (!seg.name.empty()) {
      y << "name: " << detail::quoted(seg.name) << "\n" << more;
    }
    y << "command: " << bench::to_string(seg.command) << "\n";
    if (bench::is_motion(seg.command)) {
      write_motion(y, seg, more);
    } else if (seg.command != CommandKind::kStop) {
      y << more << "values: " << detail::list(seg.values, false) << "\n";
    }
    y << more << "until: " << until_text(seg.until) << "\n";
    if (seg.kick) {  // written only where asked: a scenario without kicks writes as before
      y << more << "kick: true\n";
    }
  }
}

bool exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

}  // namespace

bench::Scenario parse_scenario(const std::string& yaml_text, const std::string& source) {
  return detail::parse_document<bench::Scenario>(
      yaml_text, source, false, bench::Scenario{}, read_scenario,
      [](const bench::Scenario& s) { bench::validate(s); });
}

std::string to_yaml(const bench::Scenario& s) {
  std::ostringstream y;
  const bench::Scenario defaults;
  const std::set<std::string> none;
  detail::write_fields(y, s, defaults, bench::table(bench::kScenarioFields), "", "", none);
  y << "variation:\n";
  detail::write_fields(y, s.variation, defaults.variation, bench::table(bench::kVariationFields),
                       "variation", "  ", none);
  y << "faults:\n";
  detail::write_fields(y, s.faults, defaults.faults, bench::table(bench::kFaultFields), "faults", "  ",
                       none);
  y << "  cut: " << flow(s.faults, bench::table(bench::kCutFields)) << "\n"
    << "  motor_open: " << flow(s.faults.motor_open, bench::table(bench::kWheelFaultFields)) << "\n"
    << "  encoder_stuck: " << flow(s.faults.encoder_stuck, bench::table(bench::kWheelFaultFields))
    << "\n"
    << "  battery_sag: " << flow(s.faults, bench::table(bench::kBatterySagFields)) << "\n";
  y << "pose_source: " << bench::to_string(s.pose_source) << "\n"
    << "camera: " << flow(s.camera, bench::table(bench::kCameraFields)) << "\n"
    << "tracker: " << bench::to_string(s.tracker) << "\n";
  if (!s.cases.empty()) {
    y << "cases:\n";
  }
  for (const bench::Case& c : s.cases) {
    y << "  - name: " << detail::quoted(c.name) << "\n";
    for (const auto& [key, value] : {std::pair{"kp", c.overrides.kp}, std::pair{"ki", c.overrides.ki},
                                     std::pair{"period_s", c.overrides.period_s}}) {
      if (value) {
        y << "    " << key << ": " << num(*value) << "\n";
      }
    }
    if (c.overrides.lifted) {
      y << "    lifted: " << (*c.overrides.lifted ? "true" : "false") << "\n";
    }
    if (c.overrides.pose_source) {
      y << "    pose_source: " << bench::to_string(*c.overrides.pose_source) << "\n";
    }
    if (c.overrides.tracker) {
      y << "    tracker: " << bench::to_string(*c.overrides.tracker) << "\n";
    }
    if (c.overrides.cycles) {
      y << "    cycles: " << *c.overrides.cycles << "\n";
    }
    if (!c.sequence.empty()) {
      y << "    sequence:\n";
      write_sequence(y, c.sequence, "      ");
    }
    write_expect(y, c.expect, "    ");
  }
  if (!s.team.empty()) {
    y << "team:\n";
  }
  for (const bench::TeamMember& m : s.team) {
    y << "  - name: " << detail::quoted(m.name) << "\n";
    if (!m.robot.empty()) {
      y << "    robot: " << detail::quoted(m.robot) << "\n";
    }
    if (m.seed) {
      y << "    seed: " << *m.seed << "\n";
    }
    if (m.start_pose) {
      y << "    start_pose: " << flow(*m.start_pose, bench::table(bench::kTeamPoseFields)) << "\n";
    }
    if (!m.sequence.empty()) {
      y << "    sequence:\n";
      write_sequence(y, m.sequence, "      ");
    }
    write_expect(y, m.expect, "    ");
  }
  if (s.ball) {
    y << "ball: " << flow(*s.ball, bench::table(bench::kBallFields)) << "\n";
  }
  y << "sequence:" << (s.sequence.empty() ? " []" : "") << "\n";
  write_sequence(y, s.sequence, "  ");
  const bench::MetricsSpec& m = s.metrics;
  y << "metrics:\n";
  if (m.step_response) {
    y << "  step_response: " << flow(*m.step_response, bench::table(bench::kStepResponseFields)) << "\n";
  }
  y << "  cycle_error: " << (m.cycle_error ? "true" : "false") << "\n";
  if (m.return_error) {
    y << "  return_error: true\n";
  }
  if (m.drift) {
    y << "  drift: " << flow(*m.drift, bench::table(bench::kDriftFields)) << "\n";
  }
  if (m.direction) {
    y << "  direction: " << flow(*m.direction, bench::table(bench::kDirectionFields)) << "\n";
  }
  y << "  speed_limits: " << (m.speed_limits ? "true" : "false") << "\n";
  if (s.kinematics_check) {
    y << "kinematics_check: " << flow(*s.kinematics_check, bench::table(bench::kKinematicsCheckFields))
      << "\n";
  }
  write_expect(y, s.expect, "");
  write_expect(y, s.team_expect, "", "team_expect");
  return y.str();
}

std::string scenario_keys_markdown() {
  const bench::Scenario defaults;
  std::ostringstream out;
  out << "| key | unit | default | allowed | what it is |\n"
      << "| --- | --- | --- | --- | --- |\n";
  const auto section = [&out](const char* key, const char* doc) {
    out << "| **" << key << "** | | | | " << doc << " |\n";
  };
  detail::doc_rows(out, "", defaults, bench::table(bench::kScenarioFields));
  section("variation", "simulated robots only; drawn from the seed");
  detail::doc_rows(out, "variation", defaults.variation, bench::table(bench::kVariationFields));
  section("faults", "the fault layer between bench and robot (docs/reliability.md)");
  detail::doc_rows(out, "faults", defaults.faults, bench::table(bench::kFaultFields));
  detail::doc_rows(out, "faults.cut", defaults.faults, bench::table(bench::kCutFields));
  detail::doc_rows(out, "faults.motor_open", bench::WheelFault{},
                   bench::table(bench::kWheelFaultFields));
  detail::doc_rows(out, "faults.encoder_stuck", bench::WheelFault{},
                   bench::table(bench::kWheelFaultFields));
  detail::doc_rows(out, "faults.battery_sag", defaults.faults,
                   bench::table(bench::kBatterySagFields));
  section("metrics", "what to compute; each spec is optional");
  detail::doc_rows(out, "metrics.step_response", bench::StepResponseSpec{},
                   bench::table(bench::kStepResponseFields));
  detail::doc_rows(out, "metrics.drift", bench::DriftSpec{}, bench::table(bench::kDriftFields));
  detail::doc_rows(out, "metrics.direction", bench::DirectionSpec{},
                   bench::table(bench::kDirectionFields));
  section("camera", "the overhead camera of `pose_source: camera` (docs/motion.md; simulated robots only)");
  detail::doc_rows(out, "camera", defaults.camera, bench::table(bench::kCameraFields));
  section("kinematics_check", "the section 4.2 check: no robot needed");
  detail::doc_rows(out, "kinematics_check", bench::KinematicsCheckSpec{},
                   bench::table(bench::kKinematicsCheckFields));
  section("sequence[]: motion keys", "a motion segment's own key (docs/motion.md); positions world frame");
  const bench::MotionSpec motion;
  detail::doc_rows(out, "goto", motion, bench::table(bench::kGotoFields));
  detail::doc_rows(out, "path", motion, bench::table(bench::kPathFields));
  detail::doc_rows(out, "circle", motion, bench::table(bench::kCircleFields));
  detail::doc_rows(out, "figure8", motion, bench::table(bench::kFigureEightFields));
  detail::doc_rows(out, "intercept.target", motion.target, bench::table(bench::kTargetFields));
  detail::doc_rows(out, "intercept.target.bounds", motion.target, bench::table(bench::kTargetBoundsFields));
  detail::doc_rows(out, "tolerance", motion.tolerance, bench::table(bench::kToleranceFields));
  section("team[]", "a team's robots, in one world (docs/scenarios.md, \"Teams\")");
  detail::doc_rows(out, "team[].start_pose", bench::TeamPose{}, bench::table(bench::kTeamPoseFields));
  section("ball", "a ball on a team's floor; the defaults are the RoboCup SSL ball");
  detail::doc_rows(out, "ball", bench::BallSpec{}, bench::table(bench::kBallFields));
  return out.str();
}

bench::Scenario load_scenario(const std::string& path) {
  return parse_scenario(detail::read_text_file(path, "scenario file"), path);
}

std::string data_dir() { return paths::data_dir(); }

std::string resolve_scenario_path(const std::string& name_or_path) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 &&
                        name_or_path.compare(name_or_path.size() - 5, 5, ".yaml") == 0);
  if (std::filesystem::is_directory(name_or_path)) {  // a run folder, as budget takes one
    const std::filesystem::path as_ran = std::filesystem::path(name_or_path) / "scenario.yaml";
    throw FileError(name_or_path + ": a folder, not a scenario file" +
                    (exists(as_ran.string()) ? "; the scenario as it ran there is " + as_ran.string() : std::string()));
  }
  const std::string path =
      is_path ? name_or_path : data_dir() + "/scenarios/" + name_or_path + ".yaml";
  if (!exists(path)) {
    std::string known;
    for (const std::string& s : shipped_scenarios()) {
      known += (known.empty() ? "" : ", ") + s;
    }
    throw FileError(path + ": no such scenario file" +
                    (is_path ? std::string() : "; shipped scenarios: " + known));
  }
  return path;
}

std::string resolve_robot_path(const std::string& robot, const std::string& scenario_path) {
  const bool is_path = robot.find('/') != std::string::npos || robot.ends_with(".yaml") || robot.ends_with(".yml");
  std::string path;
  if (!is_path) {
    path = data_dir() + "/robots/" + robot + ".yaml";
  } else if (!robot.empty() && robot[0] == '/') {
    path = robot;
  } else {
    path = (std::filesystem::path(scenario_path).parent_path() / robot).string();
  }
  if (!exists(path)) {
    if (scenario_path.empty()) {  // a robot asked for by itself (--robot-config, RobotConfig.load)
      throw FileError("'" + robot + "': no such robot file" +
                      (is_path ? std::string() : ", nor a shipped robot of that name") + " (looked for " + path + ")");
    }
    throw FileError(scenario_path + ": robot: '" + robot + "' names no robot file (looked for " +
                    path + ")");
  }
  return path;
}

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(data_dir() + "/scenarios", ec)) {
    if (entry.path().extension() == ".yaml") {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace omni::config
