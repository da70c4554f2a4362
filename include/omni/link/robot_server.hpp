#pragma once
// The robot's side of the bus, for any robot: a simulated one (SimNode) or the real one behind its
// serial port (SerialBridge). It decodes commands, poses, waypoints, parameter updates and step
// requests into calls on a backend, publishes the backend's ticks (telemetry and, where simulated,
// ground truth) and the robot's status, and keeps the epoch: the count of resets, which every
// telemetry carries so that a bench never takes a tick from before a reset for one after it.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "omni/link/lcm_bus.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/robot_link.hpp"

namespace omni::link {

/// What a robot does with what arrives on its channels. Called from RobotServer's handlers, between
/// ticks; never throws.
class RobotBackend {
 public:
  virtual ~RobotBackend() = default;
  /// Who the robot is: status_t's descriptive fields (bus name, lockstep and source are the
  /// server's to fill).
  [[nodiscard]] virtual RobotInfo describe() const = 0;
  /// A decoded command, for the robot's next tick.
  virtual void command(const Command& command) = 0;
  /// The firmware odometry's pose from now on (a pose_t), before the robot's next tick; false if
  /// refused (a non-finite value, a firmware without the motion modes).
  virtual bool set_pose(const Pose2& X_WB) = 0;
  /// The next onboard path's points (a waypoints_t: 1 to firmware::kMaxPathPoints of them, x m,
  /// y m), before the robot's next tick; false if refused.
  virtual bool set_waypoints(const std::vector<std::array<double, 2>>& xy) = 0;
  /// New PI gains; false if refused.
  virtual bool set_gains(double kp, double ki) = 0;
  /// A new firmware period from the next tick on; false if refused.
  virtual bool set_period(double period_s) = 0;
  /// New conditions (simulated robots); false if refused or not simulated.
  virtual bool set_conditions(const Conditions& conditions) = 0;
  /// Starts afresh as setup says. True if the robot did (a new epoch starts, then started() is
  /// called); false if it did not (a real robot applies the gains only).
  virtual bool reset(const RobotSetup& setup) = 0;
  /// After a reset that started the robot afresh, in the new epoch: a simulated robot publishes its
  /// tick at t = 0 here.
  virtual void started() {}
  /// Lockstep: runs one firmware tick, publishing it through the server.
  virtual void step_tick() = 0;
  /// The robot's clock now, microseconds: what answers (status, step replies) are stamped with.
  [[nodiscard]] virtual std::int64_t utime() const = 0;
};

class RobotServer {
 public:
  struct Options {
    std::string name;          ///< the robot's channel prefix ("" for the default robot)
    bool lockstep = false;     ///< advance only on step requests (real-time robots drop them)
    std::string source;        ///< "omni-sim", "omni-bridge", ...
    /// A team world's member (WorldNode): its own step requests are dropped and counted (the world
    /// steps every member at once).
    bool world_member = false;
  };

  /// Subscribes on bus (which must outlive the server) for backend (likewise).
  RobotServer(lcm::LCM& bus, RobotBackend& backend, Options options);
  RobotServer(const RobotServer&) = delete;
  RobotServer& operator=(const RobotServer&) = delete;

  /// Publishes one tick: its telemetry stamped with utime (the robot's non-wrapping clock) and the
  /// current epoch, and its ground truth where given.
  void publish_tick(const Telemetry& telemetry, std::int64_t utime,
                    const std::optional<TruthSample>& truth);
  /// Publishes status_t with utime.
  void publish_status(std::int64_t utime);
  /// The robot started afresh (a reset, a firmware restart): telemetry numbers from 1 again.
  void new_epoch() noexcept { ++epoch_; }
  /// Counts a message the backend could not carry out (a serial write that failed, say).
  void count_dropped() noexcept { ++dropped_; }

  [[nodiscard]] std::int32_t epoch() const noexcept { return epoch_; }
  /// Ticks published so far, over all epochs.
  [[nodiscard]] std::int64_t ticks() const noexcept { return ticks_; }
  [[nodiscard]] std::int32_t commands_received() const noexcept { return commands_received_; }
  /// Messages that did not decode, were out of range or were refused (a pose or waypoints the
  /// backend refused among them).
  [[nodiscard]] std::int32_t messages_dropped() const noexcept { return dropped_; }
  /// Resets that started the robot afresh.
  [[nodiscard]] std::int32_t resets() const noexcept { return resets_; }
  [[nodiscard]] const Options& options() const noexcept { return options_; }
  [[nodiscard]] lcm::LCM& bus() noexcept { return bus_; }

 private:
  void on_command(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_pose(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_waypoints(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_params(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_step(const lcm::ReceiveBuffer* rbuf, const std::string& channel);

  lcm::LCM& bus_;
  RobotBackend& backend_;
  Options options_;
  Channels channels_;
  std::int32_t epoch_ = 0;
  std::int64_t ticks_ = 0;
  std::int32_t commands_received_ = 0;
  std::int32_t dropped_ = 0;
  std::int32_t resets_ = 0;
  std::int64_t driver_client_ = 0;    ///< of the last command, pose, waypoints or step request
  std::int64_t driver_wall_us_ = 0;   ///< when it came, wall clock
  std::int64_t params_client_ = 0;    ///< of the last params_t answered
  std::int32_t params_sequence_ = 0;
  Subscriptions subscriptions_;
};

}  // namespace omni::link
