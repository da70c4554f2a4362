// Every message through a real LCM transport (memq://) and back, in the build's own optimisation:
// the generated decoders type-pun floats (DESIGN.md's trap), so this is where a wrong flag shows.

#include "omni/link/lcm_codec.hpp"
#include "omni/core/random.hpp"

#include <random>
#include <string>

#include <gtest/gtest.h>
#include <stdexcept>
#include <vector>
#include <lcm/lcm-cpp.hpp>

#include "omni/link/serial_bridge.hpp"
#include "omni/params_t.hpp"
#include "omni/step_reply_t.hpp"
#include "omni/step_request_t.hpp"

#include "../support/same_bits.hpp"

namespace omni::link {
namespace {

// Doubles that use every bit of the mantissa and exponent, so a wrong byte order or a punning
// error cannot hide.
double odd_double(std::mt19937_64& rng) {
  const auto u = [](std::mt19937_64& draw) { return uniform(draw, -1e6, 1e6); };
  return u(rng) * 1.000000000000001;
}

template <typename Message>
struct Catcher {
  Message got;
  int count = 0;
  void on(const lcm::ReceiveBuffer*, const std::string&, const Message* m) {
    got = *m;
    ++count;
  }
};

// Publishes m on memq:// and returns what a subscriber decoded.
template <typename Message>
Message through_lcm(const Message& m) {
  lcm::LCM bus("memq://");
  EXPECT_TRUE(bus.good());
  Catcher<Message> catcher;
  bus.subscribe("TEST", &Catcher<Message>::on, &catcher);
  bus.publish("TEST", &m);
  while (catcher.count == 0 && bus.handleTimeout(1000) > 0) {
  }
  EXPECT_EQ(catcher.count, 1);
  return catcher.got;
}

using omni::testing::same_bits;

TEST(LcmCodecTest, CommandRoundTripsThroughMemq) {
  std::mt19937_64 rng(1);
  for (int k = 0; k < 200; ++k) {
    Command c = firmware::make_command(static_cast<firmware::Mode>(k % 8), odd_double(rng),
                                       odd_double(rng), odd_double(rng), static_cast<std::uint32_t>(k * 7919));
    c.kick = (k % 3) == 0;
    const omni::command_t wire = through_lcm(encode_command(c, 123456789012LL + k));
    EXPECT_EQ(wire.utime, 123456789012LL + k);
    Command back;
    ASSERT_TRUE(decode_command(wire, back));
    EXPECT_EQ(back.mode, c.mode);
    EXPECT_EQ(back.sequence, c.sequence);
    EXPECT_EQ(back.kick, c.kick);
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(same_bits(back.values[i], c.values[i])) << back.values[i] << " vs " << c.values[i];
    }
  }
}

TEST(LcmCodecTest, TelemetryRoundTripsThroughMemq) {
  std::mt19937_64 rng(2);
  for (int k = 0; k < 200; ++k) {
    Telemetry t;
    t.time_us = static_cast<std::uint32_t>(k * 15000);
    t.sequence = static_cast<std::uint32_t>(k);
    for (int i = 0; i < 3; ++i) {
      t.counts[i] = static_cast<std::int32_t>(rng());
      t.measured_rad_s[i] = odd_double(rng);
      t.setpoint_rad_s[i] = odd_double(rng);
      t.pwm[i] = static_cast<std::int16_t>(static_cast<int>(rng() % 511) - 255);
    }
    t.battery_v = odd_double(rng);
    t.mode = firmware::Mode::kBodyTwist;
    t.watchdog_tripped = (k % 2) == 0;
    t.command_sequence = static_cast<std::uint32_t>(rng());
    t.commands_clamped = static_cast<std::uint16_t>(k);
    t.commands_rejected = static_cast<std::uint16_t>(2 * k);
    for (int i = 0; i < 3; ++i) {
      t.pose[i] = odd_double(rng);
      t.reference[i] = odd_double(rng);
    }
    t.motion_state = static_cast<firmware::MotionState>(k % 4);
    t.replans = static_cast<std::uint16_t>(65535 - k);
    t.kicker = static_cast<firmware::KickerState>(k % 3);
    t.kicks = static_cast<std::uint16_t>(65535 - 3 * k);
    const Telemetry back = decode_telemetry(through_lcm(encode_telemetry(t, k * 15000LL)));
    EXPECT_EQ(back.time_us, t.time_us);
    EXPECT_EQ(back.sequence, t.sequence);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(back.counts[i], t.counts[i]);
      EXPECT_TRUE(same_bits(back.measured_rad_s[i], t.measured_rad_s[i]));
      EXPECT_TRUE(same_bits(back.setpoint_rad_s[i], t.setpoint_rad_s[i]));
      EXPECT_EQ(back.pwm[i], t.pwm[i]);
    }
    EXPECT_TRUE(same_bits(back.battery_v, t.battery_v));
    EXPECT_EQ(back.mode, t.mode);
    EXPECT_EQ(back.watchdog_tripped, t.watchdog_tripped);
    EXPECT_EQ(back.command_sequence, t.command_sequence);
    EXPECT_EQ(back.commands_clamped, t.commands_clamped);
    EXPECT_EQ(back.commands_rejected, t.commands_rejected);
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(same_bits(back.pose[i], t.pose[i]));
      EXPECT_TRUE(same_bits(back.reference[i], t.reference[i]));
    }
    EXPECT_EQ(back.motion_state, t.motion_state);
    EXPECT_EQ(back.replans, t.replans);
    EXPECT_EQ(back.kicker, t.kicker);
    EXPECT_EQ(back.kicks, t.kicks);
  }
}

