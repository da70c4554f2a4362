#pragma once
// A ball on the floor of a team's world (SimWorld::team): a Box2D circle that robots, walls and
// posts push and bounce, slowed by rolling resistance. Seen from above: its roll is its motion on
// the floor, so its spin is not modelled, nor the sliding phase right after a hard kick (a ball
// skids for its first tens of centimetres before it rolls: docs/simulator.md, "A ball").

#include <cstdint>

#include "omni/core/se2.hpp"

class b2Body;

namespace omni::plant {

/// A ball's make. The defaults are the RoboCup Small Size League's ball (an orange golf ball):
/// 46 g, 43 mm across.
struct BallConfig {
  double mass_kg = 0.046;       ///< (0, 10] kg
  double radius_m = 0.0215;     ///< (0, 1] m
  /// Rolling resistance: the ball slows by this times g while it rolls; [0, 1].
  double rolling_resistance = 0.04;
  /// Box2D restitution of its contacts (Box2D takes the larger of the two bodies', and the walls'
  /// and robots' are 0); [0, 1]. Impacts slower than 0.1 m/s are inelastic (the ball's Box2D
  /// restitution threshold; Box2D's default, 1 m/s, would make most of a ball's bounces dead).
  double restitution = 0.6;
  double friction = 0.3;        ///< Coulomb friction against robots and walls; [0, 2]
};

/// Checks every field. @throws omni::ConfigError naming it ("ball.mass_kg") and its range.
void validate(const BallConfig& config);

/// A ball in a world: what the world knows of it after each step.
class Ball {
 public:
  [[nodiscard]] const BallConfig& config() const noexcept { return config_; }
  /// Where it is, in the world frame (its heading is always 0).
  [[nodiscard]] double x_m() const noexcept;
  [[nodiscard]] double y_m() const noexcept;
  [[nodiscard]] double vx_m_s() const noexcept;
  [[nodiscard]] double vy_m_s() const noexcept;
  /// The length of its path since it was placed.
  [[nodiscard]] double distance_m() const noexcept { return distance_m_; }
  /// Contacts with a robot that began, since it was placed.
  [[nodiscard]] int robot_touches() const noexcept { return robot_touches_; }
  /// Kicks that struck it (it lay in a firing kicker's zone), since it was placed.
  [[nodiscard]] int kicks() const noexcept { return kicks_; }

  /// Sets where it is and how fast it moves (a kick-off, a throw-in).
  void place(double x_m, double y_m, double vx_m_s = 0.0, double vy_m_s = 0.0) noexcept;

 private:
  friend class SimWorld;
  Ball(b2Body* body, const BallConfig& config) : body_(body), config_(config) {}
  void before_step(double h) noexcept;  // rolling resistance over the step
  void after_step() noexcept;           // its path and its touches

  b2Body* body_;
  BallConfig config_;
  double distance_m_ = 0.0;
  double last_x_ = 0.0;
  double last_y_ = 0.0;
  int robot_touches_ = 0;
  int robots_touching_ = 0;
  int kicks_ = 0;
};

}  // namespace omni::plant
