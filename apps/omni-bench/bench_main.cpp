// omni-bench: the test bench for three-omni-wheel robots. Parses the command line and runs the
// chosen subcommand (commands.cpp). A library (omni::cli), so that a user's own program is
// omni-bench with the user's own controllers registered (docs/own-controller.md).

#include <atomic>
#include <csignal>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "omni/cli/bench_main.hpp"

#include "../app_main.hpp"
#include "../cli_checks.hpp"
#include "commands.hpp"

namespace {

// Ctrl-C or SIGTERM: the run in progress stops the robot and ends incomplete; files get written.
std::atomic<bool> g_interrupted{false};
void on_signal(int /*signal*/) { g_interrupted = true; }

using omni::apps::finite_in;
using omni::apps::seed_value;

void add_link_options(CLI::App* cmd, omni::apps::LinkArgs& link) {
  cmd->add_option("--link", link.kind,
                  "sim: the built-in simulator; lcm: whatever robot answers on the bus; avr: the "
                  "sketch's own Mega 2560 binary on an emulated board, driving the simulator")
      ->check(CLI::IsMember({"sim", "lcm", "avr"}))
      ->capture_default_str();
  cmd->add_option("--elf", link.spec.elf,
                  "with --link avr: the sketch's ELF (default: the one this build made)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--name", link.spec.name, "with --link lcm: the robot's name (channel prefix)");
  cmd->add_option("--lcm-url", link.spec.url, "with --link lcm: the LCM provider")
      ->check(omni::apps::lcm_url())
      ->capture_default_str();
  cmd->add_flag("--lockstep", link.spec.lockstep, "with --link lcm: advance the robot tick by tick");
  cmd->add_option("--link-timeout", link.spec.timeout_s,
                  "with --link lcm: seconds to wait for the robot to answer, and without telemetry "
                  "before the run stops")
      ->check(finite_in(0.01, 3600.0, "s"))
      ->capture_default_str();
}

// --seed into an optional: given or not.
CLI::Option* add_seed(CLI::App* cmd, std::optional<std::uint64_t>& seed, const std::string& what) {
  return cmd->add_option_function<std::uint64_t>(
                "--seed", [&seed](const std::uint64_t& value) { seed = value; }, what)
      ->check(seed_value());
}

}  // namespace