TEST(LcmCodecTest, AnUnknownMotionStateReadsAsIdle) {
  Telemetry t;
  t.motion_state = firmware::MotionState::kFollowing;
  omni::telemetry_t m = encode_telemetry(t, 0);
  for (const std::int8_t bad : {std::int8_t{4}, std::int8_t{-1}, std::int8_t{127}, std::int8_t{-128}}) {
    m.motion_state = bad;
    EXPECT_EQ(decode_telemetry(through_lcm(m)).motion_state, firmware::MotionState::kIdle) << int{bad};
  }
  m.motion_state = 3;
  EXPECT_EQ(decode_telemetry(m).motion_state, firmware::MotionState::kNoPlan);
}

TEST(LcmCodecTest, PoseRoundTripsThroughMemq) {
  std::mt19937_64 rng(5);
  for (int k = 0; k < 200; ++k) {
    const Pose2 X_WB{odd_double(rng), odd_double(rng), odd_double(rng)};
    const omni::pose_t wire = through_lcm(encode_pose(X_WB, 1000LL + k, 77 + k));
    EXPECT_EQ(wire.utime, 1000LL + k);
    EXPECT_EQ(wire.client, 77 + k);
    const Pose2 back = decode_pose(wire);
    EXPECT_TRUE(same_bits(back.x, X_WB.x));
    EXPECT_TRUE(same_bits(back.y, X_WB.y));
    EXPECT_TRUE(same_bits(back.theta, X_WB.theta));
  }
}

TEST(LcmCodecTest, WaypointsRoundTripThroughMemq) {
  std::mt19937_64 rng(6);
  for (int n = 1; n <= firmware::kMaxPathPoints; ++n) {
    std::vector<std::array<double, 2>> xy(static_cast<std::size_t>(n));
    for (auto& p : xy) {
      p = {odd_double(rng), odd_double(rng)};
    }
    const omni::waypoints_t wire = through_lcm(encode_waypoints(xy, 42, 9));
    EXPECT_EQ(wire.utime, 42);
    EXPECT_EQ(wire.client, 9);
    EXPECT_EQ(wire.count, n);
    std::vector<std::array<double, 2>> back;
    ASSERT_TRUE(decode_waypoints(wire, back));
    ASSERT_EQ(back.size(), xy.size());
    for (std::size_t k = 0; k < xy.size(); ++k) {
      EXPECT_TRUE(same_bits(back[k][0], xy[k][0])) << n << " " << k;
      EXPECT_TRUE(same_bits(back[k][1], xy[k][1])) << n << " " << k;
    }
  }
}

