#include "omni/avr/avr_link.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mega2560.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/paths/data_paths.hpp"

namespace omni::avr {
namespace {

namespace fs = firmware::serial;

// Emulated time without a telemetry frame after which the board counts as lost: the sketch sends
// one every period (at most 1 s).
constexpr double kSilenceS = 2.0;
// Physics steps of ground truth kept: more than a frame's time on the wire at any baud the sketch
// could use with its period.
constexpr std::size_t kRecentSteps = 256;

}  // namespace

std::string built_sketch_elf() { return paths::sketch_elf(); }

AvrLink::AvrLink(const plant::RobotConfig& config, const std::string& elf_path, Wiring wiring)
    : robot_(std::make_unique<AvrRobot>(config, elf_path, wiring)), info_(link::robot_info(config)) {
  info_.source = "the sketch's ELF on an emulated ATmega2560 (simavr): " + elf_path;
  info_.lockstep = true;
  link::TickSample boot;
  if (next(boot) != link::LinkStatus::kOk) {
    throw std::invalid_argument(elf_path + ": " + why_lost_);
  }
  // The sketch compiles in its own gains and period: a case's are sent, as the bench would send
  // them to the real robot (always, when the board's own could not be read). They hold from the
  // next tick on.
  const std::optional<firmware::FirmwareConfig<float>>& sketch = robot_->firmware_config();
  const auto f = [](double v) { return static_cast<float>(v); };
  if (!sketch || f(config.firmware.kp) != sketch->kp || f(config.firmware.ki) != sketch->ki) {
    (void)set_gains(config.firmware.kp, config.firmware.ki);
  }
  if (!sketch || f(config.firmware.period_s) != sketch->period_s) {
    (void)set_period(config.firmware.period_s);
  }
  if (!sketch) {
    info_.config_source = elf_path + " has no g_core to read its firmware from: its counts, twist map "
                                     "and limits are taken to be the robot file's, unchecked";
  }
  info_.period_s = config.firmware.period_s;
}

AvrLink::~AvrLink() = default;

void AvrLink::write_frame(const std::uint8_t* frame, int n) {
  robot_->board().uart_send(frame, static_cast<std::size_t>(n));
}

link::LinkStatus AvrLink::send(const link::Command& command) {
  std::uint8_t frame[fs::kMaxEncoded];
  write_frame(frame, fs::encode_command(command, frame));
  return link::LinkStatus::kOk;
}

bool AvrLink::await_telemetry(link::Telemetry& telemetry) {
  const double dt = robot_->config().sim.physics_dt_s;
  const auto max_steps = static_cast<std::int64_t>(kSilenceS / dt);
  for (std::int64_t n = 0;; ++n) {
    for (; next_byte_ < bytes_.size(); ++next_byte_) {
      if (decoder_.feed(bytes_[next_byte_]) && decoder_.id() == fs::MessageId::kTelemetry &&
          fs::decode_telemetry(decoder_.payload(), decoder_.payload_size(), telemetry)) {
        ++next_byte_;
        return true;
      }
    }
    if (n >= max_steps) {
      why_lost_ = "the sketch sent no telemetry frame for " + std::to_string(static_cast<int>(kSilenceS)) +
                  " s of emulated time";
      return false;
    }
    if (!robot_->step()) {
      why_lost_ = "the firmware stopped on the emulated board (simavr: crashed or sleeping for ever)";
      return false;
    }
    recent_.push_back(robot_->ground_truth());
    if (recent_.size() > kRecentSteps) {
      recent_.pop_front();
    }
    robot_->board().take_uart_output(bytes_);
    next_byte_ = 0;
  }
}

link::LinkStatus AvrLink::next(link::TickSample& tick) {
  if (!await_telemetry(tick.telemetry)) {
    return link::LinkStatus::kLost;
  }
  // The firmware's 32-bit microsecond clock, unwrapped (as omni-bridge does).
  const std::uint32_t t = tick.telemetry.time_us;
  if (have_time_ && t < last_time_us_) {
    ++wraps_;
  }
  have_time_ = true;
  last_time_us_ = t;
  tick.utime_us = (wraps_ << 32) + t;
  if (frames_ > 0 && intervals_to_skip_ > 0) {
    --intervals_to_skip_;
  } else if (frames_ > 0) {
    tick_interval_max_us_ = std::max(tick_interval_max_us_, tick.utime_us - last_tick_us_);
  }
  last_tick_us_ = tick.utime_us;
  ++frames_;
  // The truth at the step end nearest the tick: the firmware's clock counts from the board's reset,
  // the plant's from the same instant (micros() runs from init(), some microseconds later).
  // recent_ holds consecutive step ends, dt apart: the nearest is found by division (the earlier
  // of two as near).
  tick.truth = recent_.empty() ? robot_->ground_truth() : recent_.back();
  if (!recent_.empty()) {
    const std::uint64_t t0 = recent_.front().time_us;
    const std::uint64_t dt = recent_.size() > 1 ? recent_[1].time_us - t0 : 1;
    const std::uint64_t at = tick.utime_us;
    std::size_t k = 0;
    if (at > t0) {
      const std::uint64_t from = at - t0;
      k = static_cast<std::size_t>(from / dt + (dt - from % dt < from % dt ? 1 : 0));
    }
    tick.truth = recent_[std::min(k, recent_.size() - 1)];
  }
  last_ = tick;
  return link::LinkStatus::kOk;
}

bool AvrLink::set_gains(double kp, double ki) {
  if (!firmware::obeys(firmware::kKpRule, kp) || !firmware::obeys(firmware::kKiRule, ki)) {
    return false;
  }
  std::uint8_t frame[fs::kMaxEncoded];
  write_frame(frame, fs::encode_params(static_cast<float>(kp), static_cast<float>(ki), frame));
  return true;
}

bool AvrLink::set_pose(const Pose2& X_WB) {
  if (!std::isfinite(X_WB.x) || !std::isfinite(X_WB.y) || !std::isfinite(X_WB.theta)) {
    return false;
  }
  std::uint8_t frame[fs::kMaxEncoded];
  write_frame(frame, fs::encode_pose(static_cast<float>(X_WB.x), static_cast<float>(X_WB.y),
                                     static_cast<float>(X_WB.theta), frame));
  return true;
}

bool AvrLink::send_waypoints(const std::vector<std::array<double, 2>>& xy) {
  if (xy.empty() || xy.size() > static_cast<std::size_t>(firmware::kMaxPathPoints)) {
    return false;
  }
  for (const std::array<double, 2>& p : xy) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) {
      return false;
    }
  }
  (void)fs::write_waypoint_frames(xy, static_cast<int>(xy.size()),
                                  [this](const std::uint8_t* frame, int n) { write_frame(frame, n); });
  return true;
}

