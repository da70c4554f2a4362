// What LCM costs the bench, measured in one run over UDP multicast on the loopback (run it in a
// private network namespace, docs/performance.md):
//   BM_RawPingPong:    a 16-byte message there and back between two LCM instances (the floor);
//   BM_LockstepTick:   one lockstep firmware tick through SimNode and LcmLink (step request,
//                      telemetry, ground truth, reply): compare with the ping-pong;
//   BM_RealtimeJitter: SimNode::run ticking by the wall clock at 15 ms (absolute deadlines), in the
//                      default scheduling class (/0) and in SCHED_FIFO (/10): its ticks' lateness
//                      and the arrival times of its telemetry at a subscriber (p50/p99/max
//                      deviation from the period).
// The two LCM ends run on two threads, as two processes would.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>
#include <lcm/lcm-cpp.hpp>

#include "omni/link/lcm_link.hpp"
#include "omni/link/pacer.hpp"
#include "omni/link/sim_node.hpp"
#include "omni/plant/robot_config.hpp"

namespace {

std::string url() {
  const char* env = std::getenv("OMNI_BENCH_LCM_URL");
  return env != nullptr ? env : "udpm://239.255.76.67:7667?ttl=0";
}

struct Echo {
  lcm::LCM* bus;
  void on(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    bus->publish("BENCH_PONG", rbuf->data, rbuf->data_size);
  }
};

struct Counter {
  std::atomic<int> got{0};
  void on(const lcm::ReceiveBuffer*, const std::string&) { ++got; }
};

// Runs handle() on bus until stop.
void serve(lcm::LCM& bus, const std::atomic<bool>& stop) {
  while (!stop) {
    bus.handleTimeout(20);
  }
}

void BM_RawPingPong(benchmark::State& state) {
  lcm::LCM a(url());
  lcm::LCM b(url());
  if (!a.good() || !b.good()) {
    state.SkipWithError("no LCM bus");
    return;
  }
  Echo echo{&b};
  b.subscribe("BENCH_PING", &Echo::on, &echo);
  Counter pongs;
  a.subscribe("BENCH_PONG", &Counter::on, &pongs);
  std::atomic<bool> stop{false};
  std::thread server([&] { serve(b, stop); });
  const char payload[16] = "ping-pong-bytes";
  for (auto _ : state) {
    const int before = pongs.got;
    a.publish("BENCH_PING", payload, sizeof payload);
    while (pongs.got == before) {
      a.handleTimeout(100);
    }
  }
  stop = true;
  server.join();
}
BENCHMARK(BM_RawPingPong)->UseRealTime();

void BM_LockstepTick(benchmark::State& state) {
  lcm::LCM robot_bus(url());
  lcm::LCM bench_bus(url());
  omni::plant::RobotConfig config;
  config.firmware.command_timeout_s = 0.0;
  omni::link::SimNode node(robot_bus, config, {"bench", true, "benchmark", {}, {}});
  std::atomic<bool> stop{false};
  std::thread robot([&] { serve(robot_bus, stop); });
  {
    omni::link::LcmLink link(bench_bus, {"bench", true, 2.0, std::nullopt, 0, false});
    (void)link.send(omni::firmware::make_command(omni::firmware::Mode::kWheelSpeeds, 0.0, 10.0, -10.0, 1));
    omni::link::TickSample t;
    for (auto _ : state) {
      if (link.next(t) != omni::link::LinkStatus::kOk) {
        state.SkipWithError("link lost");
        break;
      }
    }
    state.counters["real_time_factor"] = benchmark::Counter(
        0.015 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  }
  stop = true;
  robot.join();
}
BENCHMARK(BM_LockstepTick)->UseRealTime();

struct Arrivals {
  std::vector<std::chrono::steady_clock::time_point> times;
  void on(const lcm::ReceiveBuffer*, const std::string&) {
    times.push_back(std::chrono::steady_clock::now());
  }
};

// Arg: the SCHED_FIFO priority (0: the default class) of a thread that then builds both LCM ends,
// whose own receive threads inherit it, as omni-sim's do. The node serves as omni-sim does
// (SimNode::run: absolute deadlines); reported: its ticks' lateness after their instants
// (tick_late_*) and the telemetry's arrival deviation from the 15 ms period at a subscriber.
void BM_RealtimeJitter(benchmark::State& state) {
  const int priority = static_cast<int>(state.range(0));
  Arrivals arrivals;
  arrivals.times.reserve(1000);
  std::string scheduling;
  omni::link::SimNode::Pacing pacing;
  for (auto _ : state) {
    std::thread whole([&] {
      scheduling = omni::link::use_realtime_scheduling(priority);
      lcm::LCM robot_bus(url());
      lcm::LCM listen_bus(url());
      omni::link::SimNode node(robot_bus, omni::plant::RobotConfig{}, {"rt", false, "benchmark", {}, {}});
      listen_bus.subscribe("rt/TELEMETRY", &Arrivals::on, &arrivals)->setQueueCapacity(1000);
      std::atomic<bool> stop{false};
      std::thread listener([&] { serve(listen_bus, stop); });
      const std::atomic<bool> never{false};
      node.run(never, 6.0);  // 400 ticks
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      stop = true;
      listener.join();
      pacing = node.pacing();
    });
    whole.join();
  }
  std::vector<double> deviation_us;
  for (std::size_t k = 1; k < arrivals.times.size(); ++k) {
    const double dt =
        std::chrono::duration<double, std::micro>(arrivals.times[k] - arrivals.times[k - 1]).count();
    deviation_us.push_back(std::abs(dt - 15000.0));
  }
  std::sort(deviation_us.begin(), deviation_us.end());
  if (deviation_us.empty()) {
    state.SkipWithError("no telemetry arrived");
    return;
  }
  const auto at = [&deviation_us](double p) {
    return deviation_us[static_cast<std::size_t>(p * static_cast<double>(deviation_us.size() - 1))];
  };
  state.SetLabel(scheduling);
  state.counters["ticks"] = static_cast<double>(arrivals.times.size());
  state.counters["jitter_p50_us"] = at(0.50);
  state.counters["jitter_p99_us"] = at(0.99);
  state.counters["jitter_max_us"] = deviation_us.back();
  state.counters["tick_late_p50_us"] = pacing.p50_us;
  state.counters["tick_late_p99_us"] = pacing.p99_us;
  state.counters["tick_late_max_us"] = pacing.max_us;
}
BENCHMARK(BM_RealtimeJitter)->Arg(0)->Arg(10)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
