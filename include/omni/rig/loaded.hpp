#pragma once
// A scenario ready to run, read from its files: the scenario, the robot it runs on and, for a
// team's scenario, each member's robot and the ball. What omni-bench's commands and the Python
// module (python/) load and run alike, so that both run the same robot to the same numbers.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omni/bench/experiment.hpp"
#include "omni/bench/team.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/plant/robot_config.hpp"
#include "omni/rig/team.hpp"

namespace omni::rig {

/// A scenario ready to run: the file, its parsed content and the robot it runs on.
struct Loaded {
  std::string path;
  bench::Scenario scenario;
  std::string robot_path;
  config::RobotFile robot_file;  ///< as read: which keys came from the defaults
  plant::RobotConfig robot;
};

/// Reads a scenario (a shipped name or a file) and its robot (robot_override when not empty).
/// @throws as the loaders do, naming the file, line and key.
[[nodiscard]] Loaded load(const std::string& name_or_path, const std::string& robot_override);

/// What the files left to the defaults, and what in them is legal but unlikely (a robot file's
/// warnings, the scenario's against its robot): each a line as omni-bench says it on stderr after
/// its name, before a run ("defaults used for ...", "warning: FILE: FIELD: TEXT"). The Python
/// module gives the same lines as Python warnings.
[[nodiscard]] std::vector<std::string> assumptions(const Loaded& l);
/// The robot file's own of those lines.
[[nodiscard]] std::vector<std::string> robot_assumptions(const std::string& robot_path, const config::RobotFile& file);

/// A team scenario's robots: each member's robot file as read (its own, else the scenario's) and
/// the robot it starts as (its start pose set), and the ball (docs/scenarios.md, "Teams").
struct TeamSetup {
  std::vector<config::RobotFile> files;
  std::vector<std::string> robot_paths;  ///< each member's robot file: its own, else the scenario's
  std::vector<plant::RobotConfig> robots;
  std::optional<BallPlacement> ball;

  [[nodiscard]] std::unique_ptr<bench::TeamWorld> make_world() const { return make_team_world(robots, ball); }
};

/// A loaded team scenario's robots, checked before anything runs.
/// @throws naming the scenario file and the member (team[i], its name): a robot file that is not
/// there, robots that cannot share the world (another arena or physics step), robots that start
/// overlapping.
[[nodiscard]] TeamSetup team_setup(const Loaded& l);

/// The team on an LCM bus as omni-sim --world serves this scenario: each member by its name under
/// the world's (make_lcm_team_world).
[[nodiscard]] LcmTeamSpec lcm_team_spec(const Loaded& l, const TeamSetup& team, const std::string& world,
                                        bool lockstep, double timeout_s);

/// A team scenario's run: every member's robot in one team world (bench::run_team, the members'
/// seeds from seed), its firmware said: in process, or in `world` when given (a team's world on the
/// bus, make_lcm_team_world).
[[nodiscard]] bench::ScenarioResult run_team_scenario(const Loaded& l, const TeamSetup& team, std::uint64_t seed,
                                                      const bench::ScenarioOptions& options,
                                                      bench::TeamWorld* world = nullptr);

/// A loaded scenario's run on the built-in simulator, in process, as `omni-bench run` runs it
/// without --out: a robot's on Rig's simulated robots, a team's in one world (team_setup first);
/// the robot's motion settings taken unless options has them; the rig's warnings and the firmware
/// said in the result.
[[nodiscard]] bench::ScenarioResult run_in_process(const Loaded& l, std::uint64_t seed,
                                                   bench::ScenarioOptions options);

}  // namespace omni::rig
