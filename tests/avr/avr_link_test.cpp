// The sketch's own Mega 2560 binary on simavr, joined to the plant: it boots and talks, its wheels
// follow a step, it runs deterministically, and the numbers only the emulated board can tell.
#include "omni/avr/avr_link.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "omni/core/checks.hpp"
#include "omni/firmware/messages.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/avr/avr_robot.hpp"
#include "pins.hpp"
#include "robot.hpp"

namespace omni::avr {
namespace {

using firmware::Mode;

const std::string& elf() {
  static const std::string path = built_sketch_elf();
  return path;
}

plant::RobotConfig paper_robot(bool lifted) {
  plant::RobotConfig config;
  config.sim.lifted = lifted;
  return config;
}

link::Command command(Mode mode, double a, double b, double c, std::uint32_t sequence) {
  return firmware::make_command(mode, a, b, c, sequence);
}

TEST(AvrWiringTest, TheDefaultsAreTheSketchsPins) {
  const Wiring dut;
  for (int i = 0; i < 3; ++i) {
    const auto w = static_cast<std::size_t>(i);
    EXPECT_EQ(dut.encoder_a[w], pins::kEncoderA[i]);
    EXPECT_EQ(pins::kEncoderB[i], 0xFF) << "the join drives one Hall channel a motor";
    EXPECT_EQ(dut.in1[w], pins::kIn1[i]);
    EXPECT_EQ(dut.in2[w], pins::kIn2[i]);
    EXPECT_EQ(dut.enable[w], pins::kEnable[i]);
  }
  EXPECT_EQ(dut.battery, pins::kBattery);
  EXPECT_EQ(dut.baud, static_cast<long>(pins::kBaud));
  // kBatteryScale = 5 V / 1023 counts x divider.
  EXPECT_NEAR(dut.battery_divider, pins::kBatteryScale * 1023.0 / 5.0, 1e-6);
}

// The firmware configuration read from the booted board's RAM is robot.hpp's, field by field: the
// layout the reader assumes is avr-gcc's.
TEST(AvrRobotTest, ItReadsTheSketchsFirmwareFromTheBoard) {
  AvrRobot dut(paper_robot(true), elf());
  ASSERT_TRUE(dut.firmware_config().has_value());
  const firmware::FirmwareConfig<float> want = robot::firmware_config();
  const firmware::FirmwareConfig<float>& got = *dut.firmware_config();
  EXPECT_EQ(got.period_s, want.period_s);
  EXPECT_EQ(got.kp, want.kp);
  EXPECT_EQ(got.ki, want.ki);
  EXPECT_EQ(got.cut_at_zero_setpoint, want.cut_at_zero_setpoint);
  EXPECT_EQ(got.pwm_limit, want.pwm_limit);
  EXPECT_EQ(got.counts_per_rev, want.counts_per_rev);
  EXPECT_EQ(got.command_timeout_s, want.command_timeout_s);
  EXPECT_EQ(got.max_wheel_speed_rad_s, want.max_wheel_speed_rad_s);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(got.twist_map.m[i][j], want.twist_map.m[i][j]) << i << "," << j;
      EXPECT_EQ(got.odometry_map.m[i][j], want.odometry_map.m[i][j]) << i << "," << j;
    }
  }
  EXPECT_EQ(got.motion.limits.v_max, want.motion.limits.v_max);
  EXPECT_EQ(got.motion.limits.a_max, want.motion.limits.a_max);
  EXPECT_EQ(got.motion.limits.omega_max, want.motion.limits.omega_max);
  EXPECT_EQ(got.motion.limits.alpha_max, want.motion.limits.alpha_max);
  EXPECT_EQ(got.motion.gains.k_position, want.motion.gains.k_position);
  EXPECT_EQ(got.motion.gains.k_heading, want.motion.gains.k_heading);
  EXPECT_EQ(got.motion.lead_s, want.motion.lead_s);
  EXPECT_EQ(got.motion.replan_threshold_m, want.motion.replan_threshold_m);
  EXPECT_EQ(got.motion.period_s, want.motion.period_s);
  EXPECT_TRUE(sketch_differences(paper_robot(true), got).empty());
}

