#pragma once
// A simulated robot on the LCM bus, speaking exactly the channels of the real one (what omni-sim
// runs): commands and parameter updates in; telemetry and ground truth out every firmware tick;
// status on request (omni-sim sends it once a second). In lockstep it advances only on step
// requests and answers each; in real time its owner calls tick() every period.

#include <cstdint>
#include <memory>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "omni/link/lcm_codec.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/params_t.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::link {

class SimNode {
 public:
  struct Options {
    std::string name;        ///< channel prefix ("" for the default robot)
    bool lockstep = true;    ///< advance only on step requests
    std::string source = "omni-sim";
  };

  /// Subscribes on bus (which must outlive the node). @throws omni::ConfigError for a bad config.
  SimNode(lcm::LCM& bus, const plant::RobotConfig& config, Options options);
  ~SimNode();
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

  /// Runs one firmware tick and publishes its telemetry and ground truth.
  void tick();
  /// Publishes status_t with utime.
  void publish_status(std::int64_t utime);

  [[nodiscard]] std::int64_t ticks() const noexcept { return ticks_; }
  [[nodiscard]] std::int32_t commands_received() const noexcept { return commands_received_; }
  /// Messages that did not decode or were out of range, dropped.
  [[nodiscard]] std::int32_t messages_dropped() const noexcept { return dropped_; }
  /// Resets (params_t.reset) applied.
  [[nodiscard]] std::int32_t resets() const noexcept { return resets_; }
  [[nodiscard]] SimLink& robot() noexcept { return *robot_; }

 private:
  void on_command(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_params(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_step(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void reset(const omni::params_t& m);

  lcm::LCM& bus_;
  Options options_;
  Channels channels_;
  plant::RobotConfig config_;  ///< as started; a reset builds from it
  std::unique_ptr<SimLink> robot_;
  std::int64_t ticks_ = 0;
  std::int32_t commands_received_ = 0;
  std::int32_t dropped_ = 0;
  std::int32_t resets_ = 0;
  std::int32_t params_sequence_ = 0;  ///< of the last params_t answered
  lcm::Subscription* subscriptions_[3] = {nullptr, nullptr, nullptr};
};

}  // namespace omni::link
