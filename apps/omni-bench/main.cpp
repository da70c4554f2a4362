// omni-bench: the test bench for three-omni-wheel robots. Parses the command line, builds the
// configuration, runs the chosen experiment and prints its result.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "../app_main.hpp"
#include "../cli_checks.hpp"
#include "omni/bench/csv_replay.hpp"
#include "omni/bench/experiment.hpp"
#include "omni/bench/kinematics_check.hpp"
#include "omni/bench/paper_report.hpp"
#include "omni/bench/run_output.hpp"
#include "omni/bench/sweep.hpp"
#include "omni/config/measurements_file.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/core/checks.hpp"
#include "omni/core/kinematics.hpp"
#include "omni/link/lcm_link.hpp"
#include "omni/link/log_replay.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/rig/rig.hpp"

namespace {

constexpr int kExitBadUsage = 2;
constexpr int kExitOutsideBand = 1;

namespace fs = std::filesystem;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

using omni::apps::finite_in;
using omni::apps::seed_value;

// Zero for values that would print as "-0.00".
double tidy(double x, double resolution) { return std::abs(x) < resolution / 2 ? 0.0 : x; }

std::string wheels_text(const omni::WheelVector& w) {
  char line[128];
  std::snprintf(line, sizeof line, "phi1 = %7.2f   phi2 = %7.2f   phi3 = %7.2f rad/s",
                tidy(w(0), 0.01), tidy(w(1), 0.01), tidy(w(2), 0.01));
  return line;
}

std::string twist_text(const omni::Twist2& t) {
  char line[128];
  std::snprintf(line, sizeof line, "vx = %7.4f m/s   vy = %7.4f m/s   omega = %7.4f rad/s",
                tidy(t.vx, 1e-4), tidy(t.vy, 1e-4), tidy(t.omega, 1e-4));
  return line;
}

// -0.0 + 0.0 is +0.0: keeps "-0.0" out of the JSON.
nlohmann::json json_of(const omni::WheelVector& w) {
  return nlohmann::json::array({w(0) + 0.0, w(1) + 0.0, w(2) + 0.0});
}
nlohmann::json json_of(const omni::Twist2& t) {
  return nlohmann::json::array({t.vx + 0.0, t.vy + 0.0, t.omega + 0.0});
}

void print_text(const omni::bench::KinematicsCheck& check, const omni::OmniGeometry& g) {
  std::printf("Kinematics check (paper section 4.2)\n");
  std::printf("geometry: r = %g m, R = %g m, wheels at %g, %g, %g deg\n", g.wheel_radius_m,
              g.base_radius_m, g.wheel_angles_rad[0] * kDegPerRad,
              g.wheel_angles_rad[1] * kDegPerRad, g.wheel_angles_rad[2] * kDegPerRad);
  std::printf("twist asked (world frame, heading %g deg): %s\n\n", check.theta_rad * kDegPerRad,
              twist_text(check.twist_W).c_str());
  std::printf("inverse kinematics, eq. 1 with the rotation corrected:\n");
  std::printf("  wheel speeds      %s\n", wheels_text(check.wheel_speeds_rad_s).c_str());
  std::printf("forward kinematics, eqs. 3-5 as the exact inverse:\n");
  std::printf("  twist recovered   %s\n", twist_text(check.twist_recovered_W).c_str());
  std::printf("  round-trip error  %.1e\n\n", check.round_trip_error);
  std::printf("the paper's printed equations (eq. 1 with diag(cos, cos, 1), eq. 5 with its sign):\n");
  std::printf("  wheel speeds      %s\n", wheels_text(check.printed_wheel_speeds_rad_s).c_str());
  std::printf("  twist recovered   %s\n", twist_text(check.printed_twist_recovered).c_str());
}

void print_json(const omni::bench::KinematicsCheck& check, const omni::OmniGeometry& g) {
  nlohmann::json out;
  out["geometry"] = {{"wheel_radius_m", g.wheel_radius_m},
                     {"base_radius_m", g.base_radius_m},
                     {"wheel_angles_deg",
                      {g.wheel_angles_rad[0] * kDegPerRad, g.wheel_angles_rad[1] * kDegPerRad,
                       g.wheel_angles_rad[2] * kDegPerRad}}};
  out["twist"] = json_of(check.twist_W);
  out["theta_deg"] = check.theta_rad * kDegPerRad;
  out["wheel_speeds_rad_s"] = json_of(check.wheel_speeds_rad_s);
  out["twist_recovered"] = json_of(check.twist_recovered_W);
  out["round_trip_error"] = check.round_trip_error;
  out["paper_printed"] = {{"wheel_speeds_rad_s", json_of(check.printed_wheel_speeds_rad_s)},
                          {"twist_recovered", json_of(check.printed_twist_recovered)}};
  std::cout << out.dump(2) << '\n';
}

// A scenario ready to run: the file, its parsed content and the robot it runs on.
struct Loaded {
  std::string path;
  omni::bench::Scenario scenario;
  std::string robot_path;
  omni::plant::RobotConfig robot;
};

Loaded load(const std::string& name_or_path, const std::string& robot_override) {
  Loaded l;
  l.path = omni::config::resolve_scenario_path(name_or_path);
  l.scenario = omni::config::load_scenario(l.path);
  l.robot_path = robot_override.empty()
                     ? omni::config::resolve_robot_path(l.scenario.robot, l.path)
                     : robot_override;
  l.robot = omni::config::load_robot_config(l.robot_path);
  return l;
}

// Ctrl-C or SIGTERM: the run in progress stops the robot and ends incomplete; files get written.
std::atomic<bool> g_interrupted{false};
void on_signal(int /*signal*/) { g_interrupted = true; }

// How the bench reaches its robot (--link and the LCM options of run, paper and sweep).
omni::rig::LinkSpec g_link;
std::string g_link_kind = "sim";

// The wiring of the bench to the robot of a loaded scenario.
std::unique_ptr<omni::rig::Rig> make_rig(const Loaded& l) {
  omni::rig::LinkSpec spec = g_link;
  spec.kind = g_link_kind == "lcm" ? omni::rig::LinkSpec::Kind::kLcm : omni::rig::LinkSpec::Kind::kSim;
  return std::make_unique<omni::rig::Rig>(spec, l.robot, l.robot_path);
}

// run's progress line: shown after this much wall time, and in a log every so often.
constexpr std::chrono::seconds kQuietStart{2};
constexpr std::chrono::seconds kLogLineEvery{10};

omni::bench::ScenarioResult run_loaded(const Loaded& l, const omni::rig::Rig& rig,
                                       std::uint64_t seed, bool progress) {
  const omni::bench::LinkFactory factory = rig.factory();
  // A progress line once a run has taken a few seconds of wall time: on a terminal one line kept
  // up to date, elsewhere (a CI log) a line every 10 s.
  const bool tty = isatty(fileno(stderr)) != 0;
  const auto started = std::chrono::steady_clock::now();
  auto next_line = started + kQuietStart;
  bool shown = false;
  omni::bench::Progress report;
  if (progress) {
    report = [&](std::size_t done, std::size_t total) {
      const auto now = std::chrono::steady_clock::now();
      if (now < next_line) {
        return;
      }
      const double robot_s = static_cast<double>(done) * l.robot.firmware.period_s;
      const double wall_s = std::chrono::duration<double>(now - started).count();
      std::fprintf(stderr, "%s%s: %zu / ~%zu ticks, %.0f s of robot time in %.0f s%s",
                   tty ? "\r\033[K" : "", l.scenario.name.c_str(), done, total, robot_s, wall_s,
                   tty ? "" : "\n");
      shown = true;
      next_line = tty ? now : now + kLogLineEvery;
    };
  }
  omni::bench::ScenarioResult result =
      omni::bench::run_scenario(l.scenario, factory, seed, report, &g_interrupted);
  if (shown && tty) {
    std::fprintf(stderr, "\r\033[K");
  }
  for (const std::string& w : rig.warnings(result)) {
    std::fprintf(stderr, "omni-bench: warning: %s\n", w.c_str());
  }
  return result;
}

// Refuses a folder that already holds results, unless forced; creates it.
void prepare_out_dir(const fs::path& dir, bool force) {
  if (fs::exists(dir / "metrics.json") || fs::exists(dir / "report.json")) {
    if (!force) {
      throw std::invalid_argument("--out " + dir.string() +
                                  ": holds an earlier run; choose another folder or pass --force");
    }
  }
  fs::create_directories(dir);
}

void copy_file_atomic(const std::string& from, const fs::path& to) {
  std::ifstream in(from);
  std::stringstream text;
  text << in.rdbuf();
  omni::bench::write_file_atomic(to, text.str());
}

// Writes a scenario's files: per case telemetry, metrics.json, the resolved robot and the scenario.
void write_run(const fs::path& dir, const Loaded& l, const omni::rig::Rig& rig,
               const omni::bench::ScenarioResult& result) {
  for (const omni::bench::CaseResult& c : result.cases) {
    const fs::path case_dir = result.cases.size() == 1 ? dir : dir / c.run.case_name;
    fs::create_directories(case_dir);
    omni::bench::write_file_atomic(case_dir / "telemetry.csv", omni::bench::telemetry_csv(c.run));
  }
  const omni::rig::RobotRecord robot = rig.record(result);
  omni::bench::write_file_atomic(dir / "robot.yaml", "# " + robot.source + "\n" + robot.yaml);
  for (const auto& [case_name, yaml] : robot.case_yaml) {
    omni::bench::write_file_atomic(dir / case_name / "robot.yaml",
                                   "# case " + case_name + " as the robot ran it\n" + yaml);
  }
  copy_file_atomic(l.path, dir / "scenario.yaml");
  omni::bench::write_file_atomic(dir / "metrics.json", omni::bench::metrics_json(result));
  if (!result.complete()) {
    std::string why;
    for (const omni::bench::CaseResult& c : result.cases) {
      if (!c.run.complete) {
        why += "case " + c.run.case_name + ": " + c.run.incomplete_reason + "\n";
      }
    }
    omni::bench::write_file_atomic(dir / "INCOMPLETE", why + "the files hold what ran\n");
  }
}

// Per-cycle series longer than this print as count, mean and max.
constexpr std::size_t kSeriesShownWhole = 12;

void print_metrics(const omni::bench::ScenarioResult& result) {
  std::printf("%s (seed %llu)%s\n", result.scenario.name.c_str(),
              static_cast<unsigned long long>(result.seed),
              result.complete() ? "" : "  INCOMPLETE");
  if (result.kinematics) {
    std::printf("  wheel speeds %s\n", wheels_text(result.kinematics->wheel_speeds_rad_s).c_str());
    std::printf("  recovered    %s\n", twist_text(result.kinematics->twist_recovered_W).c_str());
  }
  for (const omni::bench::CaseResult& c : result.cases) {
    std::printf("  case %s\n", c.run.case_name.c_str());
    for (const auto& [name, value] : c.metrics.values) {
      std::printf("    %-42s %12.5g\n", name.c_str(), value);
    }
    for (const auto& [name, values] : c.metrics.series) {
      std::printf("    %-42s", name.c_str());
      if (values.size() > kSeriesShownWhole) {  // the whole series is in metrics.json
        double sum = 0.0;
        double top = -INFINITY;
        for (double v : values) {
          sum += v;
          top = std::max(top, v);
        }
        std::printf(" %zu values, mean %.3g, max %.3g (all in metrics.json)\n", values.size(),
                    sum / static_cast<double>(values.size()), top);
        continue;
      }
      for (double v : values) {
        std::printf(" %.3g", v);
      }
      std::printf("\n");
    }
  }
}

std::string sweep_json(const omni::bench::SweepResult& r, const std::string& scenario,
                       std::uint64_t master) {
  nlohmann::json out;
  const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  out["scenario"] = scenario;
  out["master_seed"] = master;
  out["runs"] = r.seeds.size();
  out["incomplete_runs"] = r.incomplete_runs;
  out["seeds"] = r.seeds;
  out["summaries"] = nlohmann::json::array();
  for (const omni::bench::Summary& s : r.summaries) {
    out["summaries"].push_back({{"name", s.name}, {"count", s.count}, {"mean", number(s.mean)},
                                {"sd", number(s.sd)}, {"min", number(s.min)}, {"p5", number(s.p5)},
                                {"p50", number(s.p50)}, {"p95", number(s.p95)},
                                {"max", number(s.max)}});
  }
  return out.dump(2) + "\n";
}

void print_sweep(const omni::bench::SweepResult& r) {
  std::printf("%-52s %6s %11s %11s %11s %11s %11s %11s %11s\n", "metric", "count", "mean", "sd",
              "min", "p5", "p50", "p95", "max");
  for (const omni::bench::Summary& s : r.summaries) {
    std::printf("%-52s %6d %11.5g %11.5g %11.5g %11.5g %11.5g %11.5g %11.5g\n", s.name.c_str(),
                s.count, s.mean, s.sd, s.min, s.p5, s.p50, s.p95, s.max);
  }
  if (r.incomplete_runs > 0) {
    std::printf("%d runs incomplete\n", r.incomplete_runs);
  }
}

// Runs tools/plot_run.py on dir with Debian's python3 (matplotlib): $OMNI_PYTHON, else
// /usr/bin/python3, else python3 on the PATH. Returns its exit status (127 if it could not start).
int plot(const std::string& dir) {
  std::string python = "python3";
  if (const char* env = std::getenv("OMNI_PYTHON"); env != nullptr && *env != '\0') {
    python = env;
  } else if (access("/usr/bin/python3", X_OK) == 0) {
    python = "/usr/bin/python3";
  }
  const std::string script = omni::config::data_dir() + "/tools/plot_run.py";
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    return 127;
  }
  if (pid == 0) {
    const char* args[] = {python.c_str(), script.c_str(), dir.c_str(), nullptr};
    execvp(args[0], const_cast<char* const*>(args));
    std::fprintf(stderr, "omni-bench: cannot start %s\n", python.c_str());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status)) {
    return 127;
  }
  return WEXITSTATUS(status);
}

