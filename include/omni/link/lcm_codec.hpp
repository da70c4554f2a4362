#pragma once
// Codecs between the domain structs the firmware and the bench use and the LCM messages on the wire
// (lcmtypes/*.lcm). Transport moves bytes; these translate. Part of omni::lcm_link: the bench never
// includes this header.

#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "omni/link/robot_link.hpp"
#include "omni/command_t.hpp"
#include "omni/ground_truth_t.hpp"
#include "omni/params_t.hpp"
#include "omni/pose_t.hpp"
#include "omni/status_t.hpp"
#include "omni/telemetry_t.hpp"
#include "omni/waypoints_t.hpp"

namespace omni::link {

/// Channel names of one robot: "<prefix>COMMAND", ... A robot named "alpha" uses the prefix
/// "alpha/", the default robot none.
struct Channels {
  std::string command;
  std::string telemetry;
  std::string ground_truth;
  std::string params;
  std::string step;
  std::string step_reply;
  std::string status;
  std::string pose;       ///< the firmware odometry's pose (pose_t)
  std::string waypoints;  ///< the next onboard path's points (waypoints_t)
};

/// Decodes bytes from the bus or a log into message m; false for anything that is not one. LCM
/// 1.3.1's generated decoders throw (std::length_error, std::bad_alloc) on a string or array length
/// that lies, where they should return -1 (found by fuzz/fuzz_lcm_log.cpp): a hostile or corrupt
/// message must never escape into LCM's dispatch, so every decode goes through here.
template <typename Message>
[[nodiscard]] bool decode_bytes(const void* data, std::size_t size, Message& m) noexcept {
  if (size > static_cast<std::size_t>(INT32_MAX)) {
    return false;
  }
  try {
    return m.decode(data, 0, static_cast<int>(size)) >= 0;
  } catch (const std::exception&) {
    return false;
  }
}

/// status_t is the one message with strings, and they come first. Its generated decoder trusts
/// their int32 lengths: 0 throws, and a negative one overflows into a read of gigabytes past the
/// buffer. Checked first.
template <>
[[nodiscard]] inline bool decode_bytes<omni::status_t>(const void* data, std::size_t size,
                                                       omni::status_t& m) noexcept {
  constexpr int kStrings = 7;  // name, robot, source, config_hash, config_yaml, config_source, world
  if (size > static_cast<std::size_t>(INT32_MAX)) {
    return false;
  }
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  std::size_t pos = 16;  // 64-bit fingerprint, int64 utime
  for (int field = 0; field < kStrings; ++field) {
    if (size < pos + 4) {
      return false;
    }
    const std::uint32_t raw = (std::uint32_t{bytes[pos]} << 24) | (std::uint32_t{bytes[pos + 1]} << 16) |
                              (std::uint32_t{bytes[pos + 2]} << 8) | std::uint32_t{bytes[pos + 3]};
    pos += 4;
    if (raw < 1 || raw > size - pos) {  // holds its terminating NUL, within the buffer
      return false;
    }
    pos += raw;
  }
  try {
    return m.decode(data, 0, static_cast<int>(size)) >= 0;
  } catch (const std::exception&) {
    return false;
  }
}

/// The channels of the robot called name ("" for the default robot).
[[nodiscard]] Channels channels_for(const std::string& name);

/// The channel prefix of member `member` of the world called `world`: "<world>/<member>", or the
/// member's name alone for a world without a name.
[[nodiscard]] std::string member_channel_name(const std::string& world, const std::string& member);
/// The world's own channels: <world>/WORLD_STEP and <world>/WORLD ("WORLD_STEP", "WORLD" without a name).
struct WorldChannels {
  std::string step;
  std::string world;
};
[[nodiscard]] WorldChannels world_channels_for(const std::string& world);
/// A world_step_t asks for at most this many physics steps.
inline constexpr std::int32_t kMaxWorldSteps = 100000;

/// Command <-> command_t. utime is the sender's clock, client its id.
[[nodiscard]] omni::command_t encode_command(const Command& command, std::int64_t utime,
                                             std::int64_t client = 0);
/// False (and out unchanged) when the message's mode is not one of the eight; values are passed on
/// as they are (the firmware refuses non-finite ones and counts them).
[[nodiscard]] bool decode_command(const omni::command_t& message, Command& out);

/// Telemetry <-> telemetry_t. utime is the robot's non-wrapping clock, epoch its resets so far.
/// decode_telemetry reads a mode it does not know as kStop and a motion_state it does not know as
/// kIdle; replans keeps its low 16 bits (the firmware's counter is 16 bits).
[[nodiscard]] omni::telemetry_t encode_telemetry(const Telemetry& telemetry, std::int64_t utime,
                                                 std::int32_t epoch = 0);
[[nodiscard]] Telemetry decode_telemetry(const omni::telemetry_t& message);

/// The firmware odometry's pose X_WB (m, m, rad) <-> pose_t. utime is the sender's clock, client
/// its id. Values pass as they are: the firmware refuses non-finite ones.
[[nodiscard]] omni::pose_t encode_pose(const Pose2& X_WB, std::int64_t utime, std::int64_t client = 0);
[[nodiscard]] Pose2 decode_pose(const omni::pose_t& message);

/// An onboard path's points (x m, y m) <-> waypoints_t. Precondition of encode_waypoints: at most
/// INT16_MAX points (LcmLink sends 1 to firmware::kMaxPathPoints). decode_waypoints is false (and
/// out unchanged) when count is outside [1, firmware::kMaxPathPoints]; points pass as they are (the
/// firmware refuses non-finite ones).
[[nodiscard]] omni::waypoints_t encode_waypoints(const std::vector<std::array<double, 2>>& xy,
                                                 std::int64_t utime, std::int64_t client = 0);
[[nodiscard]] bool decode_waypoints(const omni::waypoints_t& message,
                                    std::vector<std::array<double, 2>>& out);

/// TruthSample <-> ground_truth_t, for the telemetry tick (epoch, sequence).
[[nodiscard]] omni::ground_truth_t encode_ground_truth(const TruthSample& truth, std::int32_t epoch,
                                                       std::int32_t sequence);
[[nodiscard]] TruthSample decode_ground_truth(const omni::ground_truth_t& message);

/// RobotInfo <-> the descriptive fields of status_t (all but utime, epoch, the counters and the
/// params answered).
void encode_info(const RobotInfo& info, omni::status_t& message);
[[nodiscard]] RobotInfo decode_info(const omni::status_t& message);

/// RobotSetup <-> the reset fields of params_t (reset, seed, lifted, period_s, set_gains, kp, ki).
/// encode_setup sets reset; gains travel only when both are given.
void encode_setup(const RobotSetup& setup, omni::params_t& message);
[[nodiscard]] RobotSetup decode_setup(const omni::params_t& message);

}  // namespace omni::link
