#include "omni/bench/metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>

#include "omni/bench/path_distance.hpp"
#include "omni/core/checks.hpp"

namespace omni::bench {
namespace {

// A wheel driven this hard that the encoder sees standing still has failed (its motor, its encoder
// or its traction): 200 of 255 counts is beyond any PI start-up transient of a free wheel.
constexpr int kUnresponsivePwm = 200;
// Odometry speeds are displacements over this many ticks (one count is coarse).
constexpr std::size_t kSpeedWindowTicks = 5;
// The speed limits need at least this many ticks of the first moving segment.
constexpr std::size_t kMinLimitTicks = 7;

// Time at which y first crosses level going up, interpolated; NaN if never.
double first_crossing(std::span<const double> t, std::span<const double> y, double level) {
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (y[k] >= level) {
      if (k == 0) {
        return t[0];
      }
      const double f = (level - y[k - 1]) / (y[k] - y[k - 1]);
      return t[k - 1] + f * (t[k] - t[k - 1]);
    }
  }
  return NAN;
}

double mean(const std::vector<double>& v) {
  return v.empty() ? NAN : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double sd(const std::vector<double>& v) {
  if (v.size() < 2) {
    return NAN;
  }
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) {
    s += (x - m) * (x - m);
  }
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// Mean of the last 20 % of y (at least one sample), summed front to back.
double tail_mean(const std::vector<double>& y) {
  const std::size_t tail = std::max<std::size_t>(1, y.size() / 5);
  return std::accumulate(y.end() - static_cast<std::ptrdiff_t>(tail), y.end(), 0.0) /
         static_cast<double>(tail);
}

double distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The first segment that commands motion.
const Segment* first_moving(const std::vector<Segment>& sequence) {
  for (const Segment& s : sequence) {
    if (s.command != CommandKind::kStop) {
      return &s;
    }
  }
  return nullptr;
}

// Direction of travel of a segment, world frame, at the run's start heading theta0.
double commanded_direction(const link::RobotInfo& info, const Segment& seg, double theta0) {
  const OmniKinematics kin(info.geometry);
  Twist2 body{};
  switch (seg.command) {
    case CommandKind::kWheelSpeeds:
      body = kin.body_twist(WheelVector(seg.values[0], seg.values[1], seg.values[2]));
      break;
    case CommandKind::kBodyTwist:
      body = {seg.values[0], seg.values[1], seg.values[2]};
      break;
    case CommandKind::kWorldTwist:
      return std::atan2(seg.values[1], seg.values[0]);
    case CommandKind::kRawPwm:  // the sign pattern of the PWM, as if it were wheel speeds
      body = kin.body_twist(WheelVector(seg.values[0], seg.values[1], seg.values[2]));
      break;
    case CommandKind::kStop:
    case CommandKind::kGoto:  // planned by the bench: no one direction from the segment alone
    case CommandKind::kPath:
    case CommandKind::kCircle:
    case CommandKind::kFigureEight:
    case CommandKind::kIntercept:
      break;
  }
  return std::atan2(body.vy, body.vx) + theta0;
}

// What every metric family may read of the run so far.
struct RunSoFar {
  MetricsSpec spec;
  link::RobotInfo info;
  std::vector<Segment> sequence;
  std::size_t ticks = 0;            // added so far
  std::optional<TickRecord> first;  // the run's first tick
  std::optional<TickRecord> last;   // the last tick added
  bool in_span = false;             // between begin_span and end_span

  // "true" metrics are listed for a simulated robot, and measured where the first tick has truth.
  [[nodiscard]] bool lists_truth() const { return info.simulated || (first && first->truth); }
  [[nodiscard]] bool has_truth() const { return first && first->truth; }
};

// Why numbers are missing, worded once per run.
struct Why {
  std::string no_ticks;  // the run has no ticks
  std::string early;     // appended to "never reached" reasons when the run ended early
  std::string no_truth;  // why the "true" metrics have no number
};

void set_all_missing(Metrics& out, const std::string& prefix, std::span<const char* const> names,
                     const std::string& reason) {
  for (const char* name : names) {
    out.set_missing(prefix + name, reason);
  }
}

// duration_s, energy_j.
void put_basics(const RunSoFar& run, const Why& why, Metrics& out) {
  if (!run.first) {
    out.set_missing("duration_s", why.no_ticks);
    if (run.lists_truth()) {
      out.set_missing("energy_j", why.no_ticks);
    }
    return;
  }
  out.set("duration_s", run.last->t_s);
  if (run.ticks < 2) {
    if (run.lists_truth()) {
      out.set_missing("energy_j", "the run has no tick after its first");
    }
  } else if (run.last->truth && run.first->truth) {
    out.set("energy_j", run.last->truth->energy_j - run.first->truth->energy_j);
  } else if (run.lists_truth()) {
    out.set_missing("energy_j", "no ground truth at the run's first or last tick");
  }
}

// What went wrong on the way, from telemetry alone (so that it works on a real robot too), and the
// firmware's own counts of commands it clamped or refused.
class HealthFamily {
 public:
  void add(const TickRecord& t) {
    watchdog_ticks_ += t.telemetry.watchdog_tripped ? 1 : 0;
    bool stuck = false;
    for (int i = 0; i < 3; ++i) {
      stuck = stuck || (std::abs(t.telemetry.pwm[i]) >= kUnresponsivePwm &&
                        t.telemetry.measured_rad_s[i] == 0.0);
    }
    unresponsive_ticks_ += stuck ? 1 : 0;
    // Running 16-bit counts: the difference of each tick from the last, modulo 2^16, so that a
    // count that wraps over a long run is still counted whole.
    if (seen_) {
      clamped_ += static_cast<std::uint16_t>(t.telemetry.commands_clamped - last_clamped_);
      rejected_ += static_cast<std::uint16_t>(t.telemetry.commands_rejected - last_rejected_);
    }
    seen_ = true;
    last_clamped_ = t.telemetry.commands_clamped;
    last_rejected_ = t.telemetry.commands_rejected;
  }

  void put(const CaseRun& counters, const RunSoFar& run, const Why& why, Metrics& out) const {
    out.set("link.telemetry_stale", static_cast<double>(counters.telemetry_stale));
    out.set("link.telemetry_gaps", static_cast<double>(counters.telemetry_gaps));
    const double period = run.info.period_s;
    out.set("health.watchdog_s", static_cast<double>(watchdog_ticks_) * period);
    out.set("health.unresponsive_wheel_s", static_cast<double>(unresponsive_ticks_) * period);
    if (!seen_) {
      out.set_missing("firmware.commands_clamped", why.no_ticks);
      out.set_missing("firmware.commands_rejected", why.no_ticks);
      return;
    }
    out.set("firmware.commands_clamped", static_cast<double>(clamped_));
    out.set("firmware.commands_rejected", static_cast<double>(rejected_));
  }

 private:
  std::int64_t watchdog_ticks_ = 0;
  std::int64_t unresponsive_ticks_ = 0;
  bool seen_ = false;
  std::uint16_t last_clamped_ = 0;
  std::uint16_t last_rejected_ = 0;
  std::int64_t clamped_ = 0;
  std::int64_t rejected_ = 0;
};

// Walls and obstacles (simulated robots): how long the chassis touched them and how hard. A robot
// driven into a wall keeps its odometry running on while it stands still; this says so.
class ContactFamily {
 public:
  void add(const TickRecord& t) {
    if (!t.truth) {
      return;
    }
    if (!first_impulse_) {
      first_impulse_ = t.truth->contact_impulse_n_s;
    }
    last_impulse_ = t.truth->contact_impulse_n_s;
    ticks_ += t.truth->contact ? 1 : 0;
  }

  void put(const RunSoFar& run, const Why& why, Metrics& out) const {
    if (!run.lists_truth()) {
      return;  // a real robot: no one knows
    }
    if (!first_impulse_) {
      out.set_missing("contact.time_s", why.no_truth);
      out.set_missing("contact.impulse_n_s", why.no_truth);
      return;
    }
    out.set("contact.time_s", static_cast<double>(ticks_) * run.info.period_s);
    out.set("contact.impulse_n_s", last_impulse_ - *first_impulse_);
  }

 private:
  std::optional<double> first_impulse_;
  double last_impulse_ = 0.0;
  std::int64_t ticks_ = 0;
};

// The kicks the robot's firmware fired (its telemetry's running count), where a segment asks for
// one: a scenario without kicks lists no such metric.
class KickFamily {
 public:
  void add(const TickRecord& t) {
    if (!first_) {
      first_ = t.telemetry.kicks;
    }
    last_ = t.telemetry.kicks;
  }

  void put(const Why& why, Metrics& out) const {
    if (!first_) {
      out.set_missing("kicks", why.no_ticks);
      return;
    }
    out.set("kicks", static_cast<double>(static_cast<std::uint16_t>(last_ - *first_)));
  }

 private:
  std::optional<std::uint16_t> first_;
  std::uint16_t last_ = 0;
};

// Step response and reactivity of one wheel over the first segment: keeps that segment's samples.
class StepFamily {
 public:
  explicit StepFamily(const StepResponseSpec& spec)
      : spec_(spec), w_(static_cast<std::size_t>(spec.wheel - 1)) {}

  void begin_span(const RunSoFar& run) {
    if (begun_) {
      return;
    }
    begun_ = true;
    inside_ = run.last.has_value();  // no tick before it: no time of the command, no samples
    t0_ = inside_ ? run.last->t_s : 0.0;  // the command went out after this tick
  }

  void add(const TickRecord& r) {
    if (!inside_) {
      return;
    }
    if (t_.empty()) {
      setpoint_ = r.telemetry.setpoint_rad_s[w_];
    }
    t_.push_back(r.t_s - t0_);
    measured_.push_back(r.telemetry.measured_rad_s[w_]);
    if (r.truth) {
      truth_.push_back(r.truth->wheel_speed_rad_s[w_]);
    }
  }

  void end_span() { inside_ = false; }

  void put(const RunSoFar& run, const Why& why, Metrics& out) const {
    const std::string wheel = "wheel " + std::to_string(spec_.wheel);
    if (run.ticks == 0) {
      put_missing(run, why.no_ticks, out);
      return;
    }
    if (t_.empty()) {
      put_missing(run, "the first segment has no tick" + why.early, out);
      return;
    }
    if (setpoint_ == 0.0) {
      put_missing(run, wheel + "'s setpoint is 0 at the first segment's first tick", out);
      return;
    }
    const auto put_response = [&out, &why, &wheel](const std::string& prefix,
                                                   const StepResponse& s) {
      out.set(prefix + ".rise_time_s", s.rise_time_s,
              wheel + " never reached 90 % of its setpoint in the first segment" + why.early);
      out.set(prefix + ".overshoot_pct", s.overshoot_pct);
      out.set(prefix + ".settling_time_s", s.settling_time_s,
              wheel + " is outside the settling band at the first segment's last tick" + why.early);
      out.set(prefix + ".steady_state_error_rad_s", s.steady_state_error);
    };
    put_response("step.measured", step_response(t_, measured_, setpoint_, spec_.settle_band_pct));
    if (truth_.size() == t_.size()) {
      put_response("step.true", step_response(t_, truth_, setpoint_, spec_.settle_band_pct));
    } else if (run.lists_truth()) {
      set_all_missing(out, "step.true", kResponseNames,
                      "no ground truth at some ticks of the first segment");
    }
    out.set("step.setpoint_rad_s", setpoint_);
    out.set("step.settle_band_pct", spec_.settle_band_pct);
    // Reactivity (paper section 3.4): from the command to the first measured count and to 90 %.
    const double sign = setpoint_ > 0 ? 1.0 : -1.0;
    double first_response = NAN;
    for (std::size_t k = 0; k < measured_.size(); ++k) {
      if (sign * measured_[k] > 0.0) {
        first_response = t_[k];
        break;
      }
    }
    out.set("reactivity.first_response_s", first_response,
            wheel + "'s encoder saw no motion in the setpoint's direction in the first segment" +
                why.early);
    std::vector<double> mirrored(measured_.size());
    std::transform(measured_.begin(), measured_.end(), mirrored.begin(),
                   [sign](double v) { return sign * v; });
    out.set("reactivity.to_90pct_s", first_crossing(t_, mirrored, 0.9 * std::abs(setpoint_)),
            wheel + "'s measured speed never reached 90 % of its setpoint in the first segment" +
                why.early);
  }

 private:
  static constexpr std::array<const char*, 4> kResponseNames = {
      ".rise_time_s", ".overshoot_pct", ".settling_time_s", ".steady_state_error_rad_s"};

  void put_missing(const RunSoFar& run, const std::string& reason, Metrics& out) const {
    set_all_missing(out, "step.measured", kResponseNames, reason);
    if (run.lists_truth()) {
      set_all_missing(out, "step.true", kResponseNames, reason);
    }
    out.set_missing("step.setpoint_rad_s", reason);
    out.set("step.settle_band_pct", spec_.settle_band_pct);
    out.set_missing("reactivity.first_response_s", reason);
    out.set_missing("reactivity.to_90pct_s", reason);
  }

  StepResponseSpec spec_;
  std::size_t w_;
  bool begun_ = false;
  bool inside_ = false;
  double t0_ = 0.0;
  double setpoint_ = 0.0;
  std::vector<double> t_;
  std::vector<double> measured_;
  std::vector<double> truth_;
};

// Each cycle's start (the tick before its first segment) and end (its last tick): two poses per
// cycle, and from them the distance between them (cycle_error) and the displacement itself with
// its centroid over the cycles (return_error).
class CycleFamily {
 public:
  CycleFamily(bool distances, bool returns) : distances_(distances), returns_(returns) {}

  void begin_span(const RunSoFar& run, int cycle, int segment) {
    segment_ = segment;
    if (open_ && open_->cycle == cycle) {
      return;
    }
    close_open();
    if (run.last) {
      open_ = Open{cycle, mark_of(*run.last), mark_of(*run.last), false};
    }
  }

  void add(const RunSoFar& run, const TickRecord& r) {
    if (open_ && run.in_span) {
      open_->end = mark_of(r);
      open_->has_tick = true;
    }
  }

  // The segment begun last is over: when it is the sequence's last, its cycle ran to its end.
  void end_span(const RunSoFar& run) {
    if (open_ && segment_ + 1 == static_cast<int>(run.sequence.size())) {
      open_->finished = true;
    }
  }

  void put(const RunSoFar& run, const Why& why, Metrics& out) const {
    std::vector<Open> cycles = closed_;
    if (counts(open_)) {
      cycles.push_back(*open_);  // the last cycle, if it ran to its end
    }
    const bool cut_off = open_ && open_->has_tick && !open_->finished;
    const std::string none = run.ticks == 0 ? why.no_ticks : "no cycle ran to its end" + why.early;
    // Odometry poses, and the truth where both ends have it.
    std::vector<std::pair<Pose2, Pose2>> odometry;
    std::vector<std::pair<Pose2, Pose2>> truth;
    for (const Open& c : cycles) {
      odometry.emplace_back(c.start.odometry, c.end.odometry);
      if (c.start.truth && c.end.truth) {
        truth.emplace_back(*c.start.truth, *c.end.truth);
      }
    }
    const std::string no_truth = odometry.empty() ? none : "no ground truth at a cycle's start or end";
    if (distances_) {
      if (cut_off) {
        // An interrupted or lost run's last cycle ended early: its "error" is where the robot was
        // stopped, not where a cycle left it, and is not counted.
        out.set("cycle_error.cycles_cut_off", 1.0);
      }
      put_distances("cycle_error.odometry", odometry, none, out);
      if (run.lists_truth()) {
        put_distances("cycle_error.true", truth, no_truth, out);
      }
    }
    if (returns_) {
      if (cut_off) {
        out.set("return_error.cycles_cut_off", 1.0);
      }
      put_returns("return_error.odometry", odometry, none, out);
      if (run.lists_truth()) {
        put_returns("return_error.true", truth, no_truth, out);
      }
    }
  }

 private:
  struct Mark {
    Pose2 odometry;
    std::optional<Pose2> truth;
  };
  struct Open {
    int cycle = 0;
    Mark start;
    Mark end;
    bool has_tick = false;  // a cycle the run ended in before its first tick is no cycle
    bool finished = false;  // its last segment ended (not cut off by a lost or interrupted run)
  };

  static Mark mark_of(const TickRecord& r) {
    return {r.odometry, r.truth ? std::optional<Pose2>(r.truth->X_WB) : std::nullopt};
  }

  // A cycle that had a tick and ran to its end.
  static bool counts(const std::optional<Open>& c) { return c && c->has_tick && c->finished; }

  // Ends the open cycle: it joins the closed ones if it counts.
  void close_open() {
    if (counts(open_)) {
      closed_.push_back(*open_);
    }
    open_.reset();
  }

  static void put_distances(const std::string& prefix, const std::vector<std::pair<Pose2, Pose2>>& ends,
                            const std::string& none, Metrics& out) {
    if (ends.empty()) {
      static constexpr std::array<const char*, 4> kNames = {".mean_cm", ".sd_cm", ".max_cm",
                                                           ".min_cm"};
      set_all_missing(out, prefix, kNames, none);
      return;
    }
    std::vector<double> cm;
    for (const auto& [start, end] : ends) {
      cm.push_back(100.0 * distance(start, end));
    }
    out.set(prefix + ".mean_cm", mean(cm));
    out.set(prefix + ".sd_cm", sd(cm), "one cycle: no spread");
    out.set(prefix + ".max_cm", *std::max_element(cm.begin(), cm.end()));
    out.set(prefix + ".min_cm", *std::min_element(cm.begin(), cm.end()));
    out.series.emplace_back(prefix + ".per_cycle_cm", cm);
  }

  // The end minus the start of each cycle, world frame (the heading not wrapped: whole turns
  // count), and the centroid of the displacements (UMBmark's centre of gravity of the return errors).
  static void put_returns(const std::string& prefix, const std::vector<std::pair<Pose2, Pose2>>& ends,
                          const std::string& none, Metrics& out) {
    if (ends.empty()) {
      static constexpr std::array<const char*, 5> kNames = {".centroid_x_cm", ".centroid_y_cm", ".centroid_cm",
                                                           ".max_cm", ".mean_dtheta_deg"};
      set_all_missing(out, prefix, kNames, none);
      return;
    }
    std::vector<double> dx;
    std::vector<double> dy;
    std::vector<double> dtheta;
    std::vector<double> cm;
    for (const auto& [start, end] : ends) {
      dx.push_back(100.0 * (end.x - start.x));
      dy.push_back(100.0 * (end.y - start.y));
      dtheta.push_back(rad_to_deg(end.theta - start.theta));
      cm.push_back(std::hypot(dx.back(), dy.back()));
    }
    out.set(prefix + ".centroid_x_cm", mean(dx));
    out.set(prefix + ".centroid_y_cm", mean(dy));
    out.set(prefix + ".centroid_cm", std::hypot(mean(dx), mean(dy)));
    out.set(prefix + ".max_cm", *std::max_element(cm.begin(), cm.end()));
    out.set(prefix + ".mean_dtheta_deg", mean(dtheta));
    out.series.emplace_back(prefix + ".per_cycle_dx_cm", dx);
    out.series.emplace_back(prefix + ".per_cycle_dy_cm", dy);
    out.series.emplace_back(prefix + ".per_cycle_dtheta_deg", dtheta);
  }

  bool distances_;
  bool returns_;
  std::optional<Open> open_;
  int segment_ = 0;  // of the span begun last
  std::vector<Open> closed_;
};

// The first tick of the run at which a pose source (odometry or ground truth) has reached a
// condition on its displacement from the run's first tick.
struct FirstReach {
  bool watching = false;
  Pose2 p0;
  std::optional<Pose2> at;  // the pose at that tick
  double t_s = NAN;

  template <typename Reached>
  void see(const Pose2& p, double time_s, Reached reached) {
    if (watching && !at && reached(p0, p)) {
      at = p;
      t_s = time_s;
    }
  }
};

// The direction of travel of the first moving segment, and a reach watched on the odometry and on
// ground truth from the run's first tick: the common part of drift and direction.
class TrajectoryWatch {
 public:
  explicit TrajectoryWatch(const RunSoFar& run) : moving_(first_moving(run.sequence)) {}

  // The run's first tick: the start of every displacement, and its heading that of the command.
  void start(const RunSoFar& run, const TickRecord& r) {
    if (moving_ == nullptr) {
      return;
    }
    commanded_ = commanded_direction(run.info, *moving_, r.odometry.theta);
    odometry_ = {true, r.odometry, std::nullopt, NAN};
    if (r.truth) {
      truth_ = {true, r.truth->X_WB, std::nullopt, NAN};
    }
  }

  template <typename Reached>
  void see(const TickRecord& r, Reached reached) {
    odometry_.see(r.odometry, r.t_s, reached);
    if (r.truth) {
      truth_.see(r.truth->X_WB, r.t_s, reached);
    }
  }

  // Why nothing can be measured at all; empty when something can.
  [[nodiscard]] std::string unmeasurable(const RunSoFar& run, const Why& why) const {
    if (moving_ == nullptr) {
      return "the sequence has no moving segment";
    }
    return run.ticks == 0 ? why.no_ticks : std::string();
  }

  [[nodiscard]] double commanded() const { return commanded_; }
  [[nodiscard]] const FirstReach& odometry() const { return odometry_; }
  [[nodiscard]] const FirstReach& truth() const { return truth_; }

 private:
  const Segment* moving_;
  double commanded_ = NAN;
  FirstReach odometry_;
  FirstReach truth_;
};

// Lateral offset and heading change where the distance along the direction of travel first
// reaches at_distance_m.
class DriftFamily {
 public:
  DriftFamily(const RunSoFar& run, const DriftSpec& spec) : spec_(spec), watch_(run) {}

  void add(const RunSoFar& run, const TickRecord& r) {
    if (run.ticks == 0) {
      watch_.start(run, r);
      ux_ = std::cos(watch_.commanded());
      uy_ = std::sin(watch_.commanded());
    }
    const double target = spec_.at_distance_m;
    watch_.see(r, [this, target](const Pose2& p0, const Pose2& p) {
      return (p.x - p0.x) * ux_ + (p.y - p0.y) * uy_ >= target;
    });
  }

  void put(const RunSoFar& run, const Why& why, Metrics& out) const {
    if (const std::string none = watch_.unmeasurable(run, why); !none.empty()) {
      out.set_missing("drift.direction_deg", none);
      out.set("drift.at_distance_m", spec_.at_distance_m);
      set_all_missing(out, "drift.odometry", kNames, none);
      if (run.lists_truth()) {
        set_all_missing(out, "drift.true", kNames, none);
      }
      return;
    }
    out.set("drift.direction_deg", rad_to_deg(watch_.commanded()));
    out.set("drift.at_distance_m", spec_.at_distance_m);
    const std::string never = "the robot never went " + format_value(spec_.at_distance_m) +
                              " m along the direction of travel" + why.early;
    put_one("drift.odometry", watch_.odometry(), never, out);
    if (run.has_truth()) {
      put_one("drift.true", watch_.truth(), never, out);
    } else if (run.lists_truth()) {
      set_all_missing(out, "drift.true", kNames, why.no_truth);
    }
  }

 private:
  static constexpr std::array<const char*, 3> kNames = {".lateral_m", ".heading_change_deg",
                                                       ".time_s"};

  void put_one(const std::string& prefix, const FirstReach& reach, const std::string& never,
               Metrics& out) const {
    if (!reach.at) {
      set_all_missing(out, prefix, kNames, never);
      return;
    }
    const Pose2& p = *reach.at;
    const Pose2& p0 = reach.p0;
    // Lateral: positive to the left of the direction of travel.
    out.set(prefix + ".lateral_m", -(p.x - p0.x) * uy_ + (p.y - p0.y) * ux_);
    out.set(prefix + ".heading_change_deg", rad_to_deg(p.theta - p0.theta));
    out.set(prefix + ".time_s", reach.t_s);
  }

  DriftSpec spec_;
  TrajectoryWatch watch_;
  double ux_ = NAN;
  double uy_ = NAN;
};

// The actual direction of travel where world x has first moved at_x_m from the start.
class DirectionFamily {
 public:
  DirectionFamily(const RunSoFar& run, const DirectionSpec& spec) : spec_(spec), watch_(run) {}

  void add(const RunSoFar& run, const TickRecord& r) {
    if (run.ticks == 0) {
      watch_.start(run, r);
    }
    const double at_x = spec_.at_x_m;
    watch_.see(r, [at_x](const Pose2& p0, const Pose2& p) {
      const double dx = p.x - p0.x;
      return (at_x >= 0 && dx >= at_x) || (at_x < 0 && dx <= at_x);
    });
  }

  void put(const RunSoFar& run, const Why& why, Metrics& out) const {
    if (const std::string none = watch_.unmeasurable(run, why); !none.empty()) {
      out.set_missing("direction.commanded_deg", none);
      set_all_missing(out, "direction.odometry", kNames, none);
      if (run.lists_truth()) {
        set_all_missing(out, "direction.true", kNames, none);
      }
      return;
    }
    out.set("direction.commanded_deg", rad_to_deg(watch_.commanded()));
    const std::string never = "the robot's world x never moved " + format_value(spec_.at_x_m) +
                              " m from the start" + why.early;
    put_one("direction.odometry", watch_.odometry(), never, out);
    if (run.has_truth()) {
      put_one("direction.true", watch_.truth(), never, out);
    } else if (run.lists_truth()) {
      set_all_missing(out, "direction.true", kNames, why.no_truth);
    }
  }

 private:
  static constexpr std::array<const char*, 6> kNames = {
      ".direction_deg", ".angle_error_deg", ".x_m", ".y_m", ".drift_m", ".distance_m"};

  void put_one(const std::string& prefix, const FirstReach& reach, const std::string& never,
               Metrics& out) const {
    if (!reach.at) {
      set_all_missing(out, prefix, kNames, never);
      return;
    }
    const double commanded = watch_.commanded();
    const double dx = reach.at->x - reach.p0.x;
    const double dy = reach.at->y - reach.p0.y;
    const double actual = std::atan2(dy, dx);
    out.set(prefix + ".direction_deg", rad_to_deg(actual));
    out.set(prefix + ".angle_error_deg", rad_to_deg(actual - commanded));
    out.set(prefix + ".x_m", dx);
    out.set(prefix + ".y_m", dy);
    out.set(prefix + ".drift_m", dy - dx * std::tan(commanded));
    out.set(prefix + ".distance_m", std::hypot(dx, dy));
  }

  DirectionSpec spec_;
  TrajectoryWatch watch_;
};

// Top speed (mean over the last 20 % of the first moving segment) and acceleration to it, defined
// as 0.9 v_top / t_90 (t_90: first time the speed reaches 90 % of v_top after the command). Keeps
// that segment's speeds, and the odometry of the last ticks for its 5-tick speed window, which
// reaches back before the segment's first tick.
class LimitsFamily {
 public:
  void begin_span(const RunSoFar& run, int segment) {
    const auto j = static_cast<std::size_t>(segment);
    if (chosen_ || j >= run.sequence.size() || run.sequence[j].command == CommandKind::kStop) {
      return;
    }
    chosen_ = true;
    inside_ = run.last.has_value();  // no tick before it: no time of the command, no samples
    t0_ = inside_ ? run.last->t_s : 0.0;
  }

  void add(const RunSoFar& run, const TickRecord& r) {
    const std::size_t k = run.ticks;
    window_[k % window_.size()] = r.odometry;
    if (!inside_) {
      return;
    }
    const double t = r.t_s - t0_;
    // Odometry: displacement between ticks over a 5-tick window (one count is coarse).
    const std::size_t a = k >= kSpeedWindowTicks ? k - kSpeedWindowTicks : 0;
    const Pose2& p = r.odometry;
    const Pose2& q = window_[a % window_.size()];
    const double dt = static_cast<double>(k - a) * run.info.period_s;
    odometry_.push(t, std::hypot(p.x - q.x, p.y - q.y) / dt, (p.theta - q.theta) / dt);
    if (run.has_truth()) {
      if (r.truth) {
        const Twist2& v = r.truth->twist_B;
        truth_.push(t, std::hypot(v.vx, v.vy), v.omega);
      } else {
        truth_complete_ = false;
      }
    }
  }

  void end_span() { inside_ = false; }

  void put(const RunSoFar& run, const Why& why, Metrics& out) const {
    std::string none;
    if (run.ticks == 0) {
      none = why.no_ticks;
    } else if (!chosen_) {
      none = "no moving segment ran" + why.early;
    } else if (odometry_.t.size() < kMinLimitTicks) {
      none = "the first moving segment has fewer than " + std::to_string(kMinLimitTicks) +
             " ticks" + why.early;
    }
    if (!none.empty()) {
      if (run.lists_truth()) {
        set_all_missing(out, "limits.true", kNames, none);
      }
      set_all_missing(out, "limits.odometry", kNames, none);
      return;
    }
    if (run.has_truth() && truth_complete_) {
      measure("limits.true", truth_, out);
    } else if (run.lists_truth()) {
      set_all_missing(out, "limits.true", kNames,
                      run.has_truth() ? "no ground truth at some ticks of the first moving segment"
                                      : why.no_truth);
    }
    measure("limits.odometry", odometry_, out);
  }

 private:
  static constexpr std::array<const char*, 4> kNames = {
      ".linear_speed_mps", ".angular_speed_rad_s", ".linear_accel_mps2", ".angular_accel_rad_s2"};

  struct Samples {
    std::vector<double> t;
    std::vector<double> linear;
    std::vector<double> angular;  // |omega|
    void push(double t_s, double v, double w) {
      t.push_back(t_s);
      linear.push_back(v);
      angular.push_back(std::abs(w));
    }
  };

  static void measure(const std::string& prefix, const Samples& s, Metrics& out) {
    const double v_top = tail_mean(s.linear);
    const double w_top = tail_mean(s.angular);
    out.set(prefix + ".linear_speed_mps", v_top);
    out.set(prefix + ".angular_speed_rad_s", w_top);
    const double t90_v = first_crossing(s.t, s.linear, 0.9 * v_top);
    const double t90_w = first_crossing(s.t, s.angular, 0.9 * w_top);
    out.set(prefix + ".linear_accel_mps2", 0.9 * v_top / t90_v,
            "the speed never reached 90 % of its top speed");
    out.set(prefix + ".angular_accel_rad_s2", 0.9 * w_top / t90_w,
            "the turn rate never reached 90 % of its top rate");
  }

  bool chosen_ = false;
  bool inside_ = false;
  bool truth_complete_ = true;
  double t0_ = 0.0;
  std::array<Pose2, kSpeedWindowTicks + 1> window_{};  // odometry of the last ticks, by index
  Samples odometry_;
  Samples truth_;
};

// How a motion segment's pose followed its reference (docs/metrics.md, "Tracking"): the truth's
// (where simulated) and the estimate's distance to the reference path, heading error, and where
// each segment ended. Keeps the positions of the motion segment in progress.
class TrackingFamily {
 public:
  void begin_span(const RunSoFar& run, int segment) {
    const Segment& seg = run.sequence[static_cast<std::size_t>(segment)];
    inside_ = is_motion(seg.command);
    kind_ = seg.command;
    span_ = {};
    if (inside_) {
      ++segments_;
      t0_ = run.last ? run.last->t_s : 0.0;
      window_ticks_ = static_cast<std::size_t>(std::ceil(kPathWindowS / run.info.period_s));
    }
  }

  void add(const TickRecord& r) {
    if (!inside_ || !r.motion) {
      return;
    }
    const MotionSample& m = *r.motion;
    if (span_.reference.empty()) {
      plan_time_s_ += m.plan_time_s;
      span_.start = m.reference;
    }
    span_.reference.push_back({m.reference.x, m.reference.y});
    span_.estimate.push_back(m.estimate);
    if (r.truth) {
      span_.truth.push_back(r.truth->X_WB);
    } else {
      truth_complete_ = false;
    }
    span_.reference_theta.push_back(m.reference.theta);
    span_.last = m;
    span_.t_end = r.t_s;
    pwm_limit_ticks_ += m.at_pwm_limit ? 1 : 0;
  }

  void end_span() {
    if (!inside_) {
      return;
    }
    inside_ = false;
    if (span_.reference.empty()) {
      return;
    }
    time_s_ += span_.t_end - t0_;
    replans_ += span_.last.replans;
    measure(span_.estimate, estimate_);
    if (span_.truth.size() == span_.reference.size()) {
      measure(span_.truth, truth_);
    }
    if (kind_ == CommandKind::kIntercept) {
      ++intercepts_;
      intercept_time_s_ += span_.t_end - t0_;
    }
  }

  void put(const RunSoFar& run, const Why& why, Metrics& out) const {
    const std::string none = run.ticks == 0 ? why.no_ticks : "no motion segment had a tick" + why.early;
    if (estimate_.samples == 0) {
      if (run.lists_truth()) {
        put_errors("tracking.", truth_, none, out);
      }
      put_errors("tracking.estimate.", estimate_, none, out);
      if (segments_ == 0) {
        // The run ended before its first motion segment (or never started: what metric_names()
        // lists): every name the segments would have given, with no number.
        if (run.lists_truth()) {
          out.set("tracking.overshoot_m", NAN, none);
        }
        for (const char* name : {"tracking.time_s", "tracking.plan_time_s", "tracking.pwm_limit_time_s",
                                 "tracking.replans"}) {
          out.set(name, NAN, none);
        }
        for (const Segment& seg : run.sequence) {
          if (seg.command == CommandKind::kIntercept) {
            out.set("tracking.intercept_time_s", NAN, none);
            break;
          }
        }
      }
      return;
    }
    if (run.lists_truth()) {
      put_errors("tracking.", truth_, truth_complete_ ? std::string() : why.no_truth, out);
      out.set("tracking.overshoot_m", truth_.gotos > 0 ? truth_.overshoot_m : NAN,
              truth_.gotos > 0 ? why.no_truth : "no goto segment");
    }
    put_errors("tracking.estimate.", estimate_, {}, out);
    out.set("tracking.time_s", time_s_);
    out.set("tracking.plan_time_s", plan_time_s_, "a motion segment had no plan (an intercept with no meeting point)");
    out.set("tracking.pwm_limit_time_s", static_cast<double>(pwm_limit_ticks_) * run.info.period_s);
    out.set("tracking.replans", replans_);
    if (intercepts_ > 0) {
      out.set("tracking.intercept_time_s", intercept_time_s_);
    }
  }

 private:
  struct Span {
    Pose2 start;
    std::vector<PathPoint> reference;
    std::vector<double> reference_theta;
    std::vector<Pose2> estimate;
    std::vector<Pose2> truth;
    MotionSample last;
    double t_end = 0.0;
  };

  struct Errors {
    std::size_t samples = 0;
    double sum_sq_displacement = 0.0;
    double max_displacement_m = 0.0;
    double sum_sq_heading = 0.0;
    double final_position_m = 0.0;
    double final_heading_rad = 0.0;
    double overshoot_m = 0.0;
    int gotos = 0;
    int headed = 0;  // segments with a goal heading (an intercept's end is its target, no heading)
  };

  void measure(const std::vector<Pose2>& poses, Errors& e) const {
    const PolylineDistance to_path(span_.reference);
    const std::size_t last = span_.reference.size() - 1;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      // The reference's path within kPathWindowS either side of the tick.
      const std::size_t first = k > window_ticks_ ? k - window_ticks_ : 0;
      const double d = to_path(poses[k].x, poses[k].y, k, first, std::min(last, k + window_ticks_));
      e.sum_sq_displacement += d * d;
      e.max_displacement_m = std::max(e.max_displacement_m, d);
      const double h = wrap_angle(poses[k].theta - span_.reference_theta[k]);
      e.sum_sq_heading += h * h;
    }
    e.samples += poses.size();
    const Pose2& end = poses.back();
    const MotionSample& m = span_.last;
    const double position = m.target ? std::hypot(end.x - (*m.target)[0], end.y - (*m.target)[1])
                                     : std::hypot(end.x - m.goal.x, end.y - m.goal.y);
    e.final_position_m = std::max(e.final_position_m, position);
    if (!m.target) {
      e.final_heading_rad = std::max(e.final_heading_rad, std::abs(wrap_angle(end.theta - m.goal.theta)));
      ++e.headed;
    }
    if (kind_ == CommandKind::kGoto) {
      ++e.gotos;
      const double ux = m.goal.x - span_.start.x;
      const double uy = m.goal.y - span_.start.y;
      const double len = std::hypot(ux, uy);
      if (len > 0.0) {
        for (const Pose2& p : poses) {
          e.overshoot_m = std::max(e.overshoot_m, ((p.x - m.goal.x) * ux + (p.y - m.goal.y) * uy) / len);
        }
      }
    }
  }

  static void put_errors(const std::string& prefix, const Errors& e, const std::string& missing, Metrics& out) {
    if (e.samples == 0 || !missing.empty()) {
      for (const char* name : {"rms_displacement_m", "max_displacement_m", "rms_heading_error_deg",
                               "final_position_error_m", "final_heading_error_deg"}) {
        out.set_missing(prefix + name, missing);
      }
      return;
    }
    const auto n = static_cast<double>(e.samples);
    out.set(prefix + "rms_displacement_m", std::sqrt(e.sum_sq_displacement / n));
    out.set(prefix + "max_displacement_m", e.max_displacement_m);
    out.set(prefix + "rms_heading_error_deg", rad_to_deg(std::sqrt(e.sum_sq_heading / n)));
    out.set(prefix + "final_position_error_m", e.final_position_m);
    out.set(prefix + "final_heading_error_deg", e.headed > 0 ? rad_to_deg(e.final_heading_rad) : NAN,
            "no motion segment with a goal heading (an intercept ends on its target, in position only)");
  }

  // A pose's distance is to the reference's path within this long either side of its tick: the whole
  // path of a segment up to twice as long (every shipped one), and on a long one (a circle's
  // thousand laps) the laps about it, so a segment's cost grows with its length, not its square.
  static constexpr double kPathWindowS = 60.0;

  bool inside_ = false;
  CommandKind kind_ = CommandKind::kStop;
  std::size_t window_ticks_ = 0;
  Span span_;
  double t0_ = 0.0;
  int segments_ = 0;
  int intercepts_ = 0;
  double intercept_time_s_ = 0.0;
  double time_s_ = 0.0;
  double plan_time_s_ = 0.0;
  int replans_ = 0;
  std::int64_t pwm_limit_ticks_ = 0;
  bool truth_complete_ = true;
  Errors estimate_;
  Errors truth_;
};

}  // namespace

