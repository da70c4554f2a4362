#pragma once
// A robot for tests of what drives a RobotLink: it answers to its info, remembers the last
// command's sequence, takes no gains or period, and gives as ticks whatever make_tick() makes of
// the number of the call (nothing: the link is lost); and one that never sends a tick.

#include <cstdint>
#include <optional>
#include <utility>

#include "omni/link/robot_link.hpp"

namespace omni::testing {

class StubLink : public link::RobotLink {
 public:
  explicit StubLink(link::RobotInfo info = {}) : info_(std::move(info)) {}

  [[nodiscard]] const link::RobotInfo& info() const override { return info_; }
  link::LinkStatus send(const link::Command& c) override {
    last_command_ = c.sequence;
    return link::LinkStatus::kOk;
  }
  link::LinkStatus next(link::TickSample& tick) override {
    std::optional<link::TickSample> made = make_tick(calls_++);
    if (!made) {
      return link::LinkStatus::kLost;
    }
    tick = *made;
    return link::LinkStatus::kOk;
  }
  bool set_gains(double, double) override { return false; }
  bool set_period(double) override { return false; }
  bool set_conditions(const link::Conditions&) override { return info_.simulated; }

 protected:
  /// The tick of the call-th next() (from 0), or nothing for a lost link.
  virtual std::optional<link::TickSample> make_tick(int call) = 0;
  /// The sequence of the last command sent (0 before any).
  [[nodiscard]] std::uint32_t last_command() const noexcept { return last_command_; }

  link::RobotInfo info_;

 private:
  int calls_ = 0;
  std::uint32_t last_command_ = 0;
};

/// A robot that answers to its name and never sends a tick.
class SilentLink final : public StubLink {
 public:
  explicit SilentLink(link::RobotInfo info) : StubLink(std::move(info)) {}

 protected:
  std::optional<link::TickSample> make_tick(int) override { return std::nullopt; }
};

}  // namespace omni::testing
