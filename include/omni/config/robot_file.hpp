#pragma once
// Robot configuration files (YAML): reading with errors that say where, and writing back.
// The format, every key, its unit and range: docs/robot-config.md.

#include <stdexcept>
#include <string>

#include "omni/plant/robot_config.hpp"

namespace omni::config {

/// A bad configuration file: the message starts "<file>:<line>:<column>: <key>: " and says what is
/// wrong and what is allowed.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads a robot file. Keys left out keep the built-in defaults (the paper robot with perfect
/// wheels). Unknown keys, wrong types, out-of-range or NaN values are refused.
/// @throws FileError naming file, line, key and allowed range (also for an unreadable file).
[[nodiscard]] plant::RobotConfig load_robot_config(const std::string& path);

/// load_robot_config(path), or the built-in defaults for an empty path.
[[nodiscard]] plant::RobotConfig load_robot_or_default(const std::string& path);

/// The same from text; source names it in messages.
[[nodiscard]] plant::RobotConfig parse_robot_config(const std::string& yaml_text,
                                                    const std::string& source);

/// The whole configuration as a robot file (every key written, angles in degrees), which
/// parse_robot_config reads back to the same values.
[[nodiscard]] std::string to_yaml(const plant::RobotConfig& config);

/// The key table of docs/robot-config.md, rendered from the field tables
/// (omni/plant/robot_config_fields.hpp): "| key | unit | default | allowed | what it is |".
[[nodiscard]] std::string robot_keys_markdown();

}  // namespace omni::config
