#include "omni/config/scenario_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "omni/core/checks.hpp"
#include "yaml_reader.hpp"

namespace omni::config {
namespace {

using bench::CommandKind;
using bench::EndKind;
using detail::Reader;

CommandKind command_kind(Reader& r, const YAML::Node& node, const std::string& name) {
  const std::string text = node.IsScalar() ? node.Scalar() : std::string();
  for (CommandKind k : {CommandKind::kStop, CommandKind::kWheelSpeeds, CommandKind::kBodyTwist,
                        CommandKind::kWorldTwist, CommandKind::kRawPwm}) {
    if (text == bench::to_string(k)) {
      return k;
    }
  }
  r.fail(node.Mark(), name,
         "'" + text + "' is not a command; allowed: stop, wheel_speeds, body_twist, world_twist, raw_pwm");
}

void read_until(Reader& r, const YAML::Node& node, const std::string& path, bench::EndCondition& u) {
  r.expect_map(node, path, {"duration_s", "distance_m", "x_m", "y_m", "settled", "timeout_s"});
  int given = 0;
  for (const char* key : {"duration_s", "distance_m", "x_m", "y_m", "settled"}) {
    given += node[key] ? 1 : 0;
  }
  if (given != 1) {
    r.fail(node.Mark(), path, "give exactly one of duration_s, distance_m, x_m, y_m, settled");
  }
  if (node["duration_s"]) {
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
}

std::vector<bench::Segment> read_sequence(Reader& r, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence()) {
    r.fail(node.Mark(), path, "expected a list of segments");
  }
  std::vector<bench::Segment> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node n = node[i];
    const std::string here = path + "[" + std::to_string(i) + "]";
    r.expect_map(n, here,
                 {"name", "command", "values", "speed_mps", "direction_deg", "omega_rad_s", "until"});
    bench::Segment seg;
    r.text(n, here, "name", seg.name);
    if (!n["command"]) {
      r.fail(n.Mark(), here + ".command", "missing: every segment needs a command");
    }
    seg.command = command_kind(r, n["command"], here + ".command");
    const bool polar = n["speed_mps"] || n["direction_deg"];
    if (polar) {
      if (seg.command != CommandKind::kBodyTwist && seg.command != CommandKind::kWorldTwist) {
        r.fail(n.Mark(), here, "speed_mps and direction_deg go with body_twist or world_twist");
      }
      if (n["values"]) {
        r.fail(n["values"].Mark(), here + ".values", "give values or speed_mps/direction_deg, not both");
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
    } else if (seg.command != CommandKind::kStop) {
      if (!n["values"]) {
        r.fail(n.Mark(), here + ".values", "missing: a list of 3 numbers");
      }
      r.numbers(n, here, "values", seg.values);
    }
    if (!n["until"]) {
      r.fail(n.Mark(), here + ".until", "missing: when the segment ends");
    }
    read_until(r, n["until"], here + ".until", seg.until);
    out.push_back(seg);
  }
  return out;
}

void read_wheel_fault(Reader& r, const YAML::Node& parent, const char* key, bench::WheelFault& w) {
  if (const YAML::Node n = parent[key]) {
    const std::string here = std::string("faults.") + key;
    r.expect_map(n, here, {"wheel", "at_s"});
    if (!n["wheel"]) {
      r.fail(n.Mark(), here + ".wheel", "missing: which wheel, 1, 2 or 3");
    }
    r.integer(n, here, "wheel", w.wheel);
    r.number(n, here, "at_s", w.at_s);
  }
}

void read_faults(Reader& r, const YAML::Node& f, bench::Faults& faults) {
  r.expect_map(f, "faults",
               {"command_loss_pct", "telemetry_loss_pct", "duplicate_pct", "reorder_pct", "delay_s",
                "jitter_s", "cut", "motor_open", "encoder_stuck", "battery_sag"});
  r.number(f, "faults", "command_loss_pct", faults.command_loss_pct);
  r.number(f, "faults", "telemetry_loss_pct", faults.telemetry_loss_pct);
  r.number(f, "faults", "duplicate_pct", faults.duplicate_pct);
  r.number(f, "faults", "reorder_pct", faults.reorder_pct);
  r.number(f, "faults", "delay_s", faults.delay_s);
  r.number(f, "faults", "jitter_s", faults.jitter_s);
  if (const YAML::Node cut = f["cut"]) {
    r.expect_map(cut, "faults.cut", {"at_s", "duration_s"});
    r.number(cut, "faults.cut", "at_s", faults.cut_at_s);
    r.number(cut, "faults.cut", "duration_s", faults.cut_s);
  }
  read_wheel_fault(r, f, "motor_open", faults.motor_open);
  read_wheel_fault(r, f, "encoder_stuck", faults.encoder_stuck);
  if (const YAML::Node sag = f["battery_sag"]) {
    r.expect_map(sag, "faults.battery_sag", {"at_s", "volts_per_s", "min_v"});
    r.number(sag, "faults.battery_sag", "at_s", faults.battery_sag_at_s);
    r.number(sag, "faults.battery_sag", "volts_per_s", faults.battery_sag_v_per_s);
    r.number(sag, "faults.battery_sag", "min_v", faults.battery_min_v);
  }
}

void read_scenario(Reader& r, const YAML::Node& root, bench::Scenario& s) {
  r.expect_map(root, "",
               {"name", "description", "notes", "robot", "seed", "cycles", "variation", "faults",
                "cases", "sequence", "metrics", "kinematics_check"});
  r.text(root, "", "name", s.name);
  r.remember("name", root["name"] ? root["name"].Mark() : root.Mark());
  r.text(root, "", "description", s.description);
  r.text(root, "", "notes", s.notes);
  r.text(root, "", "robot", s.robot);
  r.seed(root, "", "seed", s.seed);
  r.integer(root, "", "cycles", s.cycles);
  if (const YAML::Node v = root["variation"]) {
    r.expect_map(v, "variation", {"battery_sd_v", "rolling_resistance_sd"});
    r.number(v, "variation", "battery_sd_v", s.variation.battery_sd_v);
    r.number(v, "variation", "rolling_resistance_sd", s.variation.rolling_resistance_sd);
  }
  if (const YAML::Node f = root["faults"]) {
    read_faults(r, f, s.faults);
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
      r.expect_map(n, here, {"name", "kp", "ki", "period_s", "lifted", "sequence"});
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
      if (n["sequence"]) {
        c.sequence = read_sequence(r, n["sequence"], here + ".sequence");
      }
      s.cases.push_back(c);
    }
  }
  if (const YAML::Node m = root["metrics"]) {
    r.expect_map(m, "metrics", {"step_response", "cycle_error", "drift", "direction", "speed_limits"});
    if (const YAML::Node n = m["step_response"]) {
      r.expect_map(n, "metrics.step_response", {"wheel", "settle_band_pct"});
      bench::StepResponseSpec spec;
      r.integer(n, "metrics.step_response", "wheel", spec.wheel);
      r.number(n, "metrics.step_response", "settle_band_pct", spec.settle_band_pct);
      s.metrics.step_response = spec;
    }
    r.boolean(m, "metrics", "cycle_error", s.metrics.cycle_error);
    if (const YAML::Node n = m["drift"]) {
      r.expect_map(n, "metrics.drift", {"at_distance_m"});
      bench::DriftSpec spec;
      r.number(n, "metrics.drift", "at_distance_m", spec.at_distance_m);
      s.metrics.drift = spec;
    }
    if (const YAML::Node n = m["direction"]) {
      r.expect_map(n, "metrics.direction", {"at_x_m"});
      bench::DirectionSpec spec;
      r.number(n, "metrics.direction", "at_x_m", spec.at_x_m);
      s.metrics.direction = spec;
    }
    r.boolean(m, "metrics", "speed_limits", s.metrics.speed_limits);
  }
  if (const YAML::Node n = root["kinematics_check"]) {
    r.expect_map(n, "kinematics_check", {"vx", "vy", "omega", "theta_deg"});
    bench::KinematicsCheckSpec spec;
    r.number(n, "kinematics_check", "vx", spec.vx);
    r.number(n, "kinematics_check", "vy", spec.vy);
    r.number(n, "kinematics_check", "omega", spec.omega);
    r.number(n, "kinematics_check", "theta_deg", spec.theta_deg);
    s.kinematics_check = spec;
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

bench::Scenario load_scenario(const std::string& path) {
  return parse_scenario(detail::read_text_file(path, "scenario file"), path);
}

std::string data_dir() {
  if (const char* env = std::getenv("OMNI_DATA_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return OMNI_DEFAULT_DATA_DIR;
}

std::string resolve_scenario_path(const std::string& name_or_path) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 &&
                        name_or_path.compare(name_or_path.size() - 5, 5, ".yaml") == 0);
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
  const bool is_path = robot.find('/') != std::string::npos ||
                       (robot.size() > 5 && robot.compare(robot.size() - 5, 5, ".yaml") == 0);
  std::string path;
  if (!is_path) {
    path = data_dir() + "/robots/" + robot + ".yaml";
  } else if (!robot.empty() && robot[0] == '/') {
    path = robot;
  } else {
    path = (std::filesystem::path(scenario_path).parent_path() / robot).string();
  }
  if (!exists(path)) {
    throw FileError(scenario_path + ": robot: '" + robot + "' names no robot file (looked for " +
                    path + ")");
  }
  return path;
}

plant::RobotConfig robot_for_case(const plant::RobotConfig& base, const bench::Case& c,
                                  std::uint64_t seed) {
  plant::RobotConfig config = base;
  config.sim.seed = seed;
  if (c.overrides.kp) {
    config.firmware.kp = *c.overrides.kp;
  }
  if (c.overrides.ki) {
    config.firmware.ki = *c.overrides.ki;
  }
  if (c.overrides.period_s) {
    config.firmware.period_s = *c.overrides.period_s;
  }
  if (c.overrides.lifted) {
    config.sim.lifted = *c.overrides.lifted;
  }
  plant::validate(config);
  return config;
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
