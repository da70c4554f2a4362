#pragma once
// omni-bench's subcommands, each from the values its command line gave: loading the scenario and
// the robot, wiring them (omni::rig), running, writing the run folder (bench/run_output), printing.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "omni/bench/experiment.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/plant/robot_config.hpp"
#include "omni/rig/loaded.hpp"
#include "omni/rig/rig.hpp"

namespace omni::apps {

/// A scenario ready to run, and how it is read (omni/rig/loaded.hpp: the Python module's too).
using rig::Loaded;
using rig::load;

/// @throws std::invalid_argument, naming the file and the command, for a team's scenario (team:):
/// the command takes a robot's (docs/scenarios.md, "Teams").
void refuse_team_for(const std::string& path, const bench::Scenario& scenario, const char* command);

/// What is legal but unlikely, and what the file left to the defaults: said once, on stderr, before
/// the run (a 6 V robot without sim.battery_v once ran at 12 V without a word).
void say_what_was_assumed(const Loaded& l);

/// The scenario as it ran, for the run folder: its robot the folder's robot.yaml, its seed the
/// run's, so that `omni-bench run DIR/scenario.yaml` runs it again to the same metrics.
[[nodiscard]] std::string scenario_as_run(const Loaded& l, std::uint64_t seed);

/// Why each incomplete case ended, on stderr: a table of NaN does not say.
void report_incomplete(const bench::ScenarioResult& result);

/// --link and the LCM options of run, sweep and paper.
struct LinkArgs {
  std::string kind = "sim";  ///< sim | lcm | avr
  rig::LinkSpec spec;        ///< its kind is set from `kind`
};

struct RunArgs {
  std::string scenario;
  std::string robot_config;
  std::optional<std::uint64_t> seed;
  std::string out_dir;
  bool force = false;
  bool json = false;
  bool check = false;  ///< exit 1 when a metric falls outside its expect: band
  std::string junit;   ///< write the bands as a JUnit XML report here
};

struct SweepArgs {
  std::string scenario;
  std::string robot_config;
  int runs = 100;
  int jobs = 1;
  bool jobs_given = false;
  int batch = 16;  ///< in process: runs per Box2D world on each thread
  std::uint64_t seed = 1;
  std::string out_dir;
  bool force = false;
  bool json = false;
  bool check = false;  ///< exit 1 when a statistic falls outside its expect: band
  std::string junit;
  std::string shard;              ///< "I/K", or empty: from the environment, else the whole sweep
  std::optional<int> shards;      ///< K with Kubernetes' JOB_COMPLETION_INDEX
  bool resume = false;            ///< go on with the runs --out's folder does not hold yet
};

struct MergeArgs {
  std::vector<std::string> shards;  ///< shard folders
  std::string out_dir;
  bool force = false;
  bool json = false;
};

struct PaperArgs {
  std::string robot_config;
  std::string out_dir;
  bool force = false;
  bool check = false;
  bool no_plots = false;
  std::string measured_file;
  std::string junit;  ///< the judged rows as a JUnit XML report
};

struct AnalyzeArgs {
  std::string record;  ///< an LCM log or a telemetry.csv
  std::string scenario;
  std::string name;
  std::string robot_config;
  std::optional<std::uint64_t> seed;
  bool json = false;
};

struct FitArgs {
  std::vector<std::string> records;   ///< telemetry.csv of run folders
  std::vector<std::string> measured;  ///< measurements files (paper --measured's)
  std::string scenario;               ///< with LCM logs: the scenario that ran
  std::string name;                   ///< with LCM logs: the robot's name (channel prefix)
  std::optional<std::uint64_t> seed;  ///< with LCM logs: the seed the run used
  std::vector<std::string> free;      ///< robot-file keys (plant::free_parameters)
  std::vector<std::string> validate;  ///< held-out records, scored before and after
  std::string robot_config;           ///< the start (default: the first record's robot.yaml)
  std::string out_dir;
  bool force = false;
  int jobs = 2;
  int max_evaluations = 0;
  bool no_plots = false;
};
int fit_command(const FitArgs& args);

/// True for a run folder's telemetry CSV (analyze and fit read it with its folder); anything else
/// they read is an lcm-logger log.
inline bool is_csv_record(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".csv") == 0;
}

struct BudgetArgs {
  std::string scenario;  ///< a scenario (name or file) or a run folder
  std::string robot_config;
  std::optional<std::uint64_t> seed;
  std::string out_dir;
  bool force = false;
  bool json = false;
  bool no_plots = false;
};
/// The odometry budget of a simulated run (docs/odometry-budget.md).
int budget_command(const BudgetArgs& args, const std::atomic<bool>& interrupted);

struct CalibrateArgs {
  std::string scenario;  ///< empty: umbmark-omni, or the measurements' return_errors.scenario
  std::string robot_config;
  std::string measured;  ///< a measurements file with return_errors; empty: simulate
  std::string record;    ///< a run folder of the scenario: its counts drive the model
  std::optional<double> side_m;  ///< umbmark-omni's square side instead of 2 m
  std::optional<std::uint64_t> seed;
  std::string out_dir;
  bool force = false;
  bool json = false;
};
/// The odometry's correction from return errors (docs/kinematics.md, "Calibrating the odometry").
int calibrate_command(const CalibrateArgs& args, const std::atomic<bool>& interrupted);

struct KinematicsArgs {
  double vx = 0.5;
  double vy = 0.0;
  double omega = 0.0;
  double theta_deg = 0.0;
  std::string robot_config;
  bool json = false;
};

// Each returns the exit status (0, or 1 for a run that lost its robot or a result outside its
// band) and throws for bad input (the app skeleton turns that into exit 2). interrupted: Ctrl-C.
int list_command();
int run_command(const RunArgs& args, const LinkArgs& link, const std::atomic<bool>& interrupted);
int sweep_command(const SweepArgs& args, const LinkArgs& link, const std::atomic<bool>& interrupted);
int paper_command(const PaperArgs& args, const LinkArgs& link, const std::atomic<bool>& interrupted);
/// Merges shard folders into the folder of the whole sweep (docs/sweeps.md).
int merge_command(const MergeArgs& args);
int analyze_command(const AnalyzeArgs& args);
/// Draws a folder's figures: a fit's (tools/plot_fit.py) where it holds fit.json, a budget's
/// (tools/plot_budget.py) where it holds budget.json, else a run's (tools/plot_run.py).
int plot_command(const std::string& dir);
int kinematics_command(const KinematicsArgs& args);

struct SketchConfigArgs {
  std::string robot_config;
  std::string out;  ///< empty: stdout
};
/// The sketch's robot.hpp for a robot file: its firmware settings and the twist map of its nominal
/// geometry, in the sketch's own floats.
int sketch_config_command(const SketchConfigArgs& args);

}  // namespace omni::apps