// A robot file whose motion: section or odometry is not the sketch's is named by its keys.
TEST(AvrRobotTest, MotionAndOdometryThatAreNotTheSketchsAreNamed) {
  const firmware::FirmwareConfig<float> sketch = robot::firmware_config();
  const auto joined = [](const std::vector<std::string>& d) {
    std::string text;
    for (const std::string& s : d) {
      text += s + ";";
    }
    return text;
  };
  plant::RobotConfig faster = paper_robot(false);
  faster.motion.top_speed_mps = 2.0;
  faster.motion.lead_s = 0.2;
  const std::vector<std::string> d = sketch_differences(faster, sketch);
  ASSERT_EQ(d.size(), 2u) << joined(d);
  // 2 x (1 - 0.3) = 1.4 m/s in the file; the sketch keeps 0.791 (1.13 x 0.7).
  EXPECT_NE(d[0].find("motion.top_speed_mps 2 x (1 - motion.margin 0.3) = 1.4 (the sketch's limit: "
                      "0.791"),
            std::string::npos)
      << d[0];
  EXPECT_NE(d[1].find("motion.lead_s 0.2 (the sketch's: 0.6"), std::string::npos) << d[1];
  plant::RobotConfig margin = paper_robot(false);
  margin.motion.margin = 0.5;  // all four limits move
  EXPECT_EQ(sketch_differences(margin, sketch).size(), 4u) << joined(sketch_differences(margin, sketch));
  firmware::FirmwareConfig<float> off = sketch;
  off.motion = firmware::FirmwareConfig<float>().motion;
  const std::vector<std::string> o = sketch_differences(paper_robot(false), off);
  ASSERT_EQ(o.size(), 1u) << joined(o);
  EXPECT_NE(o[0].find("motion modes off"), std::string::npos) << o[0];
  firmware::FirmwareConfig<float> odometry = sketch;
  odometry.odometry_map.m[2][1] *= 1.01f;
  const std::vector<std::string> m = sketch_differences(paper_robot(false), odometry);
  ASSERT_EQ(m.size(), 1u) << joined(m);
  EXPECT_NE(m[0].find("the odometry map from geometry and counts (row 2, column 1)"),
            std::string::npos)
      << m[0];
}

TEST(AvrLinkTest, TheSketchBootsAndSendsTelemetryEveryPeriod) {
  AvrLink dut(paper_robot(true), elf());
  link::TickSample tick;
  ASSERT_EQ(dut.next(tick), link::LinkStatus::kOk);
  const std::uint32_t first = tick.telemetry.sequence;
  const std::uint64_t first_us = tick.utime_us;
  std::uint64_t last_us = tick.utime_us;
  constexpr double kPollJitterUs = 100.0;  // the loop notices the period within a pass or two
  for (int k = 1; k <= 5; ++k) {
    ASSERT_EQ(dut.next(tick), link::LinkStatus::kOk);
    EXPECT_EQ(tick.telemetry.sequence, first + static_cast<std::uint32_t>(k));
    EXPECT_NEAR(static_cast<double>(tick.utime_us - last_us), 15000.0, kPollJitterUs);
    last_us = tick.utime_us;
    // 12 V through the 3:1 divider, read by the 10-bit ADC against 5 V: within one count.
    EXPECT_NEAR(tick.telemetry.battery_v, 12.0, 3 * 5.0 / 1023.0);
    ASSERT_TRUE(tick.truth.has_value());
  }
  // The schedule does not drift: the next tick is due a period after the last was due.
  EXPECT_NEAR(static_cast<double>(tick.utime_us - first_us), 5 * 15000.0, kPollJitterUs);
}

