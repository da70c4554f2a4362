#include "omni/bench/runner.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "async_runs.hpp"
#include "omni/bench/pose_estimator.hpp"
#include "omni/link/odometry_tracker.hpp"
#include "omni/core/random.hpp"
#include "omni/firmware/portable.hpp"

namespace omni::bench {
namespace {

// Ticks the robot may take to show the run's first command in force (a few periods of transport).
constexpr int kMaxTicksToAcknowledge = 100;
// Ticks between progress reports.
constexpr std::size_t kProgressEveryTicks = 2000;
// Slack on time comparisons: a segment of d seconds lasts its whole ticks, not one more.
constexpr double kTimeSlackS = 1e-9;

// What a segment's end condition measures from: the run's start, and the segment's first tick.
struct SegmentStart {
  Pose2 run_start;           // the odometry at the run's first tick
  std::int64_t first_tick = 0;  // the tick number of the segment's first tick
  double path_m = 0.0;       // the odometry's path length when the segment began
  double turned_rad = 0.0;   // the odometry's heading change since the segment began
  const MotionReference* reference = nullptr;  // a motion segment's
  bool onboard = false;  // the robot tracks it: the firmware says when its reference has ended
};

// Seconds from the segment's first tick to the end of tick `now` (whole ticks).
double elapsed_s(const TickRecord& now, const SegmentStart& start, double period_s) {
  return static_cast<double>(now.tick - start.first_tick + 1) * period_s;
}

// Whether the segment is over after tick `now`.
bool segment_done(const Segment& seg, const TickRecord& now, const SegmentStart& start,
                  double path_now, double period_s, int& settled_ticks) {
  const EndCondition& u = seg.until;
  switch (u.kind) {
    case EndKind::kDuration:
      return elapsed_s(now, start, period_s) >= u.value - kTimeSlackS;
    case EndKind::kDistance:
      return path_now - start.path_m >= u.value;
    case EndKind::kPositionX: {
      const double x0 = start.run_start.x;
      return u.value >= x0 ? now.odometry.x >= u.value : now.odometry.x <= u.value;
    }
    case EndKind::kPositionY: {
      const double y0 = start.run_start.y;
      return u.value >= y0 ? now.odometry.y >= u.value : now.odometry.y <= u.value;
    }
    case EndKind::kTurned:
      return u.value > 0.0 ? start.turned_rad >= deg_to_rad(u.value) - kTimeSlackS
                           : start.turned_rad <= deg_to_rad(u.value) + kTimeSlackS;
    case EndKind::kReached:
      if (start.reference == nullptr || !now.motion) {
        return false;
      }
      if (start.onboard) {
        return now.telemetry.motion_state == firmware::MotionState::kEnded &&
               start.reference->within(now.motion->estimate);
      }
      return start.reference->reached(elapsed_s(now, start, period_s), now.motion->estimate);
    case EndKind::kSettled: {
      bool inside = true;
      for (int i = 0; i < 3; ++i) {
        const double sp = now.telemetry.setpoint_rad_s[i];
        if (sp != 0.0) {
          inside = inside && std::abs(now.telemetry.measured_rad_s[i] - sp) <=
                                 u.settle_band_pct / 100.0 * std::abs(sp);
        }
      }
      settled_ticks = inside ? settled_ticks + 1 : 0;
      return static_cast<double>(settled_ticks) * period_s >= u.hold_s - kTimeSlackS;
    }
  }
  return true;
}

// The command values as sent: a world twist turned into the body frame at the heading given.
std::array<double, 3> values_to_send(const Segment& seg, double theta) {
  if (seg.command != CommandKind::kWorldTwist) {
    return seg.values;
  }
  const Twist2 body = world_to_body({seg.values[0], seg.values[1], seg.values[2]}, theta);
  return {body.vx, body.vy, body.omega};
}

// The firmware's own odometry, as its telemetry reports it.
Pose2 reported_pose(const firmware::Telemetry<double>& t) { return {t.pose[0], t.pose[1], t.pose[2]}; }

// The firmware's motion mode for a motion command the robot tracks itself.
firmware::Mode onboard_mode(CommandKind kind) {
  switch (kind) {
    case CommandKind::kGoto:
      return firmware::Mode::kGoto;
    case CommandKind::kPath:
      return firmware::Mode::kPath;
    case CommandKind::kCircle:
      return firmware::Mode::kCircle;
    case CommandKind::kFigureEight:
      return firmware::Mode::kFigureEight;
    default:
      return firmware::Mode::kStop;  // validate() refuses an intercept on the robot
  }
}

// Its three values (firmware::Mode).
std::array<double, 3> onboard_values(const Segment& seg) {
  const MotionSpec& m = seg.motion;
  switch (seg.command) {
    case CommandKind::kGoto:
      return {m.x_m, m.y_m, deg_to_rad(m.theta_deg)};
    case CommandKind::kPath:
      return {m.speed_mps, m.corner_speed_mps, static_cast<double>(m.waypoints.size())};
    case CommandKind::kCircle:
      return {m.radius_m, m.speed_mps, m.laps};
    case CommandKind::kFigureEight:
      return {m.size_m, m.speed_mps, m.laps};
    default:
      return {0.0, 0.0, 0.0};
  }
}

// One case run in progress: the link, the run it fills, the odometry and the sequence numbers.
class CaseRunner {
 public:
  CaseRunner(link::RobotLink& link, const Scenario& scenario, const Case& c, std::uint64_t seed,
             const RunOptions& options)
      : link_(link),
        scenario_(scenario),
        seed_(seed),
        options_(options),
        odometry_(link.info()),
        estimator_(c.overrides.pose_source.value_or(scenario.pose_source), scenario.camera, seed),
        onboard_(c.overrides.tracker.value_or(scenario.tracker) == Tracker::kRobot),
        cycles_(cycles_of(scenario, c)) {
    run_.case_name = c.name;
    run_.info = link.info();
    run_.seed = seed;
    run_.sequence = sequence_of(scenario, c);
    expected_ticks_ = expected_ticks();
    for (const Segment& seg : run_.sequence) {
      if (is_motion(seg.command) && !options.motion) {
        throw std::invalid_argument(
            "segment " + seg.name + " (" + to_string(seg.command) +
            ") needs the robot's motion settings (its robot file's motion: section), which the "
            "bench was not given");
      }
    }
    if (estimator_.source() == PoseSource::kCamera && !run_.info.simulated) {
      throw std::invalid_argument(
          "case " + c.name + ": pose_source camera samples ground truth, which only a simulated robot "
          "has (this one: " + (run_.info.source.empty() ? run_.info.name : run_.info.source) + ")");
    }
  }

