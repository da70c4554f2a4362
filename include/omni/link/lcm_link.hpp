#pragma once
// The bench's link to whatever robot answers on an LCM bus: omni-sim (in real time or in lockstep),
// or the real robot behind omni-bridge. It never hangs: when nothing arrives for the link timeout,
// next() reports the link lost. It takes only its own robot's telemetry: that of the epoch it
// started in (a reset starts a new one), newer than the last it took; and it notices another bench
// driving the same robot (its commands, step requests, poses or waypoints).

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "omni/link/lcm_bus.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/robot_link.hpp"

namespace omni::link {

/// A robot on the bus that cannot be run as asked (a lockstep robot for a real-time bench, or the
/// other way round): the message says which flag to pass. A user's mistake, not a lost link.
class LinkSetupError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// No robot answered on the link's channels in time. heard(): the channel prefixes (the --name each
/// takes) of the other robots whose status came meanwhile, sorted; the message names them too.
class NoAnswerError : public std::runtime_error {
 public:
  NoAnswerError(const std::string& what, std::vector<std::string> heard)
      : std::runtime_error(what), heard_(std::move(heard)) {}
  [[nodiscard]] const std::vector<std::string>& heard() const noexcept { return heard_; }

 private:
  std::vector<std::string> heard_;
};

/// "; robots heard on the bus, by the name to give: a, b" for heard, or nothing when it is empty.
[[nodiscard]] std::string heard_on_the_bus(const std::vector<std::string>& heard);

class LcmLink final : public RobotLink {
 public:
  /// A robot whose last command or step from another client is younger than this is in use.
  static constexpr double kBusyS = 1.0;

  struct Options {
    std::string name;                ///< the robot's channel prefix
    bool lockstep = false;           ///< advance the robot with step requests
    double timeout_s = 0.5;          ///< link timeout
    std::optional<RobotSetup> reset; ///< sent with the first parameter update
    std::int64_t client = 0;         ///< this bench's id on the bus; 0: the process's, drawn once
    /// Watch the robot rather than run it (omni-view): no reset is sent, other clients' commands are
    /// no conflict, lockstep is as the robot runs (a lockstep robot is stepped a tick per next(), but
    /// a team world's member, which its world steps, is waited for as a real-time robot is),
    /// and when the robot is reset (a new epoch) the link follows it into the new one, its info()
    /// from the new epoch's status.
    bool watch = false;
    /// A member of a team's world (omni-sim --world, WorldNode): no step request of its own; the
    /// world's step (rig's team world over LCM) brings its ticks and opens tick_gate(), and next()
    /// takes the tick that came.
    bool world_member = false;
    /// The option that sets timeout_s, named when no robot answers (empty: the app has none).
    std::string timeout_option = "--link-timeout";
  };

  /// Subscribes on bus (which must outlive the link), asks who is there (an empty params_t, which
  /// every robot answers with its status) and waits up to timeout_s for the answer; refuses a robot
  /// another client drove less than kBusyS ago, and a robot it cannot run as asked (below), before
  /// anything changes it; then sends the reset, if any, and takes the robot's identity, geometry,
  /// encoder, period and epoch from its answer.
  /// @throws LinkSetupError when the robot runs in lockstep and the link not, or the other way round,
  /// when another bench is driving it, when it is a team world's member and the link not
  /// (Options::world_member), or the other way round.
  /// @throws LinkSetupError when a reset that asks for a lifted robot or another period reaches a
  /// robot that is not simulated. @throws std::runtime_error when no status arrives in time.
  LcmLink(lcm::LCM& bus, Options options);
  /// Tells the robot this bench is done with it (params_t release), unless watching.
  ~LcmLink() override;
  LcmLink(const LcmLink&) = delete;
  LcmLink& operator=(const LcmLink&) = delete;

