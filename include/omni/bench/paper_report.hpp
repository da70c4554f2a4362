#pragma once
// The side-by-side comparison with the paper: each of its numbers, omnibench's, and the band in
// which omnibench's counts as reproducing it.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "omni/bench/experiment.hpp"
#include "omni/bench/expectations.hpp"
#include "omni/bench/odometry_budget.hpp"
#include "omni/bench/odometry_calibration.hpp"

namespace omni::bench {

/// The six shipped scenarios the paper suite runs, in report order.
[[nodiscard]] const std::vector<std::string>& paper_scenarios();

/// The shipped motion scenarios the report runs after them (the paper's future work: no paper
/// numbers, no bands), in report order.
[[nodiscard]] const std::vector<std::string>& motion_scenarios();

struct ReportRow {
  std::string id;        ///< e.g. "table1.0.1-0.3.ground.rise_time_s"
  std::string quantity;  ///< words
  std::string unit;
  std::optional<double> paper;      ///< empty where the paper gives no number ("No overshoot" is 0)
  double omnibench = NAN;
  std::optional<std::pair<double, double>> band;  ///< [lo, hi]; empty: reported, not judged
  std::optional<bool> within;       ///< set when there is a band; judges measured when given
  std::string note;
  std::optional<double> measured;   ///< the user's own measurement (paper --measured FILE)
};

/// Where each run of a calibration scenario stopped, measured on the floor: the end minus the
/// commanded end (the start mark's frame: x along the robot's heading at the start, y to its left).
struct ReturnErrors {
  std::string scenario = "umbmark-omni";  ///< the scenario the runs followed (a name or a file)
  bool placed_back = true;                ///< each run from the start mark (UMBmark's way); the file must say
  double position_sd_m = 0.01;            ///< how far a run may stop from its goal by itself
  double heading_sd_rad = deg_to_rad(1.0);
  std::map<std::string, std::vector<Displacement>> errors;  ///< per case name, each run's
};

/// A user's own measurements of a real robot, made the paper's way (tape, stopwatch): values by
/// report id, and per-cycle series from which report values are derived.
struct Measurements {
  std::string file;    ///< where they came from, for the notes
  std::string source;  ///< the user's words: how, where, when
  std::map<std::string, double> values;               ///< report id -> value, in the row's unit
  std::map<std::string, std::vector<double>> series;  ///< see measurable_series()
  /// How finely each was measured, in its unit, by report id or series name (a series' for the ids
  /// it gives): what a fit (`omni-bench fit --measured`) weighs its residual by. May be empty.
  std::map<std::string, double> resolution;
  /// Return errors measured by hand for `omni-bench calibrate --measured` (bench/odometry_calibration).
  std::optional<ReturnErrors> return_errors;
};

/// Report ids a measurement may name (every row paper_rows can make).
[[nodiscard]] const std::vector<std::string>& measurable_ids();
/// Series a measurement may give: "table2.cycle_error_cm" (end-point error of each cycle, cm),
/// which gives table2.mean_error_cm and table2.max_error_cm.
[[nodiscard]] const std::vector<std::string>& measurable_series();

/// The shipped scenario whose run gives the report id (its first word: "table2" from
/// "table2-repeatability"), or empty for an id of no paper scenario.
[[nodiscard]] std::string scenario_of_report_id(const std::string& id);

/// The measured value of each id the measurements give (a series' ids from the series; a value
/// given under values wins), in id order.
[[nodiscard]] std::map<std::string, double> measured_values(const Measurements& m);

/// Puts the measurements beside omnibench's values: rows named get `measured`, their band judges
/// the measured value, and the note says so.
void apply_measurements(std::vector<ReportRow>& rows, const Measurements& m);

/// Rows for every experiment whose result is in results (found by scenario name). paper_robot: the
/// robot that ran is the shipped robots/paper.yaml, whose wheel deviations were fitted to Table 2
/// and Fig. 9 (the notes say so only then).
[[nodiscard]] std::vector<ReportRow> paper_rows(const std::vector<ScenarioResult>& results, bool paper_robot);

/// Adds to the notes of Fig. 9's drift row and Fig. 10's direction row the odometry budget of their
/// runs (keyed by scenario name, "fig9-forward" and "fig10-manoeuvre"; others are ignored): the
/// odometry's final error and each cause's share of its position, kept alone.
void note_odometry_budgets(std::vector<ReportRow>& rows, const std::map<std::string, OdometryBudget>& budgets);

/// The motion scorecard: per case of each motion scenario in results, its tracking metrics from
/// ground truth (the odometry's where there is none), ids "motion.<scenario>.<case>.<metric>",
/// reported, not judged.
[[nodiscard]] std::vector<ReportRow> motion_rows(const std::vector<ScenarioResult>& results);

/// True when every banded row is within its band.
[[nodiscard]] bool all_within(const std::vector<ReportRow>& rows);

/// The banded rows as judged bands (for `paper --junit`): case the row's experiment (its id's first
/// word), metric the id, the value judged (the measurement where given, as `within` judges).
[[nodiscard]] std::vector<BandCheck> band_checks(const std::vector<ReportRow>& rows);

/// Which robot a report is about: the bands are the paper's whatever the robot, so a report on a
/// robot of the user's says so at its head.
struct ReportRobot {
  std::string name;           ///< its robot file's name
  std::string file;           ///< the robot file
  std::string measured_file;  ///< paper --measured: the file of measurements put beside it
  std::string firmware;       ///< what ran the firmware, in words (empty: not said)
  bool paper_robot = true;    ///< the shipped robots/paper.yaml, which the scenarios' notes describe
};

/// The report as Markdown: which robot, the paper's table, the motion rows (ids "motion.") in a
/// section of their own, and the scenario notes.
[[nodiscard]] std::string report_markdown(const std::vector<ReportRow>& rows,
                                          const std::vector<ScenarioResult>& results,
                                          const ReportRobot& robot);

/// {"robot": {"name", "file", "measured_file", "firmware"}, "experiments": [{"id", "quantity", "unit", "paper",
/// "omnibench", "band": [lo, hi], "within", "note", "measured"}]} (null where a value is absent).
[[nodiscard]] std::string report_json(const std::vector<ReportRow>& rows, const ReportRobot& robot);

}  // namespace omni::bench
