// A ball in a team's world (omni/plant/ball.hpp): it rolls to a stop in the distance its rolling
// resistance gives, bounces off a wall with its restitution, is pushed by a robot that drives into
// it (a touch counted), is kicked by a robot's kicker when it lies in the kicker's zone, and is
// refused where robots do not collide, or with a bad field.
#include "omni/plant/ball.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>

#include "omni/core/checks.hpp"
#include "omni/plant/sim_robot.hpp"
#include "omni/plant/sim_world.hpp"

namespace omni::plant {
namespace {

constexpr double kG = 9.80665;

TEST(BallTest, ABallRollsToAStopInTheDistanceItsRollingResistanceGives) {
  const std::unique_ptr<SimWorld> world = SimWorld::team(ArenaConfig{}, 0.001);
  BallConfig config;
  Ball& ball = world->add_ball(config, 0.0, 0.0);
  ball.place(0.0, 0.0, 2.0, 0.0);
  int steps = 0;
  while (std::hypot(ball.vx_m_s(), ball.vy_m_s()) > 0.0 && steps < 20000) {
    world->step();
    ++steps;
  }
  const double want = 2.0 * 2.0 / (2.0 * config.rolling_resistance * kG);  // v^2 / (2 c g): 5.10 m
  EXPECT_NEAR(ball.x_m(), want, 0.002 * want);
  EXPECT_NEAR(steps * 0.001, 2.0 / (config.rolling_resistance * kG), 0.002);  // v / (c g)
  EXPECT_NEAR(ball.distance_m(), ball.x_m(), 1e-6);
  EXPECT_NEAR(ball.y_m(), 0.0, 1e-9);
  EXPECT_EQ(ball.robot_touches(), 0);
}

TEST(BallTest, ABallBouncesOffAWallWithItsRestitution) {
  ArenaConfig arena;
  arena.boxes = {{1.0, 0.0, 0.05, 1.0, 0.0}};  // a wall across x = 0.95
  const std::unique_ptr<SimWorld> world = SimWorld::team(arena, 0.001);
  BallConfig config;
  config.rolling_resistance = 0.0;
  Ball& ball = world->add_ball(config, 0.0, 0.0);
  ball.place(0.0, 0.0, 3.0, 0.0);
  for (int k = 0; k < 1000; ++k) {
    world->step();
  }
  EXPECT_LT(ball.x_m(), 0.95);
  EXPECT_NEAR(ball.vx_m_s(), -config.restitution * 3.0, 0.01 * 3.0);
  EXPECT_NEAR(ball.vy_m_s(), 0.0, 1e-6);
}

TEST(BallTest, ARobotDrivingIntoABallPushesItAndTouchesIt) {
  const std::unique_ptr<SimWorld> world = SimWorld::team(ArenaConfig{}, 0.001);
  RobotConfig c;
  c.firmware.command_timeout_s = 0.0;
  SimRobot& robot = world->add(c);
  Ball& ball = world->add_ball(BallConfig{}, 0.4, 0.0);
  (void)robot.send(firmware::make_command(firmware::Mode::kBodyTwist, 0.5, 0.0, 0.0, 1));
  for (int k = 0; k < 2000; ++k) {
    world->step();
  }
  EXPECT_GE(ball.robot_touches(), 1);
  EXPECT_GT(ball.x_m(), robot.ground_truth().X_WB.x + c.chassis.collision_radius_m);  // ahead of it
  EXPECT_GT(ball.x_m(), 0.5);        // moved
  EXPECT_GT(ball.distance_m(), 0.1);
  EXPECT_TRUE(robot.ground_truth().contact_impulse_n_s > 0.0);
}

// A robot at rest, its kicker fired with the ball 1 cm ahead of its front (-x_B): after the tick's
// step the ball moves off at J / m along -x_B, and the chassis the other way at J / M, their
// momenta equal and opposite, before the floor's next step acts on the chassis.
TEST(BallTest, AKickGivesTheBallInItsZoneTheImpulseAndTheChassisTheOpposite) {
  constexpr double kFloatTol = 1e-6;  // Box2D keeps velocities in floats
  const std::unique_ptr<SimWorld> world = SimWorld::team(ArenaConfig{}, 0.001);
  RobotConfig c;
  c.kicker = KickerConfig{};  // 0.1 N s, reach 2 cm, width 8 cm
  SimRobot& robot = world->add(c);
  BallConfig b;
  b.rolling_resistance = 0.0;
  const double ahead = c.chassis.collision_radius_m + b.radius_m + 0.01;  // 0.1915 m
  Ball& ball = world->add_ball(b, -ahead, 0.0);
  firmware::Command<double> kick = firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, 1);
  kick.kick = true;
  (void)robot.send(kick);
  int steps = 0;
  while (robot.telemetry().kicks == 0 && steps < 100) {
    world->step();
    ++steps;
  }
  EXPECT_EQ(steps, 15);  // the next tick, 15 ms
  EXPECT_EQ(ball.kicks(), 1);
  EXPECT_EQ(robot.telemetry().kicker, firmware::KickerState::kCharging);
  const double j = c.kicker->impulse_n_s;
  EXPECT_NEAR(ball.vx_m_s(), -j / b.mass_kg, kFloatTol * j / b.mass_kg);  // -2.174 m/s
  EXPECT_NEAR(ball.vy_m_s(), 0.0, kFloatTol);
  const Twist2 twist_B = robot.ground_truth().twist_B;  // heading 0: body frame = world frame
  EXPECT_NEAR(twist_B.vx, j / c.chassis.mass_kg, kFloatTol);  // +0.0333 m/s
  EXPECT_NEAR(twist_B.vy, 0.0, kFloatTol);
  EXPECT_NEAR(twist_B.omega, 0.0, kFloatTol);  // the impulse's line passes through the centre
  EXPECT_NEAR(b.mass_kg * ball.vx_m_s() + c.chassis.mass_kg * twist_B.vx, 0.0, kFloatTol);
  for (int k = 0; k < 500; ++k) {
    world->step();
  }
  EXPECT_LT(ball.x_m(), -ahead - 1.0);  // 0.5 s at 2.17 m/s: 1.09 m on
  EXPECT_EQ(ball.kicks(), 1);           // the request holds, the kicker recharges (1 s)
}

TEST(BallTest, AKickStrikesNoBallOutsideItsZoneAndARobotWithoutAKickerNone) {
  for (const double y : {0.05, 0.0}) {  // beside the zone (half width 4 cm); ahead, but no kicker
    const std::unique_ptr<SimWorld> world = SimWorld::team(ArenaConfig{}, 0.001);
    RobotConfig c;
    if (y != 0.0) {
      c.kicker = KickerConfig{};
    }
    SimRobot& robot = world->add(c);
    Ball& ball = world->add_ball(BallConfig{}, -0.19, y);
    firmware::Command<double> kick = firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, 1);
    kick.kick = true;
    (void)robot.send(kick);
    for (int k = 0; k < 100; ++k) {
      world->step();
    }
    EXPECT_EQ(robot.telemetry().kicks, y != 0.0 ? 1u : 0u) << y;  // the firmware fires regardless
    EXPECT_EQ(ball.kicks(), 0) << y;
    EXPECT_EQ(ball.vx_m_s(), 0.0) << y;
  }
}

TEST(BallTest, ABallOutsideATeamsWorldOrWithABadFieldIsRefused) {
  SimWorld sweep_world(ArenaConfig{}, 0.001);
  EXPECT_THROW((void)sweep_world.add_ball(BallConfig{}, 0.0, 0.0), std::invalid_argument);
  const std::unique_ptr<SimWorld> team = SimWorld::team(ArenaConfig{}, 0.001);
  BallConfig bad;
  bad.mass_kg = 0.0;
  try {
    (void)team->add_ball(bad, 0.0, 0.0);
    ADD_FAILURE() << "a ball of no mass";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "ball.mass_kg");
  }
  bad = BallConfig{};
  bad.restitution = 1.5;
  EXPECT_THROW((void)team->add_ball(bad, 0.0, 0.0), ConfigError);
  EXPECT_TRUE(team->balls().empty());
}

}  // namespace
}  // namespace omni::plant
