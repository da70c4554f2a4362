#include "omni/core/se2.hpp"

#include <cmath>
#include <numbers>

namespace omni {

double wrap_angle(double angle_rad) noexcept {
  double wrapped = std::remainder(angle_rad, 2.0 * std::numbers::pi);  // in [-pi, pi]
  if (wrapped <= -std::numbers::pi) {
    wrapped += 2.0 * std::numbers::pi;
  }
  return wrapped;
}

Eigen::Matrix2d rotation(double angle_rad) noexcept {
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  Eigen::Matrix2d rot;
  rot << c, -s, s, c;
  return rot;
}

Twist2 body_to_world(const Twist2& twist_B, double theta_rad) noexcept {
  const double c = std::cos(theta_rad);
  const double s = std::sin(theta_rad);
  return {c * twist_B.vx - s * twist_B.vy, s * twist_B.vx + c * twist_B.vy, twist_B.omega};
}

Twist2 world_to_body(const Twist2& twist_W, double theta_rad) noexcept {
  const double c = std::cos(theta_rad);
  const double s = std::sin(theta_rad);
  return {c * twist_W.vx + s * twist_W.vy, -s * twist_W.vx + c * twist_W.vy, twist_W.omega};
}

Pose2 compose(const Pose2& X_AB, const Pose2& X_BC) noexcept {
  const double c = std::cos(X_AB.theta);
  const double s = std::sin(X_AB.theta);
  return {X_AB.x + c * X_BC.x - s * X_BC.y, X_AB.y + s * X_BC.x + c * X_BC.y,
          X_AB.theta + X_BC.theta};
}

Pose2 inverse(const Pose2& X_AB) noexcept {
  const double c = std::cos(X_AB.theta);
  const double s = std::sin(X_AB.theta);
  return {-(c * X_AB.x + s * X_AB.y), -(-s * X_AB.x + c * X_AB.y), -X_AB.theta};
}

Pose2 exp_twist(const Twist2& twist_B, double h_s) noexcept {
  const double phi = twist_B.omega * h_s;
  const double ux = twist_B.vx * h_s;
  const double uy = twist_B.vy * h_s;
  double a = 0.0;  // sin(phi) / phi
  double b = 0.0;  // (1 - cos(phi)) / phi
  if (std::abs(phi) < 1e-4) {
    // Taylor series; the first omitted terms are below 1e-17 at |phi| = 1e-4.
    const double phi2 = phi * phi;
    a = 1.0 - phi2 / 6.0 + phi2 * phi2 / 120.0;
    b = phi / 2.0 - phi * phi2 / 24.0;
  } else {
    a = std::sin(phi) / phi;
    b = (1.0 - std::cos(phi)) / phi;
  }
  return {a * ux - b * uy, b * ux + a * uy, phi};
}

Pose2 integrate(const Pose2& X_WB, const Twist2& twist_B, double h_s) noexcept {
  return compose(X_WB, exp_twist(twist_B, h_s));
}

}  // namespace omni
