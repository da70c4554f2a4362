#include "omni/plant/sim_robot.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

#include <gtest/gtest.h>

#include "omni/core/odometry.hpp"
#include "omni/plant/dc_motor.hpp"

namespace omni::plant {
namespace {

using firmware::Mode;

constexpr double kPaperTopSpeedMps = 1.13;   // Table 3
constexpr double kPaperSpinRadps = 7.5;      // Table 3
constexpr double kPaperBandRel = 0.05;

SimRobot::Command command(Mode mode, double a, double b, double c, std::uint32_t sequence = 1) {
  return firmware::make_command(mode, a, b, c, sequence);
}

void run_for(SimRobot& robot, double seconds) {
  const auto steps = static_cast<std::int64_t>(std::llround(seconds / robot.config().sim.physics_dt_s));
  for (std::int64_t k = 0; k < steps; ++k) {
    robot.step();
  }
}

RobotConfig no_watchdog() {
  RobotConfig c;
  c.firmware.command_timeout_s = 0.0;
  return c;
}

TEST(SimRobotTest, TwoWheelsAtFullPwmReachThePapersTopSpeed) {
  SimRobot dut(no_watchdog());
  (void)dut.send(command(Mode::kRawPwm, 0, 255, -255));
  run_for(dut, 4.0);
  const Twist2 v = dut.ground_truth().twist_B;
  const double speed = std::hypot(v.vx, v.vy);
  EXPECT_NEAR(speed, kPaperTopSpeedMps, kPaperBandRel * kPaperTopSpeedMps);
  EXPECT_LT(v.vx, 0.0);  // the paper's "forward" is -x_B (docs/kinematics.md)
}

TEST(SimRobotTest, TopSpeedMatchesTheHandDerivedForceBalance) {
  // Wheels 2 and 3 at +-12 V, wheel 1 braked and sliding on its rollers. At steady speed along -x:
  // the three rollers slide (wheel 1 at v, wheels 2 and 3 at v/2 across), each resisting with
  // c_roll N = 0.005 * 9.80665 N; their x components add to 2 c_roll N, which the drive forces F of
  // wheels 2 and 3 balance: 2 F sin(60 deg) = 2 c_roll N, F = 0.056619 N. Each driven wheel:
  // eta K (12 - K w) / R - b w = c + c_rr N r + r F, so
  // w = (0.567 - 0.02 - 0.06 * 9.80665 * 0.051 - 0.051 F) / (0.7 * 0.54^2 / 8 + 0.0013) = 19.172 rad/s,
  // and v = 2 r w / sqrt(3).
  const double n = 3.0 * kGravity / 3.0;
  const double f = 2.0 * 0.005 * n / (2.0 * std::sin(std::numbers::pi / 3.0));
  const double w = (0.7 * 0.54 * 12.0 / 8.0 - 0.02 - 0.06 * n * 0.051 - 0.051 * f) /
                   (0.7 * 0.54 * 0.54 / 8.0 + 0.0013);
  SimRobot dut(no_watchdog());
  (void)dut.send(command(Mode::kRawPwm, 0, 255, -255));
  run_for(dut, 5.0);
  const GroundTruth truth = dut.ground_truth();
  EXPECT_NEAR(truth.wheel_speed_rad_s[1], w, 1e-4 * w);
  EXPECT_NEAR(truth.wheel_speed_rad_s[2], -w, 1e-4 * w);
  EXPECT_NEAR(-truth.twist_B.vx, 2.0 * 0.051 * w / std::sqrt(3.0), 1e-4);
  // The rollers are nearly free: each resists with c_roll N = 0.049 N, and no more.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::abs(dut.plant().wheel(i).roller_force_n), 0.005 * n, 1e-6) << i;
  }
  // Box2D keeps velocities in float: rounding 1.13 m/s to float each step is an impulse of up to
  // m ulp(v) / h = 3 * 1.2e-7 / 0.001 = 3.6e-4 N that the wheels answer, hence the tolerance.
  EXPECT_NEAR(dut.plant().wheel(1).traction_force_n, f, 5e-4);
}

TEST(SimRobotTest, ThreeWheelsAtFullPwmReachThePapersSpinRate) {
  SimRobot dut(no_watchdog());
  (void)dut.send(command(Mode::kRawPwm, 255, 255, 255));
  run_for(dut, 4.0);
  EXPECT_NEAR(dut.ground_truth().twist_B.omega, kPaperSpinRadps, kPaperBandRel * kPaperSpinRadps);
}

TEST(SimRobotTest, AboveTheFrictionCapTheWheelSlipsAndTheForceIsMuN) {
  RobotConfig c = no_watchdog();
  c.traction.mu = 0.05;  // an icy floor: 0.49 N per wheel
  SimRobot dut(c);
  (void)dut.send(command(Mode::kRawPwm, 0, 255, -255));
  run_for(dut, 0.3);
  const double mu_n = 0.05 * kGravity;
  EXPECT_NEAR(std::abs(dut.plant().wheel(1).traction_force_n), mu_n, 1e-9);
  EXPECT_NEAR(std::abs(dut.plant().wheel(2).traction_force_n), mu_n, 1e-9);
  EXPECT_GT(std::abs(dut.ground_truth().slip_m_s[1]), 0.1);  // regression guard: observed 0.82 m/s
}

TEST(SimRobotTest, BelowTheCapOdometryEqualsGroundTruthWithinQuantisation) {
  SimRobot dut(no_watchdog());
  Odometry odometry(dut.nominal_kinematics(), dut.config().counts_per_rev());
  (void)dut.send(command(Mode::kWheelSpeeds, 0, 10, -10));
  std::int32_t last[3] = {0, 0, 0};
  double worst_slip = 0.0;
  for (int tick = 0; tick < 200; ++tick) {  // 3 s
    dut.advance_tick();
    const auto& t = dut.telemetry();
    CountDeltas delta{};
    for (int i = 0; i < 3; ++i) {
      delta[static_cast<std::size_t>(i)] = t.counts[i] - last[i];
      last[i] = t.counts[i];
      worst_slip = std::max(worst_slip, std::abs(dut.ground_truth().slip_m_s[static_cast<std::size_t>(i)]));
    }
    odometry.update(delta);
  }
  const Pose2 truth = dut.ground_truth().X_WB;
  // One count of wheel travel is r 2 pi / 550 = 0.58 mm; the heading estimate wobbles by up to three
  // counts' worth, r/(3R) 3 (2 pi / 550) = 4.5 mrad, laid along the path (1.34 m here): 6 mm.
  const double travelled = odometry.path_length_m();
  const double bound = 2 * 0.00058 + travelled * 0.0045;
  // regression guard: observed 1.34 m (2026-12-16), bound a loose floor under 0.589 m/s x 3 s
  EXPECT_GT(travelled, 1.2);  // 0.589 m/s after a ~1 s run-up under the PI
  EXPECT_NEAR(odometry.pose().x, truth.x, bound);
  EXPECT_NEAR(odometry.pose().y, truth.y, bound);
  EXPECT_NEAR(odometry.pose().theta, truth.theta, 0.0045);
  EXPECT_LT(worst_slip, 1e-6);  // the wheels grip throughout
}

TEST(SimRobotTest, ResultsAgreeForPhysicsStepsOfHalfOneAndTwoMilliseconds) {
  Pose2 poses[3];
  Twist2 twists[3];
  const double steps[3] = {0.0005, 0.001, 0.002};
  for (int k = 0; k < 3; ++k) {
    RobotConfig c = no_watchdog();
    c.firmware.period_s = 0.03;  // a whole multiple of all three steps
    c.sim.physics_dt_s = steps[k];
    c.tolerances.motor_constant_scale = {1.0, 0.95, 1.05};  // so that the robot also turns
    SimRobot dut(c);
    (void)dut.send(command(Mode::kRawPwm, 0, 200, -255));
    run_for(dut, 3.0);
    poses[k] = dut.ground_truth().X_WB;
    twists[k] = dut.ground_truth().twist_B;
  }
  for (int k = 1; k < 3; ++k) {
    SCOPED_TRACE(steps[k]);
    // After 2.6 m and 0.9 rad of turning: within 1 mm and 1 mrad of the 0.5 ms run (what remains is
    // Box2D's first-order position update during the run-up).
    // regression guard: observed 0.47, 0.93 mm, 0.69 mrad at 2 ms (2026-12-16); y has 7 % margin
    EXPECT_NEAR(poses[k].x, poses[0].x, 1e-3);
    EXPECT_NEAR(poses[k].y, poses[0].y, 1e-3);
    EXPECT_NEAR(poses[k].theta, poses[0].theta, 1e-3);
    EXPECT_NEAR(twists[k].vx, twists[0].vx, 1e-4);
    EXPECT_NEAR(twists[k].omega, twists[0].omega, 1e-4);
  }
  EXPECT_GT(std::abs(poses[0].theta), 0.3);  // regression guard: observed -0.89 rad, bound: it turns
}

TEST(SimRobotTest, EnergyDoesNotDependOnThePhysicsStep) {
  // The current of a step is taken at the end-of-step wheel speed, the speed the implicit motor
  // torque acted at; taken before the traction impulses (until 2026-12-17) the energy of this run
  // moved by percents between steps of 0.5 and 7.5 ms.
  const double steps[5] = {0.0005, 0.001, 0.0025, 0.005, 0.0075};
  double energy[5] = {};
  for (int k = 0; k < 5; ++k) {
    RobotConfig c = no_watchdog();
    c.firmware.period_s = 0.015;  // a whole multiple of every step
    c.sim.physics_dt_s = steps[k];
    c.tolerances.motor_constant_scale = {1.0, 0.95, 1.05};
    SimRobot dut(c);
    (void)dut.send(command(Mode::kRawPwm, 0, 200, -255));
    run_for(dut, 1.5);
    (void)dut.send(command(Mode::kRawPwm, -120, 0, 255, 2));
    run_for(dut, 1.5);
    energy[k] = dut.ground_truth().energy_j;
  }
  EXPECT_GT(energy[0], 10.0);  // regression guard: it drives (observed 26.80 J)
  for (int k = 1; k < 5; ++k) {
    SCOPED_TRACE(steps[k]);
    // observed at most 6.7e-4 (7.5 ms; 2026-12-17); 4.8e-2 with the current before the impulses
    EXPECT_NEAR(energy[k] / energy[0], 1.0, 1e-3);
  }
}

TEST(SimRobotTest, ALiftedWheelAtItsFreeSpeedDrawsVTimesTheCurrentOfThatSpeed) {
  RobotConfig c = no_watchdog();
  c.sim.lifted = true;
  SimRobot dut(c);
  (void)dut.send(command(Mode::kRawPwm, 255, 0, 0));
  run_for(dut, 3.0);
  const double e0 = dut.ground_truth().energy_j;
  run_for(dut, 1.0);
  const GroundTruth truth = dut.ground_truth();
  const DcMotorParams motor;
  const double v = truth.voltage_v[0];
  const double expected = v * (v - motor.torque_constant * truth.wheel_speed_rad_s[0]) /
                          motor.resistance_ohm;  // W, over 1 s
  EXPECT_NEAR(truth.current_a[0],
              (v - motor.torque_constant * truth.wheel_speed_rad_s[0]) / motor.resistance_ohm, 1e-12);
  EXPECT_NEAR((truth.energy_j - e0) / expected, 1.0, 1e-9);
}

TEST(SimRobotTest, ASkiddingWheelSlidesAtItsTractionLimitAndAGrippingOneDoesNotSlip) {
  // Full PWM from rest on a slippery floor: the wheels spin up faster than the chassis can follow.
  // Every step's drive force must obey Coulomb: at most mu N; sliding only at mu N, against the
  // slip. The skidding steps are solved exactly (a box LCP) in a few linear solves each.
  RobotConfig c = no_watchdog();
  c.traction.mu = 0.08;
  c.tolerances.motor_constant_scale = {1.0, 0.9, 1.1};
  SimRobot dut(c);
  (void)dut.send(command(Mode::kRawPwm, 255, -255, 180));
  int sliding = 0;
  for (int k = 0; k < 2000; ++k) {
    if (k == 1000) {
      (void)dut.send(command(Mode::kRawPwm, -255, 0, 255, 2));  // reverse: skids the other way
    }
    dut.step();
    for (int i = 0; i < 3; ++i) {
      const WheelState& w = dut.plant().wheel(i);
      const double cap = c.traction.mu * dut.instance().normal_load_n[static_cast<std::size_t>(i)];
      ASSERT_LE(std::abs(w.traction_force_n), cap * (1.0 + 1e-12)) << "step " << k << " wheel " << i;
      if (std::abs(w.slip_m_s) > 1e-9) {
        ++sliding;
        ASSERT_NEAR(std::abs(w.traction_force_n), cap, cap * 1e-12) << "step " << k << " wheel " << i;
        ASSERT_GT(w.traction_force_n * w.slip_m_s, 0.0) << "step " << k << " wheel " << i;
      }
    }
  }
  const OmniPlant& plant = dut.plant();
  // regression guard: observed 5206 sliding wheel-steps, 1985 skidding steps of 2000 (2026-12-17)
  EXPECT_GT(sliding, 4000);
  EXPECT_GT(plant.skid_solves(), 1500);
  EXPECT_EQ(plant.contact_solve_failures(), 0);
  // observed 1.99 linear solves a skidding step here, 1.68 in table2-repeatability (2026-12-17)
  EXPECT_LT(static_cast<double>(plant.lcp_solves()) / static_cast<double>(plant.skid_solves()), 3.0);
}

TEST(SimRobotTest, LiftedChassisStaysAndWheelsFollowTheMotorAlone) {
  RobotConfig c = no_watchdog();
  c.sim.lifted = true;
  c.sim.start_pose = {1.0, 2.0, 0.5};
  SimRobot dut(c);
  (void)dut.send(command(Mode::kRawPwm, 255, -255, 128));
  run_for(dut, 3.0);
  const GroundTruth truth = dut.ground_truth();
  EXPECT_NEAR(truth.X_WB.x, 1.0, 1e-6);
  EXPECT_NEAR(truth.X_WB.y, 2.0, 1e-6);
  EXPECT_NEAR(truth.X_WB.theta, 0.5, 1e-6);
  const DcMotorParams motor;
  const double full = free_speed(motor, 12.0, 0.02, 0.0013);  // 20.40 rad/s
  const double half = free_speed(motor, 12.0 * 128.0 / 255.0, 0.02, 0.0013);
  EXPECT_NEAR(truth.wheel_speed_rad_s[0], full, 1e-6);
  EXPECT_NEAR(truth.wheel_speed_rad_s[1], -full, 1e-6);
  EXPECT_NEAR(truth.wheel_speed_rad_s[2], half, 1e-6);
}

TEST(SimRobotTest, AtZeroPwmABrakingBridgeStopsTheWheelAndACoastingOneLetsItRun) {
  double speed_after[2] = {0.0, 0.0};
  for (int coast = 0; coast < 2; ++coast) {
    RobotConfig c = no_watchdog();
    c.sim.lifted = true;
    c.motor.zero_pwm = coast ? ZeroPwm::kCoast : ZeroPwm::kBrake;
    SimRobot dut(c);
    (void)dut.send(command(Mode::kRawPwm, 255, 255, 255));
    run_for(dut, 2.0);
    (void)dut.send(command(Mode::kRawPwm, 0, 0, 0));
    run_for(dut, 0.1);
    speed_after[coast] = dut.ground_truth().wheel_speed_rad_s[0];
    if (coast) {
      EXPECT_EQ(dut.ground_truth().current_a[0], 0.0);
    }
  }
  // Braking: J' w' = -(eta K^2 / R + b) w, time constant J / 0.0268 = 0.1 s: 20.4 e^-1 = 7.5 rad/s
  // less friction. Coasting: only the gearbox, 0.02 N m + 0.0013 w, slows it by ~1 rad/s.
  // Both from the next tick (2.010 s), 90 ms: coasting 18.86 (observed 18.86), braking ~7.8 (7.83).
  EXPECT_LT(speed_after[0], 8.0);
  EXPECT_GT(speed_after[1], 18.5);
}

TEST(SimRobotTest, ClosedLoopReachesFifteenRadPerSecond) {
  RobotConfig c = no_watchdog();
  c.firmware.kp = 0.1;
  c.firmware.ki = 0.3;
  SimRobot dut(c);
  (void)dut.send(command(Mode::kWheelSpeeds, 15, 15, 15));
  run_for(dut, 5.0);
  double measured = 0.0;
  double truth = 0.0;
  const int ticks = 67;  // the last second
  for (int k = 0; k < ticks; ++k) {
    dut.advance_tick();
    measured += dut.telemetry().measured_rad_s[0] / ticks;
    truth += dut.ground_truth().wheel_speed_rad_s[0] / ticks;
  }
  // regression guard: observed 15.005 and 14.99995 rad/s (2026-12-16), bounds loose
  EXPECT_NEAR(measured, 15.0, 0.15);  // one count is 0.76 rad/s: the mean of 67 ticks is finer
  EXPECT_NEAR(truth, 15.0, 0.05);
}

TEST(SimRobotTest, WatchdogStopsTheRobotWhenCommandsStop) {
  SimRobot dut{RobotConfig{}};  // command_timeout_s 0.5
  (void)dut.send(command(Mode::kWheelSpeeds, 0, 10, -10));
  run_for(dut, 0.49);
  EXPECT_FALSE(dut.telemetry().watchdog_tripped);
  EXPECT_NE(dut.telemetry().pwm[1], 0);
  run_for(dut, 0.03);
  EXPECT_TRUE(dut.telemetry().watchdog_tripped);
  EXPECT_EQ(dut.telemetry().pwm[1], 0);
  run_for(dut, 2.0);
  const Twist2 v = dut.ground_truth().twist_B;
  EXPECT_LT(std::hypot(v.vx, v.vy), 1e-3);
}

// Box2D 2.4 keeps a polygon's surface b2_polygonRadius = 2 b2_linearSlop = 1 cm outside its edges.
constexpr double kBox2dSkinM = 0.01;

TEST(SimRobotTest, AWallStopsTheChassisAndTheWheelsSlip) {
  RobotConfig c = no_watchdog();
  c.arena.boxes.push_back({-1.0, 0.0, 0.05, 2.0, 0.0});  // a wall across x = -1
  SimRobot dut(c);
  (void)dut.send(command(Mode::kRawPwm, 0, 255, -255));  // full speed along -x
  run_for(dut, 4.0);
  const GroundTruth truth = dut.ground_truth();
  // The chassis circle (0.16 m) rests on the wall's face at x = -0.95, plus Box2D 2.4's polygon
  // skin (b2_polygonRadius = 2 b2_linearSlop = 1 cm): -0.95 + 0.16 + 0.01 = -0.78.
  EXPECT_NEAR(truth.X_WB.x, -0.95 + 0.16 + kBox2dSkinM, 0.005);
  EXPECT_LT(std::abs(truth.twist_B.vx), 0.01);
  EXPECT_GT(std::abs(truth.slip_m_s[1]), 0.5);  // regression guard: observed 0.505 m/s, 1 % margin
  EXPECT_TRUE(truth.contact);
  // Pushing for a second more, both driven wheels skid at their traction cap, so the wall takes
  // 2 mu (m g / 3) cos 30 deg = 2 x 0.5 x (3 x 9.80665 / 3) x 0.8660 = 8.4928 N for 1 s.
  run_for(dut, 1.0);
  const double pushed = dut.ground_truth().contact_impulse_n_s - truth.contact_impulse_n_s;
  const double cap_n_s = 2.0 * 0.5 * 9.80665 * std::cos(std::numbers::pi / 6.0);
  EXPECT_NEAR(pushed, cap_n_s, 0.02 * cap_n_s);  // Box2D's impulses are float: 2 % of the cap
}

TEST(SimRobotTest, AnOpenFloorHasNoContact) {
  SimRobot dut(no_watchdog());
  (void)dut.send(command(Mode::kRawPwm, 0, 255, -255));
  run_for(dut, 2.0);
  EXPECT_FALSE(dut.ground_truth().contact);
  EXPECT_EQ(dut.ground_truth().contact_impulse_n_s, 0.0);
}

// FNV-1a over the bytes of what a run reports, tick by tick.
std::uint64_t run_hash(std::uint64_t seed, double missed_edges) {
  RobotConfig c = no_watchdog();
  c.sim.seed = seed;
  c.tolerances.wheel_radius_sd = 0.01;
  c.encoder.missed_edge_probability = missed_edges;
  SimRobot dut(c);
  (void)dut.send(command(Mode::kBodyTwist, -0.4, 0.2, 0.5));
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](const void* data, std::size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h = (h ^ bytes[i]) * 1099511628211ULL;
    }
  };
  for (int tick = 0; tick < 200; ++tick) {
    dut.advance_tick();
    const auto& t = dut.telemetry();
    mix(t.counts, sizeof t.counts);
    mix(t.measured_rad_s, sizeof t.measured_rad_s);
    mix(t.pwm, sizeof t.pwm);
    const GroundTruth g = dut.ground_truth();
    mix(&g.X_WB, sizeof g.X_WB);
  }
  return h;
}