TEST(LcmCodecTest, WaypointsOfACountOutOfRangeAreRefused) {
  const std::vector<std::array<double, 2>> one_point{{1.0, 2.0}};
  std::vector<std::array<double, 2>> out{{5.0, 6.0}};
  for (const int n : {0, firmware::kMaxPathPoints + 1}) {
    const std::vector<std::array<double, 2>> xy(static_cast<std::size_t>(n), {0.5, 0.5});
    EXPECT_FALSE(decode_waypoints(encode_waypoints(xy, 0), out)) << n;
    ASSERT_EQ(out.size(), 1u);  // unchanged
    EXPECT_EQ(out[0][0], 5.0);
  }
  omni::waypoints_t lying = encode_waypoints(one_point, 0);
  lying.count = 2;  // more than the arrays hold
  EXPECT_FALSE(decode_waypoints(lying, out));
  lying.count = -1;
  EXPECT_FALSE(decode_waypoints(lying, out));
  EXPECT_EQ(out[0][0], 5.0);
}

TEST(LcmCodecTest, WaypointsBytesWithANegativeCountDoNotDecode) {
  const omni::waypoints_t m = encode_waypoints({{1.0, 2.0}, {3.0, 4.0}}, 0);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  ASSERT_EQ(m.encode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  omni::waypoints_t back{};
  ASSERT_TRUE(decode_bytes(bytes.data(), bytes.size(), back));
  EXPECT_EQ(back.count, 2);
  bytes[8 + 8 + 8] = 0xFF;  // fingerprint, utime, client, then the int16 count: make it -1...
  bytes[8 + 8 + 8 + 1] = 0xFF;
  EXPECT_FALSE(decode_bytes(bytes.data(), bytes.size(), back));
  bytes[8 + 8 + 8] = 0x7F;  // ...or 32767, beyond the buffer
  EXPECT_FALSE(decode_bytes(bytes.data(), bytes.size(), back));
}

TEST(LcmCodecTest, GroundTruthRoundTripsThroughMemq) {
  std::mt19937_64 rng(3);
  TruthSample g;
  g.time_us = 987654321;
  g.X_WB = {odd_double(rng), odd_double(rng), odd_double(rng)};
  g.twist_B = {odd_double(rng), odd_double(rng), odd_double(rng)};
  for (std::size_t i = 0; i < 3; ++i) {
    g.wheel_speed_rad_s[i] = odd_double(rng);
    g.slip_m_s[i] = odd_double(rng);
    g.current_a[i] = odd_double(rng);
    g.voltage_v[i] = odd_double(rng);
  }
  g.energy_j = odd_double(rng);
  g.contact = true;
  g.contact_impulse_n_s = odd_double(rng);
  const omni::ground_truth_t wire = through_lcm(encode_ground_truth(g, 3, 42));
  EXPECT_EQ(wire.epoch, 3);
  EXPECT_EQ(wire.sequence, 42);
  const TruthSample back = decode_ground_truth(wire);
  EXPECT_EQ(back.time_us, g.time_us);
  EXPECT_TRUE(same_bits(back.X_WB.x, g.X_WB.x));
  EXPECT_TRUE(same_bits(back.X_WB.theta, g.X_WB.theta));
  EXPECT_TRUE(same_bits(back.twist_B.omega, g.twist_B.omega));
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(same_bits(back.wheel_speed_rad_s[i], g.wheel_speed_rad_s[i]));
    EXPECT_TRUE(same_bits(back.slip_m_s[i], g.slip_m_s[i]));
    EXPECT_TRUE(same_bits(back.current_a[i], g.current_a[i]));
    EXPECT_TRUE(same_bits(back.voltage_v[i], g.voltage_v[i]));
  }
  EXPECT_TRUE(same_bits(back.energy_j, g.energy_j));
  EXPECT_TRUE(back.contact);
  EXPECT_TRUE(same_bits(back.contact_impulse_n_s, g.contact_impulse_n_s));
}

