#include "omni/bench/odometry_budget.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace omni::bench {

const char* to_string(OdometryCause cause) noexcept {
  switch (cause) {
    case OdometryCause::kQuantisation:
      return "quantisation";
    case OdometryCause::kTiming:
      return "timing";
    case OdometryCause::kGeometry:
      return "geometry";
  }
  return "?";
}

double PoseError::position_m() const noexcept { return std::hypot(x_m, y_m); }

PoseError operator-(const PoseError& a, const PoseError& b) noexcept {
  return {a.x_m - b.x_m, a.y_m - b.y_m, a.theta_rad - b.theta_rad};
}

PoseError pose_error(const Pose2& a, const Pose2& b) noexcept {
  return {a.x - b.x, a.y - b.y, a.theta - b.theta};
}

double position_share(const PoseError& part, const PoseError& whole) noexcept {
  const double length2 = whole.x_m * whole.x_m + whole.y_m * whole.y_m;
  if (length2 == 0.0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return (part.x_m * whole.x_m + part.y_m * whole.y_m) / length2;
}

double heading_share(const PoseError& part, const PoseError& whole) noexcept {
  return whole.theta_rad == 0.0 ? std::numeric_limits<double>::quiet_NaN() : part.theta_rad / whole.theta_rad;
}

OdometryBudgetProbe::OdometryBudgetProbe(const OmniKinematics& nominal, const OmniKinematics& actual,
                                         double counts_per_rev, double physics_dt_s)
    : counts_per_rad_(counts_per_rev / (2.0 * std::numbers::pi)),
      physics_dt_s_(physics_dt_s),
      commanded_(actual, counts_per_rev) {
  odometry_.reserve(8);
  for (int i = 0; i < 8; ++i) {
    odometry_.emplace_back((i & 4) != 0 ? nominal : actual, counts_per_rev);
  }
}

std::array<double, kNumWheels> OdometryBudgetProbe::increments(const Wheels& now, const Wheels& from,
                                                               bool quantised) const noexcept {
  std::array<double, kNumWheels> d{};
  for (std::size_t i = 0; i < kNumWheels; ++i) {
    d[i] = quantised ? static_cast<double>(now.counts[i] - from.counts[i])
                     : (now.angle_rad[i] - from.angle_rad[i]) * counts_per_rad_;
  }
  return d;
}

void OdometryBudgetProbe::start(const Wheels& wheels, const Pose2& X_WB) {
  for (Odometry& o : odometry_) {
    o.reset(X_WB);
  }
  commanded_.reset(X_WB);
  rolled_ = X_WB;
  last_step_ = wheels;
  last_tick_ = wheels;
  setpoint_rad_s_ = {0.0, 0.0, 0.0};
  steps_since_tick_ = 0;
  started_ = true;
}

void OdometryBudgetProbe::step(const Wheels& wheels, const Twist2& twist_B, bool ticked,
                               const std::array<double, kNumWheels>& setpoint_rad_s) {
  if (!started_) {
    return;
  }
  ++steps_since_tick_;
  {
    const double d[3] = {twist_B.vx * physics_dt_s_, twist_B.vy * physics_dt_s_, twist_B.omega * physics_dt_s_};
    firmware::Pose<double> pose = {rolled_.x, rolled_.y, rolled_.theta};
    firmware::step_pose(pose, d);
    rolled_ = {pose.x, pose.y, pose.theta};
  }
  // One timing's four odometries: each set of increments (counts, true angle) taken once and fed
  // through both geometries.
  const auto advance = [this, &wheels](bool per_tick, const Wheels& from) {
    for (const bool quantised : {false, true}) {
      const std::array<double, kNumWheels> d = increments(wheels, from, quantised);
      for (const bool nominal : {false, true}) {
        odometry_[static_cast<std::size_t>(index(quantised, per_tick, nominal))].update_fractional(d);
      }
    }
  };
  advance(false, last_step_);
  last_step_ = wheels;
  if (!ticked) {
    return;
  }
  advance(true, last_tick_);
  last_tick_ = wheels;
  // The last tick's setpoints held over the period just ended, as wheel angles in counts.
  const double elapsed_s = static_cast<double>(steps_since_tick_) * physics_dt_s_;
  std::array<double, kNumWheels> commanded{};
  for (std::size_t i = 0; i < kNumWheels; ++i) {
    commanded[i] = setpoint_rad_s_[i] * elapsed_s * counts_per_rad_;
  }
  commanded_.update_fractional(commanded);
  setpoint_rad_s_ = setpoint_rad_s;
  steps_since_tick_ = 0;
}

const Pose2& OdometryBudgetProbe::pose(bool quantisation, bool timing, bool geometry) const noexcept {
  return odometry_[static_cast<std::size_t>(index(quantisation, timing, geometry))].pose();
}

OdometryBudget OdometryBudgetProbe::budget(const Pose2& truth, double path_m) const {
  const auto error = [&](int i) { return pose_error(odometry_[static_cast<std::size_t>(i)].pose(), truth); };
  OdometryBudget b;
  b.total = error(7);
  b.integration = pose_error(rolled_, truth);
  b.slip = error(0) - b.integration;
  b.remainder_removed = b.total - error(0);
  b.remainder_kept = b.total - error(0);
  for (int c = 0; c < kOdometryCauses; ++c) {
    const int bit = 1 << c;
    b.one_removed[static_cast<std::size_t>(c)] = b.total - error(7 & ~bit);
    b.one_kept[static_cast<std::size_t>(c)] = error(bit) - b.slip;
    b.remainder_removed = b.remainder_removed - b.one_removed[static_cast<std::size_t>(c)];
    b.remainder_kept = b.remainder_kept - b.one_kept[static_cast<std::size_t>(c)];
  }
  b.tracking = pose_error(odometry_[0].pose(), commanded_.pose());
  b.path_vs_commanded = pose_error(truth, commanded_.pose());
  b.path_m = path_m;
  return b;
}

}  // namespace omni::bench