  // The run, as a task that waits at each tick a shared world has not made yet (task.hpp).
  Task<CaseRun> run() {
    if (!co_await start()) {
      co_return std::move(run_);
    }
    const bool vary = run_.info.simulated && (scenario_.variation.battery_sd_v > 0.0 ||
                                              scenario_.variation.rolling_resistance_sd > 0.0);
    link::Conditions conditions;
    conditions.battery_v = run_.info.battery_v;
    for (int cycle = 0; cycle < cycles_; ++cycle) {
      if (vary) {
        draw_battery(cycle, conditions);
      }
      for (std::size_t j = 0; j < run_.sequence.size(); ++j) {
        if (vary) {
          draw_rolling_resistance(cycle, j, conditions);
          (void)link_.set_conditions(conditions);
        }
        if (!co_await run_segment(cycle, j)) {
          co_return std::move(run_);
        }
      }
    }
    co_return std::move(run_);
  }

 private:
  // Rough length, for progress: the durations (other end conditions count as 5 s).
  // A segment without a duration is guessed to last this long in the progress line's total (a
  // motion segment then takes its plan's length instead, once planned).
  static constexpr double kGuessS = 5.0;
  static std::size_t guess_ticks(double period_s) { return plan_ticks(kGuessS, period_s); }
  static std::size_t plan_ticks(double seconds, double period_s) {
    return std::isfinite(seconds) && seconds > 0.0 ? static_cast<std::size_t>(seconds / period_s) + 1 : 1;
  }

  std::size_t expected_ticks() const {
    std::size_t expected = 0;
    for (const Segment& s : run_.sequence) {
      expected += plan_ticks(s.until.kind == EndKind::kDuration ? s.until.value : kGuessS, run_.info.period_s);
    }
    return expected * static_cast<std::size_t>(cycles_);
  }

  void draw_battery(int cycle, link::Conditions& conditions) const {
    std::mt19937_64 rng = make_rng(seed_, RandomStream::kRun, static_cast<std::uint64_t>(cycle));
    conditions.battery_v =
        run_.info.battery_v + scenario_.variation.battery_sd_v * standard_normal(rng);
  }

