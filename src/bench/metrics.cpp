#include "omni/bench/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace omni::bench {
namespace {

// A wheel driven this hard that the encoder sees standing still has failed (its motor, its encoder
// or its traction): 200 of 255 counts is beyond any PI start-up transient of a free wheel.
constexpr int kUnresponsivePwm = 200;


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

double distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The first segment that commands motion, and its first wheel speed setpoint.
const Segment* first_moving(const std::vector<Segment>& sequence) {
  for (const Segment& s : sequence) {
    if (s.command != CommandKind::kStop) {
      return &s;
    }
  }
  return nullptr;
}

void step_metrics(const Scenario& scenario, const CaseRun& run, Metrics& out) {
  const StepResponseSpec& spec = *scenario.metrics.step_response;
  const int w = spec.wheel - 1;
  if (run.spans.empty()) {
    return;
  }
  const SegmentSpan& span = run.spans.front();
  const TickRecord& at_first = run.ticks[span.first];
  const double setpoint = at_first.telemetry.setpoint_rad_s[w];
  if (setpoint == 0.0) {
    return;
  }
  std::vector<double> t;
  std::vector<double> measured;
  std::vector<double> truth;
  const double t0 = run.ticks[span.first - 1].t_s;  // the command went out after this tick
  for (std::size_t k = span.first; k <= span.last; ++k) {
    const TickRecord& r = run.ticks[k];
    t.push_back(r.t_s - t0);
    measured.push_back(r.telemetry.measured_rad_s[w]);
    if (r.truth) {
      truth.push_back(r.truth->wheel_speed_rad_s[static_cast<std::size_t>(w)]);
    }
  }
  const auto put = [&out](const std::string& prefix, const StepResponse& s) {
    out.set(prefix + ".rise_time_s", s.rise_time_s);
    out.set(prefix + ".overshoot_pct", s.overshoot_pct);
    out.set(prefix + ".settling_time_s", s.settling_time_s);
    out.set(prefix + ".steady_state_error_rad_s", s.steady_state_error);
  };
  put("step.measured", step_response(t, measured, setpoint, spec.settle_band_pct));
  if (truth.size() == t.size()) {
    put("step.true", step_response(t, truth, setpoint, spec.settle_band_pct));
  }
  out.set("step.setpoint_rad_s", setpoint);
  out.set("step.settle_band_pct", spec.settle_band_pct);
  // Reactivity (paper section 3.4): from the command to the first measured count and to 90 %.
  const double sign = setpoint > 0 ? 1.0 : -1.0;
  double first_response = NAN;
  for (std::size_t k = 0; k < measured.size(); ++k) {
    if (sign * measured[k] > 0.0) {
      first_response = t[k];
      break;
    }
  }
  out.set("reactivity.first_response_s", first_response);
  std::vector<double> mirrored(measured.size());
  std::transform(measured.begin(), measured.end(), mirrored.begin(),
                 [sign](double v) { return sign * v; });
  out.set("reactivity.to_90pct_s", first_crossing(t, mirrored, 0.9 * std::abs(setpoint)));
}

void cycle_metrics(const CaseRun& run, Metrics& out) {
  std::vector<double> odo_cm;
  std::vector<double> true_cm;
  for (int cycle = 0;; ++cycle) {
    std::size_t first = 0;
    std::size_t last = 0;
    bool found = false;
    for (const SegmentSpan& s : run.spans) {
      if (s.cycle == cycle) {
        if (!found) {
          first = s.first;
          found = true;
        }
        last = s.last;
      }
    }
    if (!found) {
      break;
    }
    const TickRecord& start = run.ticks[first - 1];
    const TickRecord& end = run.ticks[last];
    odo_cm.push_back(100.0 * distance(start.odometry, end.odometry));
    if (start.truth && end.truth) {
      true_cm.push_back(100.0 * distance(start.truth->X_WB, end.truth->X_WB));
    }
  }
  const auto put = [&out](const std::string& prefix, const std::vector<double>& cm) {
    if (cm.empty()) {
      return;
    }
    out.set(prefix + ".mean_cm", mean(cm));
    out.set(prefix + ".sd_cm", sd(cm));
    out.set(prefix + ".max_cm", *std::max_element(cm.begin(), cm.end()));
    out.set(prefix + ".min_cm", *std::min_element(cm.begin(), cm.end()));
    out.series.emplace_back(prefix + ".per_cycle_cm", cm);
  };
  put("cycle_error.odometry", odo_cm);
  put("cycle_error.true", true_cm);
}

// Direction of travel of the first moving segment, world frame, at the run's start heading.
double commanded_direction(const CaseRun& run, const Segment& seg) {
  const OmniKinematics kin(run.info.geometry);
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
      break;
  }
  const double theta0 = run.ticks.front().odometry.theta;
  return std::atan2(body.vy, body.vx) + theta0;
}

