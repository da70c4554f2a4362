#pragma once
// Scenario files (YAML): the paper's experiments and any a user writes. Format: docs/scenarios.md.

#include <cstdint>
#include <string>
#include <vector>

#include "omni/bench/scenario.hpp"
#include "omni/config/robot_file.hpp"

namespace omni::config {

/// Reads a scenario file. @throws FileError naming file, line, key and the allowed range.
[[nodiscard]] bench::Scenario load_scenario(const std::string& path);

/// The same from text; source names it in messages.
[[nodiscard]] bench::Scenario parse_scenario(const std::string& yaml_text, const std::string& source);

/// The whole scenario as a scenario file, every field written (a segment given by speed and
/// direction as its values; settle_band_pct and hold_s only for a settled end, the only one that
/// has them), so that parse_scenario(to_yaml(s)) == s for any scenario a file can hold. Text is
/// double-quoted with YAML's escapes. A run folder's scenario.yaml: set robot and seed to what
/// ran, then write.
[[nodiscard]] std::string to_yaml(const bench::Scenario& scenario);

/// The key table of docs/scenarios.md for the parts a field table covers
/// (omni/bench/scenario_fields.hpp): "| key | unit | default | allowed | what it is |".
[[nodiscard]] std::string scenario_keys_markdown();

/// Where shipped files live: omni::paths::data_dir() ($OMNI_DATA_DIR if set, else an install's
/// share/omnibench, else the source tree this was built from).
[[nodiscard]] std::string data_dir();

/// A scenario argument: a path to a file (it contains '/' or ends in .yaml), or the name of a
/// shipped scenario in <data_dir>/scenarios/. @throws FileError if there is no such file.
[[nodiscard]] std::string resolve_scenario_path(const std::string& name_or_path);

/// A robot reference of a scenario: a shipped robot name in <data_dir>/robots/, or a path (it
/// contains '/' or ends in .yaml or .yml; relative paths are taken from the scenario file's
/// folder, or the working folder when scenario_path is empty). @throws FileError if there is no
/// such file.
[[nodiscard]] std::string resolve_robot_path(const std::string& robot, const std::string& scenario_path);

/// Names of the shipped scenarios, sorted.
[[nodiscard]] std::vector<std::string> shipped_scenarios();

}  // namespace omni::config
