#pragma once
// A whole scenario: every case on a fresh robot from a factory, with its metrics.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omni/bench/kinematics_check.hpp"
#include "omni/bench/metrics.hpp"
#include "omni/bench/runner.hpp"
#include "omni/bench/scenario.hpp"
#include "omni/link/robot_link.hpp"

namespace omni::bench {

/// One case: what ran, and its metrics.
struct CaseResult {
  CaseRun run;
  Metrics metrics;
};

/// A whole scenario's results, a case at a time (the cases after an incomplete one do not run).
struct ScenarioResult {
  Scenario scenario;
  std::uint64_t seed = 0;
  std::vector<CaseResult> cases;
  std::optional<KinematicsCheck> kinematics;  ///< for a kinematics_check scenario
  /// What the bench noticed about the robot that ran (another configuration than the scenario's, a
  /// robot that did not say which it was): printed, and in metrics.json.
  std::vector<std::string> warnings;
  /// What ran the firmware, in words (the host build in process, the sketch's ELF on an emulated
  /// board, the robot on the bus); metrics.json's "firmware" when given.
  std::string firmware;
  /// Every case ran to its end.
  [[nodiscard]] bool complete() const;
  /// Why the first incomplete case ended early; kNone when complete.
  [[nodiscard]] IncompleteCause incomplete_cause() const;
  /// The first incomplete case's reason in a sentence; empty when complete.
  [[nodiscard]] std::string incomplete_reason() const;
  /// The case of that name, or nullptr.
  [[nodiscard]] const CaseResult* find(const std::string& case_name) const;
};

/// Makes the robot for one case (its overrides applied) with the given seed.
using LinkFactory =
    std::function<std::unique_ptr<link::RobotLink>(const Case& c, std::uint64_t seed)>;

/// How run_scenario runs its cases.
struct ScenarioOptions {
  Progress progress;                          ///< may be empty
  const std::atomic<bool>* cancel = nullptr;  ///< see RunOptions
  bool keep_ticks = true;  ///< false: every CaseRun::ticks stays empty (the metrics are the same)
  /// Asked before each case runs for the callback of its ticks (e.g. a TelemetryCsvWriter's); may be
  /// empty, or return an empty callback.
  std::function<TickCallback(const Case& c)> tick_callback_for;
  /// For motion commands: the robot's motion settings and PWM limit (see RunOptions::motion).
  std::optional<MotionSetup> motion;
  std::size_t plan_ahead_points = 0;  ///< see RunOptions
};

/// Runs every case of the scenario on a robot of its own, seeded with `seed`, its metrics taken
/// tick by tick as it runs (MetricsAccumulator), so that a run need not keep its ticks.
/// @throws std::invalid_argument for a team's scenario (team:): it runs with run_team, every robot
/// in one world.
[[nodiscard]] ScenarioResult run_scenario(const Scenario& scenario, const LinkFactory& make_link,
                                          std::uint64_t seed, const ScenarioOptions& options);

/// The same, keeping every tick. cancel: see run_case.
[[nodiscard]] ScenarioResult run_scenario(const Scenario& scenario, const LinkFactory& make_link,
                                          std::uint64_t seed, const Progress& progress = {},
                                          const std::atomic<bool>* cancel = nullptr);

/// @throws std::invalid_argument, saying so, if the scenario is a team's (team:): its robots run at
/// once in one world (run_team), not case after case on robots of their own.
void refuse_team(const Scenario& scenario);

}  // namespace omni::bench
