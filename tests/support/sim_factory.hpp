#pragma once
// The built-in simulator as the robot of every case a test's scenario runs.

#include <cstdint>
#include <memory>

#include "omni/bench/experiment.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::testing {

/// A LinkFactory of simulated robots: base with the case's seed, lifted where the case says so.
inline bench::LinkFactory sim_factory(plant::RobotConfig base = {}) {
  return [base](const bench::Case& c, std::uint64_t seed) {
    plant::RobotConfig config = base;
    config.sim.seed = seed;
    if (c.overrides.lifted) {
      config.sim.lifted = *c.overrides.lifted;
    }
    return std::unique_ptr<link::RobotLink>(new link::SimLink(config));
  };
}

}  // namespace omni::testing
