#pragma once
// What omni-view shows, without any window: the state it keeps from the robot's ticks (traces,
// the last telemetry, a history for the plots), the projection from the floor to the screen, the
// arena's shapes and the plots' axis scale. Header-only and display-free, so that tests check it,
// and the screenshot test checks the pixels against the same projection.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <memory>
#include <utility>

#include "omni/core/kinematics.hpp"
#include "omni/link/odometry_tracker.hpp"
#include "omni/firmware/portable.hpp"
#include "omni/link/robot_link.hpp"
#include "omni/plant/robot_config.hpp"
#include "omni/view/tick.hpp"

namespace omni::view {

/// An RGB colour, 0-255 per channel.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// The colours the view draws with (docs/viewer.md); the screenshot test looks for kRobot and kWall.
inline constexpr Rgb kBackground{24, 26, 30};
inline constexpr Rgb kGrid{52, 56, 64};
inline constexpr Rgb kRobot{255, 140, 0};
inline constexpr Rgb kTruthTrace{80, 220, 100};
inline constexpr Rgb kOdometryTrace{90, 150, 255};
inline constexpr Rgb kSlip{0, 230, 230};
inline constexpr Rgb kWall{175, 160, 140};         ///< the arena's walls and obstacles
inline constexpr Rgb kSetpointLine{255, 210, 70};  ///< wheel plots: the firmware's setpoint
inline constexpr Rgb kMeasuredLine{90, 150, 255};  ///< wheel plots: the speed the firmware measured
inline constexpr Rgb kTrueLine{80, 220, 100};      ///< wheel plots: the true speed (simulated robots)
inline constexpr Rgb kReference{235, 235, 235};    ///< a motion segment's reference path and goal
inline constexpr Rgb kTarget{230, 80, 200};        ///< an intercept's target
inline constexpr Rgb kPlan{150, 150, 160};         ///< the plan ahead of the robot (thin)
inline constexpr Rgb kBall{240, 50, 50};           ///< a team's ball and its path
inline constexpr Rgb kSelected{255, 255, 255};     ///< the ring around a team's selected robot

/// A team member's colour, by its place in the team: member 0 is kRobot (a robot alone looks as it
/// always has), the next ones each their own, then round again.
[[nodiscard]] inline Rgb member_colour(std::size_t member) {
  constexpr std::array<Rgb, 6> kMembers{{{255, 140, 0},    // kRobot, orange
                                         {160, 110, 255},  // violet
                                         {235, 215, 40},   // yellow
                                         {255, 120, 200},  // pink
                                         {170, 110, 60},   // brown
                                         {130, 160, 200}}};  // grey-blue
  return kMembers[member % kMembers.size()];
}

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
  double centre_x_m = 0.0;     ///< the floor point at the middle of the region, m
  double centre_y_m = 0.0;
  double pixels_per_m = 200.0; ///< scale s
  double region_x_px = 0.0;    ///< the region's top-left corner in the window
  double region_y_px = 0.0;
  double region_w_px = 800.0;  ///< the region's size
  double region_h_px = 600.0;

