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
#include <cstring>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "../app_main.hpp"
#include "../cli_checks.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/firmware/serial_codec.hpp"
#include "omni/link/pacer.hpp"
#include "omni/plant/sim_robot.hpp"

namespace {

namespace serial = omni::firmware::serial;
using Clock = omni::link::RealTimePacer::Clock;

std::atomic<bool> g_stop{false};
void on_signal(int /*signal*/) { g_stop = true; }

// What a frame from omni-bridge asks of the simulated robot (serial::dispatch, as the sketch).
struct RobotTarget {
  omni::plant::SimRobot& robot;
  void on_command(const omni::plant::SimRobot::Command& command) { (void)robot.send(command); }
  void set_gains(float kp, float ki) { (void)robot.set_gains(kp, ki); }
  void set_period(float period_s) { (void)robot.set_period(static_cast<double>(period_s)); }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"omni-fake-firmware: the firmware core on a simulated robot behind a pseudo-terminal "
               "(docs/serial-protocol.md)"};
  std::string link_path;
  std::string robot_file;
  double duration_s = 0.0;
  app.add_option("--link", link_path, "make this path a symlink to the pseudo-terminal")->required();
  app.add_option("--robot-config", robot_file, "robot file (default: the shipped robots/paper.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--duration", duration_s, "stop after this many seconds (0: until signalled)")
      ->check(omni::apps::finite_in(0.0, 1e7, "s"));
  if (const auto status = omni::apps::parse(app, argc, argv)) {
    return *status;
  }
  return omni::apps::run("omni-fake-firmware", [&] {
    const omni::config::RobotFile robot_read = omni::apps::load_robot_saying("omni-fake-firmware", robot_file);
    const std::string& file = robot_read.source;
    omni::plant::SimRobot robot(robot_read.config);
    RobotTarget target{robot};

    const int master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
      std::perror("omni-fake-firmware: pseudo-terminal");
      return omni::apps::kExitFailed;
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
      throw std::invalid_argument("--link " + link_path + ": " + std::strerror(errno));
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::fprintf(stderr, "omni-fake-firmware: %s -> %s, robot '%s' (%s)\n", link_path.c_str(),
                 slave_name, robot.config().name.c_str(), file.c_str());

    serial::FrameDecoder decoder;
    const auto start = Clock::now();
    // The pace follows the period in force: a period frame changes it from the next tick on.
    omni::link::RealTimePacer pacer(robot.config().firmware.period_s, start);
    std::uint8_t frame[serial::kMaxEncoded];
    // The firmware's first tick ran at t = 0, as the sketch's first poll() does: sequence 1.
    bool ok = ::write(master, frame, static_cast<std::size_t>(serial::encode_telemetry(robot.telemetry(), frame))) > 0;
    while (ok && !g_stop) {
      const auto now = Clock::now();
      if (duration_s > 0.0 && now - start >= std::chrono::duration<double>(duration_s)) {
        break;
      }
      if (pacer.due(now)) {
        robot.advance_tick();
        const int n = serial::encode_telemetry(robot.telemetry(), frame);
        if (::write(master, frame, static_cast<std::size_t>(n)) != n && errno != EAGAIN) {
          break;
        }
        pacer.ticked(robot.config().firmware.period_s);
        continue;
      }
      fd_set fds;
      FD_ZERO(&fds);
      FD_SET(master, &fds);
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(pacer.next_tick() - now);
      timeval tv{0, static_cast<suseconds_t>(left.count())};
      if (select(master + 1, &fds, nullptr, nullptr, &tv) > 0) {
        std::uint8_t buffer[256];
        const long got = ::read(master, buffer, sizeof buffer);
        for (long i = 0; i < got; ++i) {
          if (decoder.feed(buffer[i])) {
            (void)serial::dispatch<double>(decoder, target);
          }
        }
      }
    }
    ::unlink(link_path.c_str());
    ::close(slave);
    ::close(master);
    std::fprintf(stderr, "omni-fake-firmware: %llu ticks, %u bad frames\n",
                 static_cast<unsigned long long>(robot.ticks()), decoder.errors());
    return 0;
  });
}
