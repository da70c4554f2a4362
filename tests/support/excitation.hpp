#pragma once
// The fit's excitation (tests/fit/excitation.yaml, in code): wheel-speed steps one wheel at a time,
// both ways, then twists that drive and turn the chassis (on a stand the wheels turn as the twists
// ask, at several speeds): what tells each wheel's motor and the chassis's inertia apart. 10 s.

#include <array>

#include "omni/bench/scenario.hpp"

namespace omni::testing {

/// A segment of kind with its values, ended by its duration.
inline bench::Segment timed_segment(bench::CommandKind kind, std::array<double, 3> values, double seconds) {
  bench::Segment seg;
  seg.command = kind;
  seg.values = values;
  seg.until.value = seconds;
  return seg;
}

inline bench::Scenario excitation() {
  bench::Scenario s;
  s.name = "excitation";
  using bench::CommandKind;
  const auto segment = timed_segment;
  s.sequence = {segment(CommandKind::kWheelSpeeds, {12, 0, 0}, 1.2),  segment(CommandKind::kWheelSpeeds, {0, -12, 0}, 1.2),
                segment(CommandKind::kWheelSpeeds, {0, 0, 12}, 1.2),  segment(CommandKind::kStop, {0, 0, 0}, 0.5),
                segment(CommandKind::kBodyTwist, {0.4, 0, 0}, 1.5),   segment(CommandKind::kBodyTwist, {0, 0, 3}, 1.5),
                segment(CommandKind::kBodyTwist, {-0.2, 0.3, -2}, 1.5), segment(CommandKind::kStop, {0, 0, 0}, 1.0)};
  return s;
}

}  // namespace omni::testing
