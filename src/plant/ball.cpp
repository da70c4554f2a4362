#include "omni/plant/ball.hpp"

#include <algorithm>
#include <cmath>

#include <box2d/box2d.h>

#include "omni/core/checks.hpp"

namespace omni::plant {
namespace {
constexpr double kGravity_m_s2 = 9.80665;
}  // namespace

void validate(const BallConfig& c) {
  check_in_range("ball.mass_kg", c.mass_kg, 0.0, 10.0, "kg", true);
  check_in_range("ball.radius_m", c.radius_m, 0.0, 1.0, "m", true);
  check_in_range("ball.rolling_resistance", c.rolling_resistance, 0.0, 1.0, "");
  check_in_range("ball.restitution", c.restitution, 0.0, 1.0, "");
  check_in_range("ball.friction", c.friction, 0.0, 2.0, "");
}

double Ball::x_m() const noexcept { return body_->GetPosition().x; }
double Ball::y_m() const noexcept { return body_->GetPosition().y; }
double Ball::vx_m_s() const noexcept { return body_->GetLinearVelocity().x; }
double Ball::vy_m_s() const noexcept { return body_->GetLinearVelocity().y; }

void Ball::place(double x_m, double y_m, double vx_m_s, double vy_m_s) noexcept {
  body_->SetTransform(b2Vec2(static_cast<float>(x_m), static_cast<float>(y_m)), 0.0f);
  body_->SetLinearVelocity(b2Vec2(static_cast<float>(vx_m_s), static_cast<float>(vy_m_s)));
  body_->SetAngularVelocity(0.0f);
  last_x_ = x_m;
  last_y_ = y_m;
}

void Ball::before_step(double h) noexcept {
  // Rolling resistance: a deceleration of c g against the motion, that stops the ball and never
  // turns it back.
  const b2Vec2 v = body_->GetLinearVelocity();
  const double speed = std::hypot(static_cast<double>(v.x), static_cast<double>(v.y));
  if (speed <= 0.0) {
    return;
  }
  const double slower = std::max(0.0, speed - config_.rolling_resistance * kGravity_m_s2 * h) / speed;
  body_->SetLinearVelocity(b2Vec2(static_cast<float>(v.x * slower), static_cast<float>(v.y * slower)));
}

void Ball::after_step() noexcept {
  const double x = x_m();
  const double y = y_m();
  distance_m_ += std::hypot(x - last_x_, y - last_y_);
  last_x_ = x;
  last_y_ = y;
  int robots = 0;  // robots (dynamic bodies other than balls) it touches now
  for (const b2ContactEdge* e = body_->GetContactList(); e != nullptr; e = e->next) {
    if (e->contact->IsTouching() && e->other->GetType() == b2_dynamicBody &&
        e->other->GetFixtureList() != nullptr && !e->other->GetFixtureList()->IsSensor() &&
        e->other->GetUserData().pointer == 0) {
      ++robots;
    }
  }
  robot_touches_ += std::max(0, robots - robots_touching_);
  robots_touching_ = robots;
}

}  // namespace omni::plant