TEST(AvrLinkTest, ALiftedWheelReachesItsSetpoint) {
  AvrLink dut(paper_robot(true), elf());
  link::TickSample tick;
  const double setpoint = 10.0;  // rad/s, half the wheel's no-load speed
  for (int k = 0; k < 200; ++k) {  // 3 s
    (void)dut.send(command(Mode::kWheelSpeeds, setpoint, 0.0, -setpoint, 1));
    ASSERT_EQ(dut.next(tick), link::LinkStatus::kOk);
  }
  EXPECT_EQ(tick.telemetry.command_sequence, 1u);
  EXPECT_DOUBLE_EQ(tick.telemetry.setpoint_rad_s[0], setpoint);  // 10 is exact in float
  // The PI holds the measured speed within a count a period (2 pi / 550 / 0.015 s = 0.76 rad/s).
  EXPECT_NEAR(tick.telemetry.measured_rad_s[0], setpoint, 0.8);
  EXPECT_NEAR(tick.telemetry.measured_rad_s[2], -setpoint, 0.8);
  EXPECT_NEAR(tick.telemetry.measured_rad_s[1], 0.0, 1e-9);
  // The plant's wheel turns as the firmware thinks: the sketch's counts follow the true angle.
  EXPECT_NEAR(tick.truth->wheel_speed_rad_s[0], setpoint, 1.0);
  EXPECT_NEAR(tick.truth->wheel_speed_rad_s[2], -setpoint, 1.0);
  EXPECT_GT(tick.telemetry.pwm[0], 0);
  EXPECT_LT(tick.telemetry.pwm[2], 0);
}

TEST(AvrLinkTest, TheSameSeedGivesTheSameRunBitForBit) {
  const auto run = [] {
    AvrLink dut(paper_robot(false), elf());
    link::TickSample tick;
    for (int k = 0; k < 60; ++k) {
      (void)dut.send(command(Mode::kBodyTwist, 0.3, 0.1, 0.5, 7));
      EXPECT_EQ(dut.next(tick), link::LinkStatus::kOk);
    }
    return tick;
  };
  const link::TickSample a = run();
  const link::TickSample b = run();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.telemetry.counts[i], b.telemetry.counts[i]);
    EXPECT_EQ(a.telemetry.pwm[i], b.telemetry.pwm[i]);
  }
  EXPECT_EQ(a.utime_us, b.utime_us);
  EXPECT_EQ(a.truth->X_WB.x, b.truth->X_WB.x);
  EXPECT_EQ(a.truth->X_WB.theta, b.truth->X_WB.theta);
  EXPECT_GT(a.truth->X_WB.x, 0.02) << "the robot drove (the PI starts from rest: 4.6 cm in 0.9 s)";
}

// The binary in the loop against the host build of the same firmware core on the same plant: the
// AVR's floats, its PWM timers (pin 4's fast PWM gives (u + 1) / 256, the others u / 255), the tick
// a poll late and the encoder edges on the sensor's own phase are all the difference there is.
TEST(AvrLinkTest, ItDrivesAsTheHostBuildOfTheFirmwareDoes) {
  AvrLink avr(paper_robot(false), elf());
  link::SimLink host(paper_robot(false));
  link::TickSample a;
  link::TickSample h;
  for (int k = 0; k < 400; ++k) {  // 6 s
    const link::Command c = command(Mode::kBodyTwist, 0.3, 0.1, 0.5, 7);
    (void)avr.send(c);
    (void)host.send(c);
    ASSERT_EQ(avr.next(a), link::LinkStatus::kOk);
    ASSERT_EQ(host.next(h), link::LinkStatus::kOk);
  }
  EXPECT_EQ(a.telemetry.sequence, h.telemetry.sequence);
  const double travelled = std::hypot(h.truth->X_WB.x, h.truth->X_WB.y);
  EXPECT_GT(travelled, 0.05);
  // Regression guard: measured 0.3 mm apart after 15 s (0.1 % of the path); 2 % is allowed.
  EXPECT_NEAR(a.truth->X_WB.x, h.truth->X_WB.x, 0.02 * travelled);
  EXPECT_NEAR(a.truth->X_WB.y, h.truth->X_WB.y, 0.02 * travelled);
  EXPECT_NEAR(a.truth->X_WB.theta, h.truth->X_WB.theta, 0.02 * std::abs(h.truth->X_WB.theta) + 0.01);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.telemetry.setpoint_rad_s[i], h.telemetry.setpoint_rad_s[i], 1e-4);
  }
}

