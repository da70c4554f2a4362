#pragma once
// A team's world on the built-in simulator (plant::SimWorld::team): what bench::run_team steps.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omni/bench/team.hpp"
#include "omni/plant/ball.hpp"
#include "omni/plant/robot_config.hpp"

namespace lcm {
class LCM;
}

namespace omni::plant {
class SimWorld;
}

namespace omni::rig {

/// A ball and where it starts.
struct BallPlacement {
  plant::BallConfig ball;
  double x_m = 0.0;
  double y_m = 0.0;
};

/// A look at a team's world after each of its physics steps (the viewer's: where the ball is, which
/// the team's metrics do not say). It reads the world and must not change it.
using TeamStepWatch = std::function<void(const plant::SimWorld&)>;

/// A team's world: member i's robot is members[i] (its start pose included) with its case's
/// settings; every member must have the arena and the physics step of the first. The team's
/// metrics are taken after every physics step, then watch (when given) looks at the world.
/// @throws std::invalid_argument for a member of another arena or physics step (naming it),
/// omni::ConfigError for a bad ball.
[[nodiscard]] std::unique_ptr<bench::TeamWorld> make_team_world(std::vector<plant::RobotConfig> members,
                                                                std::optional<BallPlacement> ball = std::nullopt,
                                                                TeamStepWatch watch = {});

/// A team's world on an LCM bus, served by omni-sim --world: member i is the robot on channels
/// link::member_channel_name(world, members[i]), robots[i] its robot as the scenario has it (its
/// start pose set; robot_files[i] names it in errors).
struct LcmTeamSpec {
  std::string world;                       ///< the world's name (--name), "" for none
  bool lockstep = true;                    ///< step the world with world_step_t; else it runs in real time
  double timeout_s = 0.5;                  ///< link timeout
  std::vector<std::string> members;        ///< member names, in member order
  std::vector<plant::RobotConfig> robots;
  std::vector<std::string> robot_files;
};

/// The team's world on the bus (which must outlive it): member i's link resets its robot (member 0's
/// starting a new world, the others joining in order) and checks it is the scenario's robot; step()
/// steps the whole world (in lockstep with a world_step_t; in real time it waits for the world's
/// next tick) and opens the gates of the members that ticked, in member order. In lockstep a run
/// gives the numbers of the same run in process, bit for bit.
/// @throws std::invalid_argument when members, robots and files do not match. Its make_link throws
/// what LcmLink throws, std::invalid_argument for another robot on the bus, std::runtime_error for a
/// reset refused. When the world does not answer a step in time (or is not complete), step() ends
/// every member's run: each link is lost, saying why, and each run writes what it has.
[[nodiscard]] std::unique_ptr<bench::TeamWorld> make_lcm_team_world(lcm::LCM& bus, LcmTeamSpec spec);

}  // namespace omni::rig
