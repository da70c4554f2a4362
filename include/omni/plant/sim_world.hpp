#pragma once
// Many simulated robots in one Box2D world: one b2World::Step advances them all, so Box2D's fixed
// cost of a step (its step bookkeeping and profiling timers) is paid once for all of them. They
// never collide with each other, only with the arena; each robot's numbers are those the same
// robot alone gives (SimRobot in a world of its own), bit for bit: docs/simulator.md, "Many robots
// in one world".

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omni/plant/ball.hpp"
#include "omni/plant/plant_world.hpp"
#include "omni/plant/robot_config.hpp"
#include "omni/plant/sim_robot.hpp"

namespace omni::plant {

/// Checks that robots can share one team's world: every one of the first's arena and physics step.
/// names[i] (robot i's name when names is short) is how an error names it.
/// @throws std::invalid_argument naming the member, its place and the field.
void check_team(const std::vector<RobotConfig>& robots, const std::vector<std::string>& names = {});

class SimWorld {
 public:
  /// An empty world with this arena, whose robots step physics_dt_s. On an open floor each robot's
  /// numbers are its numbers alone; with walls, not always (see SimWorldPool).
  SimWorld(const ArenaConfig& arena, double physics_dt_s);
  /// A world for one robot with this arena, built as the robot's own world is (its chassis, then
  /// the arena): the robot's numbers are its numbers alone. A second robot is refused.
  [[nodiscard]] static std::unique_ptr<SimWorld> for_one(const ArenaConfig& arena, double physics_dt_s);
  /// A team's world: its robots collide with each other, the walls and the posts. Built as a robot's
  /// own world is (the first robot's chassis, then the arena), so that a team of one gives the
  /// numbers of the robot alone, bit for bit.
  [[nodiscard]] static std::unique_ptr<SimWorld> team(const ArenaConfig& arena, double physics_dt_s);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  /// Called after a step in which the robot's firmware ticked; it may add and remove robots (its
  /// own included) but must not step the world.
  using OnTick = std::function<void()>;

  /// Builds a robot in the world and runs its first firmware tick, as SimRobot does.
  /// @throws omni::ConfigError naming the field, as SimRobot; std::invalid_argument when the
  /// robot's arena or physics step is not the world's.
  SimRobot& add(const RobotConfig& config, OnTick on_tick = {});
  /// Takes the robot out of the world and destroys it.
  void remove(const SimRobot& robot);

  /// Puts a ball at (x, y), at rest, in a team's world (robots, walls and posts push it).
  /// @throws omni::ConfigError naming the field (validate(BallConfig)); std::invalid_argument in a
  /// world that is not a team's (its robots would meet the ball but not each other).
  Ball& add_ball(const BallConfig& config, double x_m, double y_m);
  [[nodiscard]] const std::vector<std::unique_ptr<Ball>>& balls() const noexcept { return balls_; }

  /// Two robots touching after the last step, in the order they were added, and the normal
  /// impulse between them in that step.
  struct RobotContact {
    const SimRobot* a;
    const SimRobot* b;
    double impulse_n_s;
  };
  /// The robots touching each other now (none but in a team's world).
  [[nodiscard]] std::vector<RobotContact> robot_contacts() const;
  /// A ball touching a robot after the last step.
  struct BallContact {
    const Ball* ball;
    const SimRobot* robot;
  };
  /// The balls touching robots now, by ball then robot in the order they were added.
  [[nodiscard]] std::vector<BallContact> ball_contacts() const;
  /// The robots, in the order they were added.
  [[nodiscard]] std::vector<const SimRobot*> robots() const;
  /// Robot i (< size()) in that order.
  [[nodiscard]] const SimRobot& robot(std::size_t i) const noexcept { return *robots_[i].robot; }

  /// One physics step of every robot in the world: their motors and wheel contacts and the balls'
  /// rolling resistance, one Box2D step, then their wall contacts, encoders and, where due,
  /// firmware ticks (a tick that fired a robot's kicker strikes the ball in its zone: strike());
  /// then, in the order the robots were added, the on_tick of each robot that ticked.
  void step();

  [[nodiscard]] std::size_t size() const noexcept { return robots_.size(); }
  /// False for a world of one robot's own (for_one).
  [[nodiscard]] bool shared() const noexcept { return !arena_after_first_ || world_.robots_collide(); }
  /// Whether its robots collide with each other (team).
  [[nodiscard]] bool robots_collide() const noexcept { return world_.robots_collide(); }
  /// Whether a robot has been in it.
  [[nodiscard]] bool used() const noexcept { return arena_added_ || !robots_.empty(); }
  [[nodiscard]] double physics_dt_s() const noexcept { return dt_s_; }
  [[nodiscard]] const ArenaConfig& arena() const noexcept { return world_.arena(); }

 private:
  struct Member {
    std::unique_ptr<SimRobot> robot;
    std::shared_ptr<OnTick> on_tick;  // shared: a step's list keeps it while a callback removes it
  };
  SimWorld(double physics_dt_s, const ArenaConfig& arena_after_first, bool robots_collide);
  [[nodiscard]] std::ptrdiff_t robot_index(const b2Body* body) const;  // -1: not a robot's chassis
  // After a tick whose firmware fired the robot's kicker (its telemetry's kicks moved on): the first
  // ball in the kicker's zone takes impulse_n_s along the robot's -x_B, the chassis the opposite
  // at the ball's centre; they act in the next Box2D step.
  void strike(SimRobot& robot);
  PlantWorld world_;
  double dt_s_;
  std::optional<ArenaConfig> arena_after_first_;  // for_one: the arena, added after the robot
  bool arena_added_ = false;
  std::vector<Member> robots_;
  std::vector<std::unique_ptr<Ball>> balls_;  // after world_: gone before it
  std::vector<std::shared_ptr<OnTick>> due_;
};

/// Worlds for robots to share: what a sweep keeps per thread. Robots on an open floor share one
/// world per physics step; a robot with walls or posts gets a world of its own (SimWorld::for_one),
/// stepped with the others. Why: Box2D orders the contacts of a body in the order they began, and
/// two that begin in the same step (a robot nearing a corner) in the order its broadphase tree
/// gives them, a tree that every other robot's proxy reshapes; the contact solver's order, and so
/// the numbers, would then depend on the other robots (measured: a robot driven into a corner of a
/// shared world with walls came out different; docs/simulator.md).
class SimWorldPool {
 public:
  /// The world this robot is to join: the shared one of its physics step on an open floor, else
  /// a new one of its own (taken out of the pool once its robot leaves).
  SimWorld& world_for(const RobotConfig& config);
  /// One step of every world that has robots.
  void step();
  [[nodiscard]] std::size_t robots() const noexcept;

 private:
  std::vector<std::unique_ptr<SimWorld>> worlds_;
};

}  // namespace omni::plant
