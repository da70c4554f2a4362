#pragma once
// A team's world on the built-in simulator (plant::SimWorld::team): what bench::run_team steps.

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "omni/bench/team.hpp"
#include "omni/plant/ball.hpp"
#include "omni/plant/robot_config.hpp"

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

}  // namespace omni::rig