  [[nodiscard]] const RobotInfo& info() const override { return info_; }
  LinkStatus send(const Command& command) override;
  LinkStatus next(TickSample& tick) override;
  /// A world member's gate (Options::world_member), else none.
  [[nodiscard]] TickGate* tick_gate() noexcept override { return options_.world_member ? &gate_ : nullptr; }
  /// New PI gains for the robot (params_t), from its next tick on; true once sent (the robot
  /// counts a refusal in its status).
  bool set_gains(double kp, double ki) override;
  /// The firmware odometry's pose (pose_t), from the robot's next tick on; true once sent (the
  /// robot counts a refusal in its status). Published before the next step request or command,
  /// it reaches the robot before them (see RobotServer).
  bool set_pose(const Pose2& X_WB) override;
  /// The next onboard path's points (waypoints_t), for the robot's next path command; false, and
  /// nothing sent, for no point or more than firmware::kMaxPathPoints; true once sent. Ordered as
  /// set_pose.
  bool send_waypoints(const std::vector<std::array<double, 2>>& xy) override;
  /// A new firmware period (params_t set_period), from the robot's next tick on; true once sent.
  bool set_period(double period_s) override;
  bool set_conditions(const Conditions& conditions) override;
  [[nodiscard]] std::string why_lost() const override { return conflict_; }
  /// Ends the link's run: next() reports it lost, and why_lost() says why (a team's world that
  /// stopped answering, say), unless it already had a reason.
  void mark_lost(const std::string& why) {
    if (conflict_.empty()) {
      conflict_ = why;
    }
  }

  /// Telemetry that arrived with a sequence already seen or out of order (duplicates, reordering).
  [[nodiscard]] std::int64_t stale_telemetry() const noexcept { return stale_; }
  /// Telemetry of another epoch (from before a reset, arriving late), ignored.
  [[nodiscard]] std::int64_t foreign_telemetry() const noexcept { return foreign_; }
  /// The epoch this link takes telemetry from.
  [[nodiscard]] std::int32_t epoch() const noexcept { return epoch_; }
  /// Watching: the robot's resets followed so far (a view clears its traces at each).
  [[nodiscard]] std::int32_t resets_followed() const noexcept { return resets_followed_; }
  [[nodiscard]] std::int64_t client() const noexcept { return options_.client; }
  /// The reset the link was built with started the robot afresh (a new epoch): a world's member
  /// refuses one out of member order.
  [[nodiscard]] bool reset_applied() const noexcept { return reset_applied_; }

 private:
  void on_telemetry(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_truth(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_status(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_step_reply(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_command(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_step(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_pose(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_waypoints(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  // Notes another client's message on one of this robot's driving channels as a conflict.
  void notice(std::int64_t client, const char* doing, const std::string& channel);
  // Handles messages until done() or the deadline; false on the deadline.
  template <typename Done>
  bool wait(Done done, std::chrono::steady_clock::time_point deadline);
  omni::params_t params_message();
  // Publishes m and waits for the status that answers it (again: publishes it anew every 0.2 s
  // until then, for an update that changes nothing). @throws std::runtime_error saying what.
  void ask(omni::params_t m, const char* what, bool again = false);
  // While no robot answers: the other robots whose status is heard, by their channel prefix.
  void on_other_status(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  std::vector<std::string> heard_;
  void check_identity_after_handshake();

  lcm::LCM& bus_;
  Options options_;
  Channels channels_;
  RobotInfo info_;
  bool started_ = false;                 ///< the handshake is over
  std::int32_t hello_sequence_ = 0;
  bool answered_ = false;                ///< the status answering the hello came
  std::int64_t driver_client_ = 0;       ///< from that status: who drove the robot last
  double driver_idle_s_ = -1.0;          ///< and how long ago
  std::int32_t epoch_ = -1;              ///< -1 until the answer tells it
  std::string conflict_;                 ///< another client on this robot, in words
  std::optional<Telemetry> fresh_;       // newest telemetry not yet returned by next()
  std::optional<std::int64_t> last_sequence_;
  std::int64_t fresh_utime_ = 0;
  std::optional<TruthSample> truth_;
  std::int32_t truth_sequence_ = -1;
  std::int32_t delivered_sequence_ = -1;  ///< of the telemetry next() returned last
  std::int32_t step_sequence_ = 0;
  std::int32_t replied_sequence_ = -1;
  std::int32_t sent_ = 0;
  std::int64_t stale_ = 0;
  std::int64_t foreign_ = 0;
  std::int32_t resets_followed_ = 0;
  bool reset_applied_ = false;
  TickGate gate_;  ///< a world member's
  Subscriptions subscriptions_;
};

}  // namespace omni::link
