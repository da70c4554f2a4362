#pragma once
// A team: several robots in one world at once, each running its own case (its sequence and
// bands), stepped together; and the team's own metrics. The world is the rig's (on the plant's
// SimWorld::team); the bench sees only this. docs/simulator.md, "A team's world".

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "omni/bench/experiment.hpp"

namespace omni::bench {

/// One world that a team's robots share, one physics step for all of them.
class TeamWorld {
 public:
  virtual ~TeamWorld() = default;
  /// Member `member`'s link (its case and seed), on a robot in the world; its ticks wait for step().
  [[nodiscard]] virtual std::unique_ptr<link::RobotLink> make_link(std::size_t member, const Case& c,
                                                                   std::uint64_t seed) = 0;
  /// One physics step of every robot (and ball) in the world.
  virtual void step() = 0;
  /// The team's metrics over the steps so far: least_separation_m, robot_contacts.count, .time_s,
  /// .max_impulse_n_s, and where there is a ball ball.distance_m and ball.touches.
  [[nodiscard]] virtual Metrics metrics() const = 0;
};

/// Member i's seed in a team run of seed `seed`: the run's seed for the first (a team of one is the
/// robot alone), one derived from it and i for the others.
[[nodiscard]] std::uint64_t team_seed(std::uint64_t seed, std::size_t member);

/// Runs the members' cases at once in the world, each on its own robot, until every one has ended;
/// a robot whose case ends first stays in the world, stopped. The result holds a case per member,
/// in order, then one named "team" with the world's metrics.
[[nodiscard]] ScenarioResult run_team(const Scenario& scenario, const std::vector<Case>& members, TeamWorld& world,
                                      std::uint64_t seed, const ScenarioOptions& options);

/// The same with each member's seed given (a team file's seed: keys; team_seed for the others).
[[nodiscard]] ScenarioResult run_team(const Scenario& scenario, const std::vector<Case>& members,
                                      const std::vector<std::uint64_t>& seeds, TeamWorld& world, std::uint64_t seed,
                                      const ScenarioOptions& options);

/// Each member's seed of a team scenario's run of seed `seed`: its own seed:, else team_seed.
[[nodiscard]] std::vector<std::uint64_t> team_seeds(const Scenario& scenario, std::uint64_t seed);

}  // namespace omni::bench
