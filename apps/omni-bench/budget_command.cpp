// omni-bench budget: where a simulated run's odometry error comes from (docs/odometry-budget.md).
// Runs the scenario (or a run folder's scenario.yaml) in process with rig::run_with_budget, prints
// each case's split, and with --out writes budget.json beside the run folder's files (robot.yaml,
// scenario.yaml, metrics.json: the robot and run the budget is of) and budget.png (tools/plot_budget.py), each file to a temporary name
// first.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "../app_main.hpp"
#include "commands.hpp"
#include "json_number.hpp"
#include "console.hpp"
#include "omni/bench/run_output.hpp"
#include "omni/core/se2.hpp"
#include "omni/rig/budget.hpp"

namespace omni::apps {
namespace {

namespace fs = std::filesystem;
using bench::OdometryBudget;
using bench::PoseError;

// One part of the split: the error it carries and its shares of the total.
nlohmann::json part_json(const PoseError& part, const PoseError& total) {
  return {{"x_m", json_number(part.x_m)},
          {"y_m", json_number(part.y_m)},
          {"position_m", json_number(part.position_m())},
          {"theta_deg", json_number(rad_to_deg(part.theta_rad))},
          {"position_share", json_number(bench::position_share(part, total))},
          {"heading_share", json_number(bench::heading_share(part, total))}};
}

nlohmann::json error_json(const PoseError& e) {
  return {{"x_m", json_number(e.x_m)},
          {"y_m", json_number(e.y_m)},
          {"position_m", json_number(e.position_m())},
          {"theta_deg", json_number(rad_to_deg(e.theta_rad))}};
}

nlohmann::json case_json(const rig::CaseBudget& c) {
  const OdometryBudget& b = c.budget;
  nlohmann::json causes = nlohmann::json::object();
  for (int i = 0; i < bench::kOdometryCauses; ++i) {
    const auto k = static_cast<std::size_t>(i);
    causes[bench::to_string(static_cast<bench::OdometryCause>(i))] = {
        {"removed_alone", part_json(b.one_removed[k], b.total)}, {"kept_alone", part_json(b.one_kept[k], b.total)}};
  }
  return {{"case", c.case_name},
          {"duration_s", json_number(c.duration_s)},
          {"path_m", json_number(b.path_m)},
          {"total", error_json(b.total)},
          {"integration", part_json(b.integration, b.total)},
          {"slip", part_json(b.slip, b.total)},
          {"causes", causes},
          {"remainder", {{"removed_alone", part_json(b.remainder_removed, b.total)},
                         {"kept_alone", part_json(b.remainder_kept, b.total)}}},
          {"apart", {{"tracking", error_json(b.tracking)}, {"path_vs_commanded", error_json(b.path_vs_commanded)}}}};
}

std::string budget_json(const Loaded& l, std::uint64_t seed, const rig::BudgetedRun& run) {
  nlohmann::json cases = nlohmann::json::array();
  for (const rig::CaseBudget& c : run.cases) {
    cases.push_back(case_json(c));
  }
  const nlohmann::json j = {
      {"scenario", l.scenario.name},
      {"scenario_file", l.path},
      {"robot", l.robot.name},
      {"robot_file", l.robot_path},
      {"seed", seed},
      {"complete", run.result.complete()},
      {"method",
       "one run; beside the firmware's odometry (counts, each firmware tick, nominal geometry) the seven "
       "with quantisation, timing and geometry removed in every combination, on the same path; slip is "
       "the ideal odometry against the chassis twist integrated, integration that against the truth "
       "(docs/odometry-budget.md)"},
      {"cases", cases}};
  return j.dump(2) + "\n";
}

std::string share_text(double share) {
  if (!std::isfinite(share)) {
    return "      -";
  }
  double percent = 100.0 * share;
  if (std::abs(percent) < 0.05) {
    percent = 0.0;  // no "-0.0 %"
  }
  char text[16];
  std::snprintf(text, sizeof text, "%6.1f%%", percent);
  return text;
}

// A part's share of the total's position (as metres along the total, and %) and heading.
void print_row(const char* name, const PoseError& removed, const PoseError& kept, const PoseError& total) {
  const auto cells = [&total](const PoseError& part) {
    const double share = bench::position_share(part, total);
    char text[96];
    std::snprintf(text, sizeof text, "%9.4f m %s %8.3f deg %s", std::isfinite(share) ? share * total.position_m() : 0.0,
                  share_text(share).c_str(), rad_to_deg(part.theta_rad),
                  share_text(bench::heading_share(part, total)).c_str());
    return std::string(text);
  };
  std::printf("  %-14s %s   %s\n", name, cells(removed).c_str(), cells(kept).c_str());
}

void print_budget(const Loaded& l, std::uint64_t seed, const rig::BudgetedRun& run) {
  std::printf("odometry budget of %s on %s, seed %llu (docs/odometry-budget.md)\n", l.scenario.name.c_str(),
              l.robot.name.c_str(), static_cast<unsigned long long>(seed));
  for (const rig::CaseBudget& c : run.cases) {
    const OdometryBudget& b = c.budget;
    std::printf("\ncase %s: %.1f s, %.3f m of true path; odometry minus truth at the end: %.4f m, %.3f deg\n",
                c.case_name.c_str(), c.duration_s, b.path_m, b.total.position_m(), rad_to_deg(b.total.theta_rad));
    std::printf("  %-14s %-42s %s\n", "cause", "removed alone (what the total loses)", "kept alone (what it adds alone)");
    std::printf("  %-14s %-42s %s\n", "", "m along the total, %; heading, %", "m along the total, %; heading, %");
    print_row("integration", b.integration, b.integration, b.total);
    print_row("slip", b.slip, b.slip, b.total);
    for (int i = 0; i < bench::kOdometryCauses; ++i) {
      const auto k = static_cast<std::size_t>(i);
      print_row(bench::to_string(static_cast<bench::OdometryCause>(i)), b.one_removed[k], b.one_kept[k], b.total);
    }
    print_row("remainder", b.remainder_removed, b.remainder_kept, b.total);
    print_row("total", b.total, b.total, b.total);
    if (b.total.position_m() < 0.001) {
      std::printf("  (the position error is under a millimetre: its shares are the noise of small numbers)\n");
    }
    std::printf("  apart, path error (not the odometry's): where the wheels as they turned took it, less where "
                "the commanded wheel speeds would have (the PI's lag) %.4f m, %.3f deg; the floor's, less the "
                "commanded %.4f m, %.3f deg\n",
                b.tracking.position_m(), rad_to_deg(b.tracking.theta_rad), b.path_vs_commanded.position_m(),
                rad_to_deg(b.path_vs_commanded.theta_rad));
  }
}

// A run folder's scenario.yaml, or the argument itself.
std::string scenario_argument(const std::string& arg) {
  if (!fs::is_directory(arg)) {
    return arg;
  }
  const fs::path file = fs::path(arg) / "scenario.yaml";
  if (!fs::exists(file)) {
    throw std::invalid_argument(arg + ": a folder without scenario.yaml; give a scenario, or a run folder "
                                      "written by run --out");
  }
  return file.string();
}

}  // namespace

int budget_command(const BudgetArgs& args, const std::atomic<bool>& interrupted) {
  const Loaded loaded = load(scenario_argument(args.scenario), args.robot_config);
  refuse_team_for(loaded.path, loaded.scenario, "budget");
  say_what_was_assumed(loaded);
  if (loaded.scenario.kinematics_check) {
    throw std::invalid_argument(loaded.path + ": a kinematics_check scenario drives nothing, so its odometry "
                                              "has no error to split");
  }
  std::optional<bench::OutFolder> out;  // gone again if the budget is not written
  if (!args.out_dir.empty()) {
    if (fs::is_directory(args.scenario) && fs::exists(args.out_dir) && fs::equivalent(args.scenario, args.out_dir)) {
      throw std::invalid_argument("--out " + args.out_dir + ": the run folder the budget reads; write it elsewhere");
    }
    out.emplace(args.out_dir, args.force, "--out");
  }
  const std::uint64_t seed = args.seed.value_or(loaded.scenario.seed);
  RunProgress progress(loaded.scenario.name, loaded.robot.firmware.period_s);
  bench::ScenarioOptions options;
  options.progress = progress.callback();
  options.cancel = &interrupted;
  options.keep_ticks = false;
  options.motion = rig::motion_setup(loaded.robot);
  rig::BudgetedRun run = rig::run_with_budget(loaded.scenario, loaded.robot, seed, options);
  run.result.firmware = "the host build of the firmware core, in process";
  report_incomplete(run.result);
  const std::string json = budget_json(loaded, seed, run);
  if (!args.out_dir.empty()) {
    const rig::Rig rig(rig::LinkSpec{}, loaded.robot_file);
    const rig::RobotRecord robot = rig.record(run.result);
    bench::write_run_folder(args.out_dir, run.result,
                            {robot.yaml, robot.source, robot.case_yaml, scenario_as_run(loaded, seed), fs::path()});
    bench::write_file_atomic(fs::path(args.out_dir) / "budget.json", json);
    out->keep();
  }
  if (args.json) {
    std::cout << json;
  } else {
    print_budget(loaded, seed, run);
  }
  if (!args.out_dir.empty() && !args.no_plots && plot_command(args.out_dir) != 0) {
    std::fprintf(stderr, "omni-bench: the figure was not drawn (python3 with matplotlib: bash scripts/setup.sh); "
                         "budget.json is written\n");
  }
  return run.result.complete() ? 0 : kExitFailed;
}

}  // namespace omni::apps
