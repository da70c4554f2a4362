#include "omni/firmware/serial_codec.hpp"

#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace omni::firmware::serial {
namespace {

std::vector<uint8_t> bytes(const uint8_t* p, int n) { return {p, p + n}; }

// push_back, not insert: g++ 12 warns falsely (-Warray-bounds) on vector<uint8_t>::insert.
void append(std::vector<uint8_t>& v, const uint8_t* p, int n) {
  for (int i = 0; i < n; ++i) {
    v.push_back(p[i]);
  }
}

TEST(SerialCodecTest, Crc16MatchesTheStandardCheckValue) {
  const char* digits = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const uint8_t*>(digits), 9), 0x29B1);  // CRC-16/CCITT-FALSE
}

TEST(SerialCodecTest, CobsRoundTripsAndHasNoZeros) {
  std::mt19937 rng(5);
  for (int n : {0, 1, 2, 253, 254, 255, 300}) {
    std::vector<uint8_t> in(static_cast<std::size_t>(n));
    for (auto& b : in) {
      b = static_cast<uint8_t>(rng() % 4 == 0 ? 0 : rng());
    }
    std::vector<uint8_t> enc(static_cast<std::size_t>(n + n / 254 + 2));
    const int len = cobs_encode(in.data(), n, enc.data());
    for (int i = 0; i < len; ++i) {
      EXPECT_NE(enc[static_cast<std::size_t>(i)], 0) << n;
    }
    std::vector<uint8_t> dec(static_cast<std::size_t>(len));
    ASSERT_EQ(cobs_decode(enc.data(), len, dec.data()), n);
    EXPECT_EQ(bytes(dec.data(), n), in);
  }
  // A textbook case: 11 22 00 33 -> 03 11 22 02 33.
  const uint8_t in[] = {0x11, 0x22, 0x00, 0x33};
  uint8_t out[8];
  ASSERT_EQ(cobs_encode(in, 4, out), 5);
  EXPECT_EQ(bytes(out, 5), (std::vector<uint8_t>{0x03, 0x11, 0x22, 0x02, 0x33}));
}

TEST(SerialCodecTest, CommandAndTelemetryRoundTripThroughTheDecoder) {
  Command<double> c = make_command(Mode::kBodyTwist, 0.5, -0.25, 1.5, 77u);
  uint8_t wire[kMaxEncoded];
  const int n = encode_command(c, wire);
  EXPECT_EQ(wire[n - 1], 0);
  FrameDecoder dut;
  bool done = false;
  for (int i = 0; i < n; ++i) {
    done = dut.feed(wire[i]);
  }
  ASSERT_TRUE(done);
  ASSERT_EQ(dut.id(), MessageId::kCommand);
  Command<double> back;
  ASSERT_TRUE(decode_command(dut.payload(), dut.payload_size(), back));
  EXPECT_EQ(back.mode, Mode::kBodyTwist);
  EXPECT_EQ(back.sequence, 77u);
  EXPECT_EQ(back.values[1], -0.25);  // exact in float

  Telemetry<double> t;
  t.time_us = 0xFFFFFFF0u;
  t.sequence = 12345;
  t.counts[0] = -5;
  t.counts[2] = 2147483647;
  t.measured_rad_s[1] = 9.5;
  t.pwm[0] = -255;
  t.pwm[1] = 255;
  t.battery_v = 11.75;
  t.mode = Mode::kWheelSpeeds;
  t.watchdog_tripped = true;
  t.command_sequence = 76;
  t.commands_rejected = 3;
  const int m = encode_telemetry(t, wire);
  for (int i = 0; i < m; ++i) {
    done = dut.feed(wire[i]);
  }
  ASSERT_TRUE(done);
  Telemetry<double> tb;
  ASSERT_TRUE(decode_telemetry(dut.payload(), dut.payload_size(), tb));
  EXPECT_EQ(tb.time_us, t.time_us);
  EXPECT_EQ(tb.counts[0], -5);
  EXPECT_EQ(tb.counts[2], 2147483647);
  EXPECT_EQ(tb.measured_rad_s[1], 9.5);
  EXPECT_EQ(tb.pwm[0], -255);
  EXPECT_EQ(tb.battery_v, 11.75);
  EXPECT_EQ(tb.mode, Mode::kWheelSpeeds);
  EXPECT_TRUE(tb.watchdog_tripped);
  EXPECT_EQ(tb.commands_rejected, 3u);
  EXPECT_EQ(dut.errors(), 0u);
}

