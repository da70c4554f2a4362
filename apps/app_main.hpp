#pragma once
// The skeleton every omnibench app shares: command-line parsing and the ladder that turns what the
// app throws into one line on stderr and an exit status. 0: done; 1: the run failed (a robot lost,
// a result outside its band); 2: bad input (the message names the file, line and key, or the
// option and its allowed range).

#include <exception>
#include <functional>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/config/robot_file_warnings.hpp"

namespace omni::apps {

inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

/// Parses the command line: empty to go on, or the status to exit with (0 after --help or
/// --version, kExitBadInput after an error, which CLI11 has printed with its option).
[[nodiscard]] inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  return std::nullopt;
}

/// Runs body and returns its status; what it throws becomes "<app>: <message>" on stderr and
/// kExitBadInput (bad files, bad values) or kExitFailed (anything else).
[[nodiscard]] inline int run(const char* app, const std::function<int()>& body) {
  try {
    return body();
  } catch (const omni::config::FileError& e) {
    std::cerr << app << ": " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << app << ": " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << app << ": " << e.what() << '\n';
    return kExitFailed;
  }
}

/// The robot file an app runs: the one given, or the shipped robots/paper.yaml (the paper's robot
/// as built), the one default robot of every app.
[[nodiscard]] inline std::string robot_file_or_default(const std::string& given) {
  return given.empty() ? omni::config::resolve_robot_path("paper", "") : given;
}

/// Reads the robot an app runs (robot_file_or_default) and says on stderr which keys the file left
/// to the built-in defaults and what in it is legal but unlikely. @throws config::FileError.
[[nodiscard]] inline omni::config::RobotFile load_robot_saying(const char* app, const std::string& given) {
  omni::config::RobotFile file = omni::config::load_robot_file(robot_file_or_default(given));
  if (const std::string line = omni::config::defaults_line(file); !line.empty()) {
    std::cerr << app << ": " << line << '\n';
  }
  for (const omni::plant::ConfigWarning& w : omni::config::robot_file_warnings(file)) {
    std::cerr << app << ": warning: " << file.source << ": " << w.field << ": " << w.text << '\n';
  }
  return file;
}

}  // namespace omni::apps
