#pragma once
// The bench's link to the sketch's own binary in the loop (AvrRobot): the bench speaks the serial
// protocol of docs/serial-protocol.md to the emulated board's UART0, as omni-bridge speaks it to
// the real one, and the plant gives the ground truth. In lockstep by nature: next() runs the
// emulation and the physics until the board's next telemetry frame has left its UART.

#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "omni/avr/avr_robot.hpp"
#include "omni/firmware/serial_codec.hpp"
#include "omni/link/robot_link.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::avr {

class AvrLink final : public link::RobotLink {
 public:
  /// Boots the board on the configuration (link::configured for a case) until its first telemetry
  /// frame, then sends the configuration's gains and period where they are not the sketch's own.
  /// @throws as AvrRobot; std::invalid_argument when the board sends no telemetry within 2 s.
  AvrLink(const plant::RobotConfig& config, const std::string& elf_path, Wiring wiring = {});
  ~AvrLink() override;

  [[nodiscard]] const link::RobotInfo& info() const override { return info_; }
  link::LinkStatus send(const link::Command& command) override;
  /// kLost when the firmware crashed or sent no telemetry for 2 s of emulated time (why_lost says).
  link::LinkStatus next(link::TickSample& tick) override;
  bool set_gains(double kp, double ki) override;
  /// Writes a pose frame (docs/serial-protocol.md, id 6): the odometry's pose from the board's next
  /// loop() pass. False for a non-finite number (nothing sent).
  bool set_pose(const Pose2& X_WB) override;
  /// Writes the path in waypoints frames (id 5) of at most 11 points each, first = 0, 11, 22, ...:
  /// ceil(n / 11) frames. False (nothing sent) for 0 or more than firmware::kMaxPathPoints points
  /// or a non-finite number.
  bool send_waypoints(const std::vector<std::array<double, 2>>& xy) override;
  bool set_period(double period_s) override;
  bool set_conditions(const link::Conditions& conditions) override;
  [[nodiscard]] std::string why_lost() const override { return why_lost_; }
  /// The last tick (the board's first, from its boot, before any next()).
  [[nodiscard]] std::optional<link::TickSample> current() const override { return last_; }

  /// What the emulated board measured of the firmware, as named numbers (board.*: cycles per tick,
  /// CPU load at the period, encoder interrupt latency, stack and RAM, serial bytes).
  [[nodiscard]] std::vector<std::pair<std::string, double>> measurements() const override;
  [[nodiscard]] AvrRobot& robot() noexcept { return *robot_; }

 private:
  // Runs steps until a telemetry frame arrives; false when lost.
  bool await_telemetry(link::Telemetry& telemetry);
  void write_frame(const std::uint8_t* frame, int n);

  std::unique_ptr<AvrRobot> robot_;
  // The ground truth at the end of each recent physics step: a frame leaves the UART milliseconds
  // after the tick it reports (97 bytes at 115 200 baud: 8.4 ms), and the truth beside it is the
  // truth at the tick, as in process.
  std::deque<GroundTruth> recent_;
  link::RobotInfo info_;
  firmware::serial::FrameDecoder decoder_;
  std::vector<std::uint8_t> bytes_;
  std::size_t next_byte_ = 0;
  std::string why_lost_;
  std::optional<link::TickSample> last_;
  std::uint32_t last_time_us_ = 0;
  std::uint64_t wraps_ = 0;
  bool have_time_ = false;
  std::uint64_t last_tick_us_ = 0;
  std::uint64_t tick_interval_max_us_ = 0;
  std::uint64_t frames_ = 0;
  int intervals_to_skip_ = 0;  // after a period change: the old period's last intervals
};

/// The ELF the build made of the sketch (the same build as ctest's firmware.arduino_mega_build; in
/// an install, the one installed with it), or empty when this build has no AVR compiler.
[[nodiscard]] std::string built_sketch_elf();

}  // namespace omni::avr
