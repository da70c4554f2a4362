#pragma once
// What a run writes into its folder, and how: every file complete or not at all.

#include <filesystem>
#include <string>

#include "omni/bench/experiment.hpp"

namespace omni::bench {

/// A row per firmware tick: time, cycle, segment, counts, measured and set wheel speeds, PWM,
/// watchdog, odometry pose and, where simulated, the true pose, twist and energy.
[[nodiscard]] std::string telemetry_csv(const CaseRun& run);

/// {"scenario", "seed", "complete", "cases": [{"name", "complete", "metrics": {...},
/// "series": {...}}], "kinematics_check": {...}} with NaN as null.
[[nodiscard]] std::string metrics_json(const ScenarioResult& result);

/// Writes text to path through a temporary file in the same folder renamed over it, so that a
/// reader never sees half a file. @throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace omni::bench
