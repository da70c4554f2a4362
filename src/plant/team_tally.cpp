#include "omni/plant/team_tally.hpp"

#include <algorithm>
#include <cmath>

namespace omni::plant {

void TeamTally::observe(const SimWorld& world) {
  const std::vector<const SimRobot*> robots = world.robots();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const Pose2 a = robots[i]->ground_truth().X_WB;
    for (std::size_t j = i + 1; j < robots.size(); ++j) {
      const Pose2 b = robots[j]->ground_truth().X_WB;
      const double gap = std::hypot(a.x - b.x, a.y - b.y) - robots[i]->config().chassis.collision_radius_m -
                         robots[j]->config().chassis.collision_radius_m;
      least_separation_m_ = std::min(least_separation_m_, gap);
    }
  }
  std::set<std::pair<const SimRobot*, const SimRobot*>> touching;
  for (const SimWorld::RobotContact& c : world.robot_contacts()) {
    touching.emplace(c.a, c.b);
    max_impulse_n_s_ = std::max(max_impulse_n_s_, c.impulse_n_s);
  }
  for (const auto& pair : touching) {
    contacts_ += touching_.count(pair) == 0 ? 1 : 0;
  }
  contact_time_s_ += touching.empty() ? 0.0 : world.physics_dt_s();
  touching_ = std::move(touching);
  // A robot's touches of the ball: its contacts with it that began (as Ball counts them all).
  std::set<const SimRobot*> on_ball;
  for (const SimWorld::BallContact& c : world.ball_contacts()) {
    on_ball.insert(c.robot);
  }
  ball_touches_.resize(std::max(ball_touches_.size(), robots.size()));
  for (std::size_t i = 0; i < robots.size(); ++i) {
    ball_touches_[i] += on_ball.count(robots[i]) == 1 && on_ball_.count(robots[i]) == 0 ? 1 : 0;
  }
  on_ball_ = std::move(on_ball);
}

}  // namespace omni::plant
