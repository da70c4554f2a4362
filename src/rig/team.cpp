#include "omni/rig/team.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "omni/link/sim_link.hpp"
#include "omni/plant/sim_world.hpp"
#include "omni/plant/team_tally.hpp"
#include "omni/rig/rig.hpp"

namespace omni::rig {
namespace {

class SimTeam final : public bench::TeamWorld {
 public:
  SimTeam(std::vector<plant::RobotConfig> members, const std::optional<BallPlacement>& ball)
      : members_(std::move(members)) {
    if (members_.empty()) {
      throw std::invalid_argument("a team: no members");
    }
    const plant::RobotConfig& first = members_.front();
    for (std::size_t i = 1; i < members_.size(); ++i) {
      if (!plant::same_arena(members_[i].arena, first.arena)) {
        throw std::invalid_argument("team member " + std::to_string(i + 1) + " (" + members_[i].name +
                                    "): arena: not the first member's; a team shares one arena");
      }
      if (members_[i].sim.physics_dt_s != first.sim.physics_dt_s) {
        throw std::invalid_argument("team member " + std::to_string(i + 1) + " (" + members_[i].name +
                                    "): sim.physics_dt_s: not the first member's; a team steps together");
      }
    }
    world_ = plant::SimWorld::team(first.arena, first.sim.physics_dt_s);
    ball_ = ball;
  }

  std::unique_ptr<link::RobotLink> make_link(std::size_t member, const bench::Case& c, std::uint64_t seed) override {
    auto link = std::make_unique<link::SimLink>(case_robot(members_.at(member), c, seed), *world_);
    names_.resize(std::max(names_.size(), member + 1));
    names_[member] = c.name;
    if (ball_ && world_->balls().empty() && world_->robots().size() == members_.size()) {
      (void)world_->add_ball(ball_->ball, ball_->x_m, ball_->y_m);  // once every robot is in
    }
    return link;
  }

  void step() override {
    world_->step();
    tally_.observe(*world_);
  }

  [[nodiscard]] bench::Metrics metrics() const override {
    bench::Metrics m;
    if (world_->robots().size() > 1) {
      m.set("least_separation_m", tally_.least_separation_m());
    } else {
      m.set_missing("least_separation_m", "a team of one robot");
    }
    m.set("robot_contacts.count", static_cast<double>(tally_.robot_contacts()));
    m.set("robot_contacts.time_s", tally_.robot_contact_time_s());
    m.set("robot_contacts.max_impulse_n_s", tally_.max_impulse_n_s());
    if (!world_->balls().empty()) {
      m.set("ball.distance_m", world_->balls().front()->distance_m());
      int touches = 0;  // every robot's, each counted as its own (two at once are two)
      for (std::size_t i = 0; i < names_.size(); ++i) {
        m.set("ball.touches." + names_[i], static_cast<double>(tally_.ball_touches(i)));
        touches += tally_.ball_touches(i);
      }
      m.set("ball.touches", static_cast<double>(touches));
      const plant::Ball& ball = *world_->balls().front();
      m.set("ball.kicks", static_cast<double>(ball.kicks()));
      m.set("ball.end.x_m", ball.x_m());
      m.set("ball.end.y_m", ball.y_m());
    }
    return m;
  }

 private:
  std::vector<plant::RobotConfig> members_;
  std::optional<BallPlacement> ball_;
  std::unique_ptr<plant::SimWorld> world_;
  plant::TeamTally tally_;
  std::vector<std::string> names_;  // each member's case name, by member
};

}  // namespace

std::unique_ptr<bench::TeamWorld> make_team_world(std::vector<plant::RobotConfig> members,
                                                  std::optional<BallPlacement> ball) {
  if (ball) {
    plant::validate(ball->ball);
  }
  return std::make_unique<SimTeam>(std::move(members), ball);
}

}  // namespace omni::rig
