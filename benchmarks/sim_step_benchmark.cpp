// How much the simulated robot costs per physics step, beside the bare Box2D step it builds on.
// Both run in one process, one after the other, so their ratio is measured under the same load.
//
//   build/release/benchmarks/sim_step_benchmark
//
// BM_Box2dStep: b2World::Step for one dynamic body shaped and weighted like the chassis (a circle,
// b2MassData, sleeping off), moving, no contacts: the floor of the simulator's speed.
// BM_SimRobotStep: SimRobot::step() on the paper robot driving Fig. 9's wheel speeds under the PI:
// motors, traction, encoders, the firmware every 15 ms and its telemetry.
// BM_WorldStepPerRobot/N: N of those robots in one SimWorld, one Box2D step for all of them.
// BM_TeamWorldStepPerRobot/N: the same in a team's world, where they collide with each other.
// BM_TeamWorldTalliedPerRobot/N: and the team's tally after every step, as a team's run keeps it.
// Reported per step; real_time_factor = simulated seconds per wall-clock second.

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <box2d/box2d.h>

#include "cruising.hpp"
#include "omni/plant/sim_robot.hpp"
#include "omni/plant/sim_world.hpp"
#include "omni/plant/team_tally.hpp"

namespace {

using omni::benchmarks::kDtS;

// A body shaped and weighted like the chassis, moving as it cruises; its fixture in the robots'
// collision group (they never collide with each other).
b2Body* chassis_like(b2World& world) {
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.allowSleep = false;
  b2Body* body = world.CreateBody(&def);
  b2CircleShape hull;
  hull.m_radius = 0.16f;
  b2FixtureDef fixture;
  fixture.shape = &hull;
  fixture.filter.groupIndex = -1;
  body->CreateFixture(&fixture);
  b2MassData mass{3.0f, b2Vec2(0.0f, 0.0f), 0.028f};
  body->SetMassData(&mass);
  body->SetLinearVelocity(b2Vec2(-0.589f, 0.0f));
  body->SetAngularVelocity(0.01f);
  return body;
}

void BM_Box2dStep(benchmark::State& state) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2Body* body = chassis_like(world);
  for (auto _ : state) {
    world.Step(static_cast<float>(kDtS), 8, 3);
    benchmark::DoNotOptimize(body->GetPosition());
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(kDtS * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Box2dStep);

// BM_Box2dStepPerBody/N: the same with N such bodies in one world (each its own island), reported
// per body (body_step_ns): what Box2D costs a robot of a batch, the floor under
// BM_WorldStepPerRobot/N.
void BM_Box2dStepPerBody(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  b2World world(b2Vec2(0.0f, 0.0f));
  for (int i = 0; i < n; ++i) {
    (void)chassis_like(world);
  }
  for (auto _ : state) {
    world.Step(static_cast<float>(kDtS), 8, 3);
  }
  state.counters["body_step_ns"] = benchmark::Counter(
      static_cast<double>(n) * static_cast<double>(state.iterations()) * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Box2dStepPerBody)->Arg(1)->Arg(16)->Arg(64);

void BM_SimRobotStep(benchmark::State& state) {
  omni::plant::RobotConfig config;
  config.firmware.command_timeout_s = 0.0;  // one command for the whole run
  config.tolerances.wheel_radius_scale = {1.0, 1.003, 0.997};
  config.tolerances.motor_constant_scale = {1.0, 0.95, 1.05};
  omni::plant::SimRobot robot(config);
  omni::benchmarks::step_cruising(
      state, robot, omni::firmware::make_command(omni::firmware::Mode::kWheelSpeeds, 0.0, 10.0, -10.0));
}
BENCHMARK(BM_SimRobotStep);

// N cruising robots (each its own seed; on a grid 0.5 m apart when spread) in the world, stepped
// past their run-up, then one SimWorld::step an iteration; reported per robot step (robot_step_ns)
// and as the world's real_time_factor (its simulated time over wall time).
void step_robots_in(benchmark::State& state, omni::plant::SimWorld& world, bool spread,
                    omni::plant::TeamTally* tally = nullptr) {
  const auto n = static_cast<int>(state.range(0));
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  for (int i = 0; i < n; ++i) {
    omni::plant::RobotConfig config;
    config.firmware.command_timeout_s = 0.0;
    config.tolerances.wheel_radius_scale = {1.0, 1.003, 0.997};
    config.tolerances.motor_constant_scale = {1.0, 0.95, 1.05};
    config.sim.seed = static_cast<std::uint64_t>(i + 1);
    if (spread) {
      config.sim.start_pose = {0.5 * (i % side), 0.5 * (i / side), 0.0};
    }
    (void)world.add(config).send(
        omni::firmware::make_command(omni::firmware::Mode::kWheelSpeeds, 0.0, 10.0, -10.0));
  }
  for (int k = 0; k < 2000; ++k) {  // past the run-up, as step_cruising
    world.step();
  }
  for (auto _ : state) {
    world.step();
    if (tally != nullptr) {
      tally->observe(world);
    }
  }
  const double robot_steps = static_cast<double>(n) * static_cast<double>(state.iterations());
  state.counters["robot_step_ns"] =
      benchmark::Counter(robot_steps * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["real_time_factor"] =
      benchmark::Counter(kDtS * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// BM_WorldStepPerRobot/N: N such robots in one SimWorld (a sweep's: they never collide), one Box2D
// step for all of them.
void BM_WorldStepPerRobot(benchmark::State& state) {
  omni::plant::SimWorld world(omni::plant::ArenaConfig{}, kDtS);
  step_robots_in(state, world, false);
}
BENCHMARK(BM_WorldStepPerRobot)->Arg(1)->Arg(4)->Arg(16)->Arg(64);

// BM_TeamWorldStepPerRobot/N: the same robots in a team's world (SimWorld::team: they collide with
// each other), on a grid 0.5 m apart and cruising together.
void BM_TeamWorldStepPerRobot(benchmark::State& state) {
  const std::unique_ptr<omni::plant::SimWorld> world = omni::plant::SimWorld::team(omni::plant::ArenaConfig{}, kDtS);
  step_robots_in(state, *world, true);
}
BENCHMARK(BM_TeamWorldStepPerRobot)->Arg(1)->Arg(4)->Arg(16)->Arg(64);

// BM_TeamWorldTalliedPerRobot/N: the same, and the team's tally (plant::TeamTally: least
// separation, robot contacts, ball touches) taken after every step, as a team's run takes it.
void BM_TeamWorldTalliedPerRobot(benchmark::State& state) {
  const std::unique_ptr<omni::plant::SimWorld> world = omni::plant::SimWorld::team(omni::plant::ArenaConfig{}, kDtS);
  omni::plant::TeamTally tally;
  step_robots_in(state, *world, true, &tally);
  benchmark::DoNotOptimize(tally.least_separation_m());
}
BENCHMARK(BM_TeamWorldTalliedPerRobot)->Arg(4)->Arg(16)->Arg(64);

}  // namespace

BENCHMARK_MAIN();
