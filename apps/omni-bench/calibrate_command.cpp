// omni-bench calibrate: the odometry's correction from return errors, UMBmark's way for a
// three-wheel omni robot (docs/kinematics.md, "Calibrating the odometry"). From a simulated run of
// the calibration scenario (its ground truth, the model driven by the run's own wheel counts), or
// from a measurements file of tape values (the model driven along the scenario's legs). Prints the
// factors and the return errors before and after; with --out writes robot.yaml (the robot file with
// the corrected firmware geometry, the robot as built unchanged) and calibration.json, each to a
// temporary name first.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

#include "../app_main.hpp"
#include "commands.hpp"
#include "json_number.hpp"
#include "console.hpp"
#include "omni/bench/run_output.hpp"
#include "omni/config/measurements_file.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/core/se2.hpp"
#include "omni/rig/calibration.hpp"

namespace omni::apps {
namespace {

namespace fs = std::filesystem;
using bench::CalibrationCase;
using bench::Displacement;

// Runs the scenario in process on robot, keeping its ticks (their counts drive the model).
bench::ScenarioResult simulate(const Loaded& l, const plant::RobotConfig& robot, std::uint64_t seed,
                               const std::atomic<bool>& interrupted) {
  const rig::Rig rig(rig::LinkSpec{}, robot, l.robot_path);
  RunProgress progress(l.scenario.name, robot.firmware.period_s);
  bench::ScenarioOptions options;
  options.progress = progress.callback();
  options.cancel = &interrupted;
  options.keep_ticks = true;
  options.motion = rig::motion_setup(robot);
  bench::ScenarioResult result = bench::run_scenario(l.scenario, rig.factory(), seed, options);
  report_incomplete(result);
  if (!result.complete()) {
    throw std::runtime_error("the calibration run of " + l.scenario.name + " did not complete");
  }
  return result;
}

// Segments of a run that ran into their timeout, said on stderr: a goto that timed out did not reach
// its target, so the run's return errors are not the odometry's alone (the fit, driven by the
// recorded wheel turns, still holds).
double timed_out(const bench::ScenarioResult& result, const std::string& what) {
  double n = 0.0;
  for (const bench::CaseResult& c : result.cases) {
    const double k = c.metrics.get("segments_timed_out");
    if (std::isfinite(k) && k > 0.0) {
      n += k;
      std::fprintf(stderr,
                   "omni-bench: warning: %s: case %s: %.0f segment(s) ran into their timeout: the robot did not "
                   "reach those targets (too slow for the scenario's timeout_s? docs/kinematics.md)\n",
                   what.c_str(), c.run.case_name.c_str(), k);
    }
  }
  return n;
}

// Each case's runs as return errors (end minus commanded end), UMBmark's summary.
struct CaseFigures {
  std::string name;
  bench::ReturnSummary measured;
  bench::ReturnSummary predicted_after;  ///< the model at the factors
  std::optional<bench::ReturnSummary> after;  ///< simulated again on the corrected robot
};

// "12.3x smaller" or "1.4x larger": how before compares with after.
std::string times(double before, double after) {
  char text[48];
  if (after <= before) {
    std::snprintf(text, sizeof text, "%.1fx smaller", before / after);
  } else {
    std::snprintf(text, sizeof text, "%.1fx larger", after / before);
  }
  return text;
}

nlohmann::json summary_json(const bench::ReturnSummary& s) {
  return {{"centroid_x_cm", json_number(100.0 * s.centroid_x_m)},
          {"centroid_y_cm", json_number(100.0 * s.centroid_y_m)},
          {"centroid_cm", json_number(100.0 * s.centroid_m)},
          {"largest_cm", json_number(100.0 * s.largest_m)},
          {"mean_heading_error_deg", json_number(rad_to_deg(s.mean_heading_error_rad))}};
}

// UMBmark's E_max,syst: the larger centroid of the closed translating paths (the squares), m; and
// the largest single return error of any of them.
std::pair<double, double> umbmark_figures(const std::vector<CaseFigures>& cases,
                                          const std::vector<CalibrationCase>& model, bool after) {
  double e_max = 0.0;
  double largest = 0.0;
  for (const CaseFigures& f : cases) {
    for (const CalibrationCase& c : model) {
      bool translates = false;
      for (const Twist2& leg : c.legs) {
        translates = translates || std::hypot(leg.vx, leg.vy) > 0.0;
      }
      const bool closed = std::hypot(c.commanded.x, c.commanded.y) < 1e-9;
      if (c.name != f.name || !translates || !closed) {
        continue;
      }
      const bench::ReturnSummary& s = after ? *f.after : f.measured;
      e_max = std::max(e_max, s.centroid_m);
      largest = std::max(largest, s.largest_m);
    }
  }
  return {e_max, largest};
}

// Scales every goto target's position (a square of another side).
void scale_targets(bench::Scenario& s, double k) {
  const auto scale = [k](std::vector<bench::Segment>& sequence) {
    for (bench::Segment& seg : sequence) {
      if (seg.command == bench::CommandKind::kGoto) {
        seg.motion.x_m *= k;
        seg.motion.y_m *= k;
      }
    }
  };
  scale(s.sequence);
  for (bench::Case& c : s.cases) {
    scale(c.sequence);
  }
}

// A run folder's cases replayed from their telemetry.csv (as analyze does), their ticks kept.
bench::ScenarioResult replay_record(const std::string& dir, const bench::Scenario& scenario) {
  bench::ScenarioResult out;
  out.scenario = scenario;
  for (const bench::Case& c : bench::cases_of(scenario)) {
    const fs::path csv = bench::case_folder(dir, scenario, c.name) / "telemetry.csv";
    if (!fs::exists(csv)) {
      throw std::invalid_argument("--record " + dir + ": no " + csv.string() + " (case " + c.name + "'s record)");
    }
    const rig::CsvRecord r = rig::open_csv_record(csv.string());
    bench::ScenarioOptions options;
    options.keep_ticks = true;
    options.motion = rig::motion_setup(r.robot);
    bench::ScenarioResult one = bench::run_scenario(r.scenario, rig::csv_replay_factory(csv.string(), r.robot),
                                                    r.seed, options);
    if (one.cases.empty() || !one.cases.front().run.complete) {
      throw std::invalid_argument("--record " + csv.string() + ": the record of case " + c.name +
                                  " does not run to its end");
    }
    out.cases.push_back(std::move(one.cases.front()));
  }
  return out;
}

// Tape values as the model's runs: each run's displacement, from the error (where it stopped minus
// where it was sent). Put back on the mark, a run's displacement is its target plus its error; run
// on from where the last ended, less the last one's error too.
bench::ReturnRecord tape_record(const bench::ReturnErrors& e, const std::vector<CalibrationCase>& cases,
                                const std::string& file, const std::string& scenario) {
  bench::ReturnRecord record;
  record.continuous = !e.placed_back;
  record.position_sd_m = e.position_sd_m;
  record.heading_sd_rad = e.heading_sd_rad;
  for (const auto& [name, errors] : e.errors) {
    const CalibrationCase* c = nullptr;
    std::string known;
    for (const CalibrationCase& k : cases) {
      c = k.name == name ? &k : c;
      known += (known.empty() ? "" : ", ") + k.name;
    }
    const std::string key = file + ": return_errors.runs." + name + ": ";
    if (c == nullptr) {
      throw std::invalid_argument(key + "scenario " + scenario + " has no such case (it has " + known + ")");
    }
    if (!e.placed_back && static_cast<int>(errors.size()) > c->cycles) {
      throw std::invalid_argument(key + std::to_string(errors.size()) + " runs, but with placed_back: false they ran "
                                  "on from each other as the case's " + std::to_string(c->cycles) +
                                  " cycles; runs each from the start mark are placed_back: true");
    }
    std::vector<Displacement>& runs = record.runs[name];
    Displacement before{};
    for (const Displacement& d : errors) {
      const Pose2 target = c->commanded;
      runs.push_back({target.x + d.x_m - before.x_m, target.y + d.y_m - before.y_m,
                      target.theta + d.theta_rad - before.theta_rad});
      if (record.continuous) {
        before = d;
      }
    }
  }
  return record;
}

}  // namespace

int calibrate_command(const CalibrateArgs& args, const std::atomic<bool>& interrupted) {
  std::optional<bench::Measurements> measured;
  std::string scenario_name = args.scenario.empty() ? std::string("umbmark-omni") : args.scenario;
  std::string scenario_from;  // where the scenario's name came from, for its errors
  if (!args.measured.empty()) {
    measured = config::load_measurements(args.measured);
    if (!measured->return_errors) {
      throw std::invalid_argument(args.measured + ": return_errors: missing; calibrate needs the runs' return errors "
                                                  "(docs/scenarios.md, \"Measurements\")");
    }
    if (args.scenario.empty() && args.record.empty()) {
      // As a scenario's robot is found beside the scenario: a relative path from the file's folder.
      scenario_name = measured->return_errors->scenario;
      const fs::path path(scenario_name);
      const bool is_path = scenario_name.find('/') != std::string::npos || path.extension() == ".yaml";
      if (is_path && path.is_relative()) {
        scenario_name = (fs::path(args.measured).parent_path() / path).string();
      }
      scenario_from = args.measured + ": return_errors.scenario: ";
    }
  }
  if (!args.record.empty()) {
    // The run folder's own scenario and robot: what ran.
    if (!args.scenario.empty()) {
      throw std::invalid_argument("--record " + args.record + ": the record's own scenario.yaml is the scenario; "
                                  "give no SCENARIO with it");
    }
    scenario_name = (fs::path(args.record) / "scenario.yaml").string();
    if (!fs::exists(scenario_name)) {
      throw std::invalid_argument("--record " + args.record + ": no scenario.yaml: give a folder written by "
                                  "`omni-bench run umbmark-omni --out DIR`");
    }
  }
  if (!args.out_dir.empty()) {
    bench::check_run_folder(args.out_dir, args.force, "--out");  // made only when there is something to write
  }
  if (!args.record.empty() && !args.out_dir.empty() && fs::exists(args.out_dir) &&
      fs::equivalent(args.record, args.out_dir)) {
    throw std::invalid_argument("--out " + args.out_dir + ": the record's own folder; write the calibration elsewhere");
  }
  Loaded loaded;
  try {
    loaded = load(scenario_name, args.robot_config);
    refuse_team_for(loaded.path, loaded.scenario, "calibrate");
  } catch (const std::exception& e) {
    if (scenario_from.empty()) {
      throw;
    }
    throw std::invalid_argument(scenario_from + e.what());
  }
  if (args.side_m) {
    if (loaded.scenario.name != "umbmark-omni" || !args.record.empty()) {
      throw std::invalid_argument("--side: scales umbmark-omni's 2 m square; " + loaded.path +
                                  " is another scenario (scale its targets in the file)");
    }
    scale_targets(loaded.scenario, *args.side_m / 2.0);
  }
  say_what_was_assumed(loaded);
  const plant::RobotConfig& robot = loaded.robot;
  if (measured && robot.geometry.wheel_radii_m) {
    std::fprintf(stderr,
                 "omni-bench: warning: %s gives geometry.wheel_radii_m: the tape's runs must have been driven with "
                 "these radii in the firmware; the correction is taken on top of them\n",
                 loaded.robot_path.c_str());
  }
  const bool simulated = !measured && args.record.empty();
  const Pose2 start = measured ? Pose2{} : robot.sim.start_pose;
  std::vector<CalibrationCase> cases;
  try {
    cases = bench::calibration_cases(loaded.scenario, start);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(scenario_from + loaded.path + ": " + e.what());
  }
  if (!measured && !loaded.scenario.metrics.return_error) {
    throw std::invalid_argument(loaded.path + ": metrics: the scenario needs return_error: true for calibrate");
  }
  const std::uint64_t seed = args.seed.value_or(loaded.scenario.seed);

  // The run: simulated here, or replayed from the record (its counts drive the model).
  std::optional<bench::ScenarioResult> ran;
  if (simulated) {
    ran = simulate(loaded, robot, seed, interrupted);
  } else if (!args.record.empty()) {
    ran = replay_record(args.record, loaded.scenario);
  }
  if (ran) {
    rig::attach_recorded(cases, *ran, robot.counts_per_rev());
  }
  bench::ReturnRecord record;
  if (measured) {
    record = tape_record(*measured->return_errors, cases, args.measured, loaded.scenario.name);
    if (ran) {
      record.odometry = rig::recorded_returns(*ran, start, rig::ReturnSource::kOdometry).runs;
    }
  } else {
    if (!ran->cases.empty() && !ran->cases.front().run.info.simulated) {
      throw std::invalid_argument("--record " + args.record + ": a real robot's record has no ground truth: give "
                                  "the return errors measured on the floor with --measured");
    }
    record = rig::recorded_returns(*ran, start, rig::ReturnSource::kTruth);
  }
  bench::OdometryCalibration fit;
  try {
    fit = bench::calibrate_odometry(robot.geometry, cases, record);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument((measured ? args.measured + ": return_errors: " : loaded.path + ": ") + e.what());
  }
  if (!fit.converged) {
    std::fprintf(stderr, "omni-bench: warning: the fit did not converge in %d steps; its factors are the last step's\n",
                 fit.iterations);
  }
  const plant::RobotConfig fixed = rig::with_odometry_correction(robot, fit.factors);

  // The figures: measured, the model's at the factors, and (simulated) the corrected robot's own.
  const auto predicted = bench::predict_runs(robot.geometry, fit.factors, cases, record.continuous, record.odometry);
  std::optional<bench::ReturnRecord> after;
  double timed_out_after = 0.0;
  if (!measured) {  // a simulated robot: run the corrected one too
    const bench::ScenarioResult again = simulate(loaded, fixed, seed, interrupted);
    timed_out_after = timed_out(again, "the corrected robot's run");
    after = rig::recorded_returns(again, start, rig::ReturnSource::kTruth);
  }
  const double timed_out_before = ran ? timed_out(*ran, "the calibration run") : 0.0;
  std::vector<CaseFigures> figures;
  for (const CalibrationCase& c : cases) {
    const auto it = record.runs.find(c.name);
    if (it == record.runs.end()) {
      continue;
    }
    CaseFigures f{c.name, bench::summarise(c, it->second), bench::summarise(c, predicted.at(c.name)), std::nullopt};
    if (after) {
      f.after = bench::summarise(c, after->runs.at(c.name));
    }
    figures.push_back(f);
  }

  std::string source = "a simulated run of " + loaded.scenario.name;
  if (!args.record.empty()) {
    source = "the record " + args.record;
  }
  if (measured) {
    source = args.measured + (args.record.empty() ? std::string() : " with the wheel turns of " + args.record);
  }
  const auto [e_max, largest] = umbmark_figures(figures, cases, false);
  nlohmann::json j_after = nullptr;
  double e_max_after = NAN;
  double largest_after = NAN;
  if (after) {
    std::tie(e_max_after, largest_after) = umbmark_figures(figures, cases, true);
    j_after = {{"e_max_syst_cm", json_number(100.0 * e_max_after)}, {"largest_cm", json_number(100.0 * largest_after)}};
  }
  if (!args.json) {
    std::printf("odometry calibration of %s from %s (%s)\n", robot.name.c_str(), source.c_str(),
                record.continuous ? "each run from where the last ended" : "each run from the start mark");
    for (std::size_t i = 0; i < 3; ++i) {
      std::printf("  wheel %zu effective radius: %.5f x believed (+- %.5f): %.5f m\n", i + 1, fit.factors.radius[i],
                  fit.standard_error[i], fixed.geometry.radius_of(static_cast<int>(i)));
    }
    std::printf("  effective base radius:    %.5f x believed (+- %.5f): %.5f m\n", fit.factors.base,
                fit.standard_error[3], fixed.geometry.base_radius_m);
    if (!fit.scale_observed) {
      std::printf("  no open path among the runs: the common scale is not measured, the mean radius factor held at 1\n");
    }
    std::printf("  weighted residual RMS %.3f -> %.3f (%d components, %d iterations)\n", fit.rms_before,
                fit.rms_after, fit.residuals, fit.iterations);
    std::printf("\n  return errors: where each run stopped minus where it was sent\n");
    std::printf("  %-10s %13s %12s %13s   %s\n", "case", "centroid, cm", "largest, cm", "heading, deg",
                after ? "the corrected robot: centroid, largest cm, heading deg" : "the model's fit to them: centroid cm");
    for (const CaseFigures& f : figures) {
      std::printf("  %-10s %13.2f %12.2f %13.3f", f.name.c_str(), 100.0 * f.measured.centroid_m,
                  100.0 * f.measured.largest_m, rad_to_deg(f.measured.mean_heading_error_rad));
      if (f.after) {
        std::printf("   %10.2f %10.2f %10.3f\n", 100.0 * f.after->centroid_m, 100.0 * f.after->largest_m,
                    rad_to_deg(f.after->mean_heading_error_rad));
      } else {
        std::printf("   %10.2f\n", 100.0 * f.predicted_after.centroid_m);
      }
    }
    std::printf("\n  UMBmark E_max,syst %.2f cm, largest return error %.2f cm", 100.0 * e_max, 100.0 * largest);
    if (after) {
      std::printf(" -> corrected %.2f cm, %.2f cm (%s, %s)", 100.0 * e_max_after, 100.0 * largest_after,
                  times(e_max, e_max_after).c_str(), times(largest, largest_after).c_str());
    }
    std::printf("\n");
  }

  nlohmann::json cases_json = nlohmann::json::array();
  for (const CaseFigures& f : figures) {
    cases_json.push_back({{"case", f.name},
                          {"measured", summary_json(f.measured)},
                          {"model_at_factors", summary_json(f.predicted_after)},
                          {"corrected_robot", f.after ? summary_json(*f.after) : nlohmann::json(nullptr)}});
  }
  const nlohmann::json j = {
      {"robot", robot.name},
      {"robot_file", loaded.robot_path},
      {"scenario", loaded.scenario.name},
      {"source", simulated ? std::string("simulated, seed ") + std::to_string(seed) : source},
      {"continuous", record.continuous},
      {"factors", {{"radius", {fit.factors.radius[0], fit.factors.radius[1], fit.factors.radius[2]}},
                   {"base", fit.factors.base}}},
      {"standard_error", {{"radius", {fit.standard_error[0], fit.standard_error[1], fit.standard_error[2]}},
                          {"base", fit.standard_error[3]}}},
      {"scale_observed", fit.scale_observed},
      {"wheel_radii_m", {fixed.geometry.radius_of(0), fixed.geometry.radius_of(1), fixed.geometry.radius_of(2)}},
      {"base_radius_m", fixed.geometry.base_radius_m},
      {"converged", fit.converged},
      {"segments_timed_out", {{"calibration_run", timed_out_before}, {"corrected_run", after ? nlohmann::json(timed_out_after) : nlohmann::json(nullptr)}}},
      {"rms_before", json_number(fit.rms_before)},
      {"rms_after", json_number(fit.rms_after)},
      {"umbmark", {{"e_max_syst_cm", json_number(100.0 * e_max)}, {"largest_cm", json_number(100.0 * largest)}, {"corrected", j_after}}},
      {"cases", cases_json}};
  if (!args.out_dir.empty()) {
    bench::OutFolder out(args.out_dir, args.force, "--out");  // gone again if a file cannot be written
    const std::string head = "# " + robot.name + " with its odometry calibrated by omni-bench calibrate from " +
                             source +
                             ": geometry.wheel_radii_m and geometry.base_radius_m are the firmware's corrected "
                             "kinematics; tolerances.wheel_radius_scale and base_radius_scale keep the robot as "
                             "built (docs/kinematics.md)\n";
    bench::write_file_atomic(fs::path(args.out_dir) / "robot.yaml", head + config::to_yaml(fixed));
    bench::write_file_atomic(fs::path(args.out_dir) / "calibration.json", j.dump(2) + "\n");
    out.keep();
    std::fflush(stdout);
    std::fprintf(stderr, "omni-bench: wrote %s/robot.yaml and calibration.json; `omni-bench sketch-config --robot-config %s/robot.yaml` "
                "gives the sketch its corrected kinematics\n",
                 args.out_dir.c_str(), args.out_dir.c_str());
  }
  if (args.json) {
    std::cout << j.dump(2) << "\n";
  }
  return 0;
}

}  // namespace omni::apps
