#include "omni/link/log_replay.hpp"

#include <map>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

#include "omni/link/lcm_codec.hpp"

namespace omni::link {

LogReplayLink::LogReplayLink(const std::string& path, const std::string& name) {
  lcm::LogFile log(path, "r");
  if (!log.good()) {
    throw std::runtime_error(path + ": cannot read this LCM log");
  }
  const Channels channels = channels_for(name);
  std::map<std::int32_t, TruthSample> truth_by_sequence;
  bool started = false;
  bool have_status = false;
  for (const lcm::LogEvent* event = log.readNextEvent(); event != nullptr;
       event = log.readNextEvent()) {
    const auto size = static_cast<std::size_t>(event->datalen < 0 ? 0 : event->datalen);
    if (event->channel == channels.command && !started) {
      // The bench's first command of a run has sequence 1: the run starts with the next telemetry.
      omni::command_t m{};
      started = decode_bytes(event->data, size, m) && m.sequence == 1;
    } else if (event->channel == channels.status && !have_status) {
      omni::status_t m{};
      if (decode_bytes(event->data, size, m)) {
        info_ = decode_info(m);
        have_status = true;
      }
    } else if (event->channel == channels.ground_truth) {
      omni::ground_truth_t m{};
      if (decode_bytes(event->data, size, m)) {
        truth_by_sequence[m.sequence] = decode_ground_truth(m);
      }
    } else if (event->channel == channels.telemetry && started) {
      omni::telemetry_t m{};
      // As the runner does: the run's first tick is the first one with its first command in force.
      if (decode_bytes(event->data, size, m) && (!ticks_.empty() || m.command_sequence == 1) &&
          (ticks_.empty() || m.sequence > static_cast<std::int32_t>(ticks_.back().telemetry.sequence))) {
        ticks_.push_back({decode_telemetry(m), m.utime, std::nullopt});
      }
    }
  }
  if (ticks_.empty()) {
    throw std::runtime_error(path + ": no telemetry on " + channels.telemetry +
                             " after a run's first command (sequence 1) on " + channels.command +
                             ": was the recording started after the run?");
  }
  if (!have_status) {
    throw std::runtime_error(path + ": no status on " + channels.status +
                             " (the robot's geometry and encoder are needed)");
  }
  // A recording that lost ticks cannot give the run's numbers: say so rather than compute others.
  for (std::size_t k = 1; k < ticks_.size(); ++k) {
    const std::uint32_t gap = ticks_[k].telemetry.sequence - ticks_[k - 1].telemetry.sequence;
    if (gap != 1) {
      throw std::runtime_error(path + ": the recording lost " + std::to_string(gap - 1) +
                               " tick(s) after tick " +
                               std::to_string(ticks_[k - 1].telemetry.sequence) +
                               " (a logger too slow for the bus?): it cannot reproduce the run");
    }
  }
  for (Tick& t : ticks_) {
    const auto it = truth_by_sequence.find(static_cast<std::int32_t>(t.telemetry.sequence));
    if (it != truth_by_sequence.end()) {
      t.truth = it->second;
    }
  }
}

LinkStatus LogReplayLink::next(Telemetry& telemetry) {
  if (next_ >= ticks_.size()) {
    return LinkStatus::kLost;
  }
  telemetry = ticks_[next_].telemetry;
  time_us_ = static_cast<std::uint64_t>(ticks_[next_].utime);
  ++next_;
  return LinkStatus::kOk;
}

std::optional<TruthSample> LogReplayLink::ground_truth() const {
  if (next_ == 0) {
    return std::nullopt;
  }
  return ticks_[next_ - 1].truth;
}

}  // namespace omni::link
