// libFuzzer: the serial bridge under a fuzzer-chosen session on both of its sides: on the bus,
// commands, parameter updates (gains, period, resets, in range or not) and raw bytes on its channels
// over memq://; on the port (a pseudo-terminal whose other end the fuzzer holds, as the firmware
// would), telemetry frames with any sequence and clock (the next, a repeat, one from the past, a
// jump, a clock that wraps), garbage and frames cut short. Invariants: every telemetry frame that
// decodes is published once, in order, its epoch the count of firmware restarts so far (a sequence
// that does not move on) and its clock unwrapped, never going back within an epoch; nothing else is
// published as telemetry; every parameter update that decodes is answered by a status naming it;
// every byte the bridge writes to the port is a frame bound for the firmware that decodes.

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "fuzz_support.hpp"

#include "omni/firmware/serial_codec.hpp"
#include "omni/link/lcm_bus.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/serial_bridge.hpp"
#include "omni/params_t.hpp"

namespace {

using omni::fuzz::broken;
using omni::fuzz::Bytes;
using omni::fuzz::drain;

namespace fs = omni::firmware::serial;

// What the bridge should publish for a telemetry frame written to the port.
struct Expected {
  std::int32_t epoch;
  std::uint32_t sequence;
  std::int64_t utime;
};

// The bus side: telemetry against what was written, statuses against the updates sent.
class Watch {
 public:
  explicit Watch(lcm::LCM& bus) : subscriptions_(bus) {
    subscriptions_.add("b/TELEMETRY", &Watch::on_telemetry, this);
    subscriptions_.add("b/STATUS", &Watch::on_status, this);
  }
  std::deque<Expected> expected;
  std::deque<std::int32_t> unanswered;  // parameter updates' sequences, in order