  void draw_rolling_resistance(int cycle, std::size_t j, link::Conditions& conditions) const {
    std::mt19937_64 rng =
        make_rng(seed_, RandomStream::kSegment,
                 static_cast<std::uint64_t>(cycle) * std::uint64_t{100000} + std::uint64_t{j});
    for (double& scale : conditions.rolling_resistance_scale) {
      scale = std::max(0.0, 1.0 + scenario_.variation.rolling_resistance_sd * standard_normal(rng));
    }
  }

  // Ends the run incomplete; whatever is still listening is told to stop. Where the link knows more
  // of why it was lost (another bench on the robot), its reason is the run's.
  void lose(IncompleteCause cause, const char* why) {
    run_.complete = false;
    run_.incomplete_cause = cause;
    const std::string link_says = cause == IncompleteCause::kInterrupted ? std::string() : link_.why_lost();
    run_.incomplete_reason = link_says.empty() ? why : link_says;
    (void)link_.send(firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, ++sequence_number_));
  }

  // The run starts at the first tick that shows the run's first command in force, so that a live
  // run and its recording (which may order a command and a tick differently) agree on the start.
  // It is sent again every tick until it shows: a command can be lost on the way.
  Task<bool> start() {
    const std::uint32_t first_command = ++sequence_number_;
    for (int tries = 0;; ++tries) {
      (void)link_.send(firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, first_command));
      if (co_await next_tick(link_, tick_) != link::LinkStatus::kOk) {
        lose(IncompleteCause::kNoTelemetry, "no telemetry from the robot before the first segment");
        co_return false;
      }
      if (tick_.telemetry.command_sequence == first_command) {
        break;
      }
      if (tries >= kMaxTicksToAcknowledge) {
        lose(IncompleteCause::kNoAck,
             "the robot does not acknowledge commands (telemetry never shows the first one)");
        co_return false;
      }
    }
    TickRecord first;
    first.telemetry = tick_.telemetry;
    first.truth = tick_.truth;
    // The estimate starts where the robot is, when a simulator says.
    odometry_.start(tick_.telemetry, first.truth ? std::optional<Pose2>(first.truth->X_WB) : std::nullopt);
    first.odometry = odometry_.pose();
    estimator_.start(0.0, first.odometry, first.truth ? std::optional<Pose2>(first.truth->X_WB) : std::nullopt);
    run_start_ = first.odometry;
    record(first);
    // The robot tracks in its odometry's frame: the bench's, from the same counts.
    if (onboard_ && std::any_of(run_.sequence.begin(), run_.sequence.end(),
                                [](const Segment& s) { return is_motion(s.command); }) &&
        !link_.set_pose(first.odometry)) {
      lose(IncompleteCause::kRefused,
           "the robot does not take a pose: tracker: robot needs a firmware with the motion modes "
           "(a CSV recording cannot replay an onboard run: it has no motion state)");
      co_return false;
    }
    robot_pose_ = first.odometry;
    co_return true;
  }