void drift_metrics(const Scenario& scenario, const CaseRun& run, Metrics& out) {
  const Segment* seg = first_moving(run.sequence);
  if (seg == nullptr) {
    return;
  }
  const double dir = commanded_direction(run, *seg);
  const double ux = std::cos(dir);
  const double uy = std::sin(dir);
  const double target = scenario.metrics.drift->at_distance_m;
  const auto measure = [&](const std::string& prefix, auto pose_of) {
    const Pose2 p0 = pose_of(run.ticks.front());
    for (const TickRecord& r : run.ticks) {
      const Pose2 p = pose_of(r);
      const double along = (p.x - p0.x) * ux + (p.y - p0.y) * uy;
      if (along >= target) {
        // Lateral: positive to the left of the direction of travel.
        out.set(prefix + ".lateral_m", -(p.x - p0.x) * uy + (p.y - p0.y) * ux);
        out.set(prefix + ".heading_change_deg", rad_to_deg(p.theta - p0.theta));
        out.set(prefix + ".time_s", r.t_s);
        return;
      }
    }
    out.set(prefix + ".lateral_m", NAN);
  };
  out.set("drift.direction_deg", rad_to_deg(dir));
  out.set("drift.at_distance_m", target);
  measure("drift.odometry", [](const TickRecord& r) { return r.odometry; });
  if (run.ticks.front().truth) {
    measure("drift.true", [](const TickRecord& r) { return r.truth->X_WB; });
  }
}

void direction_metrics(const Scenario& scenario, const CaseRun& run, Metrics& out) {
  const Segment* seg = first_moving(run.sequence);
  if (seg == nullptr) {
    return;
  }
  const double commanded = commanded_direction(run, *seg);
  const double at_x = scenario.metrics.direction->at_x_m;
  const auto measure = [&](const std::string& prefix, auto pose_of) {
    const Pose2 p0 = pose_of(run.ticks.front());
    for (const TickRecord& r : run.ticks) {
      const Pose2 p = pose_of(r);
      const double dx = p.x - p0.x;
      if ((at_x >= 0 && dx >= at_x) || (at_x < 0 && dx <= at_x)) {
        const double dy = p.y - p0.y;
        const double actual = std::atan2(dy, dx);
        out.set(prefix + ".direction_deg", rad_to_deg(actual));
        out.set(prefix + ".angle_error_deg", rad_to_deg(actual - commanded));
        out.set(prefix + ".x_m", dx);
        out.set(prefix + ".y_m", dy);
        out.set(prefix + ".drift_m", dy - dx * std::tan(commanded));
        out.set(prefix + ".distance_m", std::hypot(dx, dy));
        return;
      }
    }
    out.set(prefix + ".direction_deg", NAN);
  };
  out.set("direction.commanded_deg", rad_to_deg(commanded));
  measure("direction.odometry", [](const TickRecord& r) { return r.odometry; });
  if (run.ticks.front().truth) {
    measure("direction.true", [](const TickRecord& r) { return r.truth->X_WB; });
  }
}

