// How much the simulated robot costs per physics step, beside the bare Box2D step it builds on.
// Both run in one process, one after the other, so their ratio is measured under the same load.
//
//   build/release/benchmarks/sim_step_benchmark
//
// BM_Box2dStep: b2World::Step for one dynamic body shaped and weighted like the chassis (a circle,
// b2MassData, sleeping off), moving, no contacts: the floor of the simulator's speed.
// BM_SimRobotStep: SimRobot::step() on the paper robot driving Fig. 9's wheel speeds under the PI:
// motors, traction, encoders, the firmware every 15 ms and its telemetry.
// Reported per step; real_time_factor = simulated seconds per wall-clock second.

#include <benchmark/benchmark.h>
#include <box2d/box2d.h>

#include "cruising.hpp"
#include "omni/plant/sim_robot.hpp"

namespace {

using omni::benchmarks::kDtS;

void BM_Box2dStep(benchmark::State& state) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.allowSleep = false;
  b2Body* body = world.CreateBody(&def);
  b2CircleShape hull;
  hull.m_radius = 0.16f;
  body->CreateFixture(&hull, 0.0f);
  b2MassData mass{3.0f, b2Vec2(0.0f, 0.0f), 0.028f};
  body->SetMassData(&mass);
  body->SetLinearVelocity(b2Vec2(-0.589f, 0.0f));
  body->SetAngularVelocity(0.01f);
  for (auto _ : state) {
    world.Step(static_cast<float>(kDtS), 8, 3);
    benchmark::DoNotOptimize(body->GetPosition());
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(kDtS * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Box2dStep);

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

}  // namespace

BENCHMARK_MAIN();
