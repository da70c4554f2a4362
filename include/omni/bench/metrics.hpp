#pragma once
// Metrics of a run: step response, trajectory, speed limits, energy and reactivity. Formulas in
// docs/metrics.md. Where the robot is simulated, trajectory and speed metrics come twice: from the
// robot's own odometry ("odometry") and from ground truth ("true").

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

/// Named results of one case: scalars and per-cycle series.
struct Metrics {
  std::vector<std::pair<std::string, double>> values;
  std::vector<std::pair<std::string, std::vector<double>>> series;

  void set(std::string name, double value) { values.emplace_back(std::move(name), value); }
  /// The value of name, NaN when absent.
  [[nodiscard]] double get(const std::string& name) const;
};

/// Computes the metrics the scenario asks for on one case run, plus duration_s and, where simulated,
/// energy_j.
[[nodiscard]] Metrics compute_metrics(const Scenario& scenario, const CaseRun& run);

}  // namespace omni::bench
