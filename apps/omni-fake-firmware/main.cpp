// omni-fake-firmware: the firmware core against a simulated plant, behind a pseudo-terminal that
// speaks the robot's serial protocol, so that the whole hardware path (firmware -> serial -> bridge
// -> LCM -> bench) runs without hardware. Real time: a tick every firmware period.

#include <fcntl.h>
#include <sys/select.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "../cli_checks.hpp"

#include "omni/config/robot_file.hpp"
#include "omni/firmware/serial_codec.hpp"
#include "omni/plant/sim_robot.hpp"

namespace {

namespace serial = omni::firmware::serial;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
void on_signal(int /*signal*/) { g_stop = true; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"omni-fake-firmware: the firmware core on a simulated robot behind a pseudo-terminal "
               "(docs/serial-protocol.md)"};
  std::string link_path;
  std::string robot_file;
  double duration_s = 0.0;
  app.add_option("--link", link_path, "make this path a symlink to the pseudo-terminal")->required();
  app.add_option("--robot-config", robot_file, "robot file (default: the built-in paper robot)")
      ->check(CLI::ExistingFile);
  app.add_option("--duration", duration_s, "stop after this many seconds (0: until signalled)")
      ->check(omni::apps::finite_in(0.0, 1e7, "s"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    omni::plant::RobotConfig config = omni::config::load_robot_or_default(robot_file);
    omni::plant::SimRobot robot(config);

    const int master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
      std::perror("omni-fake-firmware: pseudo-terminal");
      return 1;
    }
    const char* slave_name = ptsname(master);
    // Keep the slave open ourselves so that the master does not see a hang-up between clients, and
    // make it raw: the bytes are binary.
    const int slave = ::open(slave_name, O_RDWR | O_NOCTTY);
    termios tio{};
    tcgetattr(slave, &tio);
    cfmakeraw(&tio);
    tcsetattr(slave, TCSANOW, &tio);
    ::unlink(link_path.c_str());
    if (::symlink(slave_name, link_path.c_str()) != 0) {
      std::perror(("omni-fake-firmware: --link " + link_path).c_str());
      return 2;
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::fprintf(stderr, "omni-fake-firmware: %s -> %s\n", link_path.c_str(), slave_name);

    serial::FrameDecoder decoder;
    const auto start = Clock::now();
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(config.firmware.period_s));
    auto next_tick = start + period;
    std::uint8_t frame[serial::kMaxEncoded];
    while (!g_stop) {
      const auto now = Clock::now();
      if (duration_s > 0.0 && now - start >= std::chrono::duration<double>(duration_s)) {
        break;
      }
      if (now >= next_tick) {
        robot.advance_tick();
        const int n = serial::encode_telemetry(robot.telemetry(), frame);
        if (::write(master, frame, static_cast<std::size_t>(n)) != n && errno != EAGAIN) {
          break;
        }
        next_tick += period;
        continue;
      }
      fd_set fds;
      FD_ZERO(&fds);
      FD_SET(master, &fds);
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(next_tick - now);
      timeval tv{0, static_cast<suseconds_t>(left.count())};
      if (select(master + 1, &fds, nullptr, nullptr, &tv) > 0) {
        std::uint8_t buffer[256];
        const long got = ::read(master, buffer, sizeof buffer);
        for (long i = 0; i < got; ++i) {
          if (!decoder.feed(buffer[i])) {
            continue;
          }
          if (decoder.id() == serial::MessageId::kCommand) {
            omni::plant::SimRobot::Command command;
            if (serial::decode_command(decoder.payload(), decoder.payload_size(), command)) {
              (void)robot.send(command);
            }
          } else if (decoder.id() == serial::MessageId::kParams) {
            float kp = 0.0f;
            float ki = 0.0f;
            if (serial::decode_params(decoder.payload(), decoder.payload_size(), kp, ki)) {
              (void)robot.set_gains(kp, ki);
            }
          } else if (decoder.id() == serial::MessageId::kPeriod) {
            float period_s = 0.0f;
            if (serial::decode_period(decoder.payload(), decoder.payload_size(), period_s)) {
              (void)robot.set_period(static_cast<double>(period_s));
            }
          }
        }
      }
    }
    ::unlink(link_path.c_str());
    ::close(slave);
    ::close(master);
    std::fprintf(stderr, "omni-fake-firmware: %llu ticks, %u bad frames\n",
                 static_cast<unsigned long long>(robot.ticks()), decoder.errors());
  } catch (const omni::config::FileError& e) {
    std::cerr << "omni-fake-firmware: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "omni-fake-firmware: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
