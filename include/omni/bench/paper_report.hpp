#pragma once
// The side-by-side comparison with the paper: each of its numbers, omnibench's, and the band in
// which omnibench's counts as reproducing it.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "omni/bench/experiment.hpp"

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

/// A user's own measurements of a real robot, made the paper's way (tape, stopwatch): values by
/// report id, and per-cycle series from which report values are derived.
struct Measurements {
  std::string file;    ///< where they came from, for the notes
  std::string source;  ///< the user's words: how, where, when
  std::map<std::string, double> values;               ///< report id -> value, in the row's unit
  std::map<std::string, std::vector<double>> series;  ///< see measurable_series()
};

/// Report ids a measurement may name (every row paper_rows can make).
[[nodiscard]] const std::vector<std::string>& measurable_ids();
/// Series a measurement may give: "table2.cycle_error_cm" (end-point error of each cycle, cm),
/// which gives table2.mean_error_cm and table2.max_error_cm.
[[nodiscard]] const std::vector<std::string>& measurable_series();

/// Puts the measurements beside omnibench's values: rows named get `measured`, their band judges
/// the measured value, and the note says so.
void apply_measurements(std::vector<ReportRow>& rows, const Measurements& m);

/// Rows for every experiment whose result is in results (found by scenario name).
[[nodiscard]] std::vector<ReportRow> paper_rows(const std::vector<ScenarioResult>& results);

/// The motion scorecard: per case of each motion scenario in results, its tracking metrics from
/// ground truth (the odometry's where there is none), ids "motion.<scenario>.<case>.<metric>",
/// reported, not judged.
[[nodiscard]] std::vector<ReportRow> motion_rows(const std::vector<ScenarioResult>& results);

/// True when every banded row is within its band.
[[nodiscard]] bool all_within(const std::vector<ReportRow>& rows);

/// Which robot a report is about: the bands are the paper's whatever the robot, so a report on a
/// robot of the user's says so at its head.
struct ReportRobot {
  std::string name;           ///< its robot file's name
  std::string file;           ///< the robot file
  std::string measured_file;  ///< paper --measured: the file of measurements put beside it
  std::string firmware;       ///< what ran the firmware, in words (empty: not said)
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