  /// px = region_x + region_w / 2 + (x - c_x) s, py = region_y + region_h / 2 - (y - c_y) s.
  [[nodiscard]] std::array<double, 2> to_screen(double x_m, double y_m) const {
    return {region_x_px + region_w_px / 2.0 + (x_m - centre_x_m) * pixels_per_m,
            region_y_px + region_h_px / 2.0 - (y_m - centre_y_m) * pixels_per_m};
  }
  /// The inverse of to_screen.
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

/// A point on the floor, world frame: (x m, y m).
using FloorPoint = std::array<double, 2>;

/// The corners of an arena box (a wall), world frame, counter-clockwise from its -x, -y corner:
/// centre + Rot(angle) (+-half_width, +-half_height).
[[nodiscard]] inline std::array<FloorPoint, 4> box_corners(const plant::StaticBox& box) {
  const double c = std::cos(box.angle_rad);
  const double s = std::sin(box.angle_rad);
  const auto at = [&](double u, double v) -> FloorPoint {
    return {box.x_m + c * u - s * v, box.y_m + s * u + c * v};
  };
  const double w = box.half_width_m;
  const double h = box.half_height_m;
  return {at(-w, -h), at(w, -h), at(w, h), at(-w, h)};
}

/// A plot's value axis: a range that holds the values, in whole steps of 1, 2 or 5 x 10^k, and
/// its tick values.
struct AxisScale {
  double lo = 0.0;
  double hi = 1.0;
  double step = 1.0;
  int decimals = 0;           ///< digits after the point that tell the ticks apart
  std::vector<double> ticks;  ///< lo, lo + step, ..., hi
};

/// The axis for values in [lo, hi] with about target_ticks steps (>= 1): step is the smallest of
/// 1, 2, 5 x 10^k not below (hi - lo) / target_ticks; lo and hi go out to whole steps. An empty
/// range (hi - lo below 1e-9) is widened by 1 each way first.
[[nodiscard]] inline AxisScale axis_scale(double lo, double hi, int target_ticks = 4) {
  if (hi < lo) {
    std::swap(lo, hi);
  }
  if (hi - lo < 1e-9) {
    lo -= 1.0;
    hi += 1.0;
  }
  const double raw = (hi - lo) / std::max(1, target_ticks);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / magnitude;
  AxisScale a;
  a.step = (norm <= 1.0 + 1e-9 ? 1.0 : norm <= 2.0 + 1e-9 ? 2.0 : norm <= 5.0 + 1e-9 ? 5.0 : 10.0) *
           magnitude;
  const double first = std::floor(lo / a.step + 1e-9);
  const double last = std::ceil(hi / a.step - 1e-9);
  a.lo = first * a.step;
  a.hi = last * a.step;
  a.decimals = std::max(0, static_cast<int>(-std::floor(std::log10(a.step) + 1e-9)));
  for (double k = first; k <= last + 0.5; k += 1.0) {
    a.ticks.push_back(k * a.step);
  }
  return a;
}

/// One tick as the plots keep it.
struct PlotSample {
  double t_s = 0.0;  ///< since the run started: ticks x T
  std::array<float, 3> setpoint{}, measured{};  ///< wheel speeds, rad/s
  std::array<float, 3> pwm{};                   ///< counts
  std::array<float, 3> truth{};  ///< true wheel speeds, rad/s, where has_truth
  bool has_truth = false;
};

/// The state the view draws, fed one tick at a time by a TickSource. Copyable: the odometry (the
/// runner's own OdometryTracker) holds its own copy of the kinematics' matrix, so a fresh robot is
/// a fresh ViewState assigned in place.
class ViewState {
 public:
  /// An empty state for the robot of run (not null); history: ticks the plots keep.
  explicit ViewState(std::shared_ptr<const RunInfo> run, std::size_t history = 600)
      : run_(std::move(run)), odometry_(run_->info),
        history_(history) {}

