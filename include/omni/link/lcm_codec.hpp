#pragma once
// Codecs between the domain structs the firmware and the bench use and the LCM messages on the wire
// (lcmtypes/*.lcm). Transport moves bytes; these translate. Part of omni::lcm_link: the bench never
// includes this header.

#include <cstdint>
#include <string>

#include "omni/link/robot_link.hpp"
#include "omni/command_t.hpp"
#include "omni/ground_truth_t.hpp"
#include "omni/status_t.hpp"
#include "omni/telemetry_t.hpp"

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
};

/// The channels of the robot called name ("" for the default robot).
[[nodiscard]] Channels channels_for(const std::string& name);

/// Command <-> command_t. utime is the sender's clock.
[[nodiscard]] omni::command_t encode_command(const Command& command, std::int64_t utime);
/// False (and out unchanged) when the message's mode is not one of the four; values are passed on
/// as they are (the firmware refuses non-finite ones and counts them).
[[nodiscard]] bool decode_command(const omni::command_t& message, Command& out);

/// Telemetry <-> telemetry_t. utime is the robot's non-wrapping clock.
[[nodiscard]] omni::telemetry_t encode_telemetry(const Telemetry& telemetry, std::int64_t utime);
[[nodiscard]] Telemetry decode_telemetry(const omni::telemetry_t& message);

/// TruthSample <-> ground_truth_t.
[[nodiscard]] omni::ground_truth_t encode_ground_truth(const TruthSample& truth, std::int32_t sequence);
[[nodiscard]] TruthSample decode_ground_truth(const omni::ground_truth_t& message);

/// RobotInfo <-> the descriptive fields of status_t.
void encode_info(const RobotInfo& info, omni::status_t& message);
[[nodiscard]] RobotInfo decode_info(const omni::status_t& message);

}  // namespace omni::link
