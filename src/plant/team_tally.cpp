#include "omni/plant/team_tally.hpp"

#include <algorithm>
#include <cmath>

namespace omni::plant {
namespace {

// Sorted, each once.
template <typename T>
void sort_unique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace

void TeamTally::observe(const SimWorld& world) {
  // Each robot's pose once (what its ground truth's X_WB is), then every pair's gap.
  const std::size_t n = world.size();
  poses_.resize(n);
  radii_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    poses_[i] = world.robot(i).plant().pose();
    radii_[i] = world.robot(i).config().chassis.collision_radius_m;
  }
  // A pair plainly farther apart than the least gap so far (its squared distance over the square of
  // that gap plus the radii by more than rounding could make up) cannot lower it, and its hypot is
  // not taken; every other pair's is, so the least gap is the one every pair's hypot gives.
  for (std::size_t i = 0; i < n; ++i) {
    const Pose2& a = poses_[i];
    for (std::size_t j = i + 1; j < n; ++j) {
      const Pose2& b = poses_[j];
      const double dx = a.x - b.x;
      const double dy = a.y - b.y;
      const double reach = least_separation_m_ + radii_[i] + radii_[j];
      if (reach > 0.0 && std::isfinite(reach) && dx * dx + dy * dy > reach * reach * (1.0 + 1e-9)) {
        continue;
      }
      const double gap = std::hypot(dx, dy) - radii_[i] - radii_[j];
      least_separation_m_ = std::min(least_separation_m_, gap);
    }
  }
  // Robot contacts that began: the pairs touching now that did not after the step before.
  touching_now_.clear();
  for (const SimWorld::RobotContact& c : world.robot_contacts()) {
    touching_now_.emplace_back(c.a, c.b);
    max_impulse_n_s_ = std::max(max_impulse_n_s_, c.impulse_n_s);
  }
  sort_unique(touching_now_);
  for (const auto& pair : touching_now_) {
    contacts_ += std::binary_search(touching_.begin(), touching_.end(), pair) ? 0 : 1;
  }
  contact_time_s_ += touching_now_.empty() ? 0.0 : world.physics_dt_s();
  touching_.swap(touching_now_);
  // A robot's touches of the ball: its contacts with it that began (as Ball counts them all).
  on_ball_now_.clear();
  for (const SimWorld::BallContact& c : world.ball_contacts()) {
    on_ball_now_.push_back(c.robot);
  }
  sort_unique(on_ball_now_);
  ball_touches_.resize(std::max(ball_touches_.size(), n));
  for (std::size_t i = 0; i < n; ++i) {
    const SimRobot* r = &world.robot(i);
    const bool now = std::binary_search(on_ball_now_.begin(), on_ball_now_.end(), r);
    const bool before = std::binary_search(on_ball_.begin(), on_ball_.end(), r);
    ball_touches_[i] += now && !before ? 1 : 0;
  }
  on_ball_.swap(on_ball_now_);
}

}  // namespace omni::plant