// No command for command_timeout_s (0.5 s): a lost serial link. The sketch's watchdog stops the
// wheels at the tick the host build's does.
TEST(AvrLinkTest, ItsWatchdogStopsTheWheelsAsTheHostBuildsDoes) {
  AvrLink avr(paper_robot(true), elf());
  link::SimLink host(paper_robot(true));
  const link::Command c = command(Mode::kWheelSpeeds, 10.0, 10.0, 10.0, 5);
  (void)avr.send(c);
  (void)host.send(c);
  link::TickSample a;
  link::TickSample h;
  int tripped_avr = -1;
  int tripped_host = -1;
  for (int k = 0; k < 60; ++k) {  // 0.9 s, no command after the first
    ASSERT_EQ(avr.next(a), link::LinkStatus::kOk);
    ASSERT_EQ(host.next(h), link::LinkStatus::kOk);
    if (a.telemetry.watchdog_tripped && tripped_avr < 0) {
      tripped_avr = k;
    }
    if (h.telemetry.watchdog_tripped && tripped_host < 0) {
      tripped_host = k;
    }
    if (k == 20) {
      EXPECT_GT(a.telemetry.pwm[0], 0) << "driving before the timeout";
    }
  }
  ASSERT_GE(tripped_host, 0);
  // 0.5 s / 15 ms = 33.3: the 34th tick after the command; the board's command arrives 2 ms later
  // over the serial line, so its watchdog may trip one tick later, never earlier.
  EXPECT_GE(tripped_avr, tripped_host);
  EXPECT_LE(tripped_avr, tripped_host + 1);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.telemetry.pwm[i], 0);
    EXPECT_DOUBLE_EQ(a.telemetry.setpoint_rad_s[i], 0.0);
  }
  // A new command brings it back.
  (void)avr.send(command(Mode::kWheelSpeeds, 10.0, 10.0, 10.0, 6));
  ASSERT_EQ(avr.next(a), link::LinkStatus::kOk);
  ASSERT_EQ(avr.next(a), link::LinkStatus::kOk);
  EXPECT_FALSE(a.telemetry.watchdog_tripped);
  EXPECT_EQ(a.telemetry.command_sequence, 6u);
}

