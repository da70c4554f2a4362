#pragma once
// The serial protocol between the robot's firmware and omni-bridge (docs/serial-protocol.md).
// A frame is [id][length][payload...][crc16 low][crc16 high], COBS-encoded so that it holds no zero
// byte, then a 0x00 delimiter. CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over id, length and
// payload. Numbers little-endian; floats IEEE 754 single (the Arduino's double is 32 bits too).
// Portable: no heap, fixed buffers, C++11.

#include <string.h>

#include "messages.hpp"
#include "portable.hpp"

namespace omni {
namespace firmware {
namespace serial {

/// Message ids.
enum class MessageId : uint8_t {
  kCommand = 1,
  kTelemetry = 2,
  kParams = 3,
  kPeriod = 4,
  kWaypoints = 5,  ///< a piece of a path for the path mode
  kPose = 6,       ///< the odometry's pose from now on
};

static const int kMaxPayload = 96;              ///< bytes
static const int kMaxFrame = kMaxPayload + 4;   ///< id, length, payload, CRC
static const int kMaxEncoded = kMaxFrame + kMaxFrame / 254 + 2;  ///< COBS overhead and delimiter
static const int kCommandPayload = 17;          ///< mode u8, sequence u32, 3 x f32
static const int kKickCommandPayload = 18;      ///< then flags u8 (bit 0: kick), when it asks one
static const int kTelemetryPayload = 91;        ///< in a motion mode: kBaseTelemetryPayload, then
                                                ///< pose and reference 6 x f32, motion u8, replans u16
static const int kBaseTelemetryPayload = 64;    ///< outside the motion modes
static const int kWaypointsPerFrame = 11;       ///< waypoints a waypoints frame holds at most
static const int kPosePayload = 12;             ///< x f32, y f32, theta f32
static const int kParamsPayload = 8;            ///< kp f32, ki f32
static const int kPeriodPayload = 4;            ///< period_s f32

/// CRC-16/CCITT-FALSE of n bytes, continuing from crc (0xFFFF to start). Check value for the
/// ASCII digits "123456789": 0x29B1.
inline uint16_t crc16(const uint8_t* data, int n, uint16_t crc = 0xFFFF) {
  uint32_t c = crc;  // in 32 bits: no promotions to int, no sign conversions
  for (int i = 0; i < n; ++i) {
    c ^= static_cast<uint32_t>(data[i]) << 8U;
    for (int bit = 0; bit < 8; ++bit) {
      c = (c & 0x8000U) != 0U ? ((c << 1U) ^ 0x1021U) : (c << 1U);
      c &= 0xFFFFU;
    }
  }
  return static_cast<uint16_t>(c);
}

/// COBS-encodes n bytes into out (room for n + n / 254 + 1 bytes) and returns the encoded length
/// (no delimiter).
inline int cobs_encode(const uint8_t* in, int n, uint8_t* out) {
  int code_at = 0;
  int o = 1;
  uint8_t code = 1;
  for (int i = 0; i < n; ++i) {
    if (in[i] == 0) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
    } else {
      out[o++] = in[i];
      if (++code == 0xFF) {
        out[code_at] = code;
        code_at = o++;
        code = 1;
      }
    }
  }
  out[code_at] = code;
  return o;
}

/// COBS-decodes n bytes (no delimiter) into out (room for n bytes); returns the decoded length, or
/// -1 for malformed input.
inline int cobs_decode(const uint8_t* in, int n, uint8_t* out) {
  int i = 0;
  int o = 0;
  while (i < n) {
    const uint8_t code = in[i++];
    if (code == 0) {
      return -1;
    }
    for (int k = 1; k < code; ++k) {
      if (i >= n || in[i] == 0) {
        return -1;
      }
      out[o++] = in[i++];
    }
    if (code != 0xFF && i < n) {
      out[o++] = 0;
    }
  }
  return o;
}

// Little-endian field writers and readers over a byte cursor.
inline void put_u8(uint8_t*& p, uint8_t v) { *p++ = v; }
inline void put_u16(uint8_t*& p, uint16_t v) {
  *p++ = static_cast<uint8_t>(v & 0xFFU);
  *p++ = static_cast<uint8_t>(v >> 8);
}
inline void put_u32(uint8_t*& p, uint32_t v) {
  for (int k = 0; k < 4; ++k) {
    *p++ = static_cast<uint8_t>((v >> (8 * k)) & 0xFFU);
  }
}
inline void put_f32(uint8_t*& p, float v) {
  uint32_t bits;
  memcpy(&bits, &v, 4);
  put_u32(p, bits);
}
inline uint8_t get_u8(const uint8_t*& p) { return *p++; }
inline uint16_t get_u16(const uint8_t*& p) {
  const uint16_t v = static_cast<uint16_t>(p[0] | (p[1] << 8));
  p += 2;
  return v;
}
inline uint32_t get_u32(const uint8_t*& p) {
  uint32_t v = 0;
  for (int k = 0; k < 4; ++k) {
    v |= static_cast<uint32_t>(p[k]) << (8 * k);
  }
  p += 4;
  return v;
}
inline float get_f32(const uint8_t*& p) {
  const uint32_t bits = get_u32(p);
  float v;
  memcpy(&v, &bits, 4);
  return v;
}

/// Builds a complete frame for payload (n <= kMaxPayload bytes) into out (kMaxEncoded bytes),
/// delimiter included; returns its length.
inline int encode_frame(MessageId id, const uint8_t* payload, int n, uint8_t* out) {
  uint8_t raw[kMaxFrame];
  raw[0] = static_cast<uint8_t>(id);
  raw[1] = static_cast<uint8_t>(n);
  memcpy(raw + 2, payload, static_cast<size_t>(n));
  const uint16_t crc = crc16(raw, n + 2);
  raw[n + 2] = static_cast<uint8_t>(crc & 0xFFU);
  raw[n + 3] = static_cast<uint8_t>(crc >> 8);
  const int len = cobs_encode(raw, n + 4, out);
  out[len] = 0;
  return len + 1;
}

/// Command payload.
template <typename Scalar>
inline int encode_command(const Command<Scalar>& c, uint8_t* out) {
  uint8_t payload[kKickCommandPayload];
  uint8_t* p = payload;
  put_u8(p, static_cast<uint8_t>(c.mode));
  put_u32(p, c.sequence);
  for (int i = 0; i < kWheels; ++i) {
    put_f32(p, static_cast<float>(c.values[i]));
  }
  // A command without a kick keeps the 17-byte frame: the wire (and a board's timing) as before.
  if (!c.kick) {
    return encode_frame(MessageId::kCommand, payload, kCommandPayload, out);
  }
  put_u8(p, 1);
  return encode_frame(MessageId::kCommand, payload, kKickCommandPayload, out);
}

template <typename Scalar>
inline bool decode_command(const uint8_t* payload, int n, Command<Scalar>& c) {
  if (n != kCommandPayload && n != kKickCommandPayload) {
    return false;
  }
  const uint8_t* p = payload;
  const uint8_t mode = get_u8(p);
  if (!is_valid_mode(mode)) {
    return false;
  }
  c.mode = static_cast<Mode>(mode);
  c.sequence = get_u32(p);
  for (int i = 0; i < kWheels; ++i) {
    c.values[i] = static_cast<Scalar>(get_f32(p));
  }
  c.kick = n == kKickCommandPayload && (get_u8(p) & 1U) != 0;
  return true;
}

/// Telemetry payload.
template <typename Scalar>
inline int encode_telemetry(const Telemetry<Scalar>& t, uint8_t* out) {
  uint8_t payload[kTelemetryPayload];
  uint8_t* p = payload;
  put_u32(p, t.time_us);
  put_u32(p, t.sequence);
  for (int i = 0; i < kWheels; ++i) {
    put_u32(p, static_cast<uint32_t>(t.counts[i]));
  }
  for (int i = 0; i < kWheels; ++i) {
    put_f32(p, static_cast<float>(t.measured_rad_s[i]));
  }
  for (int i = 0; i < kWheels; ++i) {
    put_f32(p, static_cast<float>(t.setpoint_rad_s[i]));
  }
  for (int i = 0; i < kWheels; ++i) {
    put_u16(p, static_cast<uint16_t>(t.pwm[i]));
  }
  put_f32(p, static_cast<float>(t.battery_v));
  put_u8(p, static_cast<uint8_t>(t.mode));
  // flags: bit 0 the watchdog, bits 1-2 the kicker's state, bits 4-7 its kicks modulo 16 (a robot
  // without a kicker sends 0 there: its frames as before).
  put_u8(p, static_cast<uint8_t>((t.watchdog_tripped ? 1U : 0U) |
                                 ((static_cast<uint32_t>(t.kicker) & 3U) << 1U) |
                                 ((static_cast<uint32_t>(t.kicks) & 15U) << 4U)));
  put_u32(p, t.command_sequence);
  put_u16(p, t.commands_clamped);
  put_u16(p, t.commands_rejected);
  // Outside a motion mode the frame stops here: 27 bytes less on the wire every tick, so that the
  // telemetry and the bench's answer to it keep clear of the next tick (on the Mega at 115 200 baud
  // the long frame and a command took 15 ms after a 3.6 ms tick, and the command's bytes arriving
  // at the tick moved its counter reading: docs/serial-protocol.md).
  if (t.motion_state == MotionState::kIdle) {
    return encode_frame(MessageId::kTelemetry, payload, kBaseTelemetryPayload, out);
  }
  for (int i = 0; i < 3; ++i) {
    put_f32(p, static_cast<float>(t.pose[i]));
  }
  for (int i = 0; i < 3; ++i) {
    put_f32(p, static_cast<float>(t.reference[i]));
  }
  put_u8(p, static_cast<uint8_t>(t.motion_state));
  put_u16(p, t.replans);
  return encode_frame(MessageId::kTelemetry, payload, kTelemetryPayload, out);
}

template <typename Scalar>
inline bool decode_telemetry(const uint8_t* payload, int n, Telemetry<Scalar>& t) {
  if (n != kTelemetryPayload && n != kBaseTelemetryPayload) {
    return false;
  }
  const uint8_t* p = payload;
  t.time_us = get_u32(p);
  t.sequence = get_u32(p);
  for (int i = 0; i < kWheels; ++i) {
    t.counts[i] = static_cast<int32_t>(get_u32(p));
  }
  for (int i = 0; i < kWheels; ++i) {
    t.measured_rad_s[i] = static_cast<Scalar>(get_f32(p));
  }
  for (int i = 0; i < kWheels; ++i) {
    t.setpoint_rad_s[i] = static_cast<Scalar>(get_f32(p));
  }
  for (int i = 0; i < kWheels; ++i) {
    t.pwm[i] = static_cast<int16_t>(get_u16(p));
  }
  t.battery_v = static_cast<Scalar>(get_f32(p));
  const uint8_t mode = get_u8(p);
  t.mode = is_valid_mode(mode) ? static_cast<Mode>(mode) : Mode::kStop;
  const uint8_t flags = get_u8(p);
  t.watchdog_tripped = (flags & 1U) != 0;
  const uint8_t kicker = static_cast<uint8_t>((flags >> 1U) & 3U);
  t.kicker = kicker <= static_cast<uint8_t>(KickerState::kReady) ? static_cast<KickerState>(kicker)
                                                                 : KickerState::kNone;
  t.kicks = static_cast<uint16_t>(flags >> 4U);  // modulo 16: a reader that keeps count unwraps it
  t.command_sequence = get_u32(p);
  t.commands_clamped = get_u16(p);
  t.commands_rejected = get_u16(p);
  if (n == kBaseTelemetryPayload) {  // not in a motion mode: no pose or reference came
    for (int i = 0; i < 3; ++i) {
      t.pose[i] = Scalar(0);
      t.reference[i] = Scalar(0);
    }
    t.motion_state = MotionState::kIdle;
    t.replans = 0;
    return true;
  }
  for (int i = 0; i < 3; ++i) {
    t.pose[i] = static_cast<Scalar>(get_f32(p));
  }
  for (int i = 0; i < 3; ++i) {
    t.reference[i] = static_cast<Scalar>(get_f32(p));
  }
  const uint8_t state = get_u8(p);
  t.motion_state = state <= static_cast<uint8_t>(MotionState::kNoPlan) ? static_cast<MotionState>(state)
                                                                        : MotionState::kIdle;
  t.replans = get_u16(p);
  return true;
}

/// Params payload: new PI gains.
inline int encode_params(float kp, float ki, uint8_t* out) {
  uint8_t payload[kParamsPayload];
  uint8_t* p = payload;
  put_f32(p, kp);
  put_f32(p, ki);
  return encode_frame(MessageId::kParams, payload, kParamsPayload, out);
}

inline bool decode_params(const uint8_t* payload, int n, float& kp, float& ki) {
  if (n != kParamsPayload) {
    return false;
  }
  const uint8_t* p = payload;
  kp = get_f32(p);
  ki = get_f32(p);
  return true;
}

/// Period payload: a new firmware period T, s.
inline int encode_period(float period_s, uint8_t* out) {
  uint8_t payload[kPeriodPayload];
  uint8_t* p = payload;
  put_f32(p, period_s);
  return encode_frame(MessageId::kPeriod, payload, kPeriodPayload, out);
}

inline bool decode_period(const uint8_t* payload, int n, float& period_s) {
  if (n != kPeriodPayload) {
    return false;
  }
  const uint8_t* p = payload;
  period_s = get_f32(p);
  return true;
}

/// Waypoints payload: n (1 to kWaypointsPerFrame) waypoints of a path of count, from index first
/// on: first u8, count u8, n u8, then n x (x f32, y f32). Returns 0 for an n out of range.
template <typename Scalar>
inline int encode_waypoints(uint8_t first, uint8_t count, const Scalar (*xy)[2], uint8_t n,
                            uint8_t* out) {
  if (n < 1 || n > kWaypointsPerFrame) {
    return 0;
  }
  uint8_t payload[3 + 8 * kWaypointsPerFrame];
  uint8_t* p = payload;
  put_u8(p, first);
  put_u8(p, count);
  put_u8(p, n);
  for (int i = 0; i < n; ++i) {
    put_f32(p, static_cast<float>(xy[i][0]));
    put_f32(p, static_cast<float>(xy[i][1]));
  }
  return encode_frame(MessageId::kWaypoints, payload, 3 + 8 * n, out);
}

/// A whole path of count points (1 to kMaxPathPoints) as waypoints frames, kWaypointsPerFrame
/// points each but the last (first = 0, 11, 22, ...), each handed to write(frame, length) in order.
/// xy[i][0], xy[i][1] are point i's x and y. Returns the frames written: 0 for a count out of range.
template <typename Points, typename Write>
inline int write_waypoint_frames(const Points& xy, int count, Write write) {
  if (count < 1 || count > kMaxPathPoints) {
    return 0;
  }
  int frames = 0;
  for (int first = 0; first < count; first += kWaypointsPerFrame) {
    const int n = count - first < kWaypointsPerFrame ? count - first : kWaypointsPerFrame;
    double piece[kWaypointsPerFrame][2];
    for (int k = 0; k < n; ++k) {
      const unsigned i = static_cast<unsigned>(first + k);
      piece[k][0] = static_cast<double>(xy[i][0]);
      piece[k][1] = static_cast<double>(xy[i][1]);
    }
    uint8_t frame[kMaxEncoded];
    write(frame, encode_waypoints(static_cast<uint8_t>(first), static_cast<uint8_t>(count), piece,
                                  static_cast<uint8_t>(n), frame));
    ++frames;
  }
  return frames;
}

/// Decodes a waypoints payload into xy (room for kWaypointsPerFrame points).
inline bool decode_waypoints(const uint8_t* payload, int n_bytes, uint8_t& first, uint8_t& count,
                             float (*xy)[2], uint8_t& n) {
  if (n_bytes < 3) {
    return false;
  }
  const uint8_t* p = payload;
  first = get_u8(p);
  count = get_u8(p);
  n = get_u8(p);
  if (n < 1 || n > kWaypointsPerFrame || n_bytes != 3 + 8 * n) {
    return false;
  }
  for (int i = 0; i < n; ++i) {
    xy[i][0] = get_f32(p);
    xy[i][1] = get_f32(p);
  }
  return true;
}

/// Pose payload: the odometry's pose from now on.
inline int encode_pose(float x, float y, float theta, uint8_t* out) {
  uint8_t payload[kPosePayload];
  uint8_t* p = payload;
  put_f32(p, x);
  put_f32(p, y);
  put_f32(p, theta);
  return encode_frame(MessageId::kPose, payload, kPosePayload, out);
}

inline bool decode_pose(const uint8_t* payload, int n, float& x, float& y, float& theta) {
  if (n != kPosePayload) {
    return false;
  }
  const uint8_t* p = payload;
  x = get_f32(p);
  y = get_f32(p);
  theta = get_f32(p);
  return true;
}

/// Byte-at-a-time frame decoder: feed() every received byte; at a delimiter a complete, checked
/// frame is returned. Garbage, overlong or corrupt frames are counted and skipped: the decoder
/// resynchronises at the next delimiter.
class FrameDecoder {
 public:
  /// Takes one byte; returns true when it completed a valid frame (then id(), payload(),
  /// payload_size() describe it until the next feed()).
  bool feed(uint8_t byte) {
    if (byte != 0) {
      if (size_ < kMaxEncoded) {
        buffer_[size_++] = byte;
      } else {
        overflow_ = true;
      }
      return false;
    }
    const bool had_bytes = size_ > 0 || overflow_;
    const bool ok = !overflow_ && size_ > 0 && check();
    size_ = 0;
    overflow_ = false;
    if (!ok && had_bytes) {
      ++errors_;
    }
    if (ok) {
      ++frames_;
    }
    return ok;
  }

