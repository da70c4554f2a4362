#pragma once
// Validators shared by the command-line apps: CLI11's Range lets NaN through and its unsigned
// conversion takes "-1" as 18446744073709551615; these refuse both, naming what is allowed.

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "omni/config/scenario_file.hpp"

namespace omni::apps {

/// A finite number within [lo, hi] unit.
inline CLI::Validator finite_in(double lo, double hi, const std::string& unit) {
  std::ostringstream range;
  range << "a finite number in [" << lo << ", " << hi << "] " << unit;
  const std::string allowed = range.str();
  return CLI::Validator(
      [lo, hi, allowed](std::string& text) -> std::string {
        double value = 0.0;
        std::size_t used = 0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          return "'" + text + "' is not a number: expected " + allowed;
        }
        if (used != text.size() || !std::isfinite(value) || value < lo || value > hi) {
          return "'" + text + "' is out of range: expected " + allowed;
        }
        return {};
      },
      allowed);
}

/// A seed: a whole number in [0, 2^64 - 1], digits only.
inline CLI::Validator seed_value() {
  const std::string allowed = "a whole number in [0, 18446744073709551615]";
  return CLI::Validator(
      [allowed](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || text.size() > 20 || (text.size() == 20 && text > "18446744073709551615")) {
          return "'" + text + "' is not " + allowed;
        }
        return {};
      },
      allowed);
}

/// An LCM URL with a provider LCM 1.3 has (LCM itself would print its own complaint first).
inline CLI::Validator lcm_url() {
  const std::string allowed = "an LCM URL (udpm://, mpudpm://, tcpq://, memq:// or file://)";
  return CLI::Validator(
      [allowed](std::string& text) -> std::string {
        for (const char* provider : {"udpm://", "mpudpm://", "tcpq://", "memq://", "file://"}) {
          if (text.rfind(provider, 0) == 0) {
            return {};
          }
        }
        return "'" + text + "' is not " + allowed;
      },
      allowed);
}

/// A robot file as a scenario's robot: takes one: a path (it has a '/' or ends in .yaml or .yml)
/// or the name of a shipped robot (robots/NAME.yaml); the option then holds the file's path.
inline CLI::Validator robot_file() {
  const std::string allowed = "FILE or a shipped robot's name";
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          text = config::resolve_robot_path(text, "");
        } catch (const std::exception& e) {
          return e.what();
        }
        return {};
      },
      allowed);
}

/// A record of a run (an LCM log or a telemetry.csv): an existing file; a folder is named as one,
/// with the file in it a run folder keeps.
inline CLI::Validator record_file() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (std::filesystem::is_directory(text)) {
          return "'" + text + "' is a folder: give the record in it, " + text + "/telemetry.csv (a case's: " + text +
                 "/CASE/telemetry.csv)";
        }
        if (!std::filesystem::exists(text)) {
          return "'" + text + "': no such file";
        }
        return {};
      },
      "FILE");
}

}  // namespace omni::apps
