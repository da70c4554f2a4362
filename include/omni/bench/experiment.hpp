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

struct CaseResult {
  CaseRun run;
  Metrics metrics;
};

struct ScenarioResult {
  Scenario scenario;
  std::uint64_t seed = 0;
  std::vector<CaseResult> cases;
  std::optional<KinematicsCheck> kinematics;  ///< for a kinematics_check scenario
  [[nodiscard]] bool complete() const;
  /// The case of that name, or nullptr.
  [[nodiscard]] const CaseResult* find(const std::string& case_name) const;
};

/// Makes the robot for one case (its overrides applied) with the given seed.
using LinkFactory =
    std::function<std::unique_ptr<link::RobotLink>(const Case& c, std::uint64_t seed)>;

/// Runs every case of the scenario on a robot of its own, seeded with `seed`.
/// cancel: see run_case.
[[nodiscard]] ScenarioResult run_scenario(const Scenario& scenario, const LinkFactory& make_link,
                                          std::uint64_t seed, const Progress& progress = {},
                                          const std::atomic<bool>* cancel = nullptr);

}  // namespace omni::bench
