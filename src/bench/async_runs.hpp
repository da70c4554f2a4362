#pragma once
// The runs as tasks (task.hpp): what run_case and run_scenario run to the end on the spot, and
// what a batched sweep keeps many of on one thread, each waiting for its robot's tick in a shared
// world. The scenario must outlive the task; the rest is the task's own.

#include <cstdint>

#include "omni/bench/experiment.hpp"
#include "omni/bench/runner.hpp"
#include "task.hpp"

namespace omni::bench {

[[nodiscard]] Task<CaseRun> run_case_async(link::RobotLink& link, const Scenario& scenario,
                                           const Case& c, std::uint64_t seed, RunOptions options);

[[nodiscard]] Task<ScenarioResult> run_scenario_async(const Scenario& scenario, LinkFactory make_link,
                                                      std::uint64_t seed, ScenarioOptions options);

}  // namespace omni::bench
