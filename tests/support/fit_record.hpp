#pragma once
// A fit record made on the built-in simulator: case c of scenario s run on robot at seed, taken by
// the bench's runner (the synthetic records of fit_test and sysid_test).

#include <cstdint>
#include <string>

#include "omni/bench/experiment.hpp"
#include "omni/fit/fit.hpp"
#include "omni/link/sim_link.hpp"

namespace omni::testing {

inline fit::Record simulated_record(const plant::RobotConfig& robot, const bench::Scenario& s, const bench::Case& c,
                                    std::uint64_t seed, const std::string& source) {
  link::SimLink sim(link::configured(robot, link::RobotSetup{seed, c.overrides.lifted, {}, {}, {}}));
  const bench::CaseRun run = bench::run_case(sim, s, c, seed);
  return fit::record_of(run, c, robot, source);
}

}  // namespace omni::testing
