#pragma once
// A team's world on the LCM bus (what omni-sim --world runs): several simulated robots and a ball
// in one Box2D world (plant::SimWorld::team), each robot served on its own channels by its name as
// omni-sim serves one (RobotServer), and the world on its own: in lockstep a world_step_t advances
// every robot at once, physics step by physics step, until one of them ticks; the world_t that
// answers carries which ticked and the team's figures (plant::TeamTally). A bench that resets the
// members in order (member 0 first: that starts a new world) and steps the world gets the numbers
// of the same team run in process, bit for bit. docs/lcm.md, "A team's world".

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "omni/link/lcm_bus.hpp"
#include "omni/link/pacer.hpp"
#include "omni/link/robot_server.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/plant/ball.hpp"
#include "omni/plant/robot_config.hpp"
#include "omni/plant/sim_world.hpp"
#include "omni/plant/team_tally.hpp"
#include "omni/world_t.hpp"

namespace omni::link {

class WorldNode {
 public:
  struct Member {
    std::string name;           ///< its name on the bus (under the world's)
    plant::RobotConfig robot;   ///< its robot as it starts (its start pose set); a reset builds from it
  };
  struct Ball {
    plant::BallConfig config;
    double x_m = 0.0;
    double y_m = 0.0;
  };
  struct Options {
    std::string name;       ///< the world's channel prefix ("" for none)
    bool lockstep = true;   ///< advance only on world_step_t
    std::string source = "omni-sim --world";
    std::optional<Ball> ball;
    /// A robot's resolved configuration as a robot file (omni::config::to_yaml), sent in each
    /// member's status; empty: not sent.
    std::function<std::string(const plant::RobotConfig&)> describe_config;
  };

  /// Builds the world (every member at its start, then the ball), subscribes on bus (which must
  /// outlive the node) and publishes each member's tick at t = 0.
  /// @throws std::invalid_argument for no member, two of one name, members of other arenas or
  /// physics steps; omni::ConfigError for a bad robot or ball.
  WorldNode(lcm::LCM& bus, std::vector<Member> members, Options options);
  ~WorldNode();
  WorldNode(const WorldNode&) = delete;
  WorldNode& operator=(const WorldNode&) = delete;

  /// One physics step of the whole world (when every member is in it): each member's tick that it
  /// made published on the member's channels, in member order. True if a member ticked.
  bool step();
  /// Serves the world until stop (or duration_s of wall time, if > 0): its messages, every member's
  /// status and the world_t once a second and, in real time, the physics steps at the wall clock's
  /// pace (each at its absolute instant), with a world_t after every step in which a member ticked.
  void run(const std::atomic<bool>& stop, double duration_s = 0.0);
  /// Publishes world_t: an answer to request `sequence` of client after steps_done steps; in real
  /// time after a step (0, 0, 1); the once-a-second status (0, 0, 0).
  void publish_world(std::int64_t client = 0, std::int32_t sequence = 0, std::int32_t steps_done = 0);

  [[nodiscard]] std::size_t size() const noexcept { return members_.size(); }
  /// Every member is in the world (a rebuild that member 0's reset began has ended).
  [[nodiscard]] bool complete() const noexcept { return joined_ == members_.size(); }
  /// Worlds built so far after the first.
  [[nodiscard]] std::int32_t epoch() const noexcept { return epoch_; }
  [[nodiscard]] std::int64_t steps() const noexcept { return steps_; }
  [[nodiscard]] std::int32_t messages_dropped() const noexcept { return dropped_; }
  [[nodiscard]] const plant::SimWorld& world() const noexcept { return *world_; }
  /// Member i's server (its counts), i < size().
  [[nodiscard]] const RobotServer& server(std::size_t i) const;
  /// How late run()'s real-time steps that made a tick began after their instants.
  [[nodiscard]] Lateness::Summary pacing() const { return lateness_.summary(); }

 private:
  class MemberNode;
  void rebuild();                       // a new, empty world
  bool join(std::size_t member, const plant::RobotConfig& config);  // member's robot into it
  void on_world_step(const lcm::ReceiveBuffer* rbuf, const std::string& channel);

  lcm::LCM& bus_;
  Options options_;
  WorldChannels channels_;
  std::vector<std::unique_ptr<MemberNode>> members_;
  std::unique_ptr<plant::SimWorld> world_;
  plant::TeamTally tally_;
  std::size_t joined_ = 0;          // members in world_, in order
  std::int32_t epoch_ = 0;
  std::int64_t steps_ = 0;
  std::int32_t dropped_ = 0;
  std::vector<std::int8_t> ticked_;  // in the last step()
  Lateness lateness_;                // run()'s real-time steps with a tick
  Subscriptions subscriptions_;
};

}  // namespace omni::link