int omni::apps::bench_main(int argc, char** argv) {
  CLI::App app{"omni-bench: the test bench for three-omni-wheel mobile robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("omni-bench ") + OMNI_VERSION);

  omni::apps::KinematicsArgs kin;
  CLI::App* check = app.add_subcommand(
      "check-kinematics",
      "Paper section 4.2: wheel speeds from the inverse kinematics, and the twist recovered from "
      "them by the forward kinematics. The twist is the world-frame velocity at heading --theta; "
      "at heading 0 it is the body-frame velocity of the paper's check. With no options: the "
      "paper's case (0.5, 0, 0) -> (0, -8.49, 8.49) rad/s -> (0.5, 0, 0).");
  check->add_option("--vx", kin.vx, "world-frame velocity along x, m/s")
      ->capture_default_str()->check(finite_in(-100.0, 100.0, "m/s"));
  check->add_option("--vy", kin.vy, "world-frame velocity along y, m/s")
      ->capture_default_str()->check(finite_in(-100.0, 100.0, "m/s"));
  check->add_option("--omega", kin.omega, "yaw rate, rad/s (counter-clockwise positive)")
      ->capture_default_str()->check(finite_in(-1000.0, 1000.0, "rad/s"));
  check->add_option("--theta", kin.theta_deg, "heading of the robot, deg (counter-clockwise positive)")
      ->capture_default_str()->check(finite_in(-3600.0, 3600.0, "deg"));
  check->add_option("--robot-config", kin.robot_config,
                    "the robot whose nominal geometry to use (default: the shipped robots/paper.yaml)")
      ->transform(omni::apps::robot_file());
  check->add_flag("--json", kin.json,
                  "print JSON: {\"wheel_speeds_rad_s\": [3], \"twist_recovered\": [vx, vy, omega], ...}");

  omni::apps::SketchConfigArgs sketch_args;
  CLI::App* sketch = app.add_subcommand(
      "sketch-config",
      "Write the Arduino sketch's robot.hpp for a robot file: its firmware settings and the twist "
      "map of its nominal geometry (scripts/build-sketch.sh builds the sketch with it; docs/arduino.md).");
  sketch->add_option("--robot-config", sketch_args.robot_config,
                     "the robot (default: the shipped robots/paper.yaml)")
      ->transform(omni::apps::robot_file());
  sketch->add_option("--out", sketch_args.out, "write here instead of standard output");

  CLI::App* list = app.add_subcommand("list", "List the shipped scenarios.");

  omni::apps::RunArgs run_args;
  omni::apps::LinkArgs run_link;
  CLI::App* run = app.add_subcommand(
      "run", "Run one scenario (a shipped name, see 'list', or a scenario file: its keys in "
             "docs/scenarios.md, the motion commands in docs/motion.md) on the built-in "
             "simulator, or a robot on the bus, and print its metrics.");
  run->add_option("scenario", run_args.scenario, "scenario name or file")->required();
  run->add_option("--robot-config", run_args.robot_config, "robot file instead of the scenario's robot")
      ->transform(omni::apps::robot_file());
  add_seed(run, run_args.seed, "master seed instead of the scenario's");
  run->add_option("--out", run_args.out_dir,
                  "write telemetry.csv, metrics.json, robot.yaml, scenario.yaml here (docs/metrics.md)");
  run->add_flag("--force", run_args.force, "write into a folder that holds an earlier run");
  run->add_flag("--json", run_args.json, "print metrics.json instead of the table");
  run->add_flag("--check", run_args.check,
                "exit 1 when a metric falls outside its band in the scenario's expect: (docs/scenarios.md)");
  run->add_option("--junit", run_args.junit, "write the expect: bands, judged, as a JUnit XML report here");
  add_link_options(run, run_link);

  omni::apps::SweepArgs sweep_args;
  sweep_args.jobs = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  omni::apps::LinkArgs sweep_link;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run N seeded variations of a scenario on J threads and print mean, sd, min, max "
               "and percentiles of every metric.");
  sweep->add_option("scenario", sweep_args.scenario, "scenario name or file")->required();
  sweep->add_option("--runs", sweep_args.runs, "number of runs")
      ->capture_default_str()->check(CLI::Range(1, 1000000));
  sweep->add_option("--jobs", sweep_args.jobs, "threads (1 with --link lcm: one robot runs one run at a time)")
      ->capture_default_str()->check(CLI::Range(1, 256))
      ->each([&sweep_args](const std::string&) { sweep_args.jobs_given = true; });
  sweep->add_option("--batch", sweep_args.batch,
                    "in process: runs at once on each thread, their robots in one Box2D world "
                    "(the same numbers; 1: a world per run)")
      ->capture_default_str()->check(CLI::Range(1, 1024));
  sweep->add_option("--seed", sweep_args.seed, "master seed; run k uses a seed derived from it and k")
      ->check(seed_value())->capture_default_str();
  sweep->add_option("--robot-config", sweep_args.robot_config, "robot file instead of the scenario's robot")
      ->transform(omni::apps::robot_file());
  sweep->add_option("--out", sweep_args.out_dir, "write sweep.json, runs.csv (a row per run), scenario.yaml "
                                                 "and robot.yaml here");
  sweep->add_flag("--force", sweep_args.force, "write into a folder that holds an earlier sweep");
  sweep->add_option("--shard", sweep_args.shard,
                    "I/K: run only the runs i with i mod K == I, into --out's folder, for `merge` (default: "
                    "from SLURM_ARRAY_TASK_ID/_COUNT, else the whole sweep; docs/sweeps.md)");
  sweep->add_option("--shards", sweep_args.shards,
                    "K, the shard count, with Kubernetes' JOB_COMPLETION_INDEX as the shard's index")
      ->check(CLI::Range(1, 1000000));
  sweep->add_flag("--resume", sweep_args.resume,
                  "with --out: run only the runs its folder does not hold yet (after a kill or preemption)");
  sweep->add_flag("--check", sweep_args.check,
                  "exit 1 when a statistic falls outside its band (the scenario's expect: {p95: {...}})");
  sweep->add_option("--junit", sweep_args.junit, "write the statistics' bands, judged, as a JUnit XML report here");
  sweep->add_flag("--json", sweep_args.json, "print sweep.json instead of the table");
  add_link_options(sweep, sweep_link);

  omni::apps::MergeArgs merge_args;
  CLI::App* merge = app.add_subcommand(
      "merge", "Merge the folders of a sweep's shards (sweep --shard I/K --out DIR) into the folder of "
               "the whole sweep: the same sweep.json and runs.csv, byte for byte, as one sweep writes.");
  merge->add_option("shards", merge_args.shards, "the shard folders, every shard once, in any order")
      ->required()->check(CLI::ExistingDirectory);
  merge->add_option("--out", merge_args.out_dir, "write the merged sweep here")->required();
  merge->add_flag("--force", merge_args.force, "write into a folder that holds an earlier sweep");
  merge->add_flag("--json", merge_args.json, "print the merged sweep.json instead of the table");

  omni::apps::AnalyzeArgs analyze_args;
  CLI::App* analyze = app.add_subcommand(
      "analyze", "Compute a scenario's metrics again from a record of a run: an LCM log (lcm-logger's "
                 "format) or a run folder's telemetry.csv.");
  analyze->add_option("log", analyze_args.record, "the LCM log file, or a telemetry.csv")
      ->required()->check(omni::apps::record_file());
  analyze->add_option("--robot-config", analyze_args.robot_config,
                      "with a telemetry.csv: the robot that ran (default: its run folder's robot.yaml)")
      ->transform(omni::apps::robot_file());
  analyze->add_option("--scenario", analyze_args.scenario,
                      "the scenario that ran (name or file); default for a telemetry.csv: the "
                      "scenario.yaml of its run folder");
  analyze->add_option("--name", analyze_args.name, "the robot's name (channel prefix)");
  add_seed(analyze, analyze_args.seed,
           "the seed the run used (default: its run folder's metrics.json, else the scenario's)");
  analyze->add_flag("--json", analyze_args.json, "print metrics.json instead of the table");

  std::string plot_dir;
  CLI::App* plot = app.add_subcommand(
      "plot", "Plot every run under a folder written by run --out or paper --out: trajectory.png "
              "and wheels.png beside each telemetry.csv, and pose.png for a run with motion segments "
              "(python3 with matplotlib); in a folder written by fit --out, fit-K.png and validate-K.png "
              "beside each record's replay; in one written by budget --out, budget.png.");
  plot->add_option("dir", plot_dir, "the folder")->required()->check(CLI::ExistingDirectory);

  omni::apps::PaperArgs paper_args;
  omni::apps::LinkArgs paper_link;
  CLI::App* paper = app.add_subcommand(
      "paper", "Run the paper's six experiments on the built-in simulator (or a robot on the bus, "
               "--link lcm) and print omnibench's numbers beside the paper's; then the motion "
               "scenarios (the paper's future work), reported, not judged.");
  paper->add_option("--out", paper_args.out_dir, "write report.md, report.json and each run's files here");
  paper->add_flag("--force", paper_args.force, "write into a folder that holds an earlier report");
  paper->add_flag("--check", paper_args.check, "exit 1 when a result falls outside its band");
  paper->add_option("--junit", paper_args.junit, "write the judged results as a JUnit XML report here");
  paper->add_flag("--no-plots", paper_args.no_plots, "with --out: do not draw the figures");
  paper->add_option("--measured", paper_args.measured_file,
                    "YAML of your own measurements of the robot (tape, stopwatch), put beside "
                    "omnibench's numbers and judged by the bands (docs/scenarios.md)")
      ->check(CLI::ExistingFile);
  paper->add_option("--robot-config", paper_args.robot_config,
                    "run the experiments on this robot instead of robots/paper.yaml (the bands stay "
                    "the paper's)")
      ->transform(omni::apps::robot_file());
  add_link_options(paper, paper_link);

  omni::apps::FitArgs fit_args;
  CLI::App* fit = app.add_subcommand(
      "fit", "Fit the simulator to recorded runs and hand measurements: the robot-file values given by "
             "--free move until the simulated robot, given each record's commands, counts and drives as "
             "the record did, and reports in the paper's experiments what was measured (docs/fit.md). "
             "Writes robot.yaml, fit.json and the figures with --out.");
  fit->add_option("--record", fit_args.records, "a run folder's telemetry.csv (DIR/telemetry.csv or "
                                                "DIR/CASE/telemetry.csv), its scenario, robot and seed "
                                                "found beside it; or an lcm-logger log (with --scenario, --name)")
      ->check(CLI::ExistingFile);
  fit->add_option("--scenario", fit_args.scenario,
                  "the scenario the records ran (name or file); default for a telemetry.csv: its run "
                  "folder's scenario.yaml; needed with an LCM log (one case)");
  fit->add_option("--name", fit_args.name, "with an LCM log: the robot's name (channel prefix)");
  add_seed(fit, fit_args.seed, "the seed the records ran (default: a run folder's metrics.json, else the scenario's)");
  fit->add_option("--measured", fit_args.measured,
                  "a measurements file (as paper --measured reads: Table 2's cycle errors, Fig. 9's "
                  "drift, ...), fitted through the paper's scenarios run on the robot")
      ->check(CLI::ExistingFile);
  fit->add_option("--free", fit_args.free, "robot-file keys to fit, e.g. tolerances.motor_constant_scale "
                                           "(each wheel) or tolerances.motor_constant_scale[2] (one), "
                                           "motor.coulomb_friction_nm, chassis.yaw_inertia_kg_m2")
      ->required();
  fit->add_option("--robot-config", fit_args.robot_config,
                  "the robot to start from (default: the first record's robot.yaml; with --measured "
                  "alone, the paper scenarios' robot)")
      ->transform(omni::apps::robot_file());
  fit->add_option("--validate", fit_args.validate, "held-out records, scored before and after the fit")
      ->check(CLI::ExistingFile);
  fit->add_option("--out", fit_args.out_dir, "write robot.yaml and fit.json here");
  fit->add_flag("--force", fit_args.force, "write into a folder that holds an earlier run or fit");
  fit->add_flag("--no-plots", fit_args.no_plots, "with --out: do not draw the figures");
  fit->add_option("--jobs", fit_args.jobs, "records replayed at once")->capture_default_str()->check(CLI::Range(1, 256));
  fit->add_option("--max-evaluations", fit_args.max_evaluations,
                  "per pass of the minimiser, its restarts included (default: 150 per free value)")
      ->check(CLI::Range(1, 1000000));

  omni::apps::BudgetArgs budget_args;
  CLI::App* budget = app.add_subcommand(
      "budget", "Split a simulated run's odometry error at its end into what each cause contributes: "
                "wheel slip, encoder quantisation, the firmware's sampling (timing), the nominal geometry "
                "against the robot as built, and the simulator's own chassis step, each removed alone and "
                "kept alone on the run's own path; the PI's tracking apart, as path error "
                "(docs/odometry-budget.md). Writes budget.json and budget.png with --out.");
  budget->add_option("scenario", budget_args.scenario, "scenario name or file, or a run folder written by run --out")
      ->required();
  budget->add_option("--robot-config", budget_args.robot_config, "robot file instead of the scenario's robot")
      ->transform(omni::apps::robot_file());
  add_seed(budget, budget_args.seed, "master seed instead of the scenario's (a run folder's: the run's)");
  budget->add_option("--out", budget_args.out_dir,
                     "write budget.json, budget.png and the run's metrics.json, robot.yaml, scenario.yaml here");
  budget->add_flag("--force", budget_args.force, "write into a folder that holds an earlier run");
  budget->add_flag("--json", budget_args.json, "print budget.json instead of the table");
  budget->add_flag("--no-plots", budget_args.no_plots, "with --out: do not draw budget.png");

  omni::apps::CalibrateArgs calibrate_args;
  CLI::App* calibrate = app.add_subcommand(
      "calibrate", "Calibrate the odometry from return errors, UMBmark's way for a three-wheel robot: squares "
                   "driven both ways, turns on the spot and a straight line (scenario umbmark-omni), simulated "
                   "here or measured on the floor (--measured); fits each wheel's effective radius and the "
                   "effective base radius, and writes the robot file whose firmware kinematics carry them "
                   "(docs/kinematics.md, \"Calibrating the odometry\").");
  calibrate->add_option("scenario", calibrate_args.scenario,
                        "the calibration scenario (default umbmark-omni; with --measured, its return_errors.scenario)");
  calibrate->add_option("--robot-config", calibrate_args.robot_config, "robot file instead of the scenario's robot")
      ->transform(omni::apps::robot_file());
  calibrate->add_option("--measured", calibrate_args.measured,
                        "a measurements file whose return_errors give each run's error on the floor (tape): "
                        "nothing is simulated")
      ->check(CLI::ExistingFile);
  calibrate->add_option("--record", calibrate_args.record,
                        "a run folder of the calibration scenario (run --out, on the robot or simulated): its wheel "
                        "counts drive the model; with --measured the floor's errors, else its ground truth")
      ->check(CLI::ExistingDirectory);
  calibrate->add_option("--side", calibrate_args.side_m, "umbmark-omni's square side and line length, m (default 2)")
      ->check(CLI::Range(0.1, 100.0));
  add_seed(calibrate, calibrate_args.seed, "master seed of the simulated runs instead of the scenario's");
  calibrate->add_option("--out", calibrate_args.out_dir, "write robot.yaml (corrected) and calibration.json here");
  calibrate->add_flag("--force", calibrate_args.force, "write into a folder that holds an earlier result");
  calibrate->add_flag("--json", calibrate_args.json, "print calibration.json instead of the table");

  if (const auto status = omni::apps::parse(app, argc, argv)) {
    return *status;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return omni::apps::run("omni-bench", [&] {
    if (list->parsed()) {
      return omni::apps::list_command();
    }
    if (run->parsed()) {
      return omni::apps::run_command(run_args, run_link, g_interrupted);
    }
    if (analyze->parsed()) {
      return omni::apps::analyze_command(analyze_args);
    }
    if (plot->parsed()) {
      return omni::apps::plot_command(plot_dir);
    }
    if (sweep->parsed()) {
      return omni::apps::sweep_command(sweep_args, sweep_link, g_interrupted);
    }
    if (merge->parsed()) {
      return omni::apps::merge_command(merge_args);
    }
    if (paper->parsed()) {
      return omni::apps::paper_command(paper_args, paper_link, g_interrupted);
    }
    if (fit->parsed()) {
      return omni::apps::fit_command(fit_args);
    }
    if (calibrate->parsed()) {
      return omni::apps::calibrate_command(calibrate_args, g_interrupted);
    }
    if (budget->parsed()) {
      return omni::apps::budget_command(budget_args, g_interrupted);
    }
    if (sketch->parsed()) {
      return omni::apps::sketch_config_command(sketch_args);
    }
    return check->parsed() ? omni::apps::kinematics_command(kin) : 0;
  });
}