bool AvrLink::set_period(double period_s) {
  if (!firmware::obeys(firmware::kPeriodRule, period_s)) {
    return false;
  }
  std::uint8_t frame[fs::kMaxEncoded];
  write_frame(frame, fs::encode_period(static_cast<float>(period_s), frame));
  info_.period_s = period_s;
  intervals_to_skip_ = 2;  // the frame's time on the wire, then the old period's last interval
  return true;
}

bool AvrLink::set_conditions(const link::Conditions& conditions) {
  robot_->set_battery_v(conditions.battery_v);
  for (int i = 0; i < kNumWheels; ++i) {
    const auto w = static_cast<std::size_t>(i);
    robot_->plant().set_rolling_resistance_scale(i, conditions.rolling_resistance_scale[w]);
    robot_->plant().set_motor_open(i, conditions.motor_open[w]);
    robot_->set_encoder_stuck(i, conditions.encoder_stuck[w]);
  }
  return true;
}

std::vector<std::pair<std::string, double>> AvrLink::measurements() const {
  const BoardStats& s = robot_->board().stats();
  const double hz = mega2560::kClockHz;
  const auto mean = [](std::uint64_t sum, std::uint64_t n) {
    return n == 0 ? 0.0 : static_cast<double>(sum) / static_cast<double>(n);
  };
  const double seconds = static_cast<double>(s.cycles) / hz;
  const double tick_mean = mean(s.tick_cycles_sum, s.ticks);
  std::vector<std::pair<std::string, double>> out = {
      {"board.tick_cycles_max", static_cast<double>(s.tick_cycles_max)},
      {"board.tick_cycles_mean", tick_mean},
      {"board.tick_load", tick_mean / (info_.period_s * hz)},
      {"board.tick_interval_max_ms", static_cast<double>(tick_interval_max_us_) * 1e-3},
      {"board.edge_latency_max_us", static_cast<double>(s.edge_latency_max) / hz * 1e6},
      {"board.edge_latency_mean_us", mean(s.edge_latency_sum, s.edges) / hz * 1e6},
      {"board.edges", static_cast<double>(s.edges)},
      {"board.edges_missed", static_cast<double>(s.edges_missed)},
      {"board.stack_bytes_max", static_cast<double>(s.stack_bytes_max)},
      {"board.static_ram_bytes", static_cast<double>(s.static_ram_bytes)},
      {"board.ram_free_bytes",
       8192.0 - static_cast<double>(s.static_ram_bytes) - static_cast<double>(s.stack_bytes_max)},
      // 8N1: ten bits a byte on the wire.
      {"board.serial_load",
       seconds > 0 ? static_cast<double>(s.uart_bytes_out) * 10.0 /
                         static_cast<double>(robot_->board().wiring().baud) / seconds
                   : 0.0},
      {"board.serial_crc_errors", static_cast<double>(decoder_.errors())},
  };
  return out;
}

}  // namespace omni::avr