// Top speed (mean over the last 20 % of the first moving segment) and acceleration to it, defined
// as 0.9 v_top / t_90 (t_90: first time the speed reaches 90 % of v_top after the command).
void limit_metrics(const CaseRun& run, Metrics& out) {
  const SegmentSpan* span = nullptr;
  for (const SegmentSpan& s : run.spans) {
    if (run.sequence[static_cast<std::size_t>(s.segment)].command != CommandKind::kStop) {
      span = &s;
      break;
    }
  }
  if (span == nullptr || span->last <= span->first + 5) {
    return;
  }
  const double period = run.info.period_s;
  const auto measure = [&](const std::string& prefix, auto speed_of) {
    std::vector<double> t;
    std::vector<double> linear;
    std::vector<double> angular;
    const double t0 = run.ticks[span->first - 1].t_s;
    for (std::size_t k = span->first; k <= span->last; ++k) {
      const auto [v, w] = speed_of(k);
      t.push_back(run.ticks[k].t_s - t0);
      linear.push_back(v);
      angular.push_back(std::abs(w));
    }
    const std::size_t tail = std::max<std::size_t>(1, linear.size() / 5);
    const auto tail_mean = [tail](const std::vector<double>& y) {
      return std::accumulate(y.end() - static_cast<std::ptrdiff_t>(tail), y.end(), 0.0) /
             static_cast<double>(tail);
    };
    const double v_top = tail_mean(linear);
    const double w_top = tail_mean(angular);
    out.set(prefix + ".linear_speed_mps", v_top);
    out.set(prefix + ".angular_speed_rad_s", w_top);
    const double t90_v = first_crossing(t, linear, 0.9 * v_top);
    const double t90_w = first_crossing(t, angular, 0.9 * w_top);
    out.set(prefix + ".linear_accel_mps2", 0.9 * v_top / t90_v);
    out.set(prefix + ".angular_accel_rad_s2", 0.9 * w_top / t90_w);
  };
  if (run.ticks.front().truth) {
    measure("limits.true", [&run](std::size_t k) {
      const Twist2& v = run.ticks[k].truth->twist_B;
      return std::pair<double, double>{std::hypot(v.vx, v.vy), v.omega};
    });
  }
  // Odometry: displacement between ticks over a 5-tick window (one count is coarse).
  measure("limits.odometry", [&run, period](std::size_t k) {
    const std::size_t a = k >= 5 ? k - 5 : 0;
    const Pose2& p = run.ticks[k].odometry;
    const Pose2& q = run.ticks[a].odometry;
    const double dt = static_cast<double>(k - a) * period;
    return std::pair<double, double>{std::hypot(p.x - q.x, p.y - q.y) / dt, (p.theta - q.theta) / dt};
  });
}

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
  const std::size_t tail = std::max<std::size_t>(1, y.size() / 5);
  const double final_value =
      std::accumulate(y.end() - static_cast<std::ptrdiff_t>(tail), y.end(), 0.0) /
      static_cast<double>(tail);
  out.final_value = sign * final_value;
  out.steady_state_error = sign * (final_value - sp);
  return out;
}

double Metrics::get(const std::string& name) const {
  for (const auto& [key, value] : values) {
    if (key == name) {
      return value;
    }
  }
  return NAN;
}

// What went wrong on the way, from telemetry alone (so that it works on a real robot too).
void health_metrics(const CaseRun& run, Metrics& out) {
  out.set("link.telemetry_stale", static_cast<double>(run.telemetry_stale));
  out.set("link.telemetry_gaps", static_cast<double>(run.telemetry_gaps));
  int watchdog = 0;
  int unresponsive = 0;
  for (const TickRecord& t : run.ticks) {
    watchdog += t.telemetry.watchdog_tripped ? 1 : 0;
    bool stuck = false;
    for (int i = 0; i < 3; ++i) {
      stuck = stuck || (std::abs(t.telemetry.pwm[i]) >= kUnresponsivePwm &&
                        t.telemetry.measured_rad_s[i] == 0.0);
    }
    unresponsive += stuck ? 1 : 0;
  }
  const double period = run.info.period_s;
  out.set("health.watchdog_s", watchdog * period);
  out.set("health.unresponsive_wheel_s", unresponsive * period);
}

Metrics compute_metrics(const Scenario& scenario, const CaseRun& run) {
  Metrics out;
  out.set("duration_s", run.ticks.empty() ? 0.0 : run.ticks.back().t_s);
  if (!run.ticks.empty() && run.ticks.back().truth && run.ticks.front().truth) {
    out.set("energy_j", run.ticks.back().truth->energy_j - run.ticks.front().truth->energy_j);
  }
  health_metrics(run, out);
  if (scenario.metrics.step_response) {
    step_metrics(scenario, run, out);
  }
  if (scenario.metrics.cycle_error) {
    cycle_metrics(run, out);
  }
  if (scenario.metrics.drift) {
    drift_metrics(scenario, run, out);
  }
  if (scenario.metrics.direction) {
    direction_metrics(scenario, run, out);
  }
  if (scenario.metrics.speed_limits) {
    limit_metrics(run, out);
  }
  int timed_out = 0;
  for (const SegmentSpan& s : run.spans) {
    timed_out += s.timed_out ? 1 : 0;
  }
  out.set("segments_timed_out", timed_out);
  return out;
}

}  // namespace omni::bench
