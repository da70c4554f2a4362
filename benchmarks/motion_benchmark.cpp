// What a time-optimal plan costs: a 2-D bang-bang to a seeded random goal from a random moving
// start (24 bisection steps of the limits' split, two 1-D plans each), and a 1-D plan alone.
//
//   build/release/benchmarks/motion_benchmark

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "omni/motion/bang_bang.hpp"

namespace {

struct Start {
  double x0, y0, vx0, vy0, x1, y1;
};

std::vector<Start> starts() {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  std::uniform_real_distribution<double> vel(-0.8, 0.8);
  std::vector<Start> out(1024);
  for (Start& s : out) {
    s = {pos(rng), pos(rng), vel(rng), vel(rng), pos(rng), pos(rng)};
  }
  return out;
}

void BM_Plan2D(benchmark::State& state) {
  const std::vector<Start> goals = starts();
  std::size_t k = 0;
  for (auto _ : state) {
    const Start& s = goals[k++ % goals.size()];
    benchmark::DoNotOptimize(
        omni::motion::BangBang2D<double>::plan(s.x0, s.y0, s.vx0, s.vy0, s.x1, s.y1, 1.0, 0.8));
  }
}
BENCHMARK(BM_Plan2D);

void BM_Plan1D(benchmark::State& state) {
  const std::vector<Start> goals = starts();
  std::size_t k = 0;
  for (auto _ : state) {
    const Start& s = goals[k++ % goals.size()];
    benchmark::DoNotOptimize(omni::motion::BangBang1D<double>::plan(s.x0, s.vx0, s.x1, 1.0, 0.8));
  }
}
BENCHMARK(BM_Plan1D);

}  // namespace

BENCHMARK_MAIN();
