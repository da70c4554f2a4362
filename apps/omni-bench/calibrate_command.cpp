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

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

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

// Each case's runs as return errors (end minus commanded end), UMBmark's summary.
struct CaseFigures {
  std::string name;
  bench::ReturnSummary measured;
  bench::ReturnSummary predicted_after;  ///< the model at the factors
  std::optional<bench::ReturnSummary> after;  ///< simulated again on the corrected robot
};

nlohmann::json summary_json(const bench::ReturnSummary& s) {
  return {{"centroid_x_cm", number(100.0 * s.centroid_x_m)},
          {"centroid_y_cm", number(100.0 * s.centroid_y_m)},
          {"centroid_cm", number(100.0 * s.centroid_m)},
          {"largest_cm", number(100.0 * s.largest_m)},
          {"mean_heading_error_deg", number(rad_to_deg(s.mean_heading_error_rad))}};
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

}  // namespace

int calibrate_command(const CalibrateArgs& args, const std::atomic<bool>& interrupted) {
  std::optional<bench::Measurements> measured;
  std::string scenario_name = args.scenario.empty() ? std::string("umbmark-omni") : args.scenario;
  if (!args.measured.empty()) {
    measured = config::load_measurements(args.measured);
    if (!measured->return_errors) {
      throw std::invalid_argument(args.measured + ": return_errors: missing; calibrate needs the runs' return errors "
                                                  "(docs/scenarios.md, \"Measurements\")");
    }
    if (args.scenario.empty()) {
      scenario_name = measured->return_errors->scenario;
    }
  }
  const Loaded loaded = load(scenario_name, args.robot_config);
  say_what_was_assumed(loaded);
  if (!args.out_dir.empty()) {
    bench::prepare_run_folder(args.out_dir, args.force, "--out");
  }
  const plant::RobotConfig& robot = loaded.robot;
  const Pose2 start = measured ? Pose2{} : robot.sim.start_pose;
  std::vector<CalibrationCase> cases;
  try {
    cases = bench::calibration_cases(loaded.scenario, start);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(loaded.path + ": " + e.what());
  }
  const std::uint64_t seed = args.seed.value_or(loaded.scenario.seed);

  bench::ReturnRecord record;
  if (measured) {
    const bench::ReturnErrors& e = *measured->return_errors;
    record.continuous = !e.placed_back;
    record.position_sd_m = e.position_sd_m;
    record.heading_sd_rad = e.heading_sd_rad;
    for (const auto& [name, errors] : e.errors) {
      const CalibrationCase* c = nullptr;
      for (const CalibrationCase& k : cases) {
        c = k.name == name ? &k : c;
      }
      std::vector<Displacement>& runs = record.runs[name];
      for (const Displacement& d : errors) {
        // The error is where it stopped minus where it was sent: the run's displacement less that.
        runs.push_back(c == nullptr ? d
                                    : Displacement{c->commanded.x + d.x_m, c->commanded.y + d.y_m,
                                                   c->commanded.theta + d.theta_rad});
      }
    }
  } else {
    if (!loaded.scenario.metrics.return_error) {
      throw std::invalid_argument(loaded.path + ": metrics: the scenario needs return_error: true for calibrate");
    }
    const bench::ScenarioResult before = simulate(loaded, robot, seed, interrupted);
    rig::attach_recorded(cases, before, robot.counts_per_rev());
    record = rig::simulated_returns(before, start);
  }
  const bench::OdometryCalibration fit = bench::calibrate_odometry(robot.geometry, cases, record);
  const plant::RobotConfig fixed = rig::with_odometry_correction(robot, fit.factors);

  // The figures: measured, the model's at the factors, and (simulated) the corrected robot's own.
  const auto predicted = bench::predict_runs(robot.geometry, fit.factors, cases, record.continuous, record.odometry);
  std::optional<bench::ReturnRecord> after;
  if (!measured) {
    after = rig::simulated_returns(simulate(loaded, fixed, seed, interrupted), start);
  }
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

  const auto [e_max, largest] = umbmark_figures(figures, cases, false);
  nlohmann::json j_after = nullptr;
  double e_max_after = NAN;
  double largest_after = NAN;
  if (after) {
    std::tie(e_max_after, largest_after) = umbmark_figures(figures, cases, true);
    j_after = {{"e_max_syst_cm", number(100.0 * e_max_after)}, {"largest_cm", number(100.0 * largest_after)}};
  }
  if (!args.json) {
    std::printf("odometry calibration of %s from %s (%s)\n", robot.name.c_str(),
                measured ? args.measured.c_str() : ("a simulated run of " + loaded.scenario.name).c_str(),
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
    std::printf("\n  %-10s %14s %12s   %s\n", "case", "centroid, cm", "largest, cm",
                after ? "the corrected robot: centroid, largest, cm" : "the model at the factors: centroid, cm");
    for (const CaseFigures& f : figures) {
      std::printf("  %-10s %14.2f %12.2f", f.name.c_str(), 100.0 * f.measured.centroid_m, 100.0 * f.measured.largest_m);
      if (f.after) {
        std::printf("   %10.2f %10.2f\n", 100.0 * f.after->centroid_m, 100.0 * f.after->largest_m);
      } else {
        std::printf("   %10.2f\n", 100.0 * f.predicted_after.centroid_m);
      }
    }
    std::printf("\n  UMBmark E_max,syst %.2f cm, largest return error %.2f cm", 100.0 * e_max, 100.0 * largest);
    if (after) {
      std::printf(" -> corrected %.2f cm, %.2f cm (%.1fx, %.1fx smaller)", 100.0 * e_max_after,
                  100.0 * largest_after, e_max / e_max_after, largest / largest_after);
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
      {"source", measured ? args.measured : std::string("simulated, seed ") + std::to_string(seed)},
      {"continuous", record.continuous},
      {"factors", {{"radius", {fit.factors.radius[0], fit.factors.radius[1], fit.factors.radius[2]}},
                   {"base", fit.factors.base}}},
      {"standard_error", {{"radius", {fit.standard_error[0], fit.standard_error[1], fit.standard_error[2]}},
                          {"base", fit.standard_error[3]}}},
      {"scale_observed", fit.scale_observed},
      {"wheel_radii_m", {fixed.geometry.radius_of(0), fixed.geometry.radius_of(1), fixed.geometry.radius_of(2)}},
      {"base_radius_m", fixed.geometry.base_radius_m},
      {"rms_before", number(fit.rms_before)},
      {"rms_after", number(fit.rms_after)},
      {"umbmark", {{"e_max_syst_cm", number(100.0 * e_max)}, {"largest_cm", number(100.0 * largest)}, {"corrected", j_after}}},
      {"cases", cases_json}};
  if (!args.out_dir.empty()) {
    const std::string head = "# " + robot.name + " with its odometry calibrated by omni-bench calibrate from " +
                             (measured ? args.measured : "a simulated run of " + loaded.scenario.name) +
                             ": geometry.wheel_radii_m and geometry.base_radius_m are the firmware's corrected "
                             "kinematics; tolerances.wheel_radius_scale and base_radius_scale keep the robot as "
                             "built (docs/kinematics.md)\n";
    bench::write_file_atomic(fs::path(args.out_dir) / "robot.yaml", head + config::to_yaml(fixed));
    bench::write_file_atomic(fs::path(args.out_dir) / "calibration.json", j.dump(2) + "\n");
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