// 70 bytes of telemetry take 6.1 ms at 115 200 baud (8N1; simavr 1.6 sends 11 bits a byte: 6.5 ms):
// at a 5 ms period the sketch's Serial.write blocks on its full 64-byte buffer, the ticks come at
// the line's pace, and the speed estimate, which divides by the period, over-reads: the PI holds
// the wheel below its setpoint. The host build, with no serial line, cannot show it.
TEST(AvrLinkTest, TelemetryThatDoesNotFitTheLineStretchesTheTicks) {
  plant::RobotConfig config = paper_robot(true);
  config.firmware.period_s = 0.005;
  AvrLink avr(config, elf());
  link::SimLink host(config);
  link::TickSample a;
  link::TickSample h;
  std::uint64_t shortest_us = 1u << 30;
  std::uint64_t last_us = 0;
  std::uint64_t first_us = 0;
  for (int k = 0; k < 600; ++k) {  // 600 ticks: 3 s at 5 ms, more at the line's pace
    const link::Command c = command(Mode::kWheelSpeeds, 10.0, 10.0, 10.0, 7);
    (void)avr.send(c);
    (void)host.send(c);
    ASSERT_EQ(avr.next(a), link::LinkStatus::kOk);
    ASSERT_EQ(host.next(h), link::LinkStatus::kOk);
    if (k > 10) {
      shortest_us = std::min(shortest_us, a.utime_us - last_us);
    } else if (k == 10) {
      first_us = a.utime_us;
    }
    last_us = a.utime_us;
  }
  // The ticks keep the line's pace on average; one may come sooner than a frame's time since the
  // odometry's step waits until the frame is written (FirmwareCore::finish_tick), which moves the
  // wait for room in the buffer from before a tick to after it (measured: 5.3 ms the shortest).
  EXPECT_GT(static_cast<double>(a.utime_us - first_us) / 589.0, 6000.0) << "ticks at the line's pace";
  EXPECT_GT(shortest_us, 5000u) << "no tick at the 5 ms period";
  EXPECT_NEAR(h.truth->wheel_speed_rad_s[0], 10.0, 0.5);
  EXPECT_LT(a.truth->wheel_speed_rad_s[0], 0.9 * 10.0);  // measured: 7.6 rad/s
  std::map<std::string, double> m;
  for (const auto& [name, value] : avr.measurements()) {
    m[name] = value;
  }
  EXPECT_GT(m["board.tick_interval_max_ms"], 6.0);
  EXPECT_GT(m["board.serial_load"], 0.85);
}

TEST(AvrLinkTest, TheBoardReportsTheTicksCostAndItsMemory) {
  AvrLink dut(paper_robot(false), elf());
  link::TickSample tick;
  for (int k = 0; k < 100; ++k) {
    (void)dut.send(command(Mode::kBodyTwist, 0.5, 0.0, 0.0, 3));
    ASSERT_EQ(dut.next(tick), link::LinkStatus::kOk);
  }
  std::map<std::string, double> m;
  for (const auto& [name, value] : dut.measurements()) {
    m[name] = value;
  }
  // A tick is float math on an 8-bit CPU: thousands of cycles, well under the 240 000 of a period.
  EXPECT_GT(m["board.tick_cycles_max"], 1000.0);
  EXPECT_LT(m["board.tick_cycles_max"], 240000.0);
  EXPECT_GT(m["board.tick_load"], 0.0);
  EXPECT_LT(m["board.tick_load"], 1.0);
  // Edges arrive (the robot drove 1.5 s at 0.5 m/s: some 2 000 counts a wheel), each handled within
  // tens of microseconds.
  EXPECT_GT(m["board.edges"], 1000.0);
  EXPECT_GT(m["board.edge_latency_max_us"], 0.0);
  EXPECT_LT(m["board.edge_latency_max_us"], 200.0);
  EXPECT_EQ(m["board.edges_missed"], 0.0);
  EXPECT_GT(m["board.stack_bytes_max"], 16.0);
  EXPECT_GT(m["board.static_ram_bytes"], 500.0);
  EXPECT_GT(m["board.ram_free_bytes"], 1024.0);
  // 97 bytes of telemetry (a 91-byte payload, id, length, CRC, COBS and delimiter) every 15 ms at
  // 115 200 baud, 70 bytes a frame outside the motion modes: 40 % of the line.
  EXPECT_NEAR(m["board.serial_load"], 70.0 * 10.0 / 115200.0 / 0.015, 0.03);
  EXPECT_EQ(m["board.serial_crc_errors"], 0.0);
}