// A kick request adds a flags byte (18 bytes of payload); a command without one keeps the 17-byte
// frame, byte for byte. Telemetry carries the kicker's state and its kicks modulo 16 in the flags.
TEST(SerialCodecTest, AKickRequestAndTheKickerStateCrossTheWire) {
  Command<double> c = make_command(Mode::kBodyTwist, -0.5, 0.0, 0.0, 9u);
  uint8_t plain[kMaxEncoded];
  const int n_plain = encode_command(c, plain);
  c.kick = true;
  uint8_t wire[kMaxEncoded];
  const int n = encode_command(c, wire);
  FrameDecoder dut;
  bool done = false;
  for (int i = 0; i < n; ++i) {
    done = dut.feed(wire[i]);
  }
  ASSERT_TRUE(done);
  EXPECT_EQ(dut.payload_size(), kKickCommandPayload);
  Command<double> back;
  ASSERT_TRUE(decode_command(dut.payload(), dut.payload_size(), back));
  EXPECT_TRUE(back.kick);
  EXPECT_EQ(back.values[0], -0.5);
  for (int i = 0; i < n_plain; ++i) {
    done = dut.feed(plain[i]);
  }
  ASSERT_TRUE(done);
  EXPECT_EQ(dut.payload_size(), kCommandPayload);
  ASSERT_TRUE(decode_command(dut.payload(), dut.payload_size(), back));
  EXPECT_FALSE(back.kick);

  Telemetry<double> t;
  t.watchdog_tripped = true;
  t.kicker = KickerState::kCharging;
  t.kicks = 35;  // 35 mod 16 = 3 on the wire
  const int m = encode_telemetry(t, wire);
  for (int i = 0; i < m; ++i) {
    done = dut.feed(wire[i]);
  }
  ASSERT_TRUE(done);
  EXPECT_EQ(dut.payload_size(), kBaseTelemetryPayload);
  Telemetry<double> tb;
  ASSERT_TRUE(decode_telemetry(dut.payload(), dut.payload_size(), tb));
  EXPECT_TRUE(tb.watchdog_tripped);
  EXPECT_EQ(tb.kicker, KickerState::kCharging);
  EXPECT_EQ(tb.kicks, 3u);
}

TEST(SerialCodecTest, DecoderResynchronisesAfterGarbageAndCountsCorruptFrames) {
  uint8_t frame[kMaxEncoded];
  const int n = encode_params(0.1f, 0.3f, frame);
  FrameDecoder dut;
  std::vector<uint8_t> stream = {0x42, 0x13, 0x37, 0x00};  // garbage, then a delimiter
  append(stream, frame, n);                                 // a good frame
  std::vector<uint8_t> corrupt = bytes(frame, n);
  corrupt[3] ^= 0x01;                                       // a flipped bit
  append(stream, corrupt.data(), n);
  for (int i = 0; i < 300; ++i) {                           // an endless frame
    stream.push_back(0x55);
  }
  stream.push_back(0x00);
  append(stream, frame, n);                                 // and a good one again
  int good = 0;
  for (uint8_t b : stream) {
    if (dut.feed(b)) {
      ++good;
      float kp = 0.0f;
      float ki = 0.0f;
      ASSERT_TRUE(decode_params(dut.payload(), dut.payload_size(), kp, ki));
      EXPECT_EQ(kp, 0.1f);
      EXPECT_EQ(ki, 0.3f);
    }
  }
  EXPECT_EQ(good, 2);
  EXPECT_EQ(dut.errors(), 3u);  // the garbage, the flipped bit, the overflow
}

TEST(SerialCodecTest, RandomBytesNeverCrashAndRarelyPass) {
  std::mt19937 rng(9);
  FrameDecoder dut;
  for (int i = 0; i < 200000; ++i) {
    (void)dut.feed(static_cast<uint8_t>(rng() % 8 == 0 ? 0 : rng()));
  }
  // A random frame passes the CRC and the length check with odds below 1 in 65536 x 256.
  // Zeros are 1/8 + 7/8 / 256 of the bytes: ~22400 non-empty frames (observed 0 passed, 22514 errors).
  EXPECT_LE(dut.frames(), 2u);
  EXPECT_GT(dut.errors(), 1000u);
}

TEST(SerialCodecTest, PayloadOfWrongSizeIsRefused) {
  Command<double> c;
  EXPECT_FALSE(decode_command(reinterpret_cast<const uint8_t*>("short"), 5, c));
  uint8_t payload[kCommandPayload] = {9};  // mode 9
  EXPECT_FALSE(decode_command(payload, kCommandPayload, c));
}

TEST(SerialCodecTest, APeriodFrameRoundTrips) {
  uint8_t frame[kMaxEncoded];
  const int n = encode_period(0.02f, frame);
  FrameDecoder decoder;
  bool got = false;
  for (int i = 0; i < n; ++i) {
    got = decoder.feed(frame[i]) || got;
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(decoder.id(), MessageId::kPeriod);
  float period = 0.0f;
  ASSERT_TRUE(decode_period(decoder.payload(), decoder.payload_size(), period));
  EXPECT_EQ(period, 0.02f);
  EXPECT_FALSE(decode_period(decoder.payload(), 3, period));
}

}  // namespace
}  // namespace omni::firmware::serial
