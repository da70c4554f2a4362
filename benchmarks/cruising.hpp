#pragma once
// What the benchmarks share: the host build of the firmware on the paper robot, cruising under the
// PI on one command, stepped by a benchmark loop.

#include <benchmark/benchmark.h>

#include "omni/plant/sim_robot.hpp"

namespace omni::benchmarks {

inline constexpr double kDtS = 0.001;

/// Steps robot (after a 2 s run-up) in the benchmark's loop, one physics step an iteration, and
/// reports real_time_factor: simulated seconds per wall-clock second.
inline void step_cruising(benchmark::State& state, plant::SimRobot& robot,
                          const firmware::Command<double>& command) {
  (void)robot.send(command);
  for (int k = 0; k < 2000; ++k) {  // past the run-up: measure cruising
    robot.step();
  }
  for (auto _ : state) {
    robot.step();
    benchmark::DoNotOptimize(robot.telemetry());
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(kDtS * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace omni::benchmarks
