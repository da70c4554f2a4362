#include "omni/bench/csv_replay.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace omni::bench {
namespace {

// The columns telemetry_csv writes, in order; the true ones only for simulated robots.
const char* const kColumns[] = {
    "time_s", "cycle", "segment", "counts_1", "counts_2", "counts_3", "measured_1_rad_s",
    "measured_2_rad_s", "measured_3_rad_s", "setpoint_1_rad_s", "setpoint_2_rad_s",
    "setpoint_3_rad_s", "pwm_1", "pwm_2", "pwm_3", "battery_v", "watchdog", "odom_x_m", "odom_y_m",
    "odom_theta_rad"};
const char* const kTrueColumns[] = {
    "true_x_m", "true_y_m", "true_theta_rad", "true_vx_mps", "true_vy_mps", "true_omega_rad_s",
    "true_wheel_1_rad_s", "true_wheel_2_rad_s", "true_wheel_3_rad_s", "energy_j"};
constexpr std::size_t kBase = sizeof kColumns / sizeof kColumns[0];
constexpr std::size_t kTrue = sizeof kTrueColumns / sizeof kTrueColumns[0];

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) {
      return out;
    }
    start = comma + 1;
  }
}

}  // namespace

CsvReplayLink::CsvReplayLink(const std::string& csv_text, const std::string& source,
                             link::RobotInfo info)
    : info_(std::move(info)) {
  std::istringstream in(csv_text);
  std::string line;
  int line_no = 0;
  const auto fail = [&source, &line_no](const std::string& column, const std::string& what) {
    throw std::invalid_argument(source + ":" + std::to_string(line_no) + ": " + column + ": " + what);
  };
  if (!std::getline(in, line)) {
    line_no = 1;
    fail("(header)", "empty file: expected the header of a telemetry.csv");
  }
  ++line_no;
  const std::vector<std::string> header = split(line);
  const bool truth = header.size() == kBase + kTrue;
  if (header.size() != kBase && !truth) {
    fail("(header)", "expected " + std::to_string(kBase) + " or " + std::to_string(kBase + kTrue) +
                         " columns, found " + std::to_string(header.size()));
  }
  for (std::size_t c = 0; c < header.size(); ++c) {
    const char* want = c < kBase ? kColumns[c] : kTrueColumns[c - kBase];
    if (header[c] != want) {
      fail("column " + std::to_string(c + 1), "'" + header[c] + "', expected '" + want + "'");
    }
  }
  info_.simulated = truth;
  const double period = info_.period_s;
  if (!(std::isfinite(period) && period > 0.0)) {
    throw std::invalid_argument(source + ": the robot's firmware period must be positive");
  }
  std::int64_t last_tick = -1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) {
      continue;
    }
    const std::vector<std::string> f = split(line);
    if (f.size() != header.size()) {
      fail("(row)", "expected " + std::to_string(header.size()) + " values, found " +
                        std::to_string(f.size()));
    }
    const auto number = [&](std::size_t c) {
      const char* text = f[c].c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(text, &end);
      if (f[c].empty() || end != text + f[c].size() || errno == ERANGE || !std::isfinite(v)) {
        fail(header[c], "'" + f[c] + "' is not a finite number");
      }
      return v;
    };
    const auto whole = [&](std::size_t c, double lo, double hi) {
      const double v = number(c);
      if (v != std::floor(v) || v < lo || v > hi) {
        fail(header[c], "'" + f[c] + "' is not a whole number in [" + std::to_string(static_cast<long long>(lo)) +
                            ", " + std::to_string(static_cast<long long>(hi)) + "]");
      }
      return v;
    };
    Row row;
    const double t_s = number(0);
    if (t_s < 0.0 || t_s > 1e7) {
      fail("time_s", "'" + f[0] + "' is out of [0, 1e7] s");
    }
    row.tick = std::llround(t_s / period);
    if (row.tick <= last_tick) {
      fail("time_s", "'" + f[0] + "' does not come after the row before it");
    }
    last_tick = row.tick;
    link::Telemetry& t = row.telemetry;
    t.sequence = static_cast<std::uint32_t>(row.tick + 1);
    t.time_us = static_cast<std::uint32_t>(std::llround(t_s * 1e6));
    (void)whole(1, 0, 1e9);
    (void)whole(2, 0, 1e9);
    constexpr double kI32 = 2147483647.0;
    for (int i = 0; i < 3; ++i) {
      t.counts[i] = static_cast<std::int32_t>(whole(3 + static_cast<std::size_t>(i), -kI32 - 1, kI32));
      t.measured_rad_s[i] = number(6 + static_cast<std::size_t>(i));
      t.setpoint_rad_s[i] = number(9 + static_cast<std::size_t>(i));
      t.pwm[i] = static_cast<std::int16_t>(whole(12 + static_cast<std::size_t>(i), -32768, 32767));
    }
    t.battery_v = number(15);
    t.watchdog_tripped = whole(16, 0, 1) != 0;
    for (std::size_t c = 17; c < 20; ++c) {
      (void)number(c);  // the odometry is computed again from the counts
    }
    if (truth) {
      link::TruthSample g;
      g.time_us = static_cast<std::uint64_t>(std::llround(t_s * 1e6));
      g.X_WB = {number(20), number(21), number(22)};
      g.twist_B = {number(23), number(24), number(25)};
      for (std::size_t i = 0; i < 3; ++i) {
        g.wheel_speed_rad_s[i] = number(26 + i);
      }
      g.energy_j = number(29);
      row.truth = g;
    }
    rows_.push_back(row);
  }
  if (rows_.empty()) {
    line_no = 2;
    fail("(row)", "no ticks after the header");
  }
}

link::LinkStatus CsvReplayLink::send(const link::Command& command) {
  command_sequence_ = command.sequence;
  return link::LinkStatus::kOk;
}

link::LinkStatus CsvReplayLink::next(link::Telemetry& telemetry) {
  if (next_ >= rows_.size()) {
    return link::LinkStatus::kLost;
  }
  telemetry = rows_[next_].telemetry;
  // The first row is the tick that showed the run's first command in force.
  telemetry.command_sequence = started_ ? command_sequence_ : 1;
  started_ = true;
  ++next_;
  return link::LinkStatus::kOk;
}

std::uint64_t CsvReplayLink::time_us() const {
  return next_ == 0 ? 0
                    : static_cast<std::uint64_t>(
                          std::llround(static_cast<double>(rows_[next_ - 1].tick) * info_.period_s * 1e6));
}

std::optional<link::TruthSample> CsvReplayLink::ground_truth() const {
  return next_ == 0 ? std::nullopt : rows_[next_ - 1].truth;
}

std::string read_csv_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::invalid_argument(path + ": cannot open the telemetry file for reading");
  }
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace omni::bench
