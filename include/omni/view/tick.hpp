#pragma once
// What a tick source hands the view: each firmware tick of the robot (telemetry and, where
// simulated, ground truth) with the run it belongs to, so that the view knows when a fresh robot
// starts (a scenario's next case, a reset of a robot on the bus), which robot it is and, for a
// team, which member of which world (and where the world's ball is).

#include <cstddef>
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
  /// The world the robot is in: 1 for the source's first, +1 for every fresh one (a robot of its
  /// own is a world of its own; a team's members share theirs).
  std::uint32_t world = 0;
  std::size_t member = 0;     ///< its place in its world's team, from 0 (0 for a robot alone)
  std::size_t members = 1;    ///< the robots in its world
  std::string member_name;    ///< a team member's name (its case's); empty for a robot alone
};

/// A ball after a physics step of a team's world: where it is, world frame.
struct BallSample {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
};

/// One firmware tick as the view gets it.
struct Tick {
  link::Telemetry telemetry;               ///< as the robot sent it
  std::optional<link::TruthSample> truth;  ///< at the instant of the telemetry; simulated robots only
  std::shared_ptr<const RunInfo> run;      ///< never null from a TickSource
  /// A motion segment's reference at this tick, when the view runs a scenario and the bench's
  /// runner recorded it before the view took the tick (it is recorded just after the tick arrives).
  std::optional<bench::MotionSample> motion = std::nullopt;
  /// The world's ball after the physics step that made this tick, where the world has one.
  std::optional<BallSample> ball = std::nullopt;
};

}  // namespace omni::view
