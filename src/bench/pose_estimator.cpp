#include "omni/bench/pose_estimator.hpp"

#include <cmath>

#include "omni/core/random.hpp"

namespace omni::bench {
namespace {

Pose2 lerp(const Pose2& a, const Pose2& b, double f) {
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.theta + f * wrap_angle(b.theta - a.theta)};
}

}  // namespace

PoseEstimator::PoseEstimator(PoseSource source, const CameraSpec& camera, std::uint64_t seed)
    : source_(source), camera_(camera), rng_(make_rng(seed, RandomStream::kCamera)) {}

void PoseEstimator::start(double t_s, const Pose2& odometry, const std::optional<Pose2>& truth) {
  history_.clear();
  history_.push_back({t_s, odometry, truth});
  correction_ = {};
  estimate_ = odometry;
  t0_s_ = t_s;
  next_frame_ = 0;
}

const Pose2& PoseEstimator::update(double t_s, const Pose2& odometry, const std::optional<Pose2>& truth) {
  if (source_ == PoseSource::kOdometry) {
    estimate_ = odometry;
    return estimate_;
  }
  history_.push_back({t_s, odometry, truth});
  take_frames(t_s);
  // Keep what the latest frames may still need: a little more than the latency.
  while (history_.size() > 2 && history_[1].t_s < t_s - camera_.latency_s - 1.0) {
    history_.pop_front();
  }
  estimate_ = compose(correction_, odometry);
  return estimate_;
}

bool PoseEstimator::at(double t_s, Pose2& odometry, Pose2& truth) const {
  for (std::size_t k = 1; k < history_.size(); ++k) {
    const Sample& a = history_[k - 1];
    const Sample& b = history_[k];
    if (t_s >= a.t_s && t_s <= b.t_s) {
      if (!a.truth || !b.truth) {
        return false;
      }
      const double f = b.t_s > a.t_s ? (t_s - a.t_s) / (b.t_s - a.t_s) : 0.0;
      odometry = lerp(a.odometry, b.odometry, f);
      truth = lerp(*a.truth, *b.truth, f);
      return true;
    }
  }
  return false;
}

void PoseEstimator::take_frames(double now_s) {
  const double frame_s = 1.0 / camera_.rate_hz;
  for (;;) {
    const double captured_s = t0_s_ + static_cast<double>(next_frame_) * frame_s;
    if (captured_s + camera_.latency_s > now_s + 1e-12) {
      return;
    }
    ++next_frame_;
    // Every frame draws the same numbers whether it is lost or not, so that the loss of one
    // changes no other frame's noise.
    const double dx = camera_.position_sd_m * standard_normal(rng_);
    const double dy = camera_.position_sd_m * standard_normal(rng_);
    const double dtheta = deg_to_rad(camera_.heading_sd_deg) * standard_normal(rng_);
    const bool dropped = uniform01(rng_) * 100.0 < camera_.drop_pct;
    Pose2 odometry;
    Pose2 truth;
    if (dropped || !at(captured_s, odometry, truth)) {
      ++lost_;
      continue;
    }
    const Pose2 frame{truth.x + dx, truth.y + dy, truth.theta + dtheta};
    const Pose2 then = compose(correction_, odometry);
    const Pose2 moved = lerp(then, frame, camera_.gain);
    correction_ = compose(moved, inverse(odometry));
    ++used_;
  }
}

}  // namespace omni::bench