void print_report(const std::vector<omni::bench::ReportRow>& rows) {
  std::printf("%-44s %10s %10s %10s %-8s %-18s %s\n", "id", "paper", "omnibench", "measured",
              "unit", "band", "within");
  for (const omni::bench::ReportRow& r : rows) {
    char band[40] = "-";
    if (r.band) {
      std::snprintf(band, sizeof band, "[%.4g, %.4g]", r.band->first, r.band->second);
    }
    char paper[16] = "-";
    if (r.paper) {
      std::snprintf(paper, sizeof paper, "%.4g", *r.paper);
    }
    char measured[16] = "-";
    if (r.measured) {
      std::snprintf(measured, sizeof measured, "%.4g", *r.measured);
    }
    std::printf("%-44s %10s %10.4g %10s %-8s %-18s %s\n", r.id.c_str(), paper, r.omnibench,
                measured, r.unit.c_str(), band, r.within ? (*r.within ? "yes" : "NO") : "-");
  }
}

// What analyze needs of a record: the scenario of one case that ran, the robot file and the seed.
// A run folder's telemetry.csv brings its own: scenario.yaml, robot.yaml and metrics.json beside it,
// or one folder up for a case of a scenario of several (DIR/CASE/telemetry.csv).
struct Record {
  bool csv = false;
  omni::bench::Scenario scenario;
  std::string robot_path;
  std::optional<std::uint64_t> seed;
};

