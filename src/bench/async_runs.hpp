#pragma once
// The runs as tasks (task.hpp): what run_case and run_scenario run to the end on the spot, and
// what a batched sweep keeps many of on one thread, each waiting for its robot's tick in a shared
// world. The scenario must outlive the task; the rest is the task's own.

#include <cstdint>
#include <memory>

#include "omni/bench/experiment.hpp"
#include "omni/bench/runner.hpp"
#include "task.hpp"

namespace omni::bench {

[[nodiscard]] Task<CaseRun> run_case_async(link::RobotLink& link, const Scenario& scenario,
                                           const Case& c, std::uint64_t seed, RunOptions options);

/// One case on its link (which the task keeps: a finished task lets its robot go), its metrics
/// taken as it runs, with the link's measurements and the fault layer's counts.
[[nodiscard]] Task<CaseResult> run_case_measured_async(std::unique_ptr<link::RobotLink> link,
                                                       const Scenario& scenario, Case c, std::uint64_t seed,
                                                       ScenarioOptions options);

[[nodiscard]] Task<ScenarioResult> run_scenario_async(const Scenario& scenario, LinkFactory make_link,
                                                      std::uint64_t seed, ScenarioOptions options);

}  // namespace omni::bench
