// libFuzzer: the robot side of the bus under a fuzzer-chosen session: commands (any mode, values,
// client), step requests (any count), parameter updates (gains, period, conditions, resets, a
// release; in or out of range) and raw bytes, in any order, to a simulated robot (SimNode) on
// memq://. Invariants: it never steps more than it was asked (its ticks are the t = 0 tick of each
// start plus the ticks of the steps it took); it answers every parameter update that decodes with a
// status; its telemetry stays in sequence (from 1, +1 a tick, within each epoch; an epoch only
// grows, by one a reset); the PWM stays within its limit.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "fuzz_support.hpp"

#include "omni/link/lcm_bus.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/sim_node.hpp"
#include "omni/params_t.hpp"
#include "omni/plant/sim_robot.hpp"
#include "omni/step_request_t.hpp"

namespace {

using omni::fuzz::broken;
using omni::fuzz::Bytes;
using omni::fuzz::drain;

// Watches the robot's telemetry and statuses.
class Watch {
 public:
  explicit Watch(lcm::LCM& bus) : subscriptions_(bus) {
    subscriptions_.add("f/TELEMETRY", &Watch::on_telemetry, this);
    subscriptions_.add("f/STATUS", &Watch::on_status, this);
  }
  int statuses = 0;

 private:
  void on_telemetry(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    omni::telemetry_t m{};
    if (!omni::link::decode_bytes(rbuf->data, rbuf->data_size, m)) {
      broken("the robot's telemetry decodes");
    }
    if (m.epoch != epoch_) {
      if (m.epoch != epoch_ + 1 || m.sequence != 1) {
        broken("a reset starts the next epoch at sequence 1");
      }
      epoch_ = m.epoch;
    } else if (m.sequence != sequence_ + 1) {
      broken("telemetry in sequence: +1 a tick");
    }
    sequence_ = m.sequence;
  }
  void on_status(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    omni::status_t m{};
    if (!omni::link::decode_bytes(rbuf->data, rbuf->data_size, m)) {
      broken("the robot's status decodes");
    }
    ++statuses;
  }
  std::int32_t epoch_ = 0;
  std::int32_t sequence_ = 0;
  omni::link::Subscriptions subscriptions_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  // One bus for every input: LCM keeps allocations of its own across a bus's life, which would make
  // libFuzzer's leak check scan after every input (ten times the cost of the input).
  static lcm::LCM bus("memq://");
  drain(bus);
  Watch watch(bus);  // before the node: it hears the tick at t = 0
  const omni::plant::RobotConfig config;
  omni::link::SimNode node(bus, config, {"f", true, "fuzz", {}, {}});
  std::int64_t asked = 0;    // ticks asked by valid step requests
  // What the steps asked may cost: at most kSimulated_s of the robot's time an input (the longest
  // period it may tick at times the ticks), so that no input outlasts libFuzzer's timeout under
  // the sanitizers (48 requests of 1000 ticks at a 1 s period would be 48 M physics steps).
  constexpr double kSimulated_s = 60.0;
  double longest_period_s = config.firmware.period_s;
  double simulated_s = 0.0;
  int params_sent = 0;       // parameter updates that decode
  std::int32_t seq = 0;
  for (int op = 0; op < 48 && !in.done(); ++op) {
    switch (in.u8() % 5) {
      case 0: {  // a command
        const omni::command_t m = omni::fuzz::command_from(in, ++seq);
        bus.publish("f/COMMAND", &m);
        break;
      }
      case 1: {  // a step request
        omni::step_request_t m{};
        m.sequence = ++seq;
        // Mostly short (-128 .. 127: out of range below 1), now and then at or past the limit.
        const std::uint8_t size_pick = in.u8();
        m.ticks = size_pick == 255 ? 1000 : size_pick == 254 ? 1001 : static_cast<std::int8_t>(in.u8());
        if (m.ticks >= 1 && m.ticks <= 1000) {
          if (simulated_s + m.ticks * longest_period_s > kSimulated_s) {
            break;  // over the input's budget: not sent
          }
          simulated_s += m.ticks * longest_period_s;
          asked += m.ticks;
        }
        bus.publish("f/STEP", &m);
        break;
      }
      case 2: {  // a parameter update
        omni::params_t m{};
        m.client = in.u8() % 3;
        m.sequence = ++seq;
        const std::uint8_t flags = in.u8();
        m.set_gains = (flags & 1) != 0;
        m.kp = in.value();
        m.ki = in.value();
        m.set_conditions = (flags & 2) != 0;
        m.battery_v = in.value();
        for (int i = 0; i < 3; ++i) {
          m.rolling_resistance_scale[i] = in.value();
          m.motor_open[i] = (in.u8() & 1) != 0;
          m.encoder_stuck[i] = (in.u8() & 1) != 0;
        }
        m.reset = (flags & 4) != 0;
        m.seed = static_cast<std::int64_t>(in.u16());
        m.lifted = static_cast<std::int8_t>(in.u8() % 3) - 1;
        m.period_s = in.value();
        m.set_period = (flags & 8) != 0;
        if (m.set_period && std::isfinite(m.period_s) && m.period_s > longest_period_s) {
          longest_period_s = std::min(m.period_s, 1.0);  // firmware.period_s's upper bound
        }
        m.release = (flags & 16) != 0;
        ++params_sent;
        bus.publish("f/PARAMS", &m);
        break;
      }
      case 3: {  // raw bytes on one of the robot's channels
        static const char* const kChannels[] = {"f/COMMAND", "f/PARAMS", "f/STEP"};
        omni::fuzz::publish_raw(bus, in, kChannels);
        break;
      }
      default:  // let it all arrive
        break;
    }
    drain(bus);
    const omni::link::Telemetry t = node.current().telemetry;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(t.pwm[i]) > node.config().firmware.pwm_limit) {
        broken("the PWM within its limit");
      }
    }
  }
  drain(bus);
  if (node.ticks() != 1 + node.resets() + asked) {
    std::fprintf(stderr, "ticks %lld, resets %d, asked %lld\n", static_cast<long long>(node.ticks()),
                 node.resets(), static_cast<long long>(asked));
    broken("never steps more than asked");
  }
  if (watch.statuses != params_sent) {
    broken("every parameter update answered with a status");
  }
  return 0;
}
