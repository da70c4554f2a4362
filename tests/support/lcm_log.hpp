#pragma once
// Writing LCM logs (lcm-logger's format) in tests: one message as one event.

#include <cstdint>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

namespace omni::testing {

/// Appends message m on channel to log, stamped t (us).
template <typename Message>
void write(lcm::LogFile& log, const std::string& channel, const Message& m, std::int64_t t) {
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(buffer.data(), 0, static_cast<int>(buffer.size()));
  lcm::LogEvent event{};
  event.timestamp = t;
  event.channel = channel;
  event.datalen = static_cast<std::int32_t>(buffer.size());
  event.data = buffer.data();
  log.writeEvent(&event);
}

/// What lcm-logger does, in the process: every message a subscription hands it into a log file
/// (bus.subscribe("robot/.*", &Recorder::on, &recorder)).
struct Recorder {
  lcm::LogFile* log;
  void on(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    lcm::LogEvent event{};
    event.timestamp = rbuf->recv_utime;
    event.channel = channel;
    event.datalen = static_cast<std::int32_t>(rbuf->data_size);
    event.data = rbuf->data;
    log->writeEvent(&event);
  }
};

}  // namespace omni::testing
