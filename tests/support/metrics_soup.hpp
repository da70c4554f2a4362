#pragma once
// Every metric over any tick sequence, for a fuzz target (bytes from the fuzzer) and a seeded
// property test (bytes from a generator): a scenario asking for every metric family, and a run of
// 0, 1, 2 or many ticks with whatever times (going back, repeating), poses, speeds, counts, PWM and
// ground truth the bytes say, NaN, infinite and extreme values among them, spans begun and ended
// anywhere (segments of the scenario or beyond it), fed to a MetricsAccumulator as a runner would.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "omni/bench/metrics.hpp"

namespace omni::testing {

/// Values from bytes: a table of the awkward (signed zeros, huge, tiny, NaN, infinities) or a
/// scaled byte. Source has std::uint8_t u8() and bool done().
template <typename Source>
double soup_value(Source& in) {
  static const double kSpecial[] = {0.0, -0.0, 1.0, -1.0, 15.0, 1e300, -1e300, 1e-300, NAN,
                                    INFINITY, -INFINITY, std::numeric_limits<double>::denorm_min()};
  const std::uint8_t pick = in.u8();
  if (pick < sizeof kSpecial / sizeof kSpecial[0]) {
    return kSpecial[pick];
  }
  return (static_cast<double>(pick) - 140.0) / 10.0 + static_cast<double>(in.u8()) / 2560.0;
}

inline bench::Scenario every_metric_scenario() {
  bench::Scenario s;
  s.name = "every";
  bench::Segment drive;
  drive.command = bench::CommandKind::kWheelSpeeds;
  drive.values = {0.0, 10.0, -10.0};
  bench::Segment stop;
  s.sequence = {stop, drive, stop};
  s.cycles = 3;
  s.metrics.step_response = bench::StepResponseSpec{};
  s.metrics.cycle_error = true;
  s.metrics.drift = bench::DriftSpec{0.5};
  s.metrics.direction = bench::DirectionSpec{0.5};
  s.metrics.speed_limits = true;
  return s;
}

/// The metrics of a run made of in's bytes (at most max_ticks ticks).
template <typename Source>
bench::Metrics metrics_of_soup(Source& in, int max_ticks = 4000) {
  static const bench::Scenario scenario = every_metric_scenario();
  link::RobotInfo info;
  info.simulated = (in.u8() & 1) != 0;
  bench::MetricsAccumulator dut(scenario, info, scenario.sequence);
  bench::CaseRun counters;
  counters.complete = (in.u8() & 1) != 0;
  if (!counters.complete) {
    counters.incomplete_cause = bench::IncompleteCause::kLost;
    counters.incomplete_reason = "the robot stopped sending telemetry";
  }
  bool open = false;
  for (int k = 0; k < max_ticks && !in.done(); ++k) {
    const std::uint8_t op = in.u8();
    if (op % 7 == 0) {
      if (open) {
        dut.end_span((op & 8) != 0);
      }
      dut.begin_span(in.u8() % 4, in.u8() % 4);  // segment 3 is beyond the sequence
      open = true;
      continue;
    }
    if (op % 7 == 1 && open) {
      dut.end_span(false);
      open = false;
      continue;
    }
    bench::TickRecord t;
    t.cycle = in.u8() % 4;
    t.segment = in.u8() % 4;
    t.tick = k;
    t.t_s = (op % 7 == 2) ? soup_value(in) : 0.015 * k;  // now and then any time at all
    for (int i = 0; i < 3; ++i) {
      t.telemetry.counts[i] = static_cast<std::int32_t>(in.u8()) * 1000 - 100000;
      t.telemetry.measured_rad_s[i] = soup_value(in);
      t.telemetry.setpoint_rad_s[i] = soup_value(in);
      t.telemetry.pwm[i] = static_cast<std::int16_t>(in.u8() * 2 - 255);
    }
    t.telemetry.commands_clamped = in.u8();
    t.odometry = {soup_value(in), soup_value(in), soup_value(in)};
    if (info.simulated && (op & 16) == 0) {
      link::TruthSample g;
      g.X_WB = {soup_value(in), soup_value(in), soup_value(in)};
      g.twist_B = {soup_value(in), soup_value(in), soup_value(in)};
      for (std::size_t i = 0; i < 3; ++i) {
        g.wheel_speed_rad_s[i] = soup_value(in);
      }
      g.energy_j = soup_value(in);
      g.contact = (op & 32) != 0;
      g.contact_impulse_n_s = soup_value(in);
      t.truth = g;
    }
    dut.add(t);
  }
  if (open) {
    dut.end_span(false);
  }
  return dut.finish(counters);
}

/// The first metric that is neither a number nor NaN with its reason ("" when none).
inline std::string first_unreasoned(const bench::Metrics& m) {
  for (const auto& [name, value] : m.values) {
    if (!std::isfinite(value) && !(std::isnan(value) && !m.reason(name).empty())) {
      return name;
    }
  }
  return {};
}

}  // namespace omni::testing
