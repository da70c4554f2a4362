#pragma once
// omni-bridge's work: the firmware's serial frames (docs/serial-protocol.md) to and from the LCM
// messages of docs/lcm.md. It survives the port vanishing (a USB cable pulled) and reopens it.

#include <atomic>
#include <cstdint>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "omni/firmware/serial_codec.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/robot_link.hpp"

namespace omni::link {

class SerialBridge {
 public:
  struct Options {
    std::string port;        ///< serial device (or pty)
    int baud = 115200;
    std::string name;        ///< channel prefix
    RobotInfo info;          ///< what the robot is (a real robot cannot say): from its robot file
    double reopen_s = 0.5;   ///< retry period while the port is gone
  };

  SerialBridge(lcm::LCM& bus, Options options);
  ~SerialBridge();
  SerialBridge(const SerialBridge&) = delete;
  SerialBridge& operator=(const SerialBridge&) = delete;

  /// Moves bytes and messages until stop becomes true; status once a second.
  void run(const std::atomic<bool>& stop);

  [[nodiscard]] std::uint32_t frames() const noexcept { return decoder_.frames(); }
  /// Frames that failed COBS, length or CRC.
  [[nodiscard]] std::uint32_t crc_errors() const noexcept { return decoder_.errors(); }
  [[nodiscard]] std::int32_t reconnects() const noexcept { return reconnects_; }
  [[nodiscard]] bool connected() const noexcept { return fd_ >= 0; }

 private:
  bool open_port();
  void close_port();
  void on_bytes(const std::uint8_t* data, long n);
  void write_frame(const std::uint8_t* frame, int n);
  void publish_status();
  void on_command(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_params(const lcm::ReceiveBuffer* rbuf, const std::string& channel);

  lcm::LCM& bus_;
  Options options_;
  Channels channels_;
  int fd_ = -1;
  firmware::serial::FrameDecoder decoder_;
  bool have_time_ = false;
  std::uint32_t last_time_us_ = 0;
  std::int64_t wraps_ = 0;
  std::int64_t ticks_ = 0;
  std::int32_t commands_ = 0;
  std::int32_t dropped_ = 0;
  std::int32_t params_sequence_ = 0;  ///< of the last params_t answered
  std::int32_t reconnects_ = 0;
  lcm::Subscription* subscriptions_[2] = {nullptr, nullptr};
};

}  // namespace omni::link
