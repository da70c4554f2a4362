// What a time-optimal plan costs: a 2-D bang-bang to a seeded random goal from a random moving
// start (24 bisection steps of the limits' split, two 1-D plans each), and a 1-D plan alone; the
// other references (an 8-waypoint path, a circle and a figure-eight with their arc-length tables, an
// intercept's search); and one tick of the bench's tracker beside one tick of the simulated robot
// it drives (SimLink: the firmware period's 15 physics steps), measured in one run so that their
// ratio is what tracking adds to a simulated tick.
//
//   build/release/benchmarks/motion_benchmark

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "omni/bench/motion_reference.hpp"
#include "omni/bench/path_distance.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/motion/bang_bang.hpp"
#include "omni/motion/path.hpp"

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

void BM_PlanPath8(benchmark::State& state) {
  const std::vector<Start> goals = starts();
  std::size_t k = 0;
  for (auto _ : state) {
    double xy[8][2];
    for (int i = 0; i < 8; ++i) {
      const Start& s = goals[k++ % goals.size()];
      xy[i][0] = s.x1;
      xy[i][1] = s.y1;
    }
    benchmark::DoNotOptimize(omni::motion::WaypointPath<double, 32>::plan(0.0, 0.0, xy, 8, 0.8, 0.2, 0.6));
  }
}
BENCHMARK(BM_PlanPath8);

void BM_PlanCurve(benchmark::State& state) {
  const auto shape = state.range(0) == 0 ? omni::motion::kCircle : omni::motion::kFigureEight;
  for (auto _ : state) {
    benchmark::DoNotOptimize(omni::motion::ClosedCurve<double>::plan(shape, 1.0, 1.0, 0.3, 0.6, 0.0, 0.0, 0.0));
  }
  state.SetLabel(state.range(0) == 0 ? "circle" : "figure-eight");
}
BENCHMARK(BM_PlanCurve)->Arg(0)->Arg(1);

void BM_InterceptTime(benchmark::State& state) {
  const std::vector<Start> goals = starts();
  std::size_t k = 0;
  for (auto _ : state) {
    const Start& s = goals[k++ % goals.size()];
    const omni::motion::MovingTarget<double> ball = {s.x1, s.y1, 0.3 * s.vx0, 0.3 * s.vy0, true, -3, 3, -2, 2};
    benchmark::DoNotOptimize(omni::motion::intercept_time(0.0, 0.0, 0.0, 0.0, ball, 0.79, 0.61, 60.0, 0.05));
  }
}
BENCHMARK(BM_InterceptTime);

// One firmware tick of the paper robot in process: a body twist sent, the tick stepped (15 physics
// steps of 1 ms) and its telemetry and ground truth read.
void BM_SimulatedTick(benchmark::State& state) {
  omni::link::SimLink robot{omni::plant::RobotConfig{}};
  omni::link::TickSample tick;
  std::uint32_t seq = 0;
  for (auto _ : state) {
    (void)robot.send(omni::firmware::make_command(omni::firmware::Mode::kBodyTwist, 0.3, 0.0, 0.0, ++seq));
    benchmark::DoNotOptimize(robot.next(tick));
  }
}
BENCHMARK(BM_SimulatedTick);

// What the bench's tracker adds to a tick: the twist for a circle's reference and the tick's
// recorded sample, from an estimate that follows the reference.
void BM_TrackerTick(benchmark::State& state) {
  omni::bench::Segment circle;
  circle.command = omni::bench::CommandKind::kCircle;
  circle.motion.radius_m = 0.5;
  circle.motion.speed_mps = 0.3;
  circle.motion.laps = 1000.0;
  omni::bench::MotionReference reference(circle, omni::Pose2{}, omni::bench::MotionSetup{}, 0.015);
  double t = 0.0;
  omni::Pose2 estimate;
  for (auto _ : state) {
    benchmark::DoNotOptimize(reference.command(t, estimate));
    t += 0.015;
    const omni::bench::MotionSample recorded = reference.sample(t);  // as the runner records it
    estimate = recorded.reference;
    benchmark::DoNotOptimize(recorded);
  }
}
BENCHMARK(BM_TrackerTick);

// The tracking metrics' distance from each of a segment's N poses to its reference path of N
// points (one lap of a circle at 0.3 m/s, one point a tick, 4.5 mm apart; the pose 1 cm outside
// it): the plain loop over every segment (N squared) beside the tree the metrics use (N log N),
// which gives the same numbers. Where a path passes the same place L times (a circle's laps) the
// tree measures each pass there: N L log N.
std::vector<omni::bench::PathPoint> circle_points(std::size_t n) {
  std::vector<omni::bench::PathPoint> out;
  const double radius = 0.0045 * static_cast<double>(n) / (2.0 * 3.141592653589793);
  for (std::size_t k = 0; k < n; ++k) {
    const double a = 2.0 * 3.141592653589793 * static_cast<double>(k) / static_cast<double>(n);
    out.push_back({radius * std::cos(a), radius * std::sin(a)});
  }
  return out;
}

void BM_PathDistancePlain(benchmark::State& state) {
  const auto path = circle_points(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    const double out = 1.0 + 0.01 / std::hypot(path[0][0], path[0][1]);
    double sum = 0.0;
    for (const auto& p : path) {
      sum += omni::bench::distance_to_polyline(out * p[0], out * p[1], path);
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_PathDistancePlain)->Arg(1600)->Arg(6400)->Unit(benchmark::kMillisecond);

void BM_PathDistanceTree(benchmark::State& state) {
  const auto path = circle_points(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    const omni::bench::PolylineDistance to_path(path);
    const double out = 1.0 + 0.01 / std::hypot(path[0][0], path[0][1]);
    double sum = 0.0;
    for (std::size_t k = 0; k < path.size(); ++k) {
      sum += to_path(out * path[k][0], out * path[k][1], k);
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_PathDistanceTree)->Arg(1600)->Arg(6400)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
