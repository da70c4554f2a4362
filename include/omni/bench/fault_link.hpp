#pragma once
// The fault layer: a RobotLink in front of any other (the in-process simulator or a robot over
// LCM) that loses, delays, duplicates and reorders messages, cuts the link, and fails a motor, an
// encoder or the battery of a simulated robot, as a scenario's `faults` asks (docs/reliability.md).
// Its draws come from the run's seed (RandomStream::kFaults): the same seed, the same faults.

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <random>

#include "omni/bench/scenario.hpp"
#include "omni/link/robot_link.hpp"

namespace omni::bench {

class FaultLink final : public link::RobotLink {
 public:
  /// Wraps inner. timeout_s: how long without telemetry before next() reports the link lost
  /// (the bench's link timeout), in the robot's time.
  FaultLink(std::unique_ptr<link::RobotLink> inner, const Faults& faults, std::uint64_t seed,
            double timeout_s = 0.5);

  [[nodiscard]] const link::RobotInfo& info() const override { return inner_->info(); }
  link::LinkStatus send(const link::Command& command) override;
  link::LinkStatus next(link::TickSample& tick) override;
  bool set_gains(double kp, double ki) override { return inner_->set_gains(kp, ki); }
  bool set_pose(const Pose2& X_WB) override { return inner_->set_pose(X_WB); }
  bool send_waypoints(const std::vector<std::array<double, 2>>& xy) override {
    return inner_->send_waypoints(xy);
  }
  bool set_period(double period_s) override { return inner_->set_period(period_s); }
  /// The runner's conditions, with the fault's motor, encoder and battery on top.
  bool set_conditions(const link::Conditions& conditions) override;
  [[nodiscard]] std::string why_lost() const override { return inner_->why_lost(); }
  [[nodiscard]] std::vector<std::pair<std::string, double>> measurements() const override {
    return inner_->measurements();
  }

  struct Counts {
    std::int64_t commands_lost = 0;
    std::int64_t commands_delayed = 0;
    std::int64_t telemetry_lost = 0;
    std::int64_t telemetry_duplicated = 0;
    std::int64_t telemetry_reordered = 0;
  };
  [[nodiscard]] const Counts& counts() const noexcept { return counts_; }

 private:
  struct Queued {
    double release_s;
    link::Command command;
  };

  [[nodiscard]] bool chance(double pct);
  [[nodiscard]] double now_s() const;
  [[nodiscard]] bool in_cut(double t_s) const;
  link::LinkStatus fetch(link::TickSample& out);  // the next tick that gets through
  void apply_robot_faults(double t_s);

  std::unique_ptr<link::RobotLink> inner_;
  Faults faults_;
  double timeout_s_;
  std::mt19937_64 rng_;
  std::deque<Queued> queue_;
  std::optional<link::TickSample> held_;  // a duplicate or the older of a reordered pair, next
  std::uint64_t inner_us_ = 0;            // the robot's time at its last tick
  std::optional<std::uint64_t> start_us_;
  link::Conditions base_;          // as the runner last set them
  link::Conditions applied_;
  Counts counts_;
};

}  // namespace omni::bench
