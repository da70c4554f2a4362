#include "omni/bench/csv_replay.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "omni/bench/run_output.hpp"
#include "omni/core/checks.hpp"

namespace omni::bench {
namespace {

// The columns of files written before the segment name, the firmware's counters and the true slip,
// current and voltage were added: still read (those then read as 0).
std::vector<std::string> old_columns(bool truth) {
  std::vector<std::string> out = telemetry_csv_columns(truth);
  out.erase(std::find(out.begin(), out.end(), "segment_name"), out.end());
  return out;
}

// The columns of files written before the motion columns (ref_x_m ...) were added: read the same
// (the replay plans its motion segments again; it never reads those).
std::vector<std::string> before_motion_columns(bool truth) {
  std::vector<std::string> out = telemetry_csv_columns(truth);
  out.erase(std::find(out.begin(), out.end(), "ref_x_m"), out.end());
  return out;
}

// One record of a CSV text from pos (RFC 4180: a field in double quotes may hold commas, line
// breaks and doubled quotes), pos moved past its line end and lines by the lines it took. An
// unclosed quote leaves `open_quote` set.
std::vector<std::string> read_record(const std::string& text, std::size_t& pos, int& lines,
                                     bool& open_quote) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  open_quote = false;
  ++lines;
  for (; pos < text.size(); ++pos) {
    const char c = text[pos];
    if (quoted) {
      if (c == '"' && pos + 1 < text.size() && text[pos + 1] == '"') {
        fields.back() += '"';
        ++pos;
      } else if (c == '"') {
        quoted = false;
      } else {
        lines += c == '\n' ? 1 : 0;
        fields.back() += c;
      }
    } else if (c == '"' && fields.back().empty()) {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n') {
      ++pos;
      break;
    } else if (c != '\r' || pos + 1 >= text.size() || text[pos + 1] != '\n') {
      fields.back() += c;
    }
  }
  open_quote = quoted;
  return fields;
}

}  // namespace

CsvReplayLink::CsvReplayLink(const std::string& csv_text, const std::string& source,
                             link::RobotInfo info)
    : CsvReplayLink(std::make_unique<std::istringstream>(csv_text), source, std::move(info)) {}

std::unique_ptr<CsvReplayLink> CsvReplayLink::open(const std::string& path, link::RobotInfo info) {
  auto in = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*in) {
    throw FileError(path + ": cannot open the telemetry file for reading");
  }
  return std::unique_ptr<CsvReplayLink>(new CsvReplayLink(std::move(in), path, std::move(info)));
}

CsvReplayLink::~CsvReplayLink() = default;

CsvReplayLink::CsvReplayLink(std::unique_ptr<std::istream> in, std::string source,
                             link::RobotInfo info)
    : info_(std::move(info)), in_(std::move(in)), source_(std::move(source)) {
  if (!read_fields(header_) || (header_.size() == 1 && header_[0].empty())) {
    line_no_ = 1;
    fail("(header)", "empty file: expected the header of a telemetry.csv");
  }
  // The six layouts: now, before the added columns and before the motion columns, each with the
  // true columns or without.
  const std::vector<std::string> layouts[] = {telemetry_csv_columns(false), telemetry_csv_columns(true),
                                              old_columns(false), old_columns(true),
                                              before_motion_columns(false), before_motion_columns(true)};
  const std::vector<std::string>* layout = nullptr;
  for (const std::vector<std::string>& l : layouts) {
    layout = l.size() == header_.size() ? &l : layout;
  }
  if (layout == nullptr) {
    fail("(header)", "expected " + std::to_string(layouts[0].size()) + " columns, or " +
                         std::to_string(layouts[1].size()) + " with ground truth (a file of before " +
                         "the motion columns: " + std::to_string(layouts[4].size()) + " or " +
                         std::to_string(layouts[5].size()) + "; of before the segment name column: " +
                         std::to_string(layouts[2].size()) + " or " + std::to_string(layouts[3].size()) +
                         "), found " + std::to_string(header_.size()));
  }
  for (std::size_t c = 0; c < header_.size(); ++c) {
    if (header_[c] != (*layout)[c]) {
      fail("column " + std::to_string(c + 1), "'" + header_[c] + "', expected '" + (*layout)[c] + "'");
    }
  }
  truth_ = layout == &layouts[1] || layout == &layouts[3] || layout == &layouts[5];
  counters_ = layout != &layouts[2] && layout != &layouts[3];
  info_.simulated = truth_;
  if (!(std::isfinite(info_.period_s) && info_.period_s > 0.0)) {
    throw std::invalid_argument(source_ + ": the robot's firmware period must be positive");
  }
  // The first pass: every row checked, none kept.
  data_start_ = in_->tellg();
  const int data_line = line_no_;
  Row row;
  while (read_row(row)) {
    ++size_;
  }
  if (size_ == 0) {
    line_no_ = 2;
    fail("(row)", "no ticks after the header");
  }
  in_->clear();
  in_->seekg(data_start_);
  line_no_ = data_line;
  last_tick_ = -1;
  last_time_s_ = -1.0;
}

