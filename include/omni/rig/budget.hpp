#pragma once
// A scenario run in process with each case's odometry budget beside its metrics
// (bench/odometry_budget.hpp, docs/odometry-budget.md): the probe is fed every physics step of the
// simulated robot, and the budget is taken at the run's last tick. Nothing the run computes changes.

#include <cstdint>
#include <string>
#include <vector>

#include "omni/bench/experiment.hpp"
#include "omni/bench/odometry_budget.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::rig {

/// One case's budget, at its last tick.
struct CaseBudget {
  std::string case_name;
  bench::OdometryBudget budget;
  double duration_s = 0.0;  ///< from the run's first tick to its last
};

struct BudgetedRun {
  bench::ScenarioResult result;
  std::vector<CaseBudget> cases;  ///< in the order of result.cases
};

/// Runs every case of the scenario on base in process (rig::case_robot, seeded with seed), each
/// with its odometry budget. options are run_scenario's; its tick_callback_for, when given, is
/// called too. @throws std::invalid_argument for a kinematics_check scenario (it drives nothing);
/// omni::ConfigError as a case's robot does.
[[nodiscard]] BudgetedRun run_with_budget(const bench::Scenario& scenario, const plant::RobotConfig& base,
                                          std::uint64_t seed, const bench::ScenarioOptions& options);

}  // namespace omni::rig