StepResponse step_response(std::span<const double> t, std::span<const double> y_in,
                           double setpoint, double band_pct) {
  StepResponse out;
  if (t.size() != y_in.size() || t.empty() || setpoint == 0.0) {
    return out;
  }
  const double sign = setpoint > 0 ? 1.0 : -1.0;
  const double sp = std::abs(setpoint);
  std::vector<double> y(y_in.size());
  std::transform(y_in.begin(), y_in.end(), y.begin(), [sign](double v) { return sign * v; });
  out.rise_time_s = first_crossing(t, y, 0.9 * sp) - first_crossing(t, y, 0.1 * sp);
  out.overshoot_pct = std::max(0.0, (*std::max_element(y.begin(), y.end()) - sp) / sp * 100.0);
  const double band = band_pct / 100.0 * sp;
  std::size_t last_outside = y.size();
  for (std::size_t k = y.size(); k-- > 0;) {
    if (std::abs(y[k] - sp) > band) {
      last_outside = k;
      break;
    }
  }
  if (last_outside == y.size()) {
    out.settling_time_s = t[0];
  } else if (last_outside + 1 < y.size()) {
    out.settling_time_s = t[last_outside + 1];
  }
  const double final_value = tail_mean(y);
  out.final_value = sign * final_value;
  out.steady_state_error = sign * (final_value - sp);
  return out;
}

