#pragma once
// What a run writes into its folder, and how: every file complete or not at all. telemetry.csv can
// be written as the run goes (TelemetryCsvWriter), so that a long run need not keep its ticks.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "omni/bench/experiment.hpp"
#include "omni/bench/sweep.hpp"

namespace omni::bench {

/// The columns of telemetry.csv, in order (docs/metrics.md gives each one's unit): time, cycle,
/// segment, counts, measured and set wheel speeds, PWM, battery, watchdog, odometry pose; where
/// simulated (truth) the true pose, twist, wheel speeds and energy; then the segment's name, the
/// firmware's running counts of clamped and rejected commands; where simulated each wheel's true
/// slip, motor current and voltage, and whether the chassis touches a wall with the normal impulse
/// of its contacts so far.
[[nodiscard]] std::vector<std::string> telemetry_csv_columns(bool truth);

/// A whole kept run as telemetry.csv: the header (with the true columns if its first tick has
/// ground truth) and a row per tick, as TelemetryCsvWriter writes it.
[[nodiscard]] std::string telemetry_csv(const CaseRun& run);

/// Writes telemetry.csv as the run goes: the rows go to `<path>.tmp`, which finish() renames to
/// path, so that a reader never finds half a file under the final name. Use it through callback()
/// as a run's TickCallback. Every number is the shortest text that reads back exactly.
class TelemetryCsvWriter {
 public:
  /// Opens `<path>.tmp` for writing. @throws std::runtime_error naming the path if it cannot.
  explicit TelemetryCsvWriter(std::filesystem::path path);
  /// An unfinished file's `.tmp` is removed: nothing is left behind.
  ~TelemetryCsvWriter();
  TelemetryCsvWriter(const TelemetryCsvWriter&) = delete;
  TelemetryCsvWriter& operator=(const TelemetryCsvWriter&) = delete;

  /// Appends the tick's row; at the first tick, the header first (the true columns if that tick
  /// has ground truth). A later tick without ground truth leaves its true fields empty. A write
  /// error does not throw here: finish() reports it.
  void write(const CaseRun& run, const TickRecord& tick) noexcept;

  /// The callback that writes each tick here; this writer must outlive the run.
  [[nodiscard]] TickCallback callback();

  /// Closes the file and renames it into place: the rows of the ticks written, whether the run was
  /// complete or not (a run with no ticks gives the header of a robot without ground truth).
  /// @throws std::runtime_error naming the path if a write or the rename failed (the .tmp removed).
  void finish();

  /// Rows written so far.
  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path temp_;
  std::ofstream out_;
  std::string row_;
  bool truth_ = false;
  bool failed_ = false;
  bool finished_ = false;
  std::size_t rows_ = 0;
};

/// {"scenario", "seed", "complete", "warnings" (when any), "cases": [{"name", "complete",
/// "incomplete_reason" and
/// "incomplete_cause" (to_string) if not, "metrics": {...}, "series": {...}, "reasons":
/// {metric: why it is null}}], "kinematics_check": {...}} with NaN as null.
[[nodiscard]] std::string metrics_json(const ScenarioResult& result);

/// Writes text to path through a temporary file in the same folder renamed over it, so that a
/// reader never sees half a file; the folder is made when missing. @throws std::runtime_error
/// naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, const std::string& text);

// A run folder (what run --out and each experiment of paper --out write), docs/metrics.md:
//   DIR/metrics.json      the metrics of every case (metrics_json)
//   DIR/robot.yaml        the robot that ran, its first line a comment saying where it comes from
//   DIR/scenario.yaml     the scenario that ran, naming robot.yaml and the run's seed
//   DIR/telemetry.csv     a row per tick, for a scenario of one case; else DIR/CASE/telemetry.csv
//   DIR/CASE/robot.yaml   over LCM, where the cases ran on configurations of their own
//   DIR/INCOMPLETE        when a case ended early: each such case and why

/// Where a case's telemetry.csv goes: dir itself for a scenario of one case, else dir/CASE (the
/// case's case_folder_name).
[[nodiscard]] std::filesystem::path case_folder(const std::filesystem::path& dir,
                                                const Scenario& scenario, const std::string& case_name);

/// What a run folder holds besides the telemetry, as text (a robot file and a scenario file are
/// written by omni::config, which the bench does not see).
struct RunFolderFiles {
  std::string robot_yaml;
  std::string robot_source;  ///< one line: where robot_yaml comes from
  std::vector<std::pair<std::string, std::string>> case_robot_yaml;  ///< (case, robot file)
  std::string scenario_yaml;
  /// The firmware binary that ran (the sketch's ELF on the emulated board), copied into the folder
  /// as firmware.elf so that the folder reruns without the build that made it; empty: none.
  std::filesystem::path firmware_elf;
};

/// Refuses (std::invalid_argument naming `option` and dir) a folder that holds an earlier run's
/// results unless force; creates it.
void prepare_run_folder(const std::filesystem::path& dir, bool force, const std::string& option);

/// A command's output folder, prepared by prepare_run_folder. Where the command made it and ends
/// without keep() (an exception: no robot answered, a library missing, a refusal), the folder goes
/// again with what the command wrote into it, so that a command that failed leaves nothing a rerun
/// would take for an earlier run (a sweep's unfinished folder, an empty one). A folder that was
/// there before is left as it is.
class OutFolder {
 public:
  OutFolder(const std::filesystem::path& dir, bool force, const std::string& option);
  ~OutFolder();
  OutFolder(const OutFolder&) = delete;
  OutFolder& operator=(const OutFolder&) = delete;

  /// The command has results in it: the folder stays.
  void keep() noexcept { made_ = false; }

 private:
  std::filesystem::path dir_;
  bool made_;
};

/// The same refusal, creating nothing: for a command that checks its input before it makes the
/// folder, so that a refused input leaves no empty folder behind.
void check_run_folder(const std::filesystem::path& dir, bool force, const std::string& option);

/// Writes metrics.json, robot.yaml, scenario.yaml, the cases' robot files, firmware.elf where a
/// firmware binary ran and, for a run that ended early, INCOMPLETE; every file complete or not at
/// all. @throws std::runtime_error naming a file that cannot be read or written. The telemetry is written as the run goes.
void write_run_folder(const std::filesystem::path& dir, const ScenarioResult& result,
                      const RunFolderFiles& files);

/// What a telemetry.csv's run folder says of its run: the files beside it, or one folder up for a
/// case of a scenario of several; each empty when absent.
struct RunFolderRecord {
  std::filesystem::path scenario;  ///< scenario.yaml
  std::filesystem::path robot;     ///< robot.yaml (a case's own, where it has one)
  std::optional<std::uint64_t> seed;  ///< from metrics.json
  std::string case_name;           ///< the folder's name when one folder up (DIR/CASE: its case's
                                   ///< case_folder_name)
  std::string firmware;            ///< what ran the firmware, from metrics.json
  bool interrupted = false;        ///< metrics.json says the record's case was interrupted (Ctrl-C)
};
[[nodiscard]] RunFolderRecord find_run_folder(const std::filesystem::path& telemetry_csv);

}  // namespace omni::bench
