#pragma once
// omni-bridge's work: the firmware's serial frames (docs/serial-protocol.md) to and from the LCM
// messages of docs/lcm.md. It survives the port vanishing (a USB cable pulled) and reopens it.

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "omni/firmware/serial_codec.hpp"
#include "omni/link/robot_server.hpp"

namespace omni::link {

/// The serial frames that carry a path's points (x m, y m) to the firmware, in the order to write
/// them: ceil(n / kWaypointsPerFrame) waypoints frames (docs/serial-protocol.md), the k-th with
/// first = k kWaypointsPerFrame, count = n and the next up to kWaypointsPerFrame points (as f32).
/// Empty for no point or more than firmware::kMaxPathPoints. Inline: a codec, no port.
[[nodiscard]] inline std::vector<std::vector<std::uint8_t>> waypoint_frames(
    const std::vector<std::array<double, 2>>& xy) {
  std::vector<std::vector<std::uint8_t>> frames;
  if (xy.size() <= static_cast<std::size_t>(firmware::kMaxPathPoints)) {
    (void)firmware::serial::write_waypoint_frames(
        xy, static_cast<int>(xy.size()),
        [&frames](const std::uint8_t* frame, int n) { frames.emplace_back(frame, frame + n); });
  }
  return frames;
}

class SerialBridge final : private RobotBackend {
 public:
  struct Options {
    std::string port;        ///< serial device (or pty)
    int baud = 115200;
    std::string name;        ///< channel prefix
    RobotInfo info;          ///< what the robot is (a real robot cannot say): from its robot file,
                             ///< config_yaml and config_source saying which file
    double reopen_s = 0.5;   ///< retry period while the port is gone
  };

  SerialBridge(lcm::LCM& bus, Options options);
  ~SerialBridge();
  SerialBridge(const SerialBridge&) = delete;
  SerialBridge& operator=(const SerialBridge&) = delete;

  /// Moves bytes and messages until stop becomes true; status once a second.
  void run(const std::atomic<bool>& stop);
  /// One pass of run(): opens the port when it is due, publishes the status when it is due, and
  /// carries what arrives within timeout_s on the bus and the port. False when waiting failed.
  bool poll(double timeout_s);

  [[nodiscard]] std::uint32_t frames() const noexcept { return decoder_.frames(); }
  /// Frames that failed COBS, length or CRC.
  [[nodiscard]] std::uint32_t crc_errors() const noexcept { return decoder_.errors(); }
  [[nodiscard]] std::int32_t reconnects() const noexcept { return reconnects_; }
  [[nodiscard]] bool connected() const noexcept { return fd_ >= 0; }

 private:
  RobotInfo describe() const override;
  void command(const Command& command) override;
  /// A pose frame, written at once: before any later command frame.
  bool set_pose(const Pose2& X_WB) override;
  /// waypoint_frames(xy), written at once and in order: before any later command frame.
  bool set_waypoints(const std::vector<std::array<double, 2>>& xy) override;
  bool set_gains(double kp, double ki) override;
  bool set_period(double period_s) override;
  bool set_conditions(const Conditions&) override { return false; }  // a real robot's are real
  bool reset(const RobotSetup& setup) override;
  void step_tick() override {}  // never called: the bridge is not lockstep
  std::int64_t utime() const override { return wall_utime(); }

  bool open_port();
  void close_port();
  void on_bytes(const std::uint8_t* data, long n);
  void write_frame(const std::uint8_t* frame, int n);

  Options options_;
  int fd_ = -1;
  firmware::serial::FrameDecoder decoder_;
  bool have_time_ = false;
  std::uint32_t last_time_us_ = 0;
  std::uint32_t last_sequence_ = 0;
  std::int64_t wraps_ = 0;
  std::uint16_t kicks_ = 0;           // the firmware's kicks, counted on from the frames' 4 bits
  std::uint16_t last_kick_bits_ = 0;  // the last frame's
  std::int32_t reconnects_ = 0;
  bool ever_open_ = false;
  std::chrono::steady_clock::time_point next_status_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point next_open_ = std::chrono::steady_clock::now();
  RobotServer server_;
};

}  // namespace omni::link