  /// Takes one tick. A tick of another run than the state's (a fresh robot: a scenario's next case,
  /// a reset followed on the bus) first empties the state for that run's robot. The first tick of a
  /// run with ground truth puts the odometry where the robot truly is; every later one advances it
  /// by the count increments since the tick before.
  void on_tick(const Tick& tick) {
    if (tick.run && tick.run->number != run_->number) {
      *this = ViewState(tick.run, history_);
    }
    const link::Telemetry& t = tick.telemetry;
    const auto& truth = tick.truth;
    if (!odometry_.started()) {
      // The estimate starts where the robot is, when a simulator says.
      odometry_.start(t, truth ? std::optional<Pose2>(truth->X_WB) : std::nullopt);
    } else if (!odometry_.update(t)) {
      return;  // a duplicate or a late one: shown once, its counts never taken twice
    }
    last_ = t;
    truth_ = truth;
    ++ticks_;
    const double t_s = static_cast<double>(ticks_) * run_->info.period_s;
    push(odometry_trace_, odometry_.pose());
    if (truth) {
      push(truth_trace_, truth->X_WB);
    }
    if (tick.motion) {
      push(reference_trace_, tick.motion->reference);
      goal_ = tick.motion->goal;
      target_ = tick.motion->target;
      plan_ahead_ = tick.motion->ahead;
    } else {
      // A robot in a motion mode that the view does not run (on the bus, in a log) sends its
      // reference in its telemetry; its goal and plan are not on the wire.
      if (t.motion_state != firmware::MotionState::kIdle) {
        push(reference_trace_, {t.reference[0], t.reference[1], t.reference[2]});
      }
      goal_.reset();  // a segment that is no motion command: nothing to go to
      target_.reset();
      plan_ahead_.reset();
    }
    PlotSample s;
    s.t_s = t_s;
    for (std::size_t i = 0; i < 3; ++i) {
      s.setpoint[i] = static_cast<float>(t.setpoint_rad_s[i]);
      s.measured[i] = static_cast<float>(t.measured_rad_s[i]);
      s.pwm[i] = static_cast<float>(t.pwm[i]);
      s.truth[i] = truth ? static_cast<float>(truth->wheel_speed_rad_s[i]) : 0.0F;
    }
    s.has_truth = truth.has_value();
    plots_.push_back(s);
    if (plots_.size() > history_) {
      plots_.pop_front();
    }
  }

  /// The pose to draw the robot at: the true one where known, else the odometry's.
  [[nodiscard]] Pose2 robot_pose() const { return truth_ ? truth_->X_WB : odometry_.pose(); }
  /// X_WB as the robot's own odometry estimates it from its encoder counts.
  [[nodiscard]] Pose2 odometry_pose() const { return odometry_.pose(); }
  /// The last tick's telemetry; empty before the run's first tick.
  [[nodiscard]] const std::optional<link::Telemetry>& telemetry() const { return last_; }
  /// The last tick's ground truth; empty for a robot that is not simulated.
  [[nodiscard]] const std::optional<link::TruthSample>& truth() const { return truth_; }
  /// The true path so far (a point every 5 mm or more), and the odometry's.
  [[nodiscard]] const std::vector<Pose2>& truth_trace() const { return truth_trace_; }
  [[nodiscard]] const std::vector<Pose2>& odometry_trace() const { return odometry_trace_; }
  /// The motion segments' reference path so far; the goal and an intercept's target at the last
  /// tick (empty when that tick was no motion segment's).
  [[nodiscard]] const std::vector<Pose2>& reference_trace() const { return reference_trace_; }
  [[nodiscard]] const std::optional<Pose2>& goal() const { return goal_; }
  [[nodiscard]] const std::optional<std::array<double, 2>>& target() const { return target_; }
  /// The plan ahead of the robot at the last tick, from its reference to its end (null when the
  /// tick carried none: see bench::MotionSample::ahead).
  [[nodiscard]] const std::shared_ptr<const std::vector<std::array<double, 2>>>& plan_ahead() const {
    return plan_ahead_;
  }
  /// The newest history() ticks for the wheel plots, oldest first.
  [[nodiscard]] const std::deque<PlotSample>& plots() const { return plots_; }
  /// The run the state shows: its robot, its configuration (arena, gains), its label.
  [[nodiscard]] const RunInfo& run() const { return *run_; }
  /// The run's robot as its link describes it.
  [[nodiscard]] const link::RobotInfo& info() const { return run_->info; }
  /// Ticks taken in this run.
  [[nodiscard]] std::int64_t ticks() const { return ticks_; }
  /// Ticks the plots keep: the newest history() of them.
  [[nodiscard]] std::size_t history() const { return history_; }

 private:
  static void push(std::vector<Pose2>& trace, const Pose2& p) {
    // A point every 5 mm is enough to draw; a long run stays cheap.
    if (trace.empty() || std::hypot(p.x - trace.back().x, p.y - trace.back().y) >= 0.005) {
      trace.push_back(p);
    }
  }