 private:
  void on_telemetry(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    omni::telemetry_t m{};
    if (!omni::link::decode_bytes(rbuf->data, rbuf->data_size, m)) {
      broken("the bridge's telemetry decodes");
    }
    if (expected.empty()) {
      broken("no telemetry published but for a frame the firmware sent");
    }
    const Expected e = expected.front();
    expected.pop_front();
    if (m.epoch != e.epoch || static_cast<std::uint32_t>(m.sequence) != e.sequence || m.utime != e.utime) {
      std::fprintf(stderr, "published epoch %d sequence %d utime %lld; expected %d %u %lld\n", m.epoch,
                   m.sequence, static_cast<long long>(m.utime), e.epoch, e.sequence,
                   static_cast<long long>(e.utime));
      broken("each frame published once, in order, its epoch and clock as the firmware's restarts say");
    }
  }
  void on_status(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    omni::status_t m{};
    if (!omni::link::decode_bytes(rbuf->data, rbuf->data_size, m)) {
      broken("the bridge's status decodes");
    }
    while (!unanswered.empty() && unanswered.front() != m.params_sequence &&
           m.params_sequence > unanswered.front()) {
      broken("every parameter update answered by a status naming it");
    }
    if (!unanswered.empty() && unanswered.front() == m.params_sequence) {
      unanswered.pop_front();
    }
  }
  omni::link::Subscriptions subscriptions_;
};

// Reads what the bridge wrote to the port: every frame must decode and be bound for the firmware.
void check_port(int master, fs::FrameDecoder& decoder) {
  std::uint8_t buffer[512];
  for (;;) {
    const long n = ::read(master, buffer, sizeof buffer);
    if (n <= 0) {
      return;
    }
    const std::uint32_t errors = decoder.errors();
    for (long i = 0; i < n; ++i) {
      if (decoder.feed(buffer[i]) && decoder.id() == fs::MessageId::kTelemetry) {
        broken("the bridge writes only frames bound for the firmware");
      }
    }
    if (decoder.errors() != errors) {
      broken("every frame the bridge writes decodes");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  static lcm::LCM bus("memq://");  // one bus for every input (see fuzz_robot_session)
  drain(bus);
  const int master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
    std::abort();
  }
  const std::string slave_name = ptsname(master);
  const int slave = ::open(slave_name.c_str(), O_RDWR | O_NOCTTY);  // raw before the bridge opens it
  termios tio{};
  tcgetattr(slave, &tio);
  cfmakeraw(&tio);
  tcsetattr(slave, TCSANOW, &tio);
  {
    Watch watch(bus);
    omni::link::SerialBridge::Options options;
    options.port = slave_name;
    options.name = "b";
    omni::link::SerialBridge bridge(bus, options);
    (void)bridge.poll(0.0);  // opens the port
    fs::FrameDecoder from_bridge;
    std::int32_t seq = 0;
    // The firmware's side as the bridge should read it.
    bool have = false;
    std::uint32_t last_sequence = 0;
    std::uint32_t last_time = 0;
    std::int64_t wraps = 0;
    std::int32_t epoch = 0;
    std::uint32_t sequence = 0;
    std::uint32_t time_us = 0;
    for (int op = 0; op < 40 && !in.done(); ++op) {
      switch (in.u8() % 6) {
        case 0: {  // a command on the bus
          const omni::command_t m = omni::fuzz::command_from(in, ++seq);
          bus.publish("b/COMMAND", &m);
          break;
        }
        case 1: {  // a parameter update on the bus
          omni::params_t m{};
          m.client = 1 + in.u8() % 3;
          m.sequence = ++seq;
          const std::uint8_t flags = in.u8();
          m.set_gains = (flags & 1) != 0;
          m.kp = in.value();
          m.ki = in.value();
          m.reset = (flags & 2) != 0;
          m.set_period = (flags & 4) != 0;
          m.period_s = in.value();
          m.release = (flags & 8) != 0;
          watch.unanswered.push_back(m.sequence);
          bus.publish("b/PARAMS", &m);
          break;
        }
        case 2: {  // a telemetry frame from the firmware
          const std::uint8_t how = in.u8();
          switch (how % 5) {
            case 0: case 1: ++sequence; break;                   // the next tick
            case 2: break;                                       // the same again
            case 3: sequence = 1 + in.u8() % 4; break;           // a restart (or the past)
            default: sequence += 1 + in.u8(); break;             // a gap
          }
          time_us = (how & 0x80) != 0 ? in.u32() : time_us + 15000u;  // a jump (or a wrap)
          omni::firmware::Telemetry<double> t{};
          t.sequence = sequence;
          t.time_us = time_us;
          t.battery_v = in.value();
          std::uint8_t frame[fs::kMaxEncoded];
          const int n = fs::encode_telemetry(t, frame);
          const auto whole = static_cast<std::size_t>(n);
          // Cut short: at most whole - 2 bytes, so that a data byte is missing as well as the
          // delimiter (a frame cut just before its delimiter is whole once one follows).
          const std::size_t cut = (in.u8() & 0x0f) == 0 ? static_cast<std::size_t>(in.u8()) % (whole - 1) : whole;
          if (::write(master, frame, cut) != static_cast<long>(cut)) {
            std::abort();
          }
          if (cut == whole) {
            if (have && static_cast<std::int32_t>(sequence - last_sequence) <= 0) {
              ++epoch;
              have = false;
              wraps = 0;
            }
            if (have && time_us < last_time) {
              ++wraps;
            }
            have = true;
            last_time = time_us;
            last_sequence = sequence;
            watch.expected.push_back({epoch, sequence, wraps * 4294967296LL + time_us});
          } else {
            // A frame cut short (a cable pulled mid-frame): the delimiter after it makes the bridge
            // count it bad and resynchronise, so the next frame is read whole.
            const std::uint8_t zero = 0;
            (void)::write(master, &zero, 1);
          }
          break;
        }
        case 3: {  // garbage on the port, ended by a delimiter
          std::string bytes = in.raw(in.u8() % 48);
          bytes += '\0';
          if (::write(master, bytes.data(), bytes.size()) != static_cast<long>(bytes.size())) {
            std::abort();
          }
          // A garbage frame that happens to be a valid telemetry frame is vanishingly unlikely
          // (a CRC-16 and a length); the watch would report it as unexpected.
          break;
        }
        case 4: {  // raw bytes on one of the bridge's channels
          static const char* const kChannels[] = {"b/COMMAND", "b/PARAMS", "b/STEP"};
          omni::fuzz::publish_raw(bus, in, kChannels);
          break;
        }
        default:
          break;
      }
      // Let it all arrive: the port, then the bus.
      for (int k = 0; k < 4; ++k) {
        (void)bridge.poll(0.0);
      }
      drain(bus);
      check_port(master, from_bridge);
    }
    // A pseudo-terminal hands bytes over asynchronously: wait (up to 0.5 s) for what is still on
    // its way.
    for (int k = 0; k < 500 && (!watch.expected.empty() || !watch.unanswered.empty()); ++k) {
      (void)bridge.poll(0.001);
      drain(bus);
    }
    for (int k = 0; k < 4; ++k) {
      (void)bridge.poll(0.001);
    }
    drain(bus);
    check_port(master, from_bridge);
    if (!watch.expected.empty()) {
      broken("every telemetry frame that decodes is published");
    }
    if (!watch.unanswered.empty()) {
      broken("every parameter update answered by a status naming it");
    }
  }
  ::close(slave);
  ::close(master);
  return 0;
}