void Metrics::set(std::string name, double value) {
  set(std::move(name), value, {});
}

void Metrics::set(std::string name, double value, std::string reason_if_nan) {
  if (std::isinf(value)) {
    value = NAN;
    reason_if_nan = "not finite: the run's telemetry or ground truth held a non-finite value";
  } else if (std::isnan(value) && reason_if_nan.empty()) {
    reason_if_nan =
        "not a number: a measure that could not be taken, or a non-finite value in the run's "
        "telemetry or ground truth";
  }
  if (std::isnan(value)) {
    reasons.emplace_back(name, std::move(reason_if_nan));
  }
  values.emplace_back(std::move(name), value);
}

void Metrics::set_missing(std::string name, std::string reason) {
  set(std::move(name), NAN, std::move(reason));
}

double Metrics::get(const std::string& name) const {
  for (const auto& [key, value] : values) {
    if (key == name) {
      return value;
    }
  }
  return NAN;
}

std::string Metrics::reason(const std::string& name) const {
  for (const auto& [key, why] : reasons) {
    if (key == name) {
      return why;
    }
  }
  return {};
}

struct MetricsAccumulator::Impl {
  Impl(const Scenario& scenario, const link::RobotInfo& info, std::vector<Segment> sequence)
      : run{scenario.metrics, info, std::move(sequence), 0, std::nullopt, std::nullopt, false} {
    const MetricsSpec& spec = run.spec;
    if (spec.step_response) {
      step.emplace(*spec.step_response);
    }
    if (spec.cycle_error || spec.return_error) {
      cycle.emplace(spec.cycle_error, spec.return_error);
    }
    if (spec.drift) {
      drift.emplace(run, *spec.drift);
    }
    if (spec.direction) {
      direction.emplace(run, *spec.direction);
    }
    if (spec.speed_limits) {
      limits.emplace();
    }
    for (const Segment& seg : run.sequence) {
      if (is_motion(seg.command) && !tracking) {
        tracking.emplace();
      }
      if (seg.kick && !kick) {
        kick.emplace();
      }
    }
  }

