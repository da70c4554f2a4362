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
    const std::vector<const plant::SimRobot*> robots = world_->robots();
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const Pose2 a = robots[i]->ground_truth().X_WB;
      for (std::size_t j = i + 1; j < robots.size(); ++j) {
        const Pose2 b = robots[j]->ground_truth().X_WB;
        const double gap = std::hypot(a.x - b.x, a.y - b.y) - robots[i]->config().chassis.collision_radius_m -
                           robots[j]->config().chassis.collision_radius_m;
        least_separation_m_ = std::min(least_separation_m_, gap);
      }
    }
    std::set<std::pair<const plant::SimRobot*, const plant::SimRobot*>> touching;
    for (const plant::SimWorld::RobotContact& c : world_->robot_contacts()) {
      touching.emplace(c.a, c.b);
      max_impulse_n_s_ = std::max(max_impulse_n_s_, c.impulse_n_s);
    }
    for (const auto& pair : touching) {
      contacts_ += touching_.count(pair) == 0 ? 1 : 0;
    }
    contact_time_s_ += touching.empty() ? 0.0 : world_->physics_dt_s();
    touching_ = std::move(touching);
    // A robot's touches of the ball: its contacts with it that began (as Ball counts them all).
    std::set<const plant::SimRobot*> on_ball;
    for (const plant::SimWorld::BallContact& c : world_->ball_contacts()) {
      on_ball.insert(c.robot);
    }
    for (std::size_t i = 0; i < robots.size(); ++i) {
      ball_touches_.resize(robots.size());
      ball_touches_[i] += on_ball.count(robots[i]) == 1 && on_ball_.count(robots[i]) == 0 ? 1 : 0;
    }
    on_ball_ = std::move(on_ball);
  }

  [[nodiscard]] bench::Metrics metrics() const override {
    bench::Metrics m;
    if (world_->robots().size() > 1) {
      m.set("least_separation_m", least_separation_m_);
    } else {
      m.set_missing("least_separation_m", "a team of one robot");
    }
    m.set("robot_contacts.count", static_cast<double>(contacts_));
    m.set("robot_contacts.time_s", contact_time_s_);
    m.set("robot_contacts.max_impulse_n_s", max_impulse_n_s_);
    if (!world_->balls().empty()) {
      const plant::Ball& b = *world_->balls().front();
      m.set("ball.distance_m", b.distance_m());
      int touches = 0;  // every robot's, each counted as its own (two at once are two)
      for (std::size_t i = 0; i < names_.size(); ++i) {
        const int mine = i < ball_touches_.size() ? ball_touches_[i] : 0;
        m.set("ball.touches." + names_[i], static_cast<double>(mine));
        touches += mine;
      }
      m.set("ball.touches", static_cast<double>(touches));
    }
    return m;
  }

 private:
  std::vector<plant::RobotConfig> members_;
  std::optional<BallPlacement> ball_;
  std::unique_ptr<plant::SimWorld> world_;
  double least_separation_m_ = std::numeric_limits<double>::infinity();
  int contacts_ = 0;
  double contact_time_s_ = 0.0;
  double max_impulse_n_s_ = 0.0;
  std::set<std::pair<const plant::SimRobot*, const plant::SimRobot*>> touching_;
  std::vector<std::string> names_;           // each member's case name, by member
  std::vector<int> ball_touches_;            // each robot's touches of the ball, in world order
  std::set<const plant::SimRobot*> on_ball_;  // the robots touching the ball after the last step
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
