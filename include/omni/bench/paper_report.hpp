#pragma once
// The side-by-side comparison with the paper: each of its numbers, omnibench's, and the band in
// which omnibench's counts as reproducing it.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "omni/bench/experiment.hpp"

namespace omni::bench {

/// The six shipped scenarios the paper suite runs, in report order.
[[nodiscard]] const std::vector<std::string>& paper_scenarios();

struct ReportRow {
  std::string id;        ///< e.g. "table1.0.1-0.3.ground.rise_time_s"
  std::string quantity;  ///< words
  std::string unit;
  std::optional<double> paper;      ///< empty where the paper gives no number ("No overshoot" is 0)
  double omnibench = NAN;
  std::optional<std::pair<double, double>> band;  ///< [lo, hi]; empty: reported, not judged
  std::optional<bool> within;       ///< set when there is a band
  std::string note;
};

/// Rows for every experiment whose result is in results (found by scenario name).
[[nodiscard]] std::vector<ReportRow> paper_rows(const std::vector<ScenarioResult>& results);

/// True when every banded row is within its band.
[[nodiscard]] bool all_within(const std::vector<ReportRow>& rows);

/// The report as Markdown: a table per experiment with the scenario notes.
[[nodiscard]] std::string report_markdown(const std::vector<ReportRow>& rows,
                                          const std::vector<ScenarioResult>& results);

/// {"experiments": [{"id", "quantity", "unit", "paper", "omnibench", "band": [lo, hi], "within",
/// "note"}]} (null where a value is absent).
[[nodiscard]] std::string report_json(const std::vector<ReportRow>& rows);

}  // namespace omni::bench
