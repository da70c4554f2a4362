#pragma once
// A scenario's expectations judged (docs/scenarios.md, "Expectations"): each band of `expect:` on
// each case's metric (`run --check`) or on a sweep's statistic (`sweep --check`), and the JUnit XML
// report of the bands (`--junit FILE`), the format GitHub, GitLab and Jenkins show.

#include <string>
#include <vector>

#include "omni/bench/experiment.hpp"
#include "omni/bench/scenario.hpp"
#include "omni/bench/sweep.hpp"

namespace omni::bench {

/// Every metric a case of the scenario can give a value for, as a simulated run lists them (each
/// metric family names all its metrics, a number or NaN with its reason), plus the fault layer's
/// counts when the scenario has faults. A board's measurements (`board.*`, with `--link avr`) are
/// not listed: they depend on the link.
[[nodiscard]] std::vector<std::string> metric_names(const Scenario& scenario, const Case& c);

/// The team's own metrics (its result's case "team"): least_separation_m, robot_contacts.count,
/// .time_s, .max_impulse_n_s; with a ball ball.distance_m, ball.touches and ball.touches.<robot>
/// for each robot of the team. Empty for a scenario that is not a team's.
[[nodiscard]] std::vector<std::string> team_metric_names(const Scenario& scenario);

/// One band judged.
struct BandCheck {
  std::string case_name;
  Expectation band;
  double value = 0.0;   ///< the metric's value, or the sweep's statistic; NaN when there is none
  std::string reason;   ///< why there is no number (a metric the run did not measure)
  bool passed = false;  ///< a number within [lo, hi]
};

/// Each case's metrics against the scenario's bands and its own (those without a statistic).
[[nodiscard]] std::vector<BandCheck> check_run(const ScenarioResult& result);

/// The sweep's statistics against the scenario's bands that name one (each case's).
[[nodiscard]] std::vector<BandCheck> check_sweep(const Scenario& scenario, const SweepResult& sweep);

/// True when every band passed (true for no bands: the caller refuses a check with none).
[[nodiscard]] bool all_passed(const std::vector<BandCheck>& checks);

/// "case C: METRIC = V, within [LO, HI]" (or "outside", or "no number: REASON"); a statistic's
/// name before the metric for a sweep's.
[[nodiscard]] std::string describe(const BandCheck& check);

/// A JUnit XML report: one testsuite (suite, e.g. the scenario's name) of one testcase per band,
/// classname "suite.case", a failed band's message its describe(). time_s: the run's wall time.
[[nodiscard]] std::string junit_xml(const std::string& suite, const std::vector<BandCheck>& checks,
                                    double time_s);

}  // namespace omni::bench