TEST(LcmCodecTest, StatusCarriesTheRobotInfoAndIdentity) {
  RobotInfo info;
  info.name = "alpha";
  info.bus_name = "a1";
  info.source = "omni-sim";
  info.lockstep = true;
  info.simulated = true;
  info.period_s = 0.02;
  info.counts_per_rev = 2200;
  info.geometry.wheel_radius_m = 0.03;
  info.geometry.base_radius_m = 0.09;
  info.geometry.wheel_angles_rad = {0.1, 2.2, 4.3};
  info.battery_v = 11.1;
  info.config_yaml = "name: alpha\n";
  info.config_source = "omni-sim: the resolved configuration";
  omni::status_t m;
  m.utime = 5;
  m.epoch = 4;
  m.ticks = 77;
  m.commands_received = 3;
  m.messages_dropped = 1;
  encode_info(info, m);
  const omni::status_t wire = through_lcm(m);
  EXPECT_EQ(wire.source, "omni-sim");
  EXPECT_EQ(wire.ticks, 77);
  EXPECT_EQ(wire.epoch, 4);
  EXPECT_EQ(wire.name, "a1");    // what it answers to on the bus
  EXPECT_EQ(wire.robot, "alpha");  // its robot file's name
  EXPECT_EQ(wire.config_hash, config_hash("name: alpha\n"));
  const RobotInfo back = decode_info(wire);
  EXPECT_EQ(back.name, "alpha");
  EXPECT_EQ(back.bus_name, "a1");
  EXPECT_EQ(back.source, "omni-sim");
  EXPECT_TRUE(back.lockstep);
  EXPECT_TRUE(back.simulated);
  EXPECT_EQ(back.period_s, 0.02);
  EXPECT_EQ(back.counts_per_rev, 2200.0);
  EXPECT_EQ(back.geometry.wheel_angles_rad[2], 4.3);
  EXPECT_EQ(back.battery_v, 11.1);
  EXPECT_EQ(back.config_yaml, info.config_yaml);
  EXPECT_EQ(back.config_source, info.config_source);
  EXPECT_EQ(back.config_hash, config_hash(info.config_yaml));
}

TEST(LcmCodecTest, ConfigHashIsFnv1a64InHex) {
  // FNV-1a 64 of "" is the offset basis; of "a" the published test vector af63dc4c8601ec8c.
  EXPECT_EQ(config_hash(""), "cbf29ce484222325");
  EXPECT_EQ(config_hash("a"), "af63dc4c8601ec8c");
  EXPECT_NE(config_hash("kp: 0.1\n"), config_hash("kp: 0.2\n"));
}

TEST(LcmCodecTest, EveryRobotSetupRoundTripsThroughAReset) {
  for (int lifted = -1; lifted <= 1; ++lifted) {
    for (const bool period : {false, true}) {
      for (const bool gains : {false, true}) {
        RobotSetup setup;
        setup.seed = 18446744073709551615ull;  // travels as its int64 bit pattern
        if (lifted >= 0) {
          setup.lifted = lifted == 1;
        }
        if (period) {
          setup.period_s = 0.03;
        }
        if (gains) {
          setup.kp = 0.1;
          setup.ki = 0.30000000000000004;
        }
        omni::params_t m{};
        encode_setup(setup, m);
        EXPECT_TRUE(m.reset);
        const RobotSetup back = decode_setup(through_lcm(m));
        EXPECT_EQ(back.seed, setup.seed);
        EXPECT_EQ(back.lifted, setup.lifted);
        EXPECT_EQ(back.period_s, setup.period_s);
        EXPECT_EQ(back.kp, setup.kp);
        EXPECT_EQ(back.ki, setup.ki);
      }
    }
  }
}

