// libFuzzer: any bytes on a simulated robot's COMMAND, PARAMS and STEP channels, or on a team's
// world's WORLD_STEP and its first member's PARAMS (the first byte picks the channel), delivered
// through LCM's memq:// provider as from a rogue or broken client. Invariants: every message is
// either taken or dropped and counted; the PWM never leaves its limit; while no command has been
// taken, no wheel is driven; a world step request either steps the world or is counted as dropped.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cmath>

#include <lcm/lcm-cpp.hpp>

#include "omni/link/sim_node.hpp"
#include "omni/link/world_node.hpp"
#include "omni/plant/sim_robot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  static lcm::LCM bus("memq://");
  static const omni::plant::RobotConfig config;
  omni::link::SimNode node(bus, config, {"f", true, "fuzz", {}, {}});
  static omni::link::WorldNode world = [] {
    omni::plant::RobotConfig second = config;
    second.sim.start_pose = {1.0, 0.0, 0.0};
    omni::link::WorldNode::Options options;
    options.name = "w";
    return omni::link::WorldNode(bus, {{"a", config}, {"b", second}}, options);
  }();
  static const char* const channels[] = {"f/COMMAND", "f/PARAMS", "f/STEP", "w/WORLD_STEP", "w/a/PARAMS"};
  const char* channel = channels[data[0] % 5];
  const std::int32_t world_dropped = world.messages_dropped();
  const std::int64_t world_steps = world.steps();
  bus.publish(channel, data + 1, static_cast<unsigned int>(size - 1));
  while (bus.handleTimeout(0) > 0) {
  }
  if (data[0] % 5 == 3 && (world.messages_dropped() > world_dropped) == (world.steps() > world_steps)) {
    std::abort();  // a world step request steps the world or is counted, never both, never neither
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
  if (data[0] % 5 == 0 && node.commands_received() + node.messages_dropped() != 1) {
    std::abort();  // a command is taken or counted as dropped, never silently lost
  }
  return 0;
}
