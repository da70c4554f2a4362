#pragma once
// What a team's world (SimWorld::team) shows of its robots and its ball, step by step: the least
// gap between two robots, the contacts between robots, and each robot's touches of the ball. The
// in-process team (rig::make_team_world) keeps one; so can anything else that steps a team's world.

#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "omni/plant/sim_world.hpp"

namespace omni::plant {

class TeamTally {
 public:
  /// Takes in the world's state after one of its steps (call it after every step()).
  void observe(const SimWorld& world);

  /// The least gap between two robots' collision circles over the steps observed; +infinity
  /// before two robots were observed.
  [[nodiscard]] double least_separation_m() const noexcept { return least_separation_m_; }
  /// Robot-robot contacts that began.
  [[nodiscard]] int robot_contacts() const noexcept { return contacts_; }
  /// Time with two robots touching (steps with a contact, times the physics step).
  [[nodiscard]] double robot_contact_time_s() const noexcept { return contact_time_s_; }
  /// The largest normal impulse between two robots in one step.
  [[nodiscard]] double max_impulse_n_s() const noexcept { return max_impulse_n_s_; }
  /// Robot i's touches of a ball (contacts with one that began), i in the order the robots were
  /// added; 0 for a robot not observed yet.
  [[nodiscard]] int ball_touches(std::size_t robot) const noexcept {
    return robot < ball_touches_.size() ? ball_touches_[robot] : 0;
  }

 private:
  double least_separation_m_ = std::numeric_limits<double>::infinity();
  int contacts_ = 0;
  double contact_time_s_ = 0.0;
  double max_impulse_n_s_ = 0.0;
  std::vector<int> ball_touches_;
  // After the last step, each sorted and without repeats: the pairs touching, the robots on a ball.
  std::vector<std::pair<const SimRobot*, const SimRobot*>> touching_;
  std::vector<const SimRobot*> on_ball_;
  // Scratch of observe(), kept so that a step allocates nothing once the team has run a while.
  std::vector<Pose2> poses_;
  std::vector<double> radii_;
  std::vector<std::pair<const SimRobot*, const SimRobot*>> touching_now_;
  std::vector<const SimRobot*> on_ball_now_;
};

}  // namespace omni::plant
