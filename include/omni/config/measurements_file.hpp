#pragma once
// Measurements files (YAML): what a user measured by hand on a real robot, for
// `omni-bench paper --measured FILE`. Format: docs/scenarios.md, "Measurements".

#include <string>

#include "omni/bench/paper_report.hpp"

namespace omni::config {

/// Reads a measurements file. @throws FileError naming file, line, key and what is allowed.
[[nodiscard]] bench::Measurements load_measurements(const std::string& path);

/// The same from text; source names it in messages.
[[nodiscard]] bench::Measurements parse_measurements(const std::string& yaml_text,
                                                     const std::string& source);

}  // namespace omni::config
