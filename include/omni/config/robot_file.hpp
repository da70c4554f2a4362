#pragma once
// Robot configuration files (YAML): reading with errors that say where, and writing back.
// The format, every key, its unit and range: docs/robot-config.md.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "omni/core/checks.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::config {

/// A bad configuration file: the message starts "<file>:<line>:<column>: <key>: " and says what is
/// wrong and what is allowed (omni::FileError, which every file reader of omnibench throws).
using FileError = omni::FileError;

/// A robot file as read: the configuration, and which of its keys the file left out (so that they
/// came from the built-in defaults). Kept beside RobotConfig, not in it: the plant never sees
/// files, and a config built in code has no file to have left anything out.
struct RobotFile {
  std::string source;  ///< the file, as messages name it; empty for the built-in defaults
  plant::RobotConfig config;
  /// Dotted keys the file left out, in file order: "sim.battery_v", "sim.start_pose.x_m",
  /// "arena.boxes" (a list as a whole), "arena.boxes[0].angle_deg" (a key of one list item).
  std::vector<std::string> defaulted_keys;
  /// The datasheet numbers the motor's K and R were derived from, when the file gave them
  /// (motor.rated_voltage_v, ...) in place of K and R.
  std::optional<plant::MotorDatasheet> motor_datasheet;
};

/// Reads a robot file. Keys left out keep the built-in defaults (RobotConfig{}) and are listed in
/// defaulted_keys; a file without `name` is named after the file (its name without folder and
/// .yaml). Unknown keys, duplicate keys, wrong types, out-of-range or NaN values are refused.
/// @throws FileError naming file, line, key and allowed range (also for an unreadable file).
[[nodiscard]] RobotFile load_robot_file(const std::string& path);

/// The same from text; source names it in messages (and the robot, when the text has no name).
[[nodiscard]] RobotFile parse_robot_file(const std::string& yaml_text, const std::string& source);

/// load_robot_file(path), or for an empty path the built-in defaults with every key defaulted.
[[nodiscard]] RobotFile load_robot_file_or_default(const std::string& path);

/// load_robot_file(path).config.
[[nodiscard]] plant::RobotConfig load_robot_config(const std::string& path);

/// load_robot_file_or_default(path).config.
[[nodiscard]] plant::RobotConfig load_robot_or_default(const std::string& path);

/// parse_robot_file(yaml_text, source).config.
[[nodiscard]] plant::RobotConfig parse_robot_config(const std::string& yaml_text,
                                                    const std::string& source);

/// The whole configuration as a robot file (every key written, angles in degrees), which
/// parse_robot_config reads back to the same values.
[[nodiscard]] std::string to_yaml(const plant::RobotConfig& config);

/// The same, with a trailing "# default" on each line whose value came from the built-in defaults
/// (a key in defaulted_keys whose value is still the default's: a seed set afterwards is not
/// marked). A flow map or list item names its defaulted keys: "# default: half_width_m". K and R
/// derived from datasheet numbers are written as resolved, with a comment that says so.
[[nodiscard]] std::string to_yaml(const RobotFile& file);

/// defaulted_keys grouped for a person: a section or nested map whose every key was left out is
/// one entry "motor (all keys)", other keys stand alone. Empty when the file gave every key.
[[nodiscard]] std::vector<std::string> defaults_used(const RobotFile& file);

/// One line for an app to print, "robot mine.yaml: defaults used for sim.battery_v, motor (all
/// keys)"; "robot: built-in defaults (no robot file)" without a file; empty when nothing was
/// left out.
[[nodiscard]] std::string defaults_line(const RobotFile& file);

/// The key table of docs/robot-config.md, rendered from the field tables
/// (omni/plant/robot_config_fields.hpp): "| key | unit | default | allowed | what it is |".
[[nodiscard]] std::string robot_keys_markdown();

}  // namespace omni::config
