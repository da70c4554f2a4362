#pragma once
// What omni-view shows, without any window: the state it keeps from the robot's ticks (traces,
// the last telemetry, a history for the plots) and the projection from the floor to the screen.
// Header-only and display-free, so that tests check it, and the screenshot test checks the pixels
// against the same projection.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "omni/core/kinematics.hpp"
#include "omni/core/odometry.hpp"
#include "omni/firmware/portable.hpp"
#include "omni/link/robot_link.hpp"

namespace omni::view {

/// An RGB colour, 0-255 per channel.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// The colours the view draws with (docs/viewer.md); the screenshot test looks for kRobot.
inline constexpr Rgb kBackground{24, 26, 30};
inline constexpr Rgb kGrid{52, 56, 64};
inline constexpr Rgb kRobot{255, 140, 0};
inline constexpr Rgb kTruthTrace{80, 220, 100};
inline constexpr Rgb kOdometryTrace{90, 150, 255};
inline constexpr Rgb kSlip{0, 230, 230};

/// PWM as a colour: grey at rest, towards red forward and blue backward with |pwm| / full_scale.
[[nodiscard]] inline Rgb pwm_colour(double pwm, double full_scale = 255.0) {
  const double f = std::clamp(std::abs(pwm) / full_scale, 0.0, 1.0);
  const auto mix = [f](double from, double to) {
    return static_cast<std::uint8_t>(std::lround(from + (to - from) * f));
  };
  return pwm >= 0 ? Rgb{mix(150, 255), mix(150, 40), mix(150, 40)}
                  : Rgb{mix(150, 40), mix(150, 90), mix(150, 255)};
}

/// Floor (m, x right, y up) to screen (pixels, x right, y down): the point `centre` at the middle of
/// a region of the window, `pixels_per_m` apart.
struct Projection {
  double centre_x_m = 0.0;
  double centre_y_m = 0.0;
  double pixels_per_m = 200.0;
  double region_x_px = 0.0;  ///< the region's top-left corner in the window
  double region_y_px = 0.0;
  double region_w_px = 800.0;
  double region_h_px = 600.0;

  [[nodiscard]] std::array<double, 2> to_screen(double x_m, double y_m) const {
    return {region_x_px + region_w_px / 2.0 + (x_m - centre_x_m) * pixels_per_m,
            region_y_px + region_h_px / 2.0 - (y_m - centre_y_m) * pixels_per_m};
  }
  [[nodiscard]] std::array<double, 2> to_floor(double x_px, double y_px) const {
    return {centre_x_m + (x_px - region_x_px - region_w_px / 2.0) / pixels_per_m,
            centre_y_m - (y_px - region_y_px - region_h_px / 2.0) / pixels_per_m};
  }
  /// Zooms by factor about a screen point, which keeps its floor position.
  void zoom_about(double factor, double x_px, double y_px) {
    const auto at = to_floor(x_px, y_px);
    pixels_per_m = std::clamp(pixels_per_m * factor, 5.0, 5000.0);
    const auto moved = to_floor(x_px, y_px);
    centre_x_m += at[0] - moved[0];
    centre_y_m += at[1] - moved[1];
  }
};

/// One tick as the plots keep it.
struct PlotSample {
  double t_s = 0.0;
  std::array<float, 3> setpoint{}, measured{}, pwm{};
};

/// The state the view draws, fed one tick at a time by whatever source (simulator, bus, log).
/// Copyable: the odometry holds its own copy of the kinematics' matrix (Odometry's constructor
/// copies it), so a fresh robot is a fresh ViewState assigned in place.
class ViewState {
 public:
  explicit ViewState(const link::RobotInfo& info, std::size_t history = 600)
      : info_(info), odometry_(OmniKinematics(info.geometry), info.counts_per_rev), history_(history) {}

  void on_tick(const link::Telemetry& t, const std::optional<link::TruthSample>& truth) {
    if (last_) {
      CountDeltas d{};
      for (int i = 0; i < 3; ++i) {
        d[static_cast<std::size_t>(i)] = firmware::count_delta(t.counts[i], last_->counts[i]);
      }
      odometry_.update(d);
    } else if (truth) {
      odometry_.reset(truth->X_WB);  // start the estimate where the robot is
    }
    last_ = t;
    truth_ = truth;
    ++ticks_;
    const double t_s = static_cast<double>(ticks_) * info_.period_s;
    push(odometry_trace_, odometry_.pose());
    if (truth) {
      push(truth_trace_, truth->X_WB);
    }
    PlotSample s;
    s.t_s = t_s;
    for (std::size_t i = 0; i < 3; ++i) {
      s.setpoint[i] = static_cast<float>(t.setpoint_rad_s[i]);
      s.measured[i] = static_cast<float>(t.measured_rad_s[i]);
      s.pwm[i] = static_cast<float>(t.pwm[i]);
    }
    plots_.push_back(s);
    if (plots_.size() > history_) {
      plots_.pop_front();
    }
  }

  /// The pose to draw the robot at: the true one where known, else the odometry's.
  [[nodiscard]] Pose2 robot_pose() const { return truth_ ? truth_->X_WB : odometry_.pose(); }
  [[nodiscard]] Pose2 odometry_pose() const { return odometry_.pose(); }
  [[nodiscard]] const std::optional<link::Telemetry>& telemetry() const { return last_; }
  [[nodiscard]] const std::optional<link::TruthSample>& truth() const { return truth_; }
  [[nodiscard]] const std::vector<Pose2>& truth_trace() const { return truth_trace_; }
  [[nodiscard]] const std::vector<Pose2>& odometry_trace() const { return odometry_trace_; }
  [[nodiscard]] const std::deque<PlotSample>& plots() const { return plots_; }
  [[nodiscard]] const link::RobotInfo& info() const { return info_; }
  [[nodiscard]] std::int64_t ticks() const { return ticks_; }

 private:
  static void push(std::vector<Pose2>& trace, const Pose2& p) {
    // A point every 5 mm is enough to draw; a long run stays cheap.
    if (trace.empty() || std::hypot(p.x - trace.back().x, p.y - trace.back().y) >= 0.005) {
      trace.push_back(p);
    }
  }

  link::RobotInfo info_;
  Odometry odometry_;
  std::size_t history_;
  std::optional<link::Telemetry> last_;
  std::optional<link::TruthSample> truth_;
  std::vector<Pose2> truth_trace_, odometry_trace_;
  std::deque<PlotSample> plots_;
  std::int64_t ticks_ = 0;
};

}  // namespace omni::view