void CsvReplayLink::fail(const std::string& column, const std::string& what) const {
  throw FileError(source_ + ":" + std::to_string(line_no_) + ": " + column + ": " + what);
}

std::size_t CsvReplayLink::column(const char* name) const {
  return static_cast<std::size_t>(std::find(header_.begin(), header_.end(), name) - header_.begin());
}

bool CsvReplayLink::read_fields(std::vector<std::string>& fields) {
  std::string record;
  std::string line;
  if (!std::getline(*in_, line)) {
    return false;
  }
  const int record_line = line_no_ + 1;
  record = line;
  // A quoted field may hold line breaks: an odd count of quotes so far is a record not yet ended.
  while (std::count(record.begin(), record.end(), '"') % 2 != 0 && std::getline(*in_, line)) {
    record += '\n';
    record += line;
  }
  record += '\n';
  std::size_t pos = 0;
  bool open_quote = false;
  int lines = line_no_;
  fields = read_record(record, pos, lines, open_quote);
  line_no_ = lines;
  if (open_quote) {
    line_no_ = record_line;
    fail("(row)", "a quoted field is not closed");
  }
  return true;
}

bool CsvReplayLink::read_row(Row& row) {
  std::vector<std::string> f;
  do {
    if (!read_fields(f)) {
      return false;
    }
  } while (f.size() == 1 && f[0].empty());
  const std::vector<std::string>& header = header_;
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
  row = Row{};
  const double t_s = number(0);
  if (t_s < 0.0 || t_s > 1e7) {
    fail("time_s", "'" + f[0] + "' is out of [0, 1e7] s");
  }
  row.tick = std::llround(t_s / info_.period_s);
  if (row.tick <= last_tick_) {
    if (t_s > last_time_s_) {  // later, by less than a period: the period is not the record's
      char after[64];
      std::snprintf(after, sizeof after, "%.6g s", t_s - last_time_s_);
      fail("time_s", "'" + f[0] + "' comes " + after + " after the row before it, less than the robot's firmware "
                     "period of " + format_value(info_.period_s) + " s: the robot given (its robot.yaml, or "
                     "--robot-config) is not the one that ran this record");
    }
    fail("time_s", "'" + f[0] + "' does not come after the row before it");
  }
  last_tick_ = row.tick;
  last_time_s_ = t_s;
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
  if (counters_) {  // the segment's name is the scenario's: not read
    t.commands_clamped = static_cast<std::uint16_t>(whole(column("commands_clamped"), 0, 65535));
    t.commands_rejected = static_cast<std::uint16_t>(whole(column("commands_rejected"), 0, 65535));
  }
  if (truth_) {
    // A tick whose ground truth never came has its true fields empty.
    const std::size_t pose = column("true_x_m");
    const std::size_t wheels = counters_ ? column("true_slip_1_m_s") : f.size();
    const auto empty = [&f](std::size_t from, std::size_t to) {
      return std::all_of(f.begin() + static_cast<std::ptrdiff_t>(from),
                         f.begin() + static_cast<std::ptrdiff_t>(to),
                         [](const std::string& field) { return field.empty(); });
    };
    if (!empty(pose, pose + 10) || !empty(wheels, f.size())) {
      link::TruthSample g;
      g.time_us = static_cast<std::uint64_t>(std::llround(t_s * 1e6));
      g.X_WB = {number(pose), number(pose + 1), number(pose + 2)};
      g.twist_B = {number(pose + 3), number(pose + 4), number(pose + 5)};
      for (std::size_t i = 0; i < 3; ++i) {
        g.wheel_speed_rad_s[i] = number(pose + 6 + i);
      }
      g.energy_j = number(pose + 9);
      for (std::size_t i = 0; counters_ && i < 3; ++i) {
        g.slip_m_s[i] = number(wheels + i);
        g.current_a[i] = number(wheels + 3 + i);
        g.voltage_v[i] = number(wheels + 6 + i);
      }
      if (counters_) {
        g.contact = whole(wheels + 9, 0, 1) != 0;
        g.contact_impulse_n_s = number(wheels + 10);
      }
      row.truth = g;
    }
  }
  return true;
}

link::LinkStatus CsvReplayLink::send(const link::Command& command) {
  command_sequence_ = command.sequence;
  return link::LinkStatus::kOk;
}

link::LinkStatus CsvReplayLink::next(link::TickSample& tick) {
  Row row;
  if (!read_row(row)) {
    return link::LinkStatus::kLost;
  }
  tick.telemetry = row.telemetry;
  // The first row is the tick that showed the run's first command in force.
  tick.telemetry.command_sequence = started_ ? command_sequence_ : 1;
  started_ = true;
  tick.utime_us = static_cast<std::uint64_t>(
      std::llround(static_cast<double>(row.tick) * info_.period_s * 1e6));
  tick.truth = row.truth;
  if (++given_ == size_ && end_flag_ != nullptr) {
    end_flag_->store(true);
  }
  return link::LinkStatus::kOk;
}

}  // namespace omni::bench
