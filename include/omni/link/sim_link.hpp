#pragma once
// The in-process link: the bench drives a SimRobot directly, one firmware tick per next(), as fast
// as the CPU allows. Deterministic: the same configuration and seed give the same numbers, bit for
// bit.

#include <memory>

#include "omni/link/robot_link.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::plant {
class SimRobot;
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
  ~SimLink() override;

  [[nodiscard]] const RobotInfo& info() const override { return info_; }
  LinkStatus send(const Command& command) override;
  LinkStatus next(TickSample& tick) override;
  bool set_gains(double kp, double ki) override;
  bool set_pose(const Pose2& X_WB) override;
  bool send_waypoints(const std::vector<std::array<double, 2>>& xy) override;
  /// A new firmware period from the next tick on (SimRobot::set_period); info() follows.
  bool set_period(double period_s) override;
  bool set_conditions(const Conditions& conditions) override;
  /// The last tick (the first, at t = 0, before any next()).
  [[nodiscard]] std::optional<TickSample> current() const override;

  /// Advances one tick without copying it out (for a caller that reads the robot itself).
  void advance() noexcept;
  /// The robot's time now, us since it started.
  [[nodiscard]] std::uint64_t time_us() const;
  /// Ground truth now.
  [[nodiscard]] TruthSample ground_truth() const;

  [[nodiscard]] plant::SimRobot& robot() noexcept { return *robot_; }

 private:
  std::unique_ptr<plant::SimRobot> robot_;
  RobotInfo info_;
};

}  // namespace omni::link
