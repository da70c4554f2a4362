#pragma once
// Fitting the simulator to recorded runs (`omni-bench fit`, docs/fit.md): the records' commands are
// played to a simulated robot whose free values (robot-file keys, plant::free_parameters) move until
// its encoder counts and PWM match the records' tick by tick, under NLopt's Nelder-Mead simplex
// (derivative-free, within the robot file's ranges, restarted from its best: the encoder's whole
// counts make the cost a staircase). At the optimum a
// Jacobian by central differences gives each value's standard error and the correlations; a value
// the records cannot tell from another (|correlation| above the limit) or that moves nothing is named
// and left at its start value, and the others are fitted again without it.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omni/bench/paper_report.hpp"
#include "omni/bench/runner.hpp"
#include "omni/bench/scenario.hpp"
#include "omni/link/robot_link.hpp"
#include "omni/plant/free_parameters.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::fit {

/// One tick of a record, as the replay needs it.
struct RecordTick {
  bench::CommandKind command = bench::CommandKind::kStop;  ///< its segment's (the firmware's mode)
  int segment = 0;                                         ///< index into its case's sequence
  link::Telemetry telemetry;
  std::optional<Pose2> truth;  ///< where the record is a simulated robot's
};

/// A recorded run of one case: its ticks from the first (at rest, before the first segment) on.
struct Record {
  std::string source;         ///< where it came from, for messages and fit.json
  bench::Case case_settings;  ///< the case's overrides (on a stand, gains, period) the robot ran with
  std::uint64_t seed = 1;
  plant::RobotConfig robot;   ///< the robot the record says ran (its robot.yaml)
  std::string robot_from;     ///< where robot came from, in words
  std::vector<RecordTick> ticks;
};

/// A record from a run kept in memory (the ticks of bench::run_case).
/// @throws std::invalid_argument for a run with fewer than 2 ticks.
[[nodiscard]] Record record_of(const bench::CaseRun& run, const bench::Case& c, const plant::RobotConfig& robot,
                               std::string source);

/// A record from a run folder's telemetry.csv, with the scenario, case, robot and seed its folder
/// names (rig::open_csv_record's rules); scenario_file, robot_file and seed in place of the folder's.
/// @throws std::invalid_argument (a missing file, an onboard run, a scenario with seeded variation,
/// which the replay does not draw) or omni::FileError (a malformed file), naming the file.
[[nodiscard]] Record load_record(const std::string& telemetry_csv, const std::string& scenario_file = {},
                                 const std::string& robot_file = {},
                                 std::optional<std::uint64_t> seed = std::nullopt);

/// A record from an lcm-logger log of a run of scenario_file (its one case) by the robot called name:
/// the robot that ran is robot_file, else the configuration the robot's status carried in the log,
/// else the scenario's robot file (robot_from says which); the seed, seed, else the scenario's.
/// @throws std::invalid_argument (a scenario of several cases, seeded variation, an onboard run:
/// the replay cannot drive its tracker) or omni::FileError (an unreadable log), naming the file.
[[nodiscard]] Record load_log_record(const std::string& log, const std::string& scenario_file, const std::string& name,
                                     const std::string& robot_file = {},
                                     std::optional<std::uint64_t> seed = std::nullopt);

/// The robot the record's case ran: robot with the case's settings (on a stand, gains, period), and
/// the record's own conditions (its robot's stand, physics step, start pose and arena: how the record
/// was made, whatever the robot being fitted says).
[[nodiscard]] plant::RobotConfig case_robot(const Record& record, const plant::RobotConfig& robot);

/// The telemetry of robot, ticked through the record's commands: the stop
/// first, then at each tick the command the record's wheels ran under (its setpoints in a wheel
/// speed segment, their body twist in a twist or motion segment, which keeps the firmware's mode
/// and so its PI resets; its PWM in a raw PWM segment; a stop). From the record's first true pose
/// where it has one. One per record tick.
[[nodiscard]] std::vector<link::Telemetry> replay(const Record& record, const plant::RobotConfig& robot);

/// replayed - recorded, every tick after the first, per wheel: the encoder counts since the first
/// tick (in counts) and the PWM (in PWM counts). The counts carry a wheel's speed integrated, so a
/// count that falls a tick early or late is an error of one, not of a whole step of speed; the PWM
/// carries what the wheel needed (the motor constant, the friction) where the PI holds its speed.
[[nodiscard]] std::vector<double> residuals(const Record& record, const plant::RobotConfig& robot);

/// One tick of a record beside two replays of it (fit --out's replay-K.csv, for the plots): the
/// wheel speeds the encoders measured, and the path the counts give through the nominal odometry.
struct ComparedTick {
  double t_s = 0.0;  ///< since the record's first tick
  std::string segment;  ///< "<index> <command>"
  std::array<double, 3> recorded{}, before{}, after{};  ///< rad/s
  Pose2 path_recorded, path_before, path_after;
};

/// The record beside its replays on before and on after, tick by tick.
[[nodiscard]] std::vector<ComparedTick> compare(const Record& record, const plant::RobotConfig& before,
                                                const plant::RobotConfig& after);

/// Refuses (std::invalid_argument naming the record and both values) a record whose robot has
/// another firmware period, encoder resolution or nominal geometry than robot: its counts mean
/// something else.
void check_same_robot(const Record& record, const plant::RobotConfig& robot);

