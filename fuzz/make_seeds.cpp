// Writes the binary seed inputs of the fuzz targets into DIR/<target>/: serial byte streams,
// LCM messages with their channel byte, and a short LCM log of a real run. Usage: fuzz_make_seeds DIR

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "omni/command_t.hpp"
#include "omni/firmware/serial_codec.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/params_t.hpp"
#include "omni/status_t.hpp"
#include "omni/step_request_t.hpp"
#include "omni/world_step_t.hpp"

namespace fs = std::filesystem;
namespace serial = omni::firmware::serial;

namespace {

void write(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

template <typename Message>
std::vector<std::uint8_t> with_channel(std::uint8_t channel, const Message& m) {
  std::vector<std::uint8_t> out(1 + static_cast<std::size_t>(m.getEncodedSize()));
  out[0] = channel;
  m.encode(out.data() + 1, 0, m.getEncodedSize());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];

  // Serial: a command, gains and a telemetry frame back to back, then garbage and a command again.
  std::vector<std::uint8_t> stream;
  std::uint8_t frame[serial::kMaxEncoded];
  const auto add = [&stream, &frame](int n) { stream.insert(stream.end(), frame, frame + n); };
  add(serial::encode_command(omni::firmware::make_command(omni::firmware::Mode::kWheelSpeeds, 0.0f,
                                                          10.0f, -10.0f, 1u),
                             frame));
  add(serial::encode_params(0.1f, 0.3f, frame));
  add(serial::encode_telemetry(omni::firmware::Telemetry<float>{}, frame));
  write(dir / "fuzz_serial_codec" / "frames", stream);
  for (const std::uint8_t junk : {std::uint8_t{0x55}, std::uint8_t{0x00}, std::uint8_t{0xff}, std::uint8_t{0x00}}) {
    stream.push_back(junk);
  }
  add(serial::encode_command(omni::firmware::make_command(omni::firmware::Mode::kBodyTwist, 0.5f,
                                                          0.0f, 0.0f, 2u),
                             frame));
  write(dir / "fuzz_serial_codec" / "frames-with-garbage", stream);

  // LCM: a command, a parameter update with a reset, a step request.
  write(dir / "fuzz_lcm_command" / "command",
        with_channel(0, omni::link::encode_command(
                            omni::firmware::make_command(omni::firmware::Mode::kWheelSpeeds, 0.0,
                                                         10.0, -10.0, 1u),
                            1, 7)));
  omni::params_t params{};
  params.set_gains = true;
  params.kp = 0.1;
  params.ki = 0.3;
  params.client = 7;
  params.reset = true;
  params.seed = 3;
  params.lifted = -1;
  write(dir / "fuzz_lcm_command" / "params", with_channel(1, params));
  omni::step_request_t step{};
  step.client = 7;
  step.ticks = 2;
  write(dir / "fuzz_lcm_command" / "step", with_channel(2, step));
  omni::world_step_t world_step{};  // a team's world: a step request, member 0's reset
  world_step.client = 7;
  world_step.max_steps = 40;
  write(dir / "fuzz_lcm_command" / "world-step", with_channel(3, world_step));
  write(dir / "fuzz_lcm_command" / "world-reset", with_channel(4, params));

  // An LCM log of a short run, as lcm-logger writes it: status, the first command, 20 ticks.
  const fs::path log = dir / "fuzz_lcm_log" / "run.lcmlog";
  fs::create_directories(log.parent_path());
  {
    lcm::LogFile out(log.string(), "w");
    std::int64_t event = 0;
    const auto put = [&out, &event](const std::string& channel, const auto& m) {
      std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
      m.encode(bytes.data(), 0, m.getEncodedSize());
      lcm::LogEvent e{};
      e.eventnum = event++;
      e.timestamp = event * 15000;
      e.channel = channel;
      e.datalen = static_cast<std::int32_t>(bytes.size());
      e.data = bytes.data();
      out.writeEvent(&e);
    };
    omni::link::SimLink robot{omni::plant::RobotConfig{}};
    omni::status_t status{};
    omni::link::RobotInfo info = robot.info();
    info.bus_name = "r";
    info.source = "omni-sim";
    omni::link::encode_info(info, status);
    put("r/STATUS", status);
    const auto command =
        omni::firmware::make_command(omni::firmware::Mode::kWheelSpeeds, 0.0, 10.0, -10.0, 1u);
    put("r/COMMAND", omni::link::encode_command(command, 0, 7));
    (void)robot.send(command);
    for (int k = 0; k < 20; ++k) {
      omni::link::TickSample t;
      (void)robot.next(t);
      const omni::telemetry_t m =
          omni::link::encode_telemetry(t.telemetry, static_cast<std::int64_t>(t.utime_us), 0);
      put("r/TELEMETRY", m);
      put("r/GROUND_TRUTH", omni::link::encode_ground_truth(*t.truth, 0, m.sequence));
    }
  }
  std::printf("seeds written under %s\n", dir.c_str());
  return 0;
}