  OMNI_NODISCARD MessageId id() const { return static_cast<MessageId>(frame_[0]); }
  OMNI_NODISCARD const uint8_t* payload() const { return frame_ + 2; }
  OMNI_NODISCARD int payload_size() const { return frame_[1]; }
  /// Frames that failed COBS, length or CRC, or overflowed the buffer.
  OMNI_NODISCARD uint32_t errors() const { return errors_; }
  OMNI_NODISCARD uint32_t frames() const { return frames_; }

 private:
  bool check() {
    const int n = cobs_decode(buffer_, size_, frame_);
    if (n < 4 || frame_[1] != n - 4) {
      return false;
    }
    const uint16_t crc = static_cast<uint16_t>(frame_[n - 2] | (frame_[n - 1] << 8));
    return crc16(frame_, n - 2) == crc;
  }

  uint8_t buffer_[kMaxEncoded];
  uint8_t frame_[kMaxEncoded];
  int size_ = 0;
  bool overflow_ = false;
  uint32_t errors_ = 0;
  uint32_t frames_ = 0;
};

/// Carries out the robot-bound frame decoder has just completed (feed() returned true) on robot, the
/// one dispatch of the Arduino sketch and of omni-fake-firmware. Robot has
/// on_command(const Command<Scalar>&), set_gains(float kp, float ki), set_period(float period_s),
/// on_waypoints(uint8_t first, uint8_t count, const float (*xy)[2], uint8_t n) and
/// set_pose(float x, float y, float theta) (what each does with a value it refuses is its own
/// affair). Returns false for a frame it does not
/// take: one whose payload does not decode, or one that is not robot-bound (telemetry).
template <typename Scalar, typename Robot>
inline bool dispatch(const FrameDecoder& decoder, Robot& robot) {
  const uint8_t* payload = decoder.payload();
  const int n = decoder.payload_size();
  switch (decoder.id()) {
    case MessageId::kCommand: {
      Command<Scalar> command;
      if (!decode_command(payload, n, command)) {
        return false;
      }
      robot.on_command(command);
      return true;
    }
    case MessageId::kParams: {
      float kp = 0.0f;
      float ki = 0.0f;
      if (!decode_params(payload, n, kp, ki)) {
        return false;
      }
      robot.set_gains(kp, ki);
      return true;
    }
    case MessageId::kPeriod: {
      float period_s = 0.0f;
      if (!decode_period(payload, n, period_s)) {
        return false;
      }
      robot.set_period(period_s);
      return true;
    }
    case MessageId::kWaypoints: {
      uint8_t first = 0;
      uint8_t count = 0;
      uint8_t points = 0;
      float xy[kWaypointsPerFrame][2];
      if (!decode_waypoints(payload, n, first, count, xy, points)) {
        return false;
      }
      robot.on_waypoints(first, count, xy, points);
      return true;
    }
    case MessageId::kPose: {
      float x = 0.0f;
      float y = 0.0f;
      float theta = 0.0f;
      if (!decode_pose(payload, n, x, y, theta)) {
        return false;
      }
      robot.set_pose(x, y, theta);
      return true;
    }
    case MessageId::kTelemetry:
      break;
  }
  return false;
}

}  // namespace serial
}  // namespace firmware
}  // namespace omni
