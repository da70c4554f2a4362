#pragma once
// The robots omni-view drives, each behind RobotLink: the built-in simulator (link::SimLink), a
// robot on the LCM bus that the view watches (link::LcmLink with Options::watch) and a recording
// (link::LogReplayLink); with what the view may set on each besides its commands, and the
// configuration the view knows it by (its gains start the sliders, its arena is drawn).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omni/bench/experiment.hpp"
#include "omni/link/robot_link.hpp"
#include "omni/plant/robot_config.hpp"
#include "omni/rig/team.hpp"
#include "omni/view/tick.hpp"

namespace lcm {
class LCM;
}

namespace omni::view {

/// What the view may set on one robot besides its commands, bound to its link; an empty function:
/// this robot cannot. Called from the thread that drives the link, between its ticks.
struct Controls {
  /// New PI gains (all wheels, bumpless) from the robot's next tick on; false if refused.
  std::function<bool(double kp, double ki)> set_gains;
  /// A new firmware period, s, from the robot's next tick on; false if refused (a simulated robot
  /// takes only whole numbers of its physics step).
  std::function<bool(double period_s)> set_period;
  /// The resets of the robot the link has followed so far (LcmLink::resets_followed()): each starts
  /// a new run, whose traces begin afresh.
  std::function<std::int32_t()> resets_followed;
};

/// The configuration a view knows a robot by (see RunInfo::config).
struct KnownConfig {
  plant::RobotConfig config;
  bool known = false;  ///< the robot's own, not the stand-in
  std::string source;  ///< where it comes from, in words; starts "gains unknown" when not known
};

/// A robot for the view to drive: its link, what may be set on it, and its configuration.
struct ViewedRobot {
  /// What the link needs kept alive (an LCM bus), released after the link.
  std::shared_ptr<void> keep_alive;
  std::unique_ptr<link::RobotLink> link;
  Controls controls;
  KnownConfig config;
  /// Where the robot is, in words: "in process", "on the bus as 'alpha' (omni-sim, lockstep)",
  /// "recorded in run.lcmlog".
  std::string origin;
  /// The robot keeps its own time (a real-time robot on the bus): its ticks are shown as they
  /// come; it cannot be paused or stepped from the view.
  bool self_paced = false;
  /// Teleop commands go to the robot from the start (the view's own simulator), rather than only
  /// from the first non-zero teleop on (a robot on the bus, which another bench may be driving).
  bool command_from_start = true;
  /// A lost link is the end of the robot (a recording at its end), not a pause in its telemetry.
  bool end_when_lost = false;
  /// Its name on the bus (its channel prefix) where it is on one: a watched member's label.
  std::string name;
  /// For a member of a team's world on the bus (omni-sim --world): where the world's ball is, as
  /// the world last said (its world_t, read whenever the link reads the bus); empty before it said,
  /// in a world without a ball. No function for a robot alone.
  std::function<std::optional<BallSample>()> ball;
};

/// Makes the robot for one case of a scenario with the given seed (bench::LinkFactory, with the
/// rest of what the view needs beside the link).
using ViewedRobotFactory = std::function<ViewedRobot(const bench::Case& c, std::uint64_t seed)>;

/// The robot's configuration as its status sent it (info.config_yaml, parsed with
/// omni::config::parse_robot_config); else, when it sends none or it does not parse, fallback (the
/// robot file fallback_file) with known false and a source that says "gains unknown" and why.
[[nodiscard]] KnownConfig config_of(const link::RobotInfo& info, const plant::RobotConfig& fallback,
                                    const std::string& fallback_file);

/// The built-in simulator in this process, built from config: gains and period can be set.
/// @throws omni::ConfigError if config breaks a rule.
[[nodiscard]] ViewedRobot sim_robot(const plant::RobotConfig& config);

/// The factory of a scenario's robots in process: each case on a SimLink built from
/// rig::case_robot(base, c, seed), as omni-bench runs it.
[[nodiscard]] ViewedRobotFactory sim_case_factory(const plant::RobotConfig& base);

/// The robot on the bus called name, watched (LcmLink, Options::watch: no reset sent, other
/// benches minded not, its resets followed). Its lockstep or real-time mode is taken from its
/// answer: a lockstep robot is stepped one tick per next() (paced by the view), a real-time one
/// is self-paced. Gains go as params_t (LcmLink::set_gains), a period as params_t with set_period.
/// A member of a team's world also gets its world's ball (ViewedRobot::ball).
/// The link waits up to timeout_s for the robot's answer and for each tick.
/// @throws std::runtime_error when no robot answers within timeout_s.
[[nodiscard]] ViewedRobot lcm_robot(std::shared_ptr<lcm::LCM> bus, const std::string& name,
                                    double timeout_s, const plant::RobotConfig& fallback,
                                    const std::string& fallback_file);

/// The robots on the bus called names, each watched as lcm_robot watches one, for a TickSource that
/// watches them at once. Each link waits up to tick_timeout_s for each tick, so that a robot fallen
/// silent holds the others' turns no longer than that; each robot has answer_timeout_s to answer
/// at start (asked again every tick_timeout_s).
/// @throws std::invalid_argument for no names or a name given twice; std::runtime_error naming a
/// robot that does not answer in time.
[[nodiscard]] std::vector<ViewedRobot> lcm_robots(const std::shared_ptr<lcm::LCM>& bus,
                                                  const std::vector<std::string>& names, double answer_timeout_s,
                                                  double tick_timeout_s, const plant::RobotConfig& fallback,
                                                  const std::string& fallback_file);

/// The robot called name in an LCM log, replayed (link::LogReplayLink); it ends with the recording.
/// @throws std::runtime_error naming the file when it cannot be read or holds no run of the robot.
[[nodiscard]] ViewedRobot log_robot(const std::string& path, const std::string& name,
                                    const plant::RobotConfig& fallback, const std::string& fallback_file);

/// A team's world for the view to run or stand: a team scenario (team:) with its robots and ball as
/// omni-bench runs it (rig::load, rig::team_setup, bench::cases_of, bench::team_seeds).
struct ViewedTeam {
  bench::Scenario scenario;
  std::vector<bench::Case> members;         ///< each member's case, in the team's order
  std::vector<std::uint64_t> seeds;         ///< each member's seed for the run's seed
  std::uint64_t seed = 0;                   ///< the run's seed (the scenario's)
  std::vector<plant::RobotConfig> robots;   ///< each member's robot file with its start pose
  std::optional<rig::BallPlacement> ball;
  bench::MotionSetup motion;                ///< the scenario's robot's motion settings
  std::string source;                       ///< where the robots come from, in words
};

/// The team scenario name_or_path (a shipped name or a file) on its robots, robot_override standing
/// in for its robot: (as omni-bench run --robot-config).
/// @throws as rig::load and rig::team_setup (naming the file, the member, the key);
/// std::invalid_argument for a scenario that is no team's.
[[nodiscard]] ViewedTeam sim_team(const std::string& name_or_path, const std::string& robot_override);

}  // namespace omni::view
