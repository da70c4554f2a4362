#pragma once
// What a tick source hands the view: each firmware tick of the robot (telemetry and, where
// simulated, ground truth) with the run it belongs to, so that the view knows when a fresh robot
// starts (a scenario's next case, a reset of a robot on the bus) and which robot it is.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "omni/bench/motion_reference.hpp"
#include "omni/link/robot_link.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::view {

/// One run of one robot: from its start (or a reset) to its end, the ticks of one robot state.
struct RunInfo {
  /// 1 for the source's first run, +1 for every fresh robot after it.
  std::uint32_t number = 0;
  link::RobotInfo info;       ///< who the robot is (geometry, encoder, period) as its link says
  std::string origin;         ///< where it is, in words (ViewedRobot::origin)
  /// The robot's configuration: its own where known (in process: the one it was built from; over
  /// LCM or in a log: the configuration its status sent), else the robot file the view was given.
  /// Its gains start the sliders; its arena is drawn.
  plant::RobotConfig config;
  bool config_known = false;  ///< config is the robot's own, not the stand-in robot file
  std::string config_source;  ///< where config comes from, in words ("gains unknown: ..." if not known)
  std::string label;          ///< what drives the robot: "teleop", "<scenario>: <case>", ...
};

/// One firmware tick as the view gets it.
struct Tick {
  link::Telemetry telemetry;               ///< as the robot sent it
  std::optional<link::TruthSample> truth;  ///< at the instant of the telemetry; simulated robots only
  std::shared_ptr<const RunInfo> run;      ///< never null from a TickSource
  /// A motion segment's reference at this tick, when the view runs a scenario and the bench's
  /// runner recorded it before the view took the tick (it is recorded just after the tick arrives).
  std::optional<bench::MotionSample> motion = std::nullopt;
};

}  // namespace omni::view
