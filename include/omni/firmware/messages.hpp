#pragma once
// What the bench sends the robot and what the robot reports every tick, as the firmware sees them.
// Plain structs of fixed size, the same on the Arduino and on the host.

#include "portable.hpp"

namespace omni {
namespace firmware {

/// Number of wheels the firmware drives.
static const int kWheels = 3;

/// What the firmware does with a command's three values.
enum class Mode : uint8_t {
  kStop = 0,         ///< PWM 0, controllers reset; values ignored
  kWheelSpeeds = 1,  ///< values are wheel speed setpoints, rad/s, run through the PI
  kBodyTwist = 2,    ///< values are (vx m/s, vy m/s, omega rad/s) in the body frame, through the
                     ///< inverse-kinematics matrix to wheel setpoints, then the PI
  kRawPwm = 3,       ///< values are PWM counts per wheel, open loop (the top-speed tests)
  // Motion modes ("onboard"): the firmware plans and follows the reference itself, from its own
  // odometry, with omni::motion::Follower (docs/motion.md). Positions are in the odometry's frame,
  // which a pose message sets (the odometry runs from the first one on: before it the motion modes
  // are refused, and a robot the bench drives with twists spends no time on it); a command with
  // the same mode and values as the one in force feeds the watchdog and changes nothing, a new one
  // is planned from the pose now.
  kGoto = 4,         ///< values are the goal (x m, y m, theta rad)
  kPath = 5,         ///< values are (speed m/s, corner speed m/s, waypoint count): the waypoints
                     ///< are those the last waypoint messages gave, all of them received
  kCircle = 6,       ///< values are (radius m, speed m/s, laps), counterclockwise from the pose now
  kFigureEight = 7,  ///< values are (length m, speed m/s, laps), from the pose now
};

/// True for the eight modes above (a byte from the wire may hold anything).
inline bool is_valid_mode(uint8_t mode) { return mode <= static_cast<uint8_t>(Mode::kFigureEight); }

/// True for the modes whose reference the firmware plans and follows itself.
inline bool is_motion_mode(Mode mode) {
  return mode == Mode::kGoto || mode == Mode::kPath || mode == Mode::kCircle ||
         mode == Mode::kFigureEight;
}

/// Waypoints a path command may hold.
static const int kMaxPathPoints = 32;

/// Where an onboard motion mode is, as telemetry reports it.
enum class MotionState : uint8_t {
  kIdle = 0,       ///< not in a motion mode
  kFollowing = 1,  ///< the reference is running
  kEnded = 2,      ///< the reference has ended: it holds its goal
  kNoPlan = 3,     ///< the command could not be planned: the robot holds the pose it had
};

/// Where a robot's kicker is, as telemetry reports it.
enum class KickerState : uint8_t {
  kNone = 0,      ///< no kicker fitted (FirmwareConfig::kick_recharge_s 0)
  kCharging = 1,  ///< fired less than kick_recharge_s ago: a kick request waits
  kReady = 2,     ///< charged: a kick request fires at the next tick
};

/// One command. It takes effect at the next firmware tick and holds until the next command or
/// until the watchdog trips.
template <typename Scalar>
struct Command {
  Mode mode = Mode::kStop;
  Scalar values[kWheels] = {Scalar(0), Scalar(0), Scalar(0)};
  uint32_t sequence = 0;  ///< chosen by the sender, echoed in telemetry
  /// A kick request, beside the mode: while a command with it holds, the firmware fires the
  /// kicker at each tick it finds it charged (none fitted: ignored). Any mode may carry it.
  bool kick = false;
};

/// A command from its mode, three values and a sequence number.
template <typename Scalar>
inline Command<Scalar> make_command(Mode mode, Scalar a, Scalar b, Scalar c,
                                    uint32_t sequence = 0) {
  Command<Scalar> command;
  command.mode = mode;
  command.values[0] = a;
  command.values[1] = b;
  command.values[2] = c;
  command.sequence = sequence;
  return command;
}

/// How the firmware took a command. A command beyond a limit (a wheel speed over
/// max_wheel_speed_rad_s, a PWM over pwm_limit) is accepted: each tick scales or clamps it into
/// range and counts that in Telemetry::commands_clamped, since whether a body twist exceeds a wheel's
/// limit is known only when the tick maps it onto the wheels.
enum class CommandStatus : uint8_t {
  kAccepted = 0,
  kRejected = 2,  ///< a non-finite value or an unknown mode: ignored, the last command holds (counted)
};

/// What the firmware reports after every tick.
template <typename Scalar>
struct Telemetry {
  uint32_t time_us = 0;         ///< firmware clock at the tick (wraps after 71.6 min)
  uint32_t sequence = 0;        ///< tick number, +1 every tick
  int32_t counts[kWheels] = {0, 0, 0};  ///< encoder counters, free-running
  Scalar measured_rad_s[kWheels] = {Scalar(0), Scalar(0), Scalar(0)};  ///< from count deltas
  Scalar setpoint_rad_s[kWheels] = {Scalar(0), Scalar(0), Scalar(0)};  ///< 0 in kStop and kRawPwm
  int16_t pwm[kWheels] = {0, 0, 0};     ///< written this tick, held for the period
  Scalar battery_v = Scalar(0);         ///< supply voltage as the firmware measured it
  Mode mode = Mode::kStop;              ///< mode of the command in force
  bool watchdog_tripped = false;        ///< no command for command_timeout_s: PWM forced to 0
  uint32_t command_sequence = 0;        ///< sequence of the command in force
  uint16_t commands_clamped = 0;        ///< running count
  uint16_t commands_rejected = 0;       ///< running count
  /// The firmware's own odometry (x m, y m, theta rad, its frame as a pose message set it; theta
  /// not wrapped): in a motion mode after the tick; outside one, before it (the tick's step waits
  /// until its telemetry is out: FirmwareCore::finish_tick), and the serial wire leaves it out.
  Scalar pose[3] = {Scalar(0), Scalar(0), Scalar(0)};
  /// A motion mode's reference at the tick (before the tick's replanning), else the pose.
  Scalar reference[3] = {Scalar(0), Scalar(0), Scalar(0)};
  MotionState motion_state = MotionState::kIdle;
  uint16_t replans = 0;                 ///< the motion mode's plans made again from the pose
  KickerState kicker = KickerState::kNone;  ///< after the tick's kick, if it fired one
  uint16_t kicks = 0;                   ///< running count of kicks fired (one at this tick: +1)
};

}  // namespace firmware
}  // namespace omni
