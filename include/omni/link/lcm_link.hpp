#pragma once
// The bench's link to whatever robot answers on an LCM bus: omni-sim (in real time or in lockstep),
// or the real robot behind omni-bridge. It never hangs: when nothing arrives for the link timeout,
// next() reports the link lost.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "omni/link/lcm_codec.hpp"
#include "omni/link/robot_link.hpp"

namespace omni::link {

class LcmLink final : public RobotLink {
 public:
  /// A fresh start for a simulated robot, as a new in-process run: a new instance drawn from seed.
  struct Reset {
    std::uint64_t seed = 1;
    std::optional<bool> lifted;       ///< empty keeps the robot's configured condition
    double period_s = 0.0;            ///< 0 keeps the robot's configured period
    std::optional<double> kp, ki;     ///< both or neither
  };
  struct Options {
    std::string name;             ///< the robot's channel prefix
    bool lockstep = false;        ///< advance the robot with step requests
    double timeout_s = 0.5;       ///< link timeout
    std::optional<Reset> reset;   ///< sent with the first parameter update
  };

  /// Subscribes on bus (which must outlive the link), asks who is there (a params_t, which every
  /// robot answers with its status; it carries the reset, if any) and waits up to timeout_s for the
  /// status that answers it, which tells the robot's geometry, encoder and period.
  /// @throws std::runtime_error when no status arrives in time, or when a reset that asks for a
  /// lifted robot or another period reaches a robot that is not simulated.
  LcmLink(lcm::LCM& bus, Options options);
  ~LcmLink() override;
  LcmLink(const LcmLink&) = delete;
  LcmLink& operator=(const LcmLink&) = delete;

  [[nodiscard]] const RobotInfo& info() const override { return info_; }
  LinkStatus send(const Command& command) override;
  LinkStatus next(Telemetry& telemetry) override;
  [[nodiscard]] std::uint64_t time_us() const override { return time_us_; }
  [[nodiscard]] std::optional<TruthSample> ground_truth() const override;
  bool set_conditions(const Conditions& conditions) override;
  /// New PI gains for the robot (params_t), from its next tick on.
  void set_gains(double kp, double ki);

  /// Telemetry that arrived with a sequence already seen or out of order (duplicates, reordering).
  [[nodiscard]] std::int64_t stale_telemetry() const noexcept { return stale_; }

 private:
  void on_telemetry(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_truth(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_status(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_step_reply(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  // Handles messages until done() or the deadline; false on the deadline.
  template <typename Done>
  bool wait(Done done, std::chrono::steady_clock::time_point deadline);

  lcm::LCM& bus_;
  Options options_;
  Channels channels_;
  RobotInfo info_;
  bool have_status_ = false;
  std::int32_t answered_sequence_ = 0;  ///< params_sequence of the last status
  std::optional<Telemetry> fresh_;       // newest telemetry not yet returned by next()
  std::optional<std::int64_t> last_sequence_;
  std::int64_t fresh_utime_ = 0;
  std::uint64_t time_us_ = 0;
  std::optional<TruthSample> truth_;
  std::int32_t truth_sequence_ = -1;
  std::int32_t delivered_sequence_ = -1;  ///< of the telemetry next() returned last
  std::int32_t step_sequence_ = 0;
  std::int32_t replied_sequence_ = -1;
  std::int32_t sent_ = 0;
  std::int64_t stale_ = 0;
  lcm::Subscription* subscriptions_[4] = {nullptr, nullptr, nullptr, nullptr};
};

}  // namespace omni::link
