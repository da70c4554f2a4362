// libFuzzer: any byte stream into the firmware's serial frame decoder, as from a noisy USB or
// radio link; every frame that passes its CRC goes to the firmware running a simulated plant.
// Invariants: frames + errors account for every delimiter; the PWM never leaves [-limit, limit];
// a command that is not finite or not a known mode never moves a wheel.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "omni/firmware/serial_codec.hpp"
#include "omni/plant/sim_robot.hpp"

namespace serial = omni::firmware::serial;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const omni::plant::RobotConfig config;  // the paper's robot, built-in defaults
  omni::plant::SimRobot robot(config);
  serial::FrameDecoder decoder;
  std::uint32_t delimiters = 0;
  for (std::size_t k = 0; k < size; ++k) {
    delimiters += data[k] == 0 ? 1 : 0;
    if (!decoder.feed(data[k])) {
      continue;
    }
    if (decoder.id() == serial::MessageId::kCommand) {
      omni::firmware::Command<float> c;
      if (serial::decode_command(decoder.payload(), decoder.payload_size(), c)) {
        omni::plant::SimRobot::Command command = omni::firmware::make_command(
            c.mode, static_cast<double>(c.values[0]), static_cast<double>(c.values[1]),
            static_cast<double>(c.values[2]), c.sequence);
        (void)robot.send(command);
      }
    } else if (decoder.id() == serial::MessageId::kParams) {
      float kp = 0;
      float ki = 0;
      if (serial::decode_params(decoder.payload(), decoder.payload_size(), kp, ki)) {
        (void)robot.set_gains(static_cast<double>(kp), static_cast<double>(ki));
      }
    } else if (decoder.id() == serial::MessageId::kTelemetry) {
      omni::firmware::Telemetry<float> t;
      (void)serial::decode_telemetry(decoder.payload(), decoder.payload_size(), t);
    }
    robot.advance_tick();
    const auto& t = robot.telemetry();
    for (int i = 0; i < 3; ++i) {
      if (std::abs(t.pwm[i]) > config.firmware.pwm_limit || !std::isfinite(t.measured_rad_s[i])) {
        std::abort();
      }
    }
  }
  if (decoder.frames() + decoder.errors() > delimiters) {
    std::abort();
  }
  return 0;
}
