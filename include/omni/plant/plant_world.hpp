#pragma once
// The Box2D world the chassis move in: the arena's static walls and posts, and one b2World::Step a
// physics step. A plant builds a world of its own, or joins one that several robots share, where
// one Step advances them all (SimWorld): Box2D's fixed cost of a step is then paid once for all of
// them. Robots in a shared world never collide with each other (one collision group that does not
// collide with itself), only with the arena; on an open floor each robot's numbers are the ones a
// world of its own gives (docs/simulator.md, "Many robots in one world", says why not with walls).

#include <cstddef>
#include <memory>

#include "omni/plant/robot_config.hpp"

class b2World;

namespace omni::plant {

class PlantWorld {
 public:
  /// A floor with the arena's walls and posts. robots_collide: the robots in it collide with each
  /// other (a team); else they pass through each other and meet only the arena.
  explicit PlantWorld(const ArenaConfig& arena, bool robots_collide = false);
  ~PlantWorld();
  PlantWorld(const PlantWorld&) = delete;
  PlantWorld& operator=(const PlantWorld&) = delete;

  [[nodiscard]] const ArenaConfig& arena() const noexcept { return arena_; }
  /// Robots in it now.
  [[nodiscard]] std::size_t robots() const noexcept { return robots_; }
  [[nodiscard]] bool robots_collide() const noexcept { return robots_collide_; }

  /// Advances every body one step of h seconds (b2World::Step, 8 velocity and 3 position
  /// iterations; one velocity iteration for a world of one body, which has nothing to iterate).
  void step(double h) noexcept;

 private:
  friend class OmniPlant;
  friend class SimWorld;
  // No arena yet: a plant of its own adds it after its chassis (add_arena).
  explicit PlantWorld(bool robots_collide = false);
  void add_arena(const ArenaConfig& arena);
  // A body that a time-of-impact pass can stop (static: a wall, a post, a lifted chassis) or that
  // takes one (a bullet: a ball) joins (+1) or leaves (-1). Box2D's continuous pass runs only while
  // there is one: without, it finds no event (it looks only at contacts with such a body) and
  // changes nothing, so skipping it changes no number (docs/performance.md).
  void count_toi_body(int change) noexcept;

  // Counts each chassis's touching contacts as Box2D begins and ends them, so that a step need not
  // walk a contact list with none touching (OmniPlant::end_step). Before world_: it outlives it.
  class TouchCounter;
  std::unique_ptr<TouchCounter> touches_;
  ArenaConfig arena_;
  std::unique_ptr<b2World> world_;
  std::size_t robots_ = 0;
  int toi_bodies_ = 0;
  bool robots_collide_ = false;
};

/// Whether two arenas are the same walls and posts, value for value (robots share a world only
/// then).
[[nodiscard]] bool same_arena(const ArenaConfig& a, const ArenaConfig& b) noexcept;

}  // namespace omni::plant
