#pragma once
// The in-process link: the bench drives a SimRobot directly, one firmware tick per next(), as fast
// as the CPU allows. Deterministic: the same configuration and seed give the same numbers, bit for
// bit.

#include <memory>

#include "omni/link/robot_link.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::plant {
class SimRobot;
class SimWorld;
}

namespace omni::link {

/// What a bench must know of the robot a configuration describes (simulated).
[[nodiscard]] RobotInfo robot_info(const plant::RobotConfig& config);

/// The robot a case runs on: base with the setup's seed and settings applied, validated. The one
/// place a case's settings reach a configuration: the in-process link, omni-sim's reset and the
/// viewer all build their robot through it. @throws omni::ConfigError if a setting breaks a rule.
[[nodiscard]] plant::RobotConfig configured(const plant::RobotConfig& base, const RobotSetup& setup);

class SimLink final : public RobotLink {
 public:
  /// @throws omni::ConfigError if the configuration breaks a rule.
  explicit SimLink(const plant::RobotConfig& config);
  /// The robot in a world it shares with other robots (which must outlive the link): the world's
  /// steps make its ticks, and next() takes the tick the world made since the last one
  /// (tick_gate() says when there is one; the bench's runs wait for it). The numbers are those of
  /// the same robot alone, bit for bit. @throws as SimWorld::add.
  SimLink(const plant::RobotConfig& config, plant::SimWorld& world);
  ~SimLink() override;
  SimLink(const SimLink&) = delete;
  SimLink& operator=(const SimLink&) = delete;

  [[nodiscard]] const RobotInfo& info() const override { return info_; }
  LinkStatus send(const Command& command) override;
  LinkStatus next(TickSample& tick) override;
  [[nodiscard]] TickGate* tick_gate() noexcept override;
  bool set_gains(double kp, double ki) override;
  bool set_pose(const Pose2& X_WB) override;
  bool send_waypoints(const std::vector<std::array<double, 2>>& xy) override;
  /// A new firmware period from the next tick on (SimRobot::set_period); info() follows.
  bool set_period(double period_s) override;
  bool set_conditions(const Conditions& conditions) override;
  /// The last tick (the first, at t = 0, before any next()).
  [[nodiscard]] std::optional<TickSample> current() const override;

  /// Advances one tick without copying it out (for a caller that reads the robot itself); in a
  /// world of its own only (in a shared one the world advances it).
  void advance() noexcept;
  /// The robot's time now, us since it started.
  [[nodiscard]] std::uint64_t time_us() const;
  /// Ground truth now.
  [[nodiscard]] TruthSample ground_truth() const;

  [[nodiscard]] plant::SimRobot& robot() noexcept { return *robot_; }

 private:
  std::unique_ptr<plant::SimRobot> own_;  // null in a shared world, which owns the robot
  plant::SimRobot* robot_ = nullptr;
  plant::SimWorld* world_ = nullptr;
  TickGate gate_;
  RobotInfo info_;
};

}  // namespace omni::link
