#pragma once
// A simulated robot on the LCM bus, speaking exactly the channels of the real one (what omni-sim
// runs): a RobotServer over the built-in simulator. In lockstep it advances only on step requests
// and answers each; in real time its owner calls tick() every period (RealTimePacer).

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "omni/link/pacer.hpp"
#include "omni/link/robot_server.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::link {

class SimNode final : private RobotBackend {
 public:
  struct Options {
    std::string name;        ///< channel prefix ("" for the default robot)
    bool lockstep = true;    ///< advance only on step requests
    std::string source = "omni-sim";
    /// The robot's resolved configuration as a robot file (omni::config::to_yaml), sent in its
    /// status so that a bench records the robot that ran; empty: not sent.
    std::function<std::string(const plant::RobotConfig&)> describe_config;
    /// Builds the robot for a configuration (at the start and at every reset): the built-in
    /// simulator when empty; omni-sim --avr gives the sketch's own binary on an emulated board.
    /// Its link must keep current() (the tick it ran when built).
    std::function<std::unique_ptr<RobotLink>(const plant::RobotConfig&)> make_robot;
  };

  /// Subscribes on bus (which must outlive the node) and publishes the robot's tick at t = 0.
  /// @throws omni::ConfigError for a bad config (and what make_robot throws).
  SimNode(lcm::LCM& bus, const plant::RobotConfig& config, Options options);
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

  /// Runs one firmware tick and publishes its telemetry and ground truth.
  void tick();
  /// Publishes status_t with utime.
  void publish_status(std::int64_t utime) { server_.publish_status(utime); }
  /// Serves the robot until stop becomes true (or duration_s of wall time, if > 0): handles its
  /// messages, publishes its status once a second and, in real time, ticks it every firmware period,
  /// following the period as resets and updates change it (RealTimePacer): each tick at its
  /// absolute instant (sleep_until), the messages that came until then handled first. In lockstep
  /// the step requests tick it.
  void run(const std::atomic<bool>& stop, double duration_s = 0.0);

  /// How late run()'s real-time ticks began after their instants, over the last 8192 ticks.
  struct Pacing {
    std::int64_t ticks = 0;  ///< ticks the figures are over (0: none yet)
    double p50_us = 0.0;
    double p99_us = 0.0;
    double max_us = 0.0;
  };
  [[nodiscard]] Pacing pacing() const;

  [[nodiscard]] std::int64_t ticks() const noexcept { return server_.ticks(); }
  [[nodiscard]] std::int32_t commands_received() const noexcept { return server_.commands_received(); }
  /// Messages that did not decode or were out of range, dropped.
  [[nodiscard]] std::int32_t messages_dropped() const noexcept { return server_.messages_dropped(); }
  /// Resets (params_t.reset) applied.
  [[nodiscard]] std::int32_t resets() const noexcept { return server_.resets(); }
  [[nodiscard]] std::int32_t epoch() const noexcept { return server_.epoch(); }
  [[nodiscard]] RobotLink& robot() noexcept { return *robot_; }
  /// The robot's latest tick (RobotLink::current()).
  [[nodiscard]] TickSample current() const { return robot_->current().value_or(TickSample{}); }
  /// The configuration the robot runs now (the start one with the last reset applied).
  [[nodiscard]] const plant::RobotConfig& config() const noexcept { return running_; }
  /// The firmware period now, s (a reset or a period update changes it).
  [[nodiscard]] double period_s() const noexcept { return robot_->info().period_s; }

 private:
  RobotInfo describe() const override;
  void command(const Command& command) override;
  bool set_pose(const Pose2& X_WB) override { return robot_->set_pose(X_WB); }
  bool set_waypoints(const std::vector<std::array<double, 2>>& xy) override {
    return robot_->send_waypoints(xy);
  }
  bool set_gains(double kp, double ki) override;
  bool set_period(double period_s) override;
  bool set_conditions(const Conditions& conditions) override;
  bool reset(const RobotSetup& setup) override;
  void started() override { publish_current(); }
  void step_tick() override { tick(); }
  std::int64_t utime() const override { return static_cast<std::int64_t>(current().utime_us); }
  void publish_current();

  Options options_;
  plant::RobotConfig config_;   ///< as started; a reset builds from it
  plant::RobotConfig running_;  ///< config_ with the last reset applied
  std::string config_yaml_;     ///< describe_config(running_)
  std::unique_ptr<RobotLink> robot_;
  RobotServer server_;
  Lateness lateness_;  // run()'s ticks
};

}  // namespace omni::link