  std::shared_ptr<const RunInfo> run_;
  link::OdometryTracker odometry_;  ///< the runner's own tracker: the view shows what it measures
  std::size_t history_;
  std::optional<link::Telemetry> last_;
  std::optional<link::TruthSample> truth_;
  std::vector<Pose2> truth_trace_, odometry_trace_, reference_trace_;
  std::optional<Pose2> goal_;
  std::optional<std::array<double, 2>> target_;
  std::shared_ptr<const std::vector<std::array<double, 2>>> plan_ahead_;
  std::deque<PlotSample> plots_;
  std::int64_t ticks_ = 0;
};

/// What the view draws of a world: a ViewState per robot in it (a robot alone is a team of one),
/// the ball's path, and which member the side panel shows. Fed one tick at a time; a tick of
/// another world (a fresh robot or a fresh team) first empties it for that world.
class TeamView {
 public:
  /// An empty view of run's world (run not null), its member run->member empty for run's robot.
  explicit TeamView(std::shared_ptr<const RunInfo> run, std::size_t history = 600)
      : world_(run->world), history_(history) {
    members_.resize(std::max<std::size_t>(run->members, run->member + 1), ViewState(run, history));
  }

  /// Takes one tick: into its member's ViewState (grown to the world's members as they come), the
  /// ball's position onto its path. A tick of another world (RunInfo::world) empties the view first;
  /// the selection stays where it was, within the new world's members.
  void on_tick(const Tick& tick) {
    if (!tick.run) {
      return;
    }
    const RunInfo& run = *tick.run;
    if (run.world != world_) {
      world_ = run.world;
      members_.clear();
      ball_.reset();
      ball_trace_.clear();
    }
    const std::size_t n = std::max<std::size_t>(run.members, run.member + 1);
    while (members_.size() < n) {
      members_.emplace_back(tick.run, history_);
    }
    members_[run.member].on_tick(tick);
    if (tick.ball) {
      ball_ = tick.ball;
      if (ball_trace_.empty() || std::hypot(tick.ball->x_m - ball_trace_.back()[0],
                                            tick.ball->y_m - ball_trace_.back()[1]) >= 0.005) {
        ball_trace_.push_back({tick.ball->x_m, tick.ball->y_m});
      }
    }
  }

  /// Chooses the member the panel shows (and the teleop drives); clamped to the members there are.
  void select(std::size_t member) noexcept { selected_ = member; }
  /// The selected member, within the members there are.
  [[nodiscard]] std::size_t selected() const noexcept { return std::min(selected_, members_.size() - 1); }
  /// The selected member's state.
  [[nodiscard]] const ViewState& shown() const { return members_[selected()]; }
  /// Member i's state (i < size()).
  [[nodiscard]] const ViewState& member(std::size_t i) const { return members_.at(i); }
  /// The robots of the world, at least 1.
  [[nodiscard]] std::size_t size() const noexcept { return members_.size(); }
  /// A member's name: its team name, else its robot's name.
  [[nodiscard]] std::string name(std::size_t i) const {
    const RunInfo& r = members_.at(i).run();
    return r.member_name.empty() ? r.info.name : r.member_name;
  }
  /// The ball after the last tick that carried it; empty in a world without one.
  [[nodiscard]] const std::optional<BallSample>& ball() const noexcept { return ball_; }
  /// The ball's path so far (a point every 5 mm or more).
  [[nodiscard]] const std::vector<FloorPoint>& ball_trace() const noexcept { return ball_trace_; }
  /// The world shown (RunInfo::world).
  [[nodiscard]] std::uint32_t world() const noexcept { return world_; }

 private:
  std::uint32_t world_;
  std::size_t history_;
  std::vector<ViewState> members_;  // never empty
  std::size_t selected_ = 0;
  std::optional<BallSample> ball_;
  std::vector<FloorPoint> ball_trace_;
};

}  // namespace omni::view