TEST(SimRobotTest, SameSeedGivesBitIdenticalRunsAndAnotherSeedDiffers) {
  const std::uint64_t a = run_hash(7, 0.01);
  EXPECT_EQ(a, run_hash(7, 0.01));
  EXPECT_NE(a, run_hash(8, 0.01));
  EXPECT_NE(a, run_hash(7, 0.0));
}

TEST(SimRobotTest, StoredRunHashIsUnchanged) {
  // Box2D's determinism test in spirit: the same build of the same code gives these exact numbers.
  // Regenerate only on purpose (a physics or firmware change), saying why in the commit.
  EXPECT_EQ(run_hash(1, 0.0), 8727030313605032581ULL) << "regenerate: " << run_hash(1, 0.0);
}

TEST(SimRobotTest, ThePeriodChangesOnTheFlyInWholePhysicsSteps) {
  SimRobot robot{RobotConfig{}};  // 1 ms physics, 15 ms firmware
  robot.advance_tick();
  const std::int64_t before = robot.steps();
  EXPECT_FALSE(robot.set_period(0.0155));  // not a whole number of 1 ms steps
  EXPECT_FALSE(robot.set_period(-1.0));
  ASSERT_TRUE(robot.set_period(0.020));
  EXPECT_EQ(robot.steps_per_tick(), 20);  // 0.020 s / 0.001 s
  robot.advance_tick();
  robot.advance_tick();
  EXPECT_EQ(robot.steps() - before, 40);  // two ticks of 20 steps
  EXPECT_DOUBLE_EQ(robot.config().firmware.period_s, 0.020);
}

}  // namespace
}  // namespace omni::plant
