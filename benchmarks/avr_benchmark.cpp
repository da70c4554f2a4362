// How fast the sketch's own binary runs on the emulated board, with the plant attached and without,
// beside the host build of the firmware on the same plant. One process, one after the other, so the
// ratios are measured under the same load.
//
//   build/release/benchmarks/avr_benchmark
//
// BM_AvrRobotStep: AvrRobot::step(): 16 000 cycles of the ATmega2560 (the sketch's loop, its
// interrupts, the UART) with the Hall edges and the PWM duty joined to the plant, then the plant's
// step; the paper robot cruising at Fig. 9's wheel speeds under the PI.
// BM_AvrBoardOnly: the same 16 000 cycles of the idle sketch, no plant: the emulation alone.
// BM_HostStep: SimRobot::step() on the same robot and command: the host build of the firmware core.
// real_time_factor = emulated (simulated) seconds per wall-clock second.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "cruising.hpp"
#include "omni/avr/avr_board.hpp"
#include "omni/avr/avr_link.hpp"
#include "omni/avr/avr_robot.hpp"
#include "omni/firmware/serial_codec.hpp"
#include "omni/plant/sim_robot.hpp"

namespace {

using omni::benchmarks::kDtS;

omni::plant::RobotConfig cruising_robot() {
  omni::plant::RobotConfig config;
  config.firmware.command_timeout_s = 0.0;  // one command for the whole run
  return config;
}

const omni::firmware::Command<double> kCommand =
    omni::firmware::make_command(omni::firmware::Mode::kWheelSpeeds, 0.0, 10.0, -10.0);

void BM_AvrRobotStep(benchmark::State& state) {
  omni::plant::RobotConfig config = cruising_robot();
  config.firmware.command_timeout_s = 0.5;  // the sketch's own watchdog: the command is resent
  omni::avr::AvrRobot robot(config, omni::avr::built_sketch_elf());
  std::uint8_t frame[omni::firmware::serial::kMaxEncoded];
  const int n = omni::firmware::serial::encode_command(kCommand, frame);
  std::vector<std::uint8_t> out;
  std::int64_t k = 0;
  const auto step = [&] {
    if (k++ % 100 == 0) {
      robot.board().uart_send(frame, static_cast<std::size_t>(n));
    }
    (void)robot.step();
    robot.board().take_uart_output(out);
  };
  for (int i = 0; i < 2000; ++i) {  // past the run-up: measure cruising
    step();
  }
  for (auto _ : state) {
    step();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(kDtS * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AvrRobotStep);

void BM_AvrBoardOnly(benchmark::State& state) {
  omni::avr::AvrBoard board(omni::avr::built_sketch_elf());
  std::vector<std::uint8_t> out;
  std::uint64_t until = 0;
  for (auto _ : state) {
    until += 16000;
    (void)board.run_until(until);
    board.take_uart_output(out);
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(kDtS * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AvrBoardOnly);

void BM_HostStep(benchmark::State& state) {
  omni::plant::SimRobot robot(cruising_robot());
  omni::benchmarks::step_cruising(state, robot, kCommand);
}
BENCHMARK(BM_HostStep);

}  // namespace

BENCHMARK_MAIN();