  RunSoFar run;
  HealthFamily health;
  ContactFamily contact;
  std::optional<StepFamily> step;
  std::optional<CycleFamily> cycle;
  std::optional<DriftFamily> drift;
  std::optional<DirectionFamily> direction;
  std::optional<LimitsFamily> limits;
  std::optional<TrackingFamily> tracking;
  std::optional<KickFamily> kick;
  int timed_out = 0;
};

MetricsAccumulator::MetricsAccumulator(const Scenario& scenario, const link::RobotInfo& info,
                                       std::vector<Segment> sequence)
    : impl_(std::make_unique<Impl>(scenario, info, std::move(sequence))) {}

MetricsAccumulator::~MetricsAccumulator() = default;
MetricsAccumulator::MetricsAccumulator(MetricsAccumulator&&) noexcept = default;
MetricsAccumulator& MetricsAccumulator::operator=(MetricsAccumulator&&) noexcept = default;

void MetricsAccumulator::begin_span(int cycle, int segment) {
  Impl& m = *impl_;
  if (m.step) {
    m.step->begin_span(m.run);
  }
  if (m.cycle) {
    m.cycle->begin_span(m.run, cycle, segment);
  }
  if (m.limits) {
    m.limits->begin_span(m.run, segment);
  }
  if (m.tracking) {
    m.tracking->begin_span(m.run, segment);
  }
  m.run.in_span = true;
}

