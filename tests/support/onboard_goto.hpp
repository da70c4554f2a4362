#pragma once
// A scenario of one goto tracked on the robot (its goto mode), ended when reached or after 10 s:
// what the tests of the links and the view run onboard.

#include "omni/bench/scenario.hpp"

namespace omni::testing {

inline bench::Scenario onboard_goto(double x_m, double y_m) {
  bench::Scenario s;
  s.name = "onboard";
  s.tracker = bench::Tracker::kRobot;
  bench::Segment go;
  go.command = bench::CommandKind::kGoto;
  go.motion.x_m = x_m;
  go.motion.y_m = y_m;
  go.until.kind = bench::EndKind::kReached;
  go.until.timeout_s = 10.0;
  s.sequence = {go};
  return s;
}

}  // namespace omni::testing
