#pragma once
// What omni-bench prints: tables of metrics, sweeps and the paper report, the kinematics check, and
// the progress line of a long run.

#include <chrono>
#include <cstdio>
#include <cstddef>
#include <string>
#include <vector>

#include "omni/bench/experiment.hpp"
#include "omni/bench/kinematics_check.hpp"
#include "omni/bench/expectations.hpp"
#include "omni/bench/paper_report.hpp"
#include "omni/bench/sweep_folder.hpp"

namespace omni::apps {

/// The section 4.2 check as text, or as JSON ({"wheel_speeds_rad_s": [3], "twist_recovered": ...}).
void print_kinematics(const bench::KinematicsCheck& check, const OmniGeometry& geometry, bool json);
/// A scenario's metrics as a table: a value per line, NaN with its reason, long series summarised.
void print_metrics(const bench::ScenarioResult& result);
/// A sweep's summaries, the metrics no run measured and the runs that did not complete.
/// A sweep's table. folder: the sweep's folder ("" for none), which --resume goes on in and whose
/// copies of the scenario and robot rerun a run as it ran.
void print_sweep(const bench::SweepPlan& plan, const bench::RunStats& stats,
                 const bench::SweepFolderCounts& counts, const std::string& folder);
/// A word of a command line as a shell reads it back.
[[nodiscard]] std::string shell_word(const std::string& word);
/// The paper report's rows.
void print_report(const std::vector<bench::ReportRow>& rows);
/// The bands judged: "check: N bands, F outside" and a line for each, on out.
void print_checks(const std::vector<bench::BandCheck>& checks, std::FILE* out);

/// The progress line of a run: nothing for its first kQuietStart of wall time; then on a terminal
/// one line kept up to date, elsewhere (a CI log) a line every kLogLineEvery.
class RunProgress {
 public:
  static constexpr std::chrono::seconds kQuietStart{2};
  static constexpr std::chrono::seconds kLogLineEvery{10};
  RunProgress(std::string name, double period_s);
  ~RunProgress();
  RunProgress(const RunProgress&) = delete;
  RunProgress& operator=(const RunProgress&) = delete;
  /// The bench::Progress callback (this must outlive the run).
  [[nodiscard]] bench::Progress callback();

 private:
  void report(std::size_t done, std::size_t total);
  std::string name_;
  double period_s_;
  bool tty_;
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point next_line_;
  bool shown_ = false;
};

}  // namespace omni::apps
