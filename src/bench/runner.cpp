#include "omni/bench/runner.hpp"

#include <cmath>

#include "omni/core/odometry.hpp"
#include "omni/core/random.hpp"
#include "omni/firmware/portable.hpp"

namespace omni::bench {
namespace {

// Ticks the robot may take to show the run's first command in force (a few periods of transport).
constexpr int kMaxTicksToAcknowledge = 100;

firmware::Mode mode_of(CommandKind kind) {
  switch (kind) {
    case CommandKind::kStop:
      return firmware::Mode::kStop;
    case CommandKind::kWheelSpeeds:
      return firmware::Mode::kWheelSpeeds;
    case CommandKind::kBodyTwist:
    case CommandKind::kWorldTwist:
      return firmware::Mode::kBodyTwist;
    case CommandKind::kRawPwm:
      return firmware::Mode::kRawPwm;
  }
  return firmware::Mode::kStop;
}

// Whether the segment that started at tick `first` is over after tick `now`.
bool segment_done(const Segment& seg, const std::vector<TickRecord>& ticks, std::size_t first,
                  double path_at_start, double path_now, double period_s, int& settled_ticks) {
  const TickRecord& now = ticks.back();
  const double elapsed = static_cast<double>(now.tick - ticks[first].tick + 1) * period_s;
  const EndCondition& u = seg.until;
  switch (u.kind) {
    case EndKind::kDuration:
      return elapsed >= u.value - 1e-9;
    case EndKind::kDistance:
      return path_now - path_at_start >= u.value;
    case EndKind::kPositionX: {
      const double x0 = ticks.front().odometry.x;
      return u.value >= x0 ? now.odometry.x >= u.value : now.odometry.x <= u.value;
    }
    case EndKind::kPositionY: {
      const double y0 = ticks.front().odometry.y;
      return u.value >= y0 ? now.odometry.y >= u.value : now.odometry.y <= u.value;
    }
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
      return static_cast<double>(settled_ticks) * period_s >= u.hold_s - 1e-9;
    }
  }
  return true;
}

}  // namespace

