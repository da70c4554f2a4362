#pragma once
// Metrics of a run: step response, trajectory, speed limits, energy and reactivity. Formulas in
// docs/metrics.md. Where the robot is simulated, trajectory and speed metrics come twice: from the
// robot's own odometry ("odometry") and from ground truth ("true").
//
// One implementation, fed a tick at a time: MetricsAccumulator takes a run as run_case makes it
// (a RunSink) and keeps only what a metric needs (the samples of the first segment for the step
// response, of the first moving segment for the speed limits; a few numbers for the rest), so a run
// of any length is measured in bounded memory. compute_metrics replays a kept run through it.

#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "omni/bench/runner.hpp"
#include "omni/bench/scenario.hpp"

namespace omni::bench {

/// Step response of a signal y(t) to a step to `setpoint` at t = 0 (y starting near 0).
struct StepResponse {
  double rise_time_s = NAN;      ///< from 10 % to 90 % of the setpoint (first crossings, interpolated)
  double overshoot_pct = NAN;    ///< max(0, (max y - sp) / sp) * 100
  double settling_time_s = NAN;  ///< from t = 0 until y stays within the band for good; NaN if never
  double steady_state_error = NAN;  ///< mean of y over the last 20 % of samples, minus the setpoint
  double final_value = NAN;      ///< mean of y over the last 20 % of samples
};

/// Step response metrics. t_s and y have the same length; band_pct is the settling band in % of
/// |setpoint|. A negative setpoint is handled by mirroring.
[[nodiscard]] StepResponse step_response(std::span<const double> t_s, std::span<const double> y,
                                         double setpoint, double band_pct);

/// Named results of one case: scalars, per-cycle series, and why a scalar is not a number.
struct Metrics {
  std::vector<std::pair<std::string, double>> values;
  std::vector<std::pair<std::string, std::vector<double>>> series;
  std::vector<std::pair<std::string, std::string>> reasons;  ///< (name, why it is NaN)

  /// Adds a value.
  /// Adds a value. One that is not finite (a run whose telemetry or ground truth held NaN or an
  /// infinity) is kept as NaN with that reason: a metric is a number, or NaN with its reason.
  void set(std::string name, double value);
  /// Adds a value and, if it is NaN, why (an infinite one becomes NaN, as above).
  void set(std::string name, double value, std::string reason_if_nan);
  /// Adds a NaN and why there is no number.
  void set_missing(std::string name, std::string reason);
  /// The value of name, NaN when absent.
  [[nodiscard]] double get(const std::string& name) const;
  /// Why name is NaN; empty when it is a number, absent, or no reason was given.
  [[nodiscard]] std::string reason(const std::string& name) const;
};

/// The metrics the scenario asks for, plus duration_s, the link, health and firmware counts and,
/// where simulated, energy_j, computed from a run given a tick at a time in run_case's order
/// (RunSink). Memory: a few numbers per metric and per cycle, plus the samples of the first segment
/// (with a step response) and of the first moving segment (with speed limits).
class MetricsAccumulator final : public RunSink {
 public:
  /// For a case of scenario run on the robot info describes, running sequence.
  MetricsAccumulator(const Scenario& scenario, const link::RobotInfo& info,
                     std::vector<Segment> sequence);
  ~MetricsAccumulator() override;
  /// Movable (its state lives on the heap), not copyable.
  MetricsAccumulator(MetricsAccumulator&&) noexcept;
  /// Movable, not copyable.
  MetricsAccumulator& operator=(MetricsAccumulator&&) noexcept;

  /// RunSink: a segment of the run starts (the cycle and step start, the first moving segment).
  void begin_span(int cycle, int segment) override;
  /// RunSink: the run's next tick.
  void add(const TickRecord& tick) override;
  /// RunSink: the segment begun last is over.
  void end_span(bool timed_out) override;

  /// The metrics of what has been added so far, with the run's own counters (stale and missing
  /// telemetry) and, for an incomplete run, its reason in the reasons of what it left unmeasured.
  /// Every metric of a run with no ticks is NaN with a reason, save the counts (0).
  [[nodiscard]] Metrics finish(const CaseRun& run) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The metrics of a kept run (its ticks and spans replayed through a MetricsAccumulator).
[[nodiscard]] Metrics compute_metrics(const Scenario& scenario, const CaseRun& run);

}  // namespace omni::bench