Record find_record(const std::string& log, const std::string& scenario_arg, const std::string& robot_arg) {
  Record r;
  r.csv = log.size() > 4 && log.compare(log.size() - 4, 4, ".csv") == 0;
  const fs::path folder = fs::path(log).parent_path();
  const auto beside = [&](const char* name) -> std::optional<fs::path> {
    for (const fs::path& dir : {folder, folder.parent_path()}) {
      if (r.csv && fs::exists(dir / name)) {
        return dir / name;
      }
    }
    return std::nullopt;
  };
  std::string scenario_path;
  if (!scenario_arg.empty()) {
    scenario_path = omni::config::resolve_scenario_path(scenario_arg);
  } else if (const auto found = beside("scenario.yaml")) {
    scenario_path = found->string();
  } else {
    throw std::invalid_argument(log + (r.csv ? ": no scenario.yaml beside it or one folder up; give --scenario"
                                             : ": an LCM log names no scenario; give --scenario"));
  }
  r.scenario = omni::config::load_scenario(scenario_path);
  const std::vector<omni::bench::Case> cases = omni::bench::cases_of(r.scenario);
  if (cases.size() != 1) {
    // A case folder of a run of several cases: that case alone.
    const std::string case_name = folder.filename().string();
    const auto it = std::find_if(cases.begin(), cases.end(),
                                 [&case_name](const omni::bench::Case& c) { return c.name == case_name; });
    if (!r.csv || it == cases.end()) {
      throw std::invalid_argument(scenario_path + ": " + std::to_string(cases.size()) +
                                  " cases; analyze takes one: give the telemetry.csv of a case "
                                  "folder (DIR/CASE/telemetry.csv)");
    }
    r.scenario.cases = {*it};
  }
  if (r.csv) {
    if (!robot_arg.empty()) {
      r.robot_path = robot_arg;
    } else if (const auto found = beside("robot.yaml")) {
      r.robot_path = found->string();
    } else {
      throw std::invalid_argument(log + ": no robot.yaml beside it; give --robot-config");
    }
    if (const auto metrics = beside("metrics.json")) {
      std::ifstream in(*metrics);
      const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
      if (j.is_object() && j.contains("seed") && j["seed"].is_number_unsigned()) {
        r.seed = j["seed"].get<std::uint64_t>();
      }
    }
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"omni-bench: the test bench for three-omni-wheel mobile robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("omni-bench ") + "0.1.0");

  double vx = 0.5;
  double vy = 0.0;
  double omega = 0.0;
  double theta_deg = 0.0;
  bool as_json = false;
  CLI::App* check = app.add_subcommand(
      "check-kinematics",
      "Paper section 4.2: wheel speeds from the inverse kinematics, and the twist recovered from "
      "them by the forward kinematics. The twist is the world-frame velocity at heading --theta; "
      "at heading 0 it is the body-frame velocity of the paper's check. With no options: the "
      "paper's case (0.5, 0, 0) -> (0, -8.49, 8.49) rad/s -> (0.5, 0, 0).");
  check->add_option("--vx", vx, "world-frame velocity along x, m/s")
      ->capture_default_str()
      ->check(finite_in(-100.0, 100.0, "m/s"));
  check->add_option("--vy", vy, "world-frame velocity along y, m/s")
      ->capture_default_str()
      ->check(finite_in(-100.0, 100.0, "m/s"));
  check->add_option("--omega", omega, "yaw rate, rad/s (counter-clockwise positive)")
      ->capture_default_str()
      ->check(finite_in(-1000.0, 1000.0, "rad/s"));
  check->add_option("--theta", theta_deg, "heading of the robot, deg (counter-clockwise positive)")
      ->capture_default_str()
      ->check(finite_in(-3600.0, 3600.0, "deg"));
  std::string check_robot;
  check->add_option("--robot-config", check_robot,
                    "the robot whose nominal geometry to use (default: the paper's robot)")
      ->check(CLI::ExistingFile);
  check->add_flag("--json", as_json,
                  "print JSON: {\"wheel_speeds_rad_s\": [3], \"twist_recovered\": [vx, vy, omega], ...}");

  CLI::App* list = app.add_subcommand("list", "List the shipped scenarios.");

  std::string scenario_arg;
  std::string robot_config;
  std::uint64_t seed = 0;
  bool seed_given = false;
  std::string out_dir;
  bool force = false;
  bool run_json = false;
  CLI::App* run = app.add_subcommand(
      "run", "Run one scenario (a shipped name, see 'list', or a scenario file) on the built-in "
             "simulator and print its metrics.");
  run->add_option("scenario", scenario_arg, "scenario name or file")->required();
  run->add_option("--robot-config", robot_config, "robot file instead of the scenario's robot")
      ->check(CLI::ExistingFile);
  run->add_option("--seed", seed, "master seed instead of the scenario's")
      ->check(seed_value())
      ->each([&seed_given](const std::string&) { seed_given = true; });
  run->add_option("--out", out_dir, "write telemetry.csv, metrics.json, robot.yaml, scenario.yaml here");
  run->add_flag("--force", force, "write into a folder that holds an earlier run");
  run->add_flag("--json", run_json, "print metrics.json instead of the table");
  const auto add_link_options = [](CLI::App* cmd) {
    cmd->add_option("--link", g_link_kind, "sim: the built-in simulator; lcm: whatever robot answers on the bus")
        ->check(CLI::IsMember({"sim", "lcm"}))
        ->capture_default_str();
    cmd->add_option("--name", g_link.name, "with --link lcm: the robot's name (channel prefix)");
    cmd->add_option("--lcm-url", g_link.url, "with --link lcm: the LCM provider")
        ->check(omni::apps::lcm_url())
        ->capture_default_str();
    cmd->add_flag("--lockstep", g_link.lockstep, "with --link lcm: advance the robot tick by tick");
    cmd->add_option("--link-timeout", g_link.timeout_s, "with --link lcm: seconds without telemetry before the run stops")
        ->check(finite_in(0.01, 3600.0, "s"))
        ->capture_default_str();
  };
  add_link_options(run);

  std::string sweep_arg;
  int sweep_runs = 100;
  int sweep_jobs = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  std::uint64_t sweep_seed = 1;
  std::string sweep_robot;
  std::string sweep_out;
  bool sweep_force = false;
  bool sweep_as_json = false;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run N seeded variations of a scenario on J threads and print mean, sd, min, max "
               "and percentiles of every metric.");
  sweep->add_option("scenario", sweep_arg, "scenario name or file")->required();
  sweep->add_option("--runs", sweep_runs, "number of runs")->capture_default_str()->check(CLI::Range(1, 1000000));
  CLI::Option* jobs_option = sweep->add_option("--jobs", sweep_jobs, "threads (1 with --link lcm: one robot runs one run at a time)")
                                 ->capture_default_str()
                                 ->check(CLI::Range(1, 256));
  sweep->add_option("--seed", sweep_seed, "master seed; run k uses a seed derived from it and k")
      ->check(seed_value())
      ->capture_default_str();
  sweep->add_option("--robot-config", sweep_robot, "robot file instead of the scenario's robot")
      ->check(CLI::ExistingFile);
  sweep->add_option("--out", sweep_out, "write sweep.json here");
  sweep->add_flag("--force", sweep_force, "write into a folder that holds an earlier sweep");
  sweep->add_flag("--json", sweep_as_json, "print sweep.json instead of the table");
  add_link_options(sweep);

  std::string log_path;
  std::string analyze_scenario;
  std::string analyze_name;
  bool analyze_json = false;
  std::uint64_t analyze_seed = 0;
  bool analyze_seed_given = false;
  std::string analyze_robot;
  CLI::App* analyze = app.add_subcommand(
      "analyze", "Compute a scenario's metrics again from a record of a run: an LCM log (lcm-logger's "
                 "format) or a run folder's telemetry.csv.");
  analyze->add_option("log", log_path, "the LCM log file, or a telemetry.csv")->required()->check(CLI::ExistingFile);
  analyze->add_option("--robot-config", analyze_robot,
                      "with a telemetry.csv: the robot that ran (default: robot.yaml beside it)")
      ->check(CLI::ExistingFile);
  analyze->add_option("--scenario", analyze_scenario,
                      "the scenario that ran (name or file); default for a telemetry.csv: the "
                      "scenario.yaml of its run folder");
  analyze->add_option("--name", analyze_name, "the robot's name (channel prefix)");
  analyze->add_option("--seed", analyze_seed,
                      "the seed the run used (default: its run folder's metrics.json, else the scenario's)")
      ->check(seed_value())
      ->each([&analyze_seed_given](const std::string&) { analyze_seed_given = true; });
  analyze->add_flag("--json", analyze_json, "print metrics.json instead of the table");

  std::string plot_dir;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot", "Plot every run under a folder written by run --out or paper --out: trajectory.png "
              "and wheels.png beside each telemetry.csv (python3 with matplotlib).");
  plot_cmd->add_option("dir", plot_dir, "the folder")->required()->check(CLI::ExistingDirectory);

  bool check_bands = false;
  bool no_plots = false;
  std::string paper_out;
  bool paper_force = false;
  std::string measured_file;
  std::string paper_robot;
  CLI::App* paper = app.add_subcommand(
      "paper", "Run the paper's six experiments on the built-in simulator and print omnibench's "
               "numbers beside the paper's.");
  paper->add_option("--out", paper_out, "write report.md, report.json and each run's files here");
  paper->add_flag("--force", paper_force, "write into a folder that holds an earlier report");
  paper->add_flag("--check", check_bands, "exit 1 when a result falls outside its band");
  paper->add_flag("--no-plots", no_plots, "with --out: do not draw the figures");
  paper->add_option("--measured", measured_file,
                    "YAML of your own measurements of the robot (tape, stopwatch), put beside "
                    "omnibench's numbers and judged by the bands (docs/scenarios.md)")
      ->check(CLI::ExistingFile);
  paper->add_option("--robot-config", paper_robot,
                    "run the experiments on this robot instead of robots/paper.yaml (the bands stay "
                    "the paper's)")
      ->check(CLI::ExistingFile);
  add_link_options(paper);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, version or the error with its option
    return code == 0 ? 0 : kExitBadUsage;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    if (list->parsed()) {
      for (const std::string& name : omni::config::shipped_scenarios()) {
        const omni::bench::Scenario s = omni::config::load_scenario(
            omni::config::resolve_scenario_path(name));
        std::string summary = s.description;
        if (summary.size() > 96) {
          summary = summary.substr(0, 93) + "...";
        }
        std::printf("%-22s %s\n", name.c_str(), summary.c_str());
      }
      return 0;
    }
    if (run->parsed()) {
      const Loaded loaded = load(scenario_arg, robot_config);
      if (!out_dir.empty()) {
        prepare_out_dir(out_dir, force);
      }
      const auto rig = make_rig(loaded);
      const auto result = run_loaded(loaded, *rig, seed_given ? seed : loaded.scenario.seed, true);
      if (!out_dir.empty()) {
        write_run(out_dir, loaded, *rig, result);
      }
      if (!result.complete()) {
        for (const auto& c : result.cases) {
          if (!c.run.complete) {
            std::fprintf(stderr, "omni-bench: case %s incomplete: %s\n", c.run.case_name.c_str(),
                         c.run.incomplete_reason.c_str());
          }
        }
      }
      if (run_json) {
        std::cout << omni::bench::metrics_json(result);
      } else {
        print_metrics(result);
      }
      return result.complete() ? 0 : 1;
    }
    if (analyze->parsed()) {
      const Record record = find_record(log_path, analyze_scenario, analyze_robot);
      const std::string log = log_path;
      const std::string robot = analyze_name;
      omni::bench::LinkFactory replay;
      if (record.csv) {
        const omni::plant::RobotConfig base = omni::config::load_robot_config(record.robot_path);
        // CsvReplayLink sets `simulated` from the file: true columns or not.
        const auto text = std::make_shared<std::string>(omni::bench::read_csv_file(log));
        replay = [text, log, base](const omni::bench::Case& c, std::uint64_t case_seed) {
          const omni::link::RobotInfo info = omni::link::robot_info(
              omni::link::configured(base, omni::rig::setup_for_case(c, case_seed, base)));
          return std::unique_ptr<omni::link::RobotLink>(new omni::bench::CsvReplayLink(*text, log, info));
        };
      } else {
        replay = [log, robot](const omni::bench::Case&, std::uint64_t) {
          return std::unique_ptr<omni::link::RobotLink>(new omni::link::LogReplayLink(log, robot));
        };
      }
      const std::uint64_t run_seed =
          analyze_seed_given ? analyze_seed : record.seed.value_or(record.scenario.seed);
      const auto result = omni::bench::run_scenario(record.scenario, replay, run_seed);
      if (analyze_json) {
        std::cout << omni::bench::metrics_json(result);
      } else {
        print_metrics(result);
      }
      return result.complete() ? 0 : 1;
    }
    if (plot_cmd->parsed()) {
      const int status = plot(plot_dir);
      return status == 0 ? 0 : (status == 2 ? kExitBadUsage : 1);
    }
    if (sweep->parsed()) {
      const Loaded loaded = load(sweep_arg, sweep_robot);
      if (!sweep_out.empty()) {
        if (fs::exists(fs::path(sweep_out) / "sweep.json") && !sweep_force) {
          throw std::invalid_argument("--out " + sweep_out +
                                      ": holds an earlier sweep; choose another folder or pass --force");
        }
        fs::create_directories(sweep_out);
      }
      const bool tty = isatty(fileno(stderr)) != 0;
      const auto progress = [tty](int done, int total) {
        if (tty) {
          std::fprintf(stderr, "\rsweep: %d / %d runs", done, total);
          if (done == total) {
            std::fprintf(stderr, "\r\033[K");
          }
        } else if (done == total || (total >= 10 && done % (total / 10) == 0)) {
          std::fprintf(stderr, "sweep: %d / %d runs\n", done, total);
        }
      };
      const bool over_lcm = g_link_kind == "lcm";
      if (over_lcm && jobs_option->count() > 0 && sweep_jobs > 1) {
        throw std::invalid_argument("--jobs " + std::to_string(sweep_jobs) +
                                    ": with --link lcm one robot runs one run at a time; use --jobs 1");
      }
      const auto rig = make_rig(loaded);
      const auto result = omni::bench::sweep(loaded.scenario, rig->factory(), sweep_seed,
                                             sweep_runs, over_lcm ? 1 : sweep_jobs, progress,
                                             &g_interrupted);
      if (g_interrupted) {
        std::fprintf(stderr, "omni-bench: sweep interrupted; the summaries hold the runs that finished\n");
      }
      const std::string json = sweep_json(result, loaded.scenario.name, sweep_seed);
      if (!sweep_out.empty()) {
        omni::bench::write_file_atomic(fs::path(sweep_out) / "sweep.json", json);
      }
      if (sweep_as_json) {
        std::cout << json;
      } else {
        print_sweep(result);
      }
      return result.incomplete_runs == 0 ? 0 : 1;
    }
    if (paper->parsed()) {
      std::optional<omni::bench::Measurements> measured;
      if (!measured_file.empty()) {
        measured = omni::config::load_measurements(measured_file);  // refused before any run
      }
      if (!paper_out.empty()) {
        prepare_out_dir(paper_out, paper_force);
      }
      std::vector<omni::bench::ScenarioResult> results;
      std::vector<Loaded> loaded;
      for (const std::string& name : omni::bench::paper_scenarios()) {
        loaded.push_back(load(name, paper_robot));
        const auto rig = make_rig(loaded.back());
        results.push_back(run_loaded(loaded.back(), *rig, loaded.back().scenario.seed, true));
        if (g_interrupted) {
          std::fprintf(stderr, "omni-bench: interrupted during %s\n", name.c_str());
        }
        if (!paper_out.empty()) {
          const fs::path dir = fs::path(paper_out) / name;
          fs::create_directories(dir);
          write_run(dir, loaded.back(), *rig, results.back());
        }
      }
      auto rows = omni::bench::paper_rows(results);
      if (measured) {
        omni::bench::apply_measurements(rows, *measured);
      }
      const omni::bench::ReportRobot robot{loaded.front().robot.name, loaded.front().robot_path,
                                           measured_file};
      std::printf("robot: %s (%s)%s\n", robot.name.c_str(), robot.file.c_str(),
                  paper_robot.empty() ? "" : "; the bands are the paper's, for the paper's robot");
      if (measured) {
        std::printf("measured: %s, compared against this robot\n", measured_file.c_str());
      }
      print_report(rows);
      if (!paper_out.empty()) {
        omni::bench::write_file_atomic(fs::path(paper_out) / "report.json",
                                       omni::bench::report_json(rows, robot));
        omni::bench::write_file_atomic(fs::path(paper_out) / "report.md",
                                       omni::bench::report_markdown(rows, results, robot));
        if (!no_plots && plot(paper_out) != 0) {
          std::fprintf(stderr, "omni-bench: the figures were not drawn (python3 with matplotlib: "
                               "bash scripts/setup.sh installs it)\n");
        }
      }
      if (g_interrupted) {
        return 1;
      }
      const bool ok = omni::bench::all_within(rows);
      std::printf("\n%s\n", ok ? "every judged result is within its band"
                                : "some results are outside their bands (see the notes in report.md)");
      return check_bands && !ok ? kExitOutsideBand : 0;
    }
    if (check->parsed()) {
      const omni::OmniGeometry geometry =
          omni::config::load_robot_config(omni::apps::robot_file_or_default(check_robot)).geometry;
      const omni::OmniKinematics kinematics(geometry);
      const auto result = omni::bench::check_kinematics(kinematics, {vx, vy, omega},
                                                        theta_deg / kDegPerRad);
      if (as_json) {
        print_json(result, geometry);
      } else {
        print_text(result, geometry);
      }
    }
  } catch (const omni::config::FileError& e) {
    std::cerr << "omni-bench: " << e.what() << '\n';
    return kExitBadUsage;
  } catch (const std::invalid_argument& e) {
    std::cerr << "omni-bench: " << e.what() << '\n';
    return kExitBadUsage;
  } catch (const std::exception& e) {
    std::cerr << "omni-bench: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