void MetricsAccumulator::add(const TickRecord& tick) {
  Impl& m = *impl_;
  if (!m.run.first) {
    m.run.first = tick;
  }
  m.health.add(tick);
  m.contact.add(tick);
  if (m.step) {
    m.step->add(tick);
  }
  if (m.cycle) {
    m.cycle->add(m.run, tick);
  }
  if (m.drift) {
    m.drift->add(m.run, tick);
  }
  if (m.direction) {
    m.direction->add(m.run, tick);
  }
  if (m.limits) {
    m.limits->add(m.run, tick);
  }
  if (m.tracking) {
    m.tracking->add(tick);
  }
  if (m.kick) {
    m.kick->add(tick);
  }
  m.run.last = tick;
  ++m.run.ticks;
}

void MetricsAccumulator::end_span(bool timed_out) {
  Impl& m = *impl_;
  if (m.cycle) {
    m.cycle->end_span(m.run);
  }
  if (m.step) {
    m.step->end_span();
  }
  if (m.limits) {
    m.limits->end_span();
  }
  if (m.tracking) {
    m.tracking->end_span();
  }
  m.timed_out += timed_out ? 1 : 0;
  m.run.in_span = false;
}

Metrics MetricsAccumulator::finish(const CaseRun& counters) const {
  const Impl& m = *impl_;
  const std::string ended =
      counters.incomplete_reason.empty() ? std::string() : " (" + counters.incomplete_reason + ")";
  Why why;
  why.no_ticks = "the run has no ticks" + ended;
  why.early = counters.complete ? std::string() : " before the run ended" + ended;
  why.no_truth = m.run.ticks == 0 ? why.no_ticks : "no ground truth at the run's first tick";
  Metrics out;
  put_basics(m.run, why, out);
  m.health.put(counters, m.run, why, out);
  if (m.step) {
    m.step->put(m.run, why, out);
  }
  if (m.cycle) {
    m.cycle->put(m.run, why, out);
  }
  if (m.drift) {
    m.drift->put(m.run, why, out);
  }
  if (m.direction) {
    m.direction->put(m.run, why, out);
  }
  if (m.limits) {
    m.limits->put(m.run, why, out);
  }
  if (m.tracking) {
    m.tracking->put(m.run, why, out);
  }
  out.set("segments_timed_out", m.timed_out);
  m.contact.put(m.run, why, out);
  if (m.kick) {
    m.kick->put(why, out);
  }
  return out;
}

Metrics compute_metrics(const Scenario& scenario, const CaseRun& run) {
  MetricsAccumulator metrics(scenario, run.info, run.sequence);
  replay(run, metrics);
  return metrics.finish(run);
}

}  // namespace omni::bench