TEST(LcmCodecTest, LockstepAndParamsMessagesRoundTrip) {
  omni::step_request_t request;
  request.utime = 1;
  request.sequence = 9;
  request.ticks = 3;
  EXPECT_EQ(through_lcm(request).ticks, 3);
  omni::step_reply_t reply;
  reply.utime = 45000;
  reply.sequence = 9;
  reply.ticks_done = 3;
  reply.tick = 1234567890123LL;
  EXPECT_EQ(through_lcm(reply).tick, 1234567890123LL);
  omni::params_t params{};
  params.utime = 2;
  params.sequence = 1;
  params.set_gains = true;
  params.kp = 0.1;
  params.ki = 0.30000000000000004;
  params.set_conditions = false;
  params.battery_v = 11.9;
  params.rolling_resistance_scale[2] = 1.04;
  params.reset = true;
  params.seed = -7;  // the bench's uint64 seed travels as its int64 bit pattern
  params.lifted = -1;
  params.period_s = 0.02;
  const omni::params_t back = through_lcm(params);
  EXPECT_TRUE(back.reset);
  EXPECT_EQ(back.seed, -7);
  EXPECT_EQ(back.lifted, -1);
  EXPECT_TRUE(same_bits(back.period_s, 0.02));
  EXPECT_TRUE(same_bits(back.ki, 0.30000000000000004));
  EXPECT_TRUE(back.set_gains);
  EXPECT_FALSE(back.set_conditions);
  EXPECT_EQ(back.rolling_resistance_scale[2], 1.04);
}

TEST(LcmCodecTest, AMessageWhoseStringLengthLiesIsRefusedNotThrown) {
  // Found by fuzz/fuzz_lcm_log.cpp: LCM 1.3.1's generated decoder takes a string length of 0 as
  // -1 characters and std::string throws length_error out of decode(). decode_bytes refuses it.
  omni::status_t status{};
  status.name = "r";
  status.source = "omni-sim";
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(status.getEncodedSize()));
  ASSERT_GT(status.encode(bytes.data(), 0, status.getEncodedSize()), 0);
  omni::status_t back{};
  ASSERT_TRUE(decode_bytes(bytes.data(), bytes.size(), back));
  EXPECT_EQ(back.name, "r");
  // fingerprint (8 bytes), utime (8 bytes), then the name's int32 length, big-endian.
  bytes[16] = bytes[17] = bytes[18] = bytes[19] = 0;
  EXPECT_THROW((void)status.decode(bytes.data(), 0, static_cast<int>(bytes.size())), std::length_error);
  EXPECT_FALSE(decode_bytes(bytes.data(), bytes.size(), back));
  bytes[16] = 0x80;  // negative
  EXPECT_FALSE(decode_bytes(bytes.data(), bytes.size(), back));
  EXPECT_FALSE(decode_bytes(bytes.data(), 3, back));  // truncated
}

TEST(LcmCodecTest, AStatusWhoseLastStringLengthLiesIsRefused) {
  omni::status_t status{};
  status.name = "r";
  status.robot = "paper";
  status.source = "omni-sim";
  status.config_hash = "0123456789abcdef";
  status.config_yaml = "name: paper\n";
  status.config_source = "s";
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(status.getEncodedSize()));
  ASSERT_GT(status.encode(bytes.data(), 0, status.getEncodedSize()), 0);
  omni::status_t back{};
  ASSERT_TRUE(decode_bytes(bytes.data(), bytes.size(), back));
  EXPECT_EQ(back.config_yaml, "name: paper\n");
  // The sixth string's length sits after the five before it (each int32 length, then its bytes
  // and a NUL): make it negative.
  std::size_t pos = 16;
  for (const std::string* text : {&status.name, &status.robot, &status.source, &status.config_hash,
                                  &status.config_yaml}) {
    pos += 4 + text->size() + 1;
  }
  bytes[pos] = 0x80;
  EXPECT_FALSE(decode_bytes(bytes.data(), bytes.size(), back));
}