  // Runs segment j of the cycle to its end condition or timeout; false if the run ended in it.
  Task<bool> run_segment(int cycle, std::size_t j) {
    const Segment& seg = run_.sequence[j];
    SegmentSpan span;
    span.cycle = cycle;
    span.segment = static_cast<int>(j);
    span.first = run_.tick_count;
    if (options_.sink != nullptr) {
      options_.sink->begin_span(cycle, span.segment);
    }
    SegmentStart start{run_start_, 0, odometry_.path_length_m()};
    // A motion segment plans from the estimate now; its time counts in ticks from here.
    std::optional<MotionReference> reference;
    const std::int64_t origin_tick = odometry_.ticks_since_start();
    const double period_s = run_.info.period_s;
    const bool onboard = onboard_ && is_motion(seg.command);
    if (is_motion(seg.command)) {
      // Onboard, the robot plans from its own pose: the bench's copy of the plan, from the same
      // pose, gives the goal and the plan's time.
      reference.emplace(seg, onboard ? robot_pose_ : estimator_.pose(),
                        *options_.motion, period_s);
      start.reference = &*reference;
      start.onboard = onboard;
      // The progress line's total guessed 5 s for the segment: its plan says how long it runs.
      if (guess_ticks(period_s) < plan_ticks(reference->follower().end_s(), period_s)) {
        expected_ticks_ += plan_ticks(reference->follower().end_s(), period_s) - guess_ticks(period_s);
      }
    }
    if (onboard && seg.command == CommandKind::kPath && !link_.send_waypoints(seg.motion.waypoints)) {
      lose(IncompleteCause::kRefused, "the robot does not take a path's waypoints");
      end_span(span);
      co_return false;
    }
    double last_theta = odometry_.pose().theta;
    bool first_tick = true;
    int settled_ticks = 0;
    bool running = true;
    while (running) {
      std::array<double, 3> values{};
      if (onboard) {
        values = onboard_values(seg);
      } else if (reference) {
        const double t_s = static_cast<double>(odometry_.ticks_since_start() - origin_tick) * period_s;
        const Twist2 twist_B = reference->command(t_s, estimator_.pose());
        values = {twist_B.vx, twist_B.vy, twist_B.omega};
      } else {
        values = values_to_send(seg, odometry_.pose().theta);
      }
      firmware::Command<double> command =
          firmware::make_command(onboard ? onboard_mode(seg.command) : mode_of(seg.command), values[0],
                                 values[1], values[2], ++sequence_number_);
      command.kick = seg.kick;
      (void)link_.send(command);
      if (options_.cancel != nullptr && options_.cancel->load()) {
        lose(IncompleteCause::kInterrupted, "interrupted (Ctrl-C)");
        end_span(span);
        co_return false;
      }
      if (co_await next_tick(link_, tick_) != link::LinkStatus::kOk) {
        lose(IncompleteCause::kLost, "the robot stopped sending telemetry");
        end_span(span);
        co_return false;
      }
      // A duplicate or a late one is counted and never used (the odometry would take its count
      // delta twice); a skipped one is counted as a gap.
      if (!odometry_.update(tick_.telemetry)) {
        run_.telemetry_stale = odometry_.stale();
        continue;
      }
      run_.telemetry_gaps = odometry_.gaps();
      TickRecord rec;
      rec.cycle = cycle;
      rec.segment = span.segment;
      rec.tick = odometry_.ticks_since_start();
      rec.t_s = static_cast<double>(rec.tick) * run_.info.period_s;
      rec.telemetry = tick_.telemetry;
      // Outside a motion mode the serial wire does not carry the robot's pose; the bench's odometry
      // from the same counts stands for it (in double the same bit for bit, on the Arduino within
      // float rounding): it is only where the next onboard segment's copy of the plan starts.
      robot_pose_ = rec.telemetry.motion_state != firmware::MotionState::kIdle ? reported_pose(rec.telemetry)
                                                                               : odometry_.pose();
      rec.odometry = odometry_.pose();
      rec.truth = tick_.truth;
      estimator_.update(rec.t_s, rec.odometry, rec.truth ? std::optional<Pose2>(rec.truth->X_WB) : std::nullopt);
      rec.command = seg.command;
      rec.command_values = values;
      if (reference) {
        const double t_s = static_cast<double>(rec.tick - origin_tick) * period_s;
        rec.motion = reference->sample(t_s);
        rec.motion->estimate = estimator_.pose();
        if (onboard) {  // what the robot had: its reference and its own odometry
          const firmware::Telemetry<double>& t = rec.telemetry;
          rec.motion->reference = {t.reference[0], t.reference[1], t.reference[2]};
          rec.motion->estimate = reported_pose(t);
          rec.motion->replans = t.replans;
        }
        // Onboard the bench's copy of the plan is the robot's until the robot plans again.
        if (options_.plan_ahead_points > 1 && (!onboard || rec.motion->replans == reference->follower().replans())) {
          rec.motion->ahead = std::make_shared<const std::vector<std::array<double, 2>>>(
              reference->ahead(t_s, options_.plan_ahead_points));
        }
        for (const std::int16_t pwm : rec.telemetry.pwm) {
          rec.motion->at_pwm_limit = rec.motion->at_pwm_limit || std::abs(pwm) >= options_.motion->pwm_limit;
        }
      }
      start.turned_rad += wrap_angle(rec.odometry.theta - last_theta);
      last_theta = rec.odometry.theta;
      if (first_tick) {
        start.first_tick = rec.tick;
        first_tick = false;
      }
      record(rec);
      if (segment_done(seg, rec, start, odometry_.path_length_m(), run_.info.period_s,
                       settled_ticks)) {
        running = false;
      } else if (elapsed_s(rec, start, run_.info.period_s) >= seg.until.timeout_s - kTimeSlackS) {
        span.timed_out = true;
        running = false;
      }
    }
    end_span(span);
    co_return true;
  }