CaseRun run_case(link::RobotLink& link, const Scenario& scenario, const Case& c,
                 std::uint64_t seed, const Progress& progress, const std::atomic<bool>* cancel) {
  CaseRun run;
  run.case_name = c.name;
  run.info = link.info();
  run.seed = seed;
  run.sequence = c.sequence.empty() ? scenario.sequence : c.sequence;
  const double period = run.info.period_s;
  const OmniKinematics kinematics(run.info.geometry);
  Odometry odometry(kinematics, run.info.counts_per_rev);

  // Rough length, for progress: the durations (other end conditions count as 5 s).
  std::size_t expected = 0;
  for (const Segment& s : run.sequence) {
    const double seconds = s.until.kind == EndKind::kDuration ? s.until.value : 5.0;
    expected += static_cast<std::size_t>(seconds / period) + 1;
  }
  expected *= static_cast<std::size_t>(scenario.cycles);

  std::uint32_t sequence_number = 0;
  link::Telemetry telemetry;
  const auto lose = [&run, &link, &sequence_number](const char* why) {
    run.complete = false;
    run.incomplete_reason = why;
    // Whatever is still listening is told to stop.
    (void)link.send(firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, ++sequence_number));
  };
  // The run starts at the first tick that shows the run's first command in force, so that a live
  // run and its recording (which may order a command and a tick differently) agree on the start.
  // It is sent again every tick until it shows: a command can be lost on the way.
  const std::uint32_t first_command = ++sequence_number;
  for (int tries = 0;; ++tries) {
    (void)link.send(firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, first_command));
    if (link.next(telemetry) != link::LinkStatus::kOk) {
      lose("no telemetry from the robot before the first segment");
      return run;
    }
    if (telemetry.command_sequence == first_command) {
      break;
    }
    if (tries >= kMaxTicksToAcknowledge) {
      lose("the robot does not acknowledge commands (telemetry never shows the first one)");
      return run;
    }
  }
  int32_t last_counts[3] = {telemetry.counts[0], telemetry.counts[1], telemetry.counts[2]};
  const std::uint32_t first_sequence = telemetry.sequence;
  std::uint32_t last_sequence = telemetry.sequence;
  TickRecord first;
  first.telemetry = telemetry;
  first.truth = link.ground_truth();
  if (first.truth) {
    odometry.reset(first.truth->X_WB);  // start the estimate where the robot is
  }
  first.odometry = odometry.pose();
  run.ticks.push_back(first);

  const bool vary = run.info.simulated && (scenario.variation.battery_sd_v > 0.0 ||
                                           scenario.variation.rolling_resistance_sd > 0.0);
  link::Conditions conditions;
  conditions.battery_v = run.info.battery_v;

  for (int cycle = 0; cycle < scenario.cycles; ++cycle) {
    if (vary) {
      std::mt19937_64 rng = make_rng(seed, RandomStream::kRun, static_cast<std::uint64_t>(cycle));
      conditions.battery_v =
          run.info.battery_v + scenario.variation.battery_sd_v * standard_normal(rng);
    }
    for (std::size_t j = 0; j < run.sequence.size(); ++j) {
      const Segment& seg = run.sequence[j];
      if (vary) {
        std::mt19937_64 rng =
            make_rng(seed, RandomStream::kSegment,
                     static_cast<std::uint64_t>(cycle) * std::uint64_t{100000} + std::uint64_t{j});
        for (double& scale : conditions.rolling_resistance_scale) {
          scale = std::max(0.0, 1.0 + scenario.variation.rolling_resistance_sd *
                                          standard_normal(rng));
        }
        (void)link.set_conditions(conditions);
      }
      SegmentSpan span;
      span.cycle = cycle;
      span.segment = static_cast<int>(j);
      span.first = run.ticks.size();
      const double path_at_start = odometry.path_length_m();
      int settled_ticks = 0;
      for (;;) {
        std::array<double, 3> values = seg.values;
        if (seg.command == CommandKind::kWorldTwist) {
          const Twist2 body = world_to_body({values[0], values[1], values[2]}, odometry.pose().theta);
          values = {body.vx, body.vy, body.omega};
        }
        (void)link.send(firmware::make_command(mode_of(seg.command), values[0], values[1],
                                               values[2], ++sequence_number));
        if (cancel != nullptr && cancel->load()) {
          lose("interrupted");
          span.last = run.ticks.size() - 1;
          run.spans.push_back(span);
          return run;
        }
        if (link.next(telemetry) != link::LinkStatus::kOk) {
          lose("the robot stopped sending telemetry");
          span.last = run.ticks.size() - 1;
          run.spans.push_back(span);
          return run;
        }
        // By sequence number (wrap-safe): a duplicate or a late one is counted and never used, so
        // the odometry cannot take a count delta twice; a skipped one is counted as a gap.
        const auto ahead = static_cast<std::int32_t>(telemetry.sequence - last_sequence);
        if (ahead <= 0) {
          ++run.telemetry_stale;
          continue;
        }
        run.telemetry_gaps += ahead - 1;
        last_sequence = telemetry.sequence;
        CountDeltas delta{};
        for (int i = 0; i < 3; ++i) {
          delta[static_cast<std::size_t>(i)] = firmware::count_delta(telemetry.counts[i], last_counts[i]);
          last_counts[i] = telemetry.counts[i];
        }
        odometry.update(delta);
        TickRecord rec;
        rec.cycle = cycle;
        rec.segment = static_cast<int>(j);
        rec.tick = static_cast<std::int64_t>(telemetry.sequence - first_sequence);
        rec.t_s = static_cast<double>(rec.tick) * period;
        rec.telemetry = telemetry;
        rec.odometry = odometry.pose();
        rec.truth = link.ground_truth();
        rec.command = seg.command;
        rec.command_values = values;
        run.ticks.push_back(rec);
        if (progress && run.ticks.size() % 2000 == 0) {
          progress(run.ticks.size(), expected);
        }
        const double elapsed =
            static_cast<double>(rec.tick - run.ticks[span.first].tick + 1) * period;
        if (segment_done(seg, run.ticks, span.first, path_at_start, odometry.path_length_m(),
                         period, settled_ticks)) {
          break;
        }
        if (elapsed >= seg.until.timeout_s - 1e-9) {
          span.timed_out = true;
          break;
        }
      }
      span.last = run.ticks.size() - 1;
      run.spans.push_back(span);
    }
  }
  return run;
}

}  // namespace omni::bench
