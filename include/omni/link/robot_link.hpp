#pragma once
// How the bench talks to any robot: the built-in simulator in the same process, a simulated robot
// on the LCM bus, or the real one behind its bridge. The bench sees only this interface.

#include <array>
#include <coroutine>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "omni/core/ground_truth.hpp"
#include "omni/core/kinematics.hpp"
#include "omni/core/se2.hpp"
#include "omni/firmware/messages.hpp"

namespace omni::link {

using Command = firmware::Command<double>;
using Telemetry = firmware::Telemetry<double>;

/// What the bench must know about the robot behind a link to interpret its telemetry, and who it is.
struct RobotInfo {
  std::string name;             ///< the robot's own name (its robot file's `name`)
  OmniGeometry geometry;        ///< nominal: what the firmware and the odometry use
  double counts_per_rev = 550;  ///< encoder counts per wheel turn
  double period_s = 0.015;      ///< firmware period T
  bool simulated = false;       ///< ground truth and conditions are available
  double battery_v = 12.0;      ///< nominal supply voltage
  // Known over LCM only (empty in process, where the bench built the robot itself):
  std::string bus_name;         ///< the name it answers to on the bus (its channel prefix)
  std::string source;           ///< what serves it: "omni-sim", "omni-bridge", ...
  bool lockstep = false;        ///< advances only on step requests
  std::string config_yaml;      ///< its resolved configuration as a robot file, when it says
  std::string config_source;    ///< where config_yaml comes from, in words
  std::string config_hash;      ///< config_hash(config_yaml), or empty
  /// The team's world it is a member of (omni-sim --world: the world's name, or kUnnamedWorld),
  /// stepped by the world and never alone; empty for a robot alone.
  std::string world;
};

/// RobotInfo::world of a member of a world without a name (whose channels have no prefix).
inline constexpr const char* kUnnamedWorld = "(unnamed)";

/// FNV-1a 64 of a robot's resolved configuration text, as 16 hex digits: a robot's identity on the
/// bus. Equal texts give equal hashes; the text is written by omni::config::to_yaml.
[[nodiscard]] inline std::string config_hash(const std::string& config_yaml) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : config_yaml) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) {
    out[static_cast<std::size_t>(i)] = kHex[h & 0xf];
  }
  return out;
}

/// A fresh start for a robot, as each case of a scenario begins: the seed a simulated robot draws
/// its instance and noise from, and the case's settings (empty: as the robot is configured).
/// In process the bench builds the robot with it; over LCM it travels as a reset (params_t), which a
/// simulated robot applies the same way (link::configured) and a real one ignores but for the gains.
struct RobotSetup {
  std::uint64_t seed = 1;
  std::optional<bool> lifted;    ///< on a stand (wheels in the air) or on the floor
  std::optional<double> period_s;  ///< firmware period T, s
  std::optional<double> kp;      ///< PI gains: over LCM both or neither
  std::optional<double> ki;
};

/// What only a simulated robot knows, at the instant of the telemetry it comes with.
using TruthSample = GroundTruth;

/// Conditions of the floor, the supply and the hardware's health that an experiment may vary
/// (simulated robots only).
struct Conditions {
  double battery_v = 12.0;
  std::array<double, kNumWheels> rolling_resistance_scale{1.0, 1.0, 1.0};
  std::array<bool, kNumWheels> motor_open{false, false, false};     ///< fault: a broken motor circuit
  std::array<bool, kNumWheels> encoder_stuck{false, false, false};  ///< fault: a counter that holds
};

/// Outcome of a link call.
enum class LinkStatus {
  kOk,
  kLost,  ///< no telemetry within the link's timeout: the run cannot go on
};

/// One firmware tick as a link delivers it: what the robot reported, when, and (from a simulated
/// robot) what was true at that instant.
struct TickSample {
  Telemetry telemetry;
  /// The robot's time at the tick, us since it started (the simulator's step count x dt, or the
  /// utime the robot stamped on its telemetry); unlike Telemetry::time_us it does not wrap.
  std::uint64_t utime_us = 0;
  std::optional<TruthSample> truth;  ///< empty for a real robot
};

/// For a link whose ticks a world shared by many robots makes (a SimLink in a plant::SimWorld): the
/// world sets ready when it has made the robot's next tick, and resumes what waits for it. next()
/// takes that tick; called before, it reports the link lost.
struct TickGate {
  bool ready = false;
  std::coroutine_handle<> waiting;  ///< a run suspended until the tick (omni::bench's runner)
};

class RobotLink {
 public:
  virtual ~RobotLink() = default;

  [[nodiscard]] virtual const RobotInfo& info() const = 0;
  /// Hands a command to the robot; it takes effect at the robot's next tick.
  virtual LinkStatus send(const Command& command) = 0;
  /// Waits for (or, in lockstep, advances to) the robot's next tick and fills tick with it.
  virtual LinkStatus next(TickSample& tick) = 0;
  /// Non-null for a link whose ticks a shared world makes: wait until it is ready before next().
  [[nodiscard]] virtual TickGate* tick_gate() noexcept { return nullptr; }
  /// New PI gains from the robot's next tick on (bumpless); false if the robot refuses them or
  /// cannot take them (a recording).
  virtual bool set_gains(double kp, double ki) = 0;
  /// The firmware odometry's pose from now on: the frame an onboard motion mode's goals are in
  /// (firmware::Mode::kGoto and on). False where the robot cannot take it (a recording, an old
  /// firmware) or refuses it.
  virtual bool set_pose(const Pose2& /*X_WB*/) { return false; }
  /// The waypoints of the next onboard path command (firmware::Mode::kPath): 1 to
  /// firmware::kMaxPathPoints points (x, y) in the odometry's frame, m. False where the robot
  /// cannot take them or refuses them.
  virtual bool send_waypoints(const std::vector<std::array<double, 2>>& /*xy*/) { return false; }
  /// A new firmware period from the robot's next tick on; info() follows where the link knows it.
  /// False if refused or impossible.
  virtual bool set_period(double period_s) = 0;
  /// Applies conditions from the next tick on; false (and nothing changes) for a real robot.
  virtual bool set_conditions(const Conditions& conditions) = 0;
  /// Why next() reported the link lost, when the link knows more than "nothing arrived" (another
  /// bench driving the same robot, a reset from elsewhere); empty otherwise.
  [[nodiscard]] virtual std::string why_lost() const { return {}; }
  /// The robot's latest tick, as next() gave it or, for a robot just built, the one it ran then (a
  /// simulated firmware's first, at t = 0); empty where the link does not keep it.
  [[nodiscard]] virtual std::optional<TickSample> current() const { return std::nullopt; }
  /// What the link measured of its robot beyond the telemetry, as named numbers that join each
  /// case's metrics (an emulated board's cycles per tick, its stack depth); empty for most links.
  [[nodiscard]] virtual std::vector<std::pair<std::string, double>> measurements() const { return {}; }
};

}  // namespace omni::link
