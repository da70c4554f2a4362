// libFuzzer: any bytes on a simulated robot's COMMAND, PARAMS and STEP channels (the first byte
// picks the channel), delivered through LCM's memq:// provider as from a rogue or broken client.
// Invariants: every message is either taken or dropped and counted; the PWM never leaves its
// limit; while no command has been taken, no wheel is driven.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cmath>

#include <lcm/lcm-cpp.hpp>

#include "omni/link/sim_node.hpp"
#include "omni/plant/sim_robot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  static lcm::LCM bus("memq://");
  static const omni::plant::RobotConfig config;
  omni::link::SimNode node(bus, config, {"f", true, "fuzz", {}, {}});
  static const char* const channels[] = {"f/COMMAND", "f/PARAMS", "f/STEP"};
  const char* channel = channels[data[0] % 3];
  bus.publish(channel, data + 1, static_cast<unsigned int>(size - 1));
  while (bus.handleTimeout(0) > 0) {
  }
  for (int k = 0; k < 3; ++k) {
    node.tick();
  }
  const omni::link::Telemetry t = node.current().telemetry;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t.pwm[i]) > node.config().firmware.pwm_limit) {
      std::abort();
    }
    if (node.commands_received() == 0 && t.pwm[i] != 0) {
      std::abort();  // nothing taken, nothing moves
    }
  }
  if (data[0] % 3 == 0 && node.commands_received() + node.messages_dropped() != 1) {
    std::abort();  // a command is taken or counted as dropped, never silently lost
  }
  return 0;
}