/// One hand-measured value of a measurements file.
struct MeasuredValue {
  std::string id;            ///< its report id ("table2.mean_error_cm")
  double measured = 0.0;     ///< in the report row's unit
  double resolution = 0.0;   ///< how finely: the file's, else 1 % of the value
  bool resolution_given = false;
};

/// Hand measurements (the file `paper --measured` reads: the paper's Table 2 and Fig. 9, or a
/// user's tape and stopwatch) as a record: each value is what a shipped paper scenario reports, run
/// on the candidate robot at the scenario's own seed, so the record is the experiment, not a replay.
struct MeasuredRecord {
  std::string source;
  std::vector<MeasuredValue> values;       ///< in id order
  std::vector<bench::Scenario> scenarios;  ///< the shipped scenarios that report them
};

/// The record of a measurements file's values; its scenarios loaded from the shipped scenarios.
/// @throws std::invalid_argument naming the file and id for a value no paper scenario reports, or
/// a value of 0 without a resolution (1 % of it would weigh it without bound).
[[nodiscard]] MeasuredRecord measured_record(const bench::Measurements& m);

/// What robot reports for each of the record's values (its scenarios run in process).
/// @throws std::runtime_error when a scenario does not complete on robot or reports no such value.
[[nodiscard]] std::vector<double> simulated_values(const MeasuredRecord& record, const plant::RobotConfig& robot);

/// (simulated - measured) / resolution, one per value.
[[nodiscard]] std::vector<double> residuals(const MeasuredRecord& record, const plant::RobotConfig& robot);

/// What a fit is fitted to: replayed records and measured ones, weighed together (each residual in
/// its own unit: counts, PWM counts, resolutions).
struct Records {
  std::vector<Record> replays;
  std::vector<MeasuredRecord> measured;
};

struct Options {
  int max_evaluations = 0;           ///< per pass, restarts included; 0: 150 per free value
  double correlation_limit = 0.95;   ///< |correlation| above it: the two are not told apart
  int threads = 2;                   ///< records replayed at once
  bool linear_start = true;          ///< begin at the linear start where it gives values and pays
  /// Called after every evaluation: (evaluations so far, this cost, the best cost so far).
  std::function<void(int, double, double)> progress;
};

struct ParameterFit {
  std::string key;
  std::string unit;
  double start = 0.0;
  double value = 0.0;           ///< fitted (the start value when not identified)
  double standard_error = 0.0;  ///< sqrt of the covariance's diagonal; NaN when not identified
  bool identified = true;
  std::string why_not;          ///< when not identified: what the records cannot tell
};

struct RecordScore {
  std::string source;
  std::size_t samples = 0;   ///< residuals (ticks after the first x 3 wheels x counts and PWM)
  double rms_before = 0.0;   ///< RMS residual (counts and PWM counts) at the start values
  double rms_after = 0.0;    ///< at the fitted values
};

/// One measured value before and after.
struct MeasuredScore {
  std::string source;
  MeasuredValue value;
  double before = 0.0;  ///< simulated at the start values
  double after = 0.0;   ///< at the fitted values
};

/// What the linear start (linear_start, docs/fit.md: the motor model regressed on records on a
/// stand, WPILib SysId style) gave, and whether the minimiser started from it.
struct LinearStartUse {
  bool tried = false;   ///< there were records to regress
  bool used = false;    ///< it gave values and its cost was below the start's: the simplex began there
  double cost = NAN;    ///< the records' cost at it
  std::vector<std::pair<std::string, double>> values;  ///< the values it gave, by key
  std::vector<std::string> notes;                       ///< what it did not use or give, and why
};

struct FitResult {
  std::vector<ParameterFit> parameters;
  /// Correlation matrix of the identified values' estimates (rows and columns in parameters' order,
  /// unidentified ones NaN).
  std::vector<std::vector<double>> correlation;
  std::vector<RecordScore> records;  ///< the replays, then the measured records (RMS in resolutions)
  std::vector<MeasuredScore> measured;
  LinearStartUse linear;
  double cost_before = 0.0;  ///< sum of squared residuals at the start
  double cost_after = 0.0;
  int evaluations = 0;       ///< replays of all records, both passes and the Jacobians
  int passes = 0;            ///< 1, or 2 when values were left out and the rest fitted again
  std::string stop_reason;   ///< NLopt's, in words
  bool converged = true;     ///< false when the evaluation budget ran out first
  plant::RobotConfig robot;  ///< start with the fitted values
};

/// Fits free's values of start to the records (each replay checked against start with
/// check_same_robot).
/// @throws std::invalid_argument for no records, no free values, or a record of another robot.
[[nodiscard]] FitResult fit(const Records& records, const plant::RobotConfig& start,
                            const std::vector<plant::FreeParameter>& free, const Options& options = {});
/// The same with replays alone.
[[nodiscard]] FitResult fit(const std::vector<Record>& records, const plant::RobotConfig& start,
                            const std::vector<plant::FreeParameter>& free, const Options& options = {});

/// The score of one record at robot (validation): its RMS residual (rms_after).
[[nodiscard]] RecordScore score(const Record& record, const plant::RobotConfig& robot);

}  // namespace omni::fit