  // Hands a tick to the sink, the list (if kept) and the callback.
  void record(const TickRecord& rec) {
    if (options_.sink != nullptr) {
      options_.sink->add(rec);
    }
    if (options_.keep_ticks) {
      run_.ticks.push_back(rec);
    }
    ++run_.tick_count;
    if (options_.on_tick) {
      options_.on_tick(run_, rec);
    }
    if (options_.progress && run_.tick_count % kProgressEveryTicks == 0) {
      options_.progress(run_.tick_count, expected_ticks_);
    }
  }

  void end_span(SegmentSpan& span) {
    span.last = run_.tick_count - 1;
    if (options_.sink != nullptr) {
      options_.sink->end_span(span.timed_out);
    }
    run_.spans.push_back(span);
  }

  link::RobotLink& link_;
  const Scenario& scenario_;
  std::uint64_t seed_;
  const RunOptions& options_;
  link::OdometryTracker odometry_;
  PoseEstimator estimator_;
  CaseRun run_;
  std::size_t expected_ticks_ = 0;
  link::TickSample tick_;
  bool onboard_;
  int cycles_;        // the case's, else the scenario's
  Pose2 robot_pose_;  // the firmware's odometry at the last tick taken
  std::uint32_t sequence_number_ = 0;
  Pose2 run_start_;
};

}  // namespace

std::vector<std::string> timed_out_segments(const CaseRun& run) {
  std::vector<std::string> out;
  for (const SegmentSpan& span : run.spans) {
    if (!span.timed_out) {
      continue;
    }
    const auto k = static_cast<std::size_t>(span.segment);
    const std::string name = k < run.sequence.size() && !run.sequence[k].name.empty()
                                 ? run.sequence[k].name
                                 : "sequence[" + std::to_string(k) + "]";
    out.push_back(name + ", cycle " + std::to_string(span.cycle + 1));
  }
  return out;
}

firmware::Mode mode_of(CommandKind kind) {
  switch (kind) {
    case CommandKind::kStop:
      return firmware::Mode::kStop;
    case CommandKind::kWheelSpeeds:
      return firmware::Mode::kWheelSpeeds;
    case CommandKind::kBodyTwist:
    case CommandKind::kWorldTwist:
    case CommandKind::kGoto:
    case CommandKind::kPath:
    case CommandKind::kCircle:
    case CommandKind::kFigureEight:
    case CommandKind::kIntercept:
      return firmware::Mode::kBodyTwist;
    case CommandKind::kRawPwm:
      return firmware::Mode::kRawPwm;
  }
  return firmware::Mode::kStop;
}


const char* to_string(IncompleteCause cause) noexcept {
  switch (cause) {
    case IncompleteCause::kNone:
      return "none";
    case IncompleteCause::kNoTelemetry:
      return "no_telemetry";
    case IncompleteCause::kNoAck:
      return "no_ack";
    case IncompleteCause::kLost:
      return "lost";
    case IncompleteCause::kRefused:
      return "refused";
    case IncompleteCause::kInterrupted:
      return "interrupted";
  }
  return "none";
}

void replay(const CaseRun& run, RunSink& sink) {
  std::size_t k = 0;
  const auto add_until = [&run, &sink, &k](std::size_t end) {
    for (; k < end && k < run.ticks.size(); ++k) {
      sink.add(run.ticks[k]);
    }
  };
  for (const SegmentSpan& span : run.spans) {
    add_until(span.first);
    sink.begin_span(span.cycle, span.segment);
    add_until(span.last + 1);
    sink.end_span(span.timed_out);
  }
  add_until(run.ticks.size());
}

Task<CaseRun> run_case_async(link::RobotLink& link, const Scenario& scenario, const Case& c,
                             std::uint64_t seed, RunOptions options) {
  CaseRunner runner(link, scenario, c, seed, options);
  co_return co_await runner.run();
}

CaseRun run_case(link::RobotLink& link, const Scenario& scenario, const Case& c,
                 std::uint64_t seed, const RunOptions& options) {
  return run_case_async(link, scenario, c, seed, options).run_sync();
}

CaseRun run_case(link::RobotLink& link, const Scenario& scenario, const Case& c,
                 std::uint64_t seed, const Progress& progress, const std::atomic<bool>* cancel) {
  RunOptions options;
  options.progress = progress;
  options.cancel = cancel;
  return run_case(link, scenario, c, seed, options);
}

}  // namespace omni::bench
