#include "omni/core/kinematics.hpp"

#include "omni/core/checks.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace omni {
namespace {

constexpr double kMaxMountOffsetRad = 10.0 * std::numbers::pi / 180.0;
constexpr double kMinAngleSeparationRad = 1.0 * std::numbers::pi / 180.0;

// "geometry.name[i]", built with a stream: g++ 12 at -O3 warns falsely (-Wrestrict) on
// "[" + std::string.
std::string field(const char* name, int i = -1) {
  std::ostringstream text;
  text << "geometry." << name;
  if (i >= 0) {
    text << '[' << i << ']';
  }
  return text.str();
}

// Unit-free wheel matrix: rows (d_i, cos(delta_i) R_i / R); its condition number is independent of
// the size of the robot.
Eigen::Matrix3d shape_matrix(const OmniGeometry& g) {
  Eigen::Matrix3d shape;
  for (int i = 0; i < kNumWheels; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double drive = g.wheel_angles_rad[k] + g.mount_offsets_rad[k];
    shape.row(i) << -std::sin(drive), std::cos(drive), std::cos(g.mount_offsets_rad[k]);
  }
  return shape;
}

}  // namespace

void validate(const OmniGeometry& g) {
  check_in_range(field("wheel_radius_m"), g.wheel_radius_m, 0.0, kMaxWheelRadiusM, "m", true);
  check_in_range(field("base_radius_m"), g.base_radius_m, 0.0, kMaxBaseRadiusM, "m", true);
  for (int i = 0; i < kNumWheels; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (g.wheel_radii_m) {
      check_in_range(field("wheel_radii_m", i), (*g.wheel_radii_m)[k], 0.0, kMaxWheelRadiusM, "m",
                     true);
    }
    // One turn either way: beyond it an angle is a typo (and sin/cos lose digits).
    check_in_range(field("wheel_angles_rad", i), g.wheel_angles_rad[k], -kMaxWheelAngleRad,
                   kMaxWheelAngleRad, "rad");
    const double offset = g.mount_offsets_rad[k];
    if (!std::isfinite(offset) || std::abs(offset) > kMaxMountOffsetRad) {
      refuse(field("mount_offsets_rad", i), offset, "must be in [-0.1745, 0.1745] rad (10 deg)");
    }
  }
  for (int i = 0; i < kNumWheels; ++i) {
    for (int j = i + 1; j < kNumWheels; ++j) {
      const double gap = std::abs(wrap_angle(g.wheel_angles_rad[static_cast<std::size_t>(i)] -
                                             g.wheel_angles_rad[static_cast<std::size_t>(j)]));
      if (gap < kMinAngleSeparationRad) {
        std::ostringstream allowed;
        allowed << "must be at least 1 deg (0.01745 rad) from " << field("wheel_angles_rad", i);
        refuse(field("wheel_angles_rad", j), g.wheel_angles_rad[static_cast<std::size_t>(j)],
               allowed.str());
      }
    }
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(shape_matrix(g));
  const Eigen::Vector3d sv = svd.singularValues();
  const double condition = sv(2) > 0.0 ? sv(0) / sv(2) : INFINITY;
  if (!(condition <= kMaxGeometryConditionNumber)) {
    std::ostringstream allowed;
    allowed << "with these angles and offsets the wheel matrix has condition number " << condition
            << ", allowed at most " << kMaxGeometryConditionNumber
            << " (the wheels cannot produce every planar motion)";
    refuse(field("wheel_angles_rad", 0), g.wheel_angles_rad[0], allowed.str());
  }
}

OmniKinematics::OmniKinematics(const OmniGeometry& geometry) : geometry_(geometry) {
  validate(geometry_);
  for (int i = 0; i < kNumWheels; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double drive = geometry_.wheel_angles_rad[k] + geometry_.mount_offsets_rad[k];
    inverse_.row(i) << -std::sin(drive), std::cos(drive),
        geometry_.base_radius_m * std::cos(geometry_.mount_offsets_rad[k]);
    inverse_.row(i) /= geometry_.radius_of(i);
  }
  forward_ = inverse_.inverse();
}

WheelVector OmniKinematics::wheel_speeds(const Twist2& twist_B) const noexcept {
  return inverse_ * twist_B.vector();
}

WheelVector OmniKinematics::wheel_speeds_from_world(const Twist2& twist_W,
                                                    double theta_rad) const noexcept {
  return wheel_speeds(world_to_body(twist_W, theta_rad));
}

Twist2 OmniKinematics::body_twist(const WheelVector& wheel_speeds) const noexcept {
  return Twist2::from_vector(forward_ * wheel_speeds);
}

namespace paper_printed {

WheelVector wheel_speeds(const OmniGeometry& g, const Twist2& twist, double theta_rad) noexcept {
  const double c = std::cos(theta_rad);
  WheelVector speeds;
  for (int i = 0; i < kNumWheels; ++i) {
    const double a = theta_rad + g.wheel_angles_rad[static_cast<std::size_t>(i)];
    speeds(i) = (-std::sin(a) * c * twist.vx + std::cos(a) * c * twist.vy +
                 g.base_radius_m * twist.omega) /
                g.wheel_radius_m;
  }
  return speeds;
}

Twist2 body_twist(const OmniGeometry& g, const WheelVector& w) noexcept {
  const double r = g.wheel_radius_m;
  const double sqrt3 = std::sqrt(3.0);
  return {r * (w(2) / sqrt3 - w(1) / sqrt3),                          // eq. (3)
          r * (-w(1) / 3.0 + 2.0 * w(0) / 3.0 - w(2) / 3.0),          // eq. (4)
          r / (3.0 * g.base_radius_m) * (-w(0) - w(1) - w(2))};       // eq. (5)
}

}  // namespace paper_printed

}  // namespace omni