// The pose frame reaches the firmware's odometry; a path of 23 waypoints crosses in three frames
// (11, 11, 1) and the path mode runs it as the host build does.
TEST(AvrLinkTest, ThePoseAndAPathsWaypointsReachTheFirmware) {
  AvrLink avr(paper_robot(false), elf());
  link::SimLink host(paper_robot(false));
  const Pose2 start = {0.25, -0.5, 0.3};
  ASSERT_TRUE(avr.set_pose(start));
  ASSERT_TRUE(host.set_pose(start));
  link::TickSample a;
  link::TickSample h;
  ASSERT_EQ(avr.next(a), link::LinkStatus::kOk);
  ASSERT_EQ(avr.next(a), link::LinkStatus::kOk);  // the frame's time on the wire, then a tick
  EXPECT_EQ(a.telemetry.motion_state, firmware::MotionState::kIdle);  // no pose on the wire yet
  EXPECT_FALSE(avr.send_waypoints({}));
  EXPECT_FALSE(avr.send_waypoints(std::vector<std::array<double, 2>>(firmware::kMaxPathPoints + 1)));
  EXPECT_FALSE(avr.send_waypoints({{0.0, std::nan("")}}));
  std::vector<std::array<double, 2>> xy;
  for (int i = 1; i <= 23; ++i) {  // a staircase away from the start, 5 cm a step
    xy.push_back({0.25 + 0.05 * i, -0.5 + 0.05 * (i / 2)});
  }
  ASSERT_TRUE(avr.send_waypoints(xy));
  ASSERT_TRUE(host.send_waypoints(xy));
  const link::Command path = command(Mode::kPath, 0.3, 0.1, 23.0, 9);
  // 1.5 s, the command sent every tick as the runner does (the same one: no new plan), against
  // the watchdog.
  bool following = false;
  for (int k = 0; k < 100; ++k) {
    (void)avr.send(path);
    ASSERT_EQ(avr.next(a), link::LinkStatus::kOk);
    // The first tick in the path mode (after the waypoints' 27 ms on the wire): still at the start.
    if (!following && a.telemetry.motion_state == firmware::MotionState::kFollowing) {
      following = true;
      EXPECT_NEAR(a.telemetry.pose[0], 0.25, 1e-3);
      EXPECT_NEAR(a.telemetry.pose[1], -0.5, 1e-3);
      EXPECT_NEAR(a.telemetry.pose[2], 0.3, 1e-3);
    }
  }
  while (!h.truth || h.telemetry.sequence < a.telemetry.sequence) {
    (void)host.send(path);
    ASSERT_EQ(host.next(h), link::LinkStatus::kOk);
  }
  EXPECT_TRUE(following);
  EXPECT_EQ(a.telemetry.mode, Mode::kPath);
  EXPECT_EQ(a.telemetry.motion_state, firmware::MotionState::kFollowing);
  EXPECT_EQ(a.telemetry.commands_rejected, 0);
  // The same path planned from the same pose: the references agree to float rounding and the
  // board's later ticks (a regression guard's band: 1 cm).
  EXPECT_NEAR(a.telemetry.reference[0], h.telemetry.reference[0], 0.01);
  EXPECT_NEAR(a.telemetry.reference[1], h.telemetry.reference[1], 0.01);
  EXPECT_GT(a.telemetry.reference[0], 0.3);  // it has moved along the path
}

TEST(AvrLinkTest, ARobotFileTheSketchWasNotBuiltForIsRefused) {
  plant::RobotConfig other = paper_robot(false);
  other.encoder.counts_per_rev = 1440.0;
  try {
    AvrLink dut(other, elf());
    FAIL() << "a 1440-count robot ran on the 550-count sketch";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("counts per wheel turn 1440"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(the sketch's: 550)"), std::string::npos) << e.what();
  }
  plant::RobotConfig wider = paper_robot(false);
  wider.geometry.wheel_radius_m = 0.03;
  EXPECT_THROW(AvrLink(wider, elf()), ConfigError);
}

TEST(AvrLinkTest, AFileThatIsNotAnElfIsRefusedByName) {
  try {
    AvrLink dut(paper_robot(false), "/etc/hostname");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/etc/hostname"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is not an ELF file"), std::string::npos) << e.what();
  }
  // An ELF for the host (this test itself): simavr would crash on it; it is refused first.
  try {
    AvrLink dut(paper_robot(false), "/proc/self/exe");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("another processor"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace omni::avr
