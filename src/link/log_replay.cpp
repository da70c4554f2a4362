#include "omni/link/log_replay.hpp"

#include <sys/types.h>

#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "omni/core/checks.hpp"
#include "omni/link/lcm_codec.hpp"

namespace omni::link {
namespace {

// lcm-logger's file format (https://lcm-proj.github.io/lcm/content/log-file-format.html): events,
// each a 28-byte big-endian header (sync word 0xEDA1DA01, int64 event number, int64 timestamp,
// int32 channel length, int32 data length), then the channel's name and the message's bytes.
// Read here rather than with lcm::LogFile: LCM 1.3.1's reader allocates whatever lengths a header
// gives, unchecked, and a data length of 2^31-1 or below 0 makes it write through a null pointer
// (found by fuzz_lcm_log). This one takes an event only when its lengths fit the file.
class LogReader {
 public:
  explicit LogReader(const std::string& path) : file_(std::fopen(path.c_str(), "rb")) {
    if (file_ != nullptr && (fseeko(file_, 0, SEEK_END) != 0 || (size_ = ftello(file_)) < 0 ||
                             fseeko(file_, 0, SEEK_SET) != 0)) {
      std::fclose(file_);
      file_ = nullptr;
    }
  }
  ~LogReader() {
    if (file_ != nullptr) {
      std::fclose(file_);
    }
  }
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  [[nodiscard]] bool good() const noexcept { return file_ != nullptr; }

  /// The next event; false at the end of the file. Bytes that are not an event (garbage, or a sync
  /// word whose lengths do not fit, as in a recording cut off mid-event) are passed over, as LCM
  /// passes over bytes until the next sync word.
  bool next(std::string& channel, std::vector<std::uint8_t>& data) {
    std::uint32_t word = 0;
    for (;;) {
      int c = 0;
      while ((c = std::fgetc(file_)) != EOF) {
        word = (word << 8) | static_cast<std::uint32_t>(c);
        if (word == kSync) {
          break;
        }
      }
      if (c == EOF) {
        return false;
      }
      const off_t after_sync = ftello(file_);
      unsigned char header[24];
      if (std::fread(header, 1, sizeof header, file_) != sizeof header) {
        return false;
      }
      const std::int32_t channel_length = big_endian_32(header + 16);
      const std::int32_t data_length = big_endian_32(header + 20);
      const off_t left = size_ - after_sync - static_cast<off_t>(sizeof header);
      if (channel_length <= 0 || channel_length >= kMaxChannelLength || data_length < 0 ||
          static_cast<off_t>(channel_length) + static_cast<off_t>(data_length) > left) {
        if (fseeko(file_, after_sync, SEEK_SET) != 0) {
          return false;
        }
        word = 0;
        continue;
      }
      channel.resize(static_cast<std::size_t>(channel_length));
      data.resize(static_cast<std::size_t>(data_length));
      if (std::fread(channel.data(), 1, channel.size(), file_) != channel.size() ||
          std::fread(data.data(), 1, data.size(), file_) != data.size()) {
        return false;
      }
      return true;
    }
  }

 private:
  static constexpr std::uint32_t kSync = 0xEDA1DA01u;
  static constexpr std::int32_t kMaxChannelLength = 1000;  // as newer LCM readers check

  static std::int32_t big_endian_32(const unsigned char* p) noexcept {
    return static_cast<std::int32_t>((std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) |
                                     (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]});
  }

  std::FILE* file_ = nullptr;
  off_t size_ = 0;
};

}  // namespace

LogReplayLink::LogReplayLink(const std::string& path, const std::string& name) {
  LogReader log(path);
  if (!log.good()) {
    throw FileError(path + ": cannot read this LCM log");
  }
  const Channels channels = channels_for(name);
  std::map<std::pair<std::int32_t, std::int32_t>, TruthSample> truth_by_tick;  // (epoch, sequence)
  std::int32_t epoch = 0;  // of the run's first tick
  bool started = false;
  bool have_status = false;
  std::string channel;
  std::vector<std::uint8_t> bytes;
  std::size_t events = 0;
  while (log.next(channel, bytes)) {
    ++events;
    const std::uint8_t* data = bytes.data();
    const std::size_t size = bytes.size();
    if (channel == channels.command && !started) {
      // The bench's first command of a run has sequence 1: the run starts with the next telemetry.
      omni::command_t m{};
      started = decode_bytes(data, size, m) && m.sequence == 1;
    } else if (channel == channels.status && !have_status) {
      omni::status_t m{};
      if (decode_bytes(data, size, m)) {
        info_ = decode_info(m);
        have_status = true;
      }
    } else if (channel == channels.ground_truth) {
      omni::ground_truth_t m{};
      if (decode_bytes(data, size, m)) {
        truth_by_tick[{m.epoch, m.sequence}] = decode_ground_truth(m);
      }
    } else if (channel == channels.telemetry && started) {
      omni::telemetry_t m{};
      // As the runner does: the run's first tick is the first one with its first command in force;
      // the run's ticks are those of its epoch (telemetry from before a reset is not the run's).
      if (!decode_bytes(data, size, m)) {
        continue;
      }
      if (ticks_.empty() && m.command_sequence == 1) {
        epoch = m.epoch;
        ticks_.push_back({decode_telemetry(m), static_cast<std::uint64_t>(m.utime), std::nullopt});
      } else if (!ticks_.empty() && m.epoch == epoch &&
                 m.sequence > static_cast<std::int32_t>(ticks_.back().telemetry.sequence)) {
        ticks_.push_back({decode_telemetry(m), static_cast<std::uint64_t>(m.utime), std::nullopt});
      }
    }
  }
  if (events == 0) {
    throw FileError(path + ": not an LCM log: it holds no event (each begins with the sync word 0xEDA1DA01)");
  }
  if (ticks_.empty()) {
    throw FileError(path + ": no telemetry on " + channels.telemetry +
                             " after a run's first command (sequence 1) on " + channels.command +
                             ": was the recording started after the run?");
  }
  if (!have_status) {
    throw FileError(path + ": no status on " + channels.status +
                             " (the robot's geometry and encoder are needed)");
  }
  // A recording that lost ticks cannot give the run's numbers: say so rather than compute others.
  for (std::size_t k = 1; k < ticks_.size(); ++k) {
    const std::uint32_t gap = ticks_[k].telemetry.sequence - ticks_[k - 1].telemetry.sequence;
    if (gap != 1) {
      throw FileError(path + ": the recording lost " + std::to_string(gap - 1) +
                               " tick(s) after tick " +
                               std::to_string(ticks_[k - 1].telemetry.sequence) +
                               " (a logger too slow for the bus?): it cannot reproduce the run");
    }
  }
  for (TickSample& t : ticks_) {
    const auto it = truth_by_tick.find({epoch, static_cast<std::int32_t>(t.telemetry.sequence)});
    if (it != truth_by_tick.end()) {
      t.truth = it->second;
    }
  }
}

LinkStatus LogReplayLink::next(TickSample& tick) {
  if (next_ >= ticks_.size()) {
    return LinkStatus::kLost;
  }
  tick = ticks_[next_++];
  return LinkStatus::kOk;
}

}  // namespace omni::link