TEST(LcmCodecTest, UnknownModeIsRefused) {
  omni::command_t m = encode_command(firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0), 0);
  Command out = firmware::make_command(firmware::Mode::kRawPwm, 1.0, 2.0, 3.0, 5);
  for (const std::int8_t bad : {std::int8_t{8}, std::int8_t{-1}, std::int8_t{127}}) {
    m.mode = bad;
    EXPECT_FALSE(decode_command(m, out));
    EXPECT_EQ(out.mode, firmware::Mode::kRawPwm);  // unchanged
    EXPECT_EQ(out.sequence, 5u);
  }
}

TEST(LcmCodecTest, ChannelsArePrefixedByTheRobotName) {
  EXPECT_EQ(channels_for("").telemetry, "TELEMETRY");
  EXPECT_EQ(channels_for("alpha").command, "alpha/COMMAND");
  EXPECT_EQ(channels_for("alpha").step_reply, "alpha/STEP_REPLY");
  EXPECT_EQ(channels_for("alpha").pose, "alpha/POSE");
  EXPECT_EQ(channels_for("").waypoints, "WAYPOINTS");
}

// omni-bridge's half of the waypoints: the serial frames a waypoints_t becomes (the bridge writes
// them in this order, at once). Here because omni::serial_bridge has no test of its own.
struct PathPieces {
  int frames = 0;
  std::vector<int> firsts;
  std::vector<int> counts;
  float xy[firmware::kMaxPathPoints][2] = {};
  void on_waypoints(std::uint8_t first, std::uint8_t count, const float (*piece)[2], std::uint8_t n) {
    ++frames;
    firsts.push_back(first);
    counts.push_back(count);
    for (int k = 0; k < n; ++k) {
      xy[first + k][0] = piece[k][0];
      xy[first + k][1] = piece[k][1];
    }
  }
  void on_command(const firmware::Command<float>&) {}
  void set_gains(float, float) {}
  void set_period(float) {}
  void set_pose(float, float, float) {}
};

TEST(WaypointFramesTest, TwentyFivePointsBecomeThreeFramesThatDecodeBack) {
  std::vector<std::array<double, 2>> xy;
  for (int k = 0; k < 25; ++k) {
    xy.push_back({0.1 * k, -0.05 * k + 0.3});
  }
  const auto frames = waypoint_frames(xy);
  ASSERT_EQ(frames.size(), 3u);  // ceil(25 / 11)
  firmware::serial::FrameDecoder decoder;
  PathPieces robot;
  for (const auto& frame : frames) {
    for (const std::uint8_t byte : frame) {
      if (decoder.feed(byte)) {
        EXPECT_EQ(decoder.id(), firmware::serial::MessageId::kWaypoints);
        EXPECT_TRUE((firmware::serial::dispatch<float>(decoder, robot)));
      }
    }
  }
  EXPECT_EQ(decoder.errors(), 0u);
  ASSERT_EQ(robot.frames, 3);
  EXPECT_EQ(robot.firsts, (std::vector<int>{0, 11, 22}));
  EXPECT_EQ(robot.counts, (std::vector<int>{25, 25, 25}));
  for (std::size_t k = 0; k < xy.size(); ++k) {
    EXPECT_EQ(robot.xy[k][0], static_cast<float>(xy[k][0])) << k;  // f32 on the wire
    EXPECT_EQ(robot.xy[k][1], static_cast<float>(xy[k][1])) << k;
  }
}

TEST(WaypointFramesTest, NoPointOrTooManyGiveNoFrame) {
  EXPECT_TRUE(waypoint_frames({}).empty());
  EXPECT_TRUE(waypoint_frames(std::vector<std::array<double, 2>>(33, {0.0, 0.0})).empty());
  EXPECT_EQ(waypoint_frames(std::vector<std::array<double, 2>>(32, {0.0, 0.0})).size(), 3u);
  EXPECT_EQ(waypoint_frames(std::vector<std::array<double, 2>>(11, {0.0, 0.0})).size(), 1u);
}

}  // namespace
}  // namespace omni::link
