// omni-fake-firmware: the firmware core against a simulated plant, behind a pseudo-terminal that
// speaks the robot's serial protocol, so that the whole hardware path (firmware -> serial -> bridge
// -> LCM -> bench) runs without hardware. Real time: a tick every firmware period.

#include <fcntl.h>
#include <sys/select.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "../app_main.hpp"
#include "../cli_checks.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/firmware/serial_codec.hpp"
#include "omni/link/pacer.hpp"
#include "omni/plant/sim_robot.hpp"

#ifdef OMNI_HAVE_AVR
#include <vector>

#include "omni/avr/avr_link.hpp"
#include "omni/avr/avr_robot.hpp"
#endif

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
  void on_waypoints(std::uint8_t first, std::uint8_t count, const float (*xy)[2], std::uint8_t n) {
    double points[serial::kWaypointsPerFrame][2];
    for (int i = 0; i < n; ++i) {
      points[i][0] = xy[i][0];
      points[i][1] = xy[i][1];
    }
    (void)robot.on_waypoints(first, count, points, n);
  }
  void set_pose(float x, float y, float theta) { (void)robot.set_pose(x, y, theta); }
};

// Waits up to `left` for bytes from the pseudo-terminal and hands each to take(byte).
template <typename Take>
void read_for(int master, std::chrono::microseconds left, Take take) {
  fd_set fds;
  FD_ZERO(&fds);
  FD_SET(master, &fds);
  timeval tv{0, static_cast<suseconds_t>(std::max<long long>(0, left.count()))};
  if (select(master + 1, &fds, nullptr, nullptr, &tv) > 0) {
    std::uint8_t buffer[256];
    const long got = ::read(master, buffer, sizeof buffer);
    for (long i = 0; i < got; ++i) {
      take(buffer[i]);
    }
  }
}

#ifdef OMNI_HAVE_AVR
// The sketch's own binary on the emulated board behind the terminal, in real time: a physics step
// every physics_dt_s of wall time, the bytes of UART0 to and from the terminal as they come.
int serve_board(omni::avr::AvrRobot& robot, int master, double duration_s) {
  const omni::plant::RobotConfig& config = robot.config();
  // A UART with nobody listening loses its bytes; it never stops the board.
  (void)::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  const auto start = Clock::now();
  omni::link::RealTimePacer pacer(config.sim.physics_dt_s, start);
  std::vector<std::uint8_t> out;
  bool ok = true;
  while (ok && !g_stop) {
    const auto now = Clock::now();
    if (duration_s > 0.0 && now - start >= std::chrono::duration<double>(duration_s)) {
      break;
    }
    if (pacer.due(now)) {
      // What arrived meanwhile goes in first: a loop catching up must still hear the bridge.
      read_for(master, std::chrono::microseconds(0),
               [&robot](std::uint8_t byte) { robot.board().uart_send(&byte, 1); });
      if (!robot.step()) {
        std::fprintf(stderr, "omni-fake-firmware: the firmware stopped on the emulated board\n");
        return omni::apps::kExitFailed;
      }
      robot.board().take_uart_output(out);
      if (!out.empty() && ::write(master, out.data(), out.size()) < 0 && errno != EAGAIN) {
        ok = false;
      }
      pacer.ticked(config.sim.physics_dt_s);
      continue;
    }
    read_for(master, std::chrono::duration_cast<std::chrono::microseconds>(pacer.next_tick() - now),
             [&robot](std::uint8_t byte) { robot.board().uart_send(&byte, 1); });
  }
  const omni::avr::BoardStats& s = robot.board().stats();
  std::fprintf(stderr, "omni-fake-firmware: %.1f s on the emulated board, %llu bytes sent\n",
               static_cast<double>(s.cycles) / 16e6, static_cast<unsigned long long>(s.uart_bytes_out));
  return 0;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"omni-fake-firmware: the firmware core on a simulated robot behind a pseudo-terminal "
               "(docs/serial-protocol.md)"};
  std::string link_path;
  std::string robot_file;
  double duration_s = 0.0;
  std::string elf;
  app.add_option("--link", link_path, "make this path a symlink to the pseudo-terminal")->required();
  app.add_option("--robot-config", robot_file, "robot file (default: the shipped robots/paper.yaml)")
      ->transform(omni::apps::robot_file());
  app.add_option("--duration", duration_s, "stop after this many seconds (0: until signalled)")
      ->check(omni::apps::finite_in(0.0, 1e7, "s"));
  app.add_option("--avr", elf,
                 "the firmware is the sketch's own Mega 2560 ELF on an emulated board, not the host "
                 "build of its core ('built': the one this build made)");
  if (const auto status = omni::apps::parse(app, argc, argv)) {
    return *status;
  }
  return omni::apps::run("omni-fake-firmware", [&] {
#ifdef OMNI_HAVE_AVR
    if (elf == "built") {
      elf = omni::avr::built_sketch_elf();
      if (elf.empty()) {
        throw std::invalid_argument("--avr built: this build made no sketch ELF (no avr-g++)");
      }
    }
#endif
    const omni::config::RobotFile robot_read = omni::apps::load_robot_saying("omni-fake-firmware", robot_file);
    const std::string& file = robot_read.source;
#ifdef OMNI_HAVE_AVR
    // The board is built (its ELF read, booted, its firmware checked against the robot file) before
    // the terminal exists: a refusal leaves no link behind.
    std::unique_ptr<omni::avr::AvrRobot> board;
    if (!elf.empty()) {
      board = std::make_unique<omni::avr::AvrRobot>(robot_read.config, elf);
    }
#endif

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
    std::fprintf(stderr, "omni-fake-firmware: %s -> %s, robot '%s' (%s)%s\n", link_path.c_str(),
                 slave_name, robot_read.config.name.c_str(), file.c_str(),
                 elf.empty() ? "" : (", firmware: " + elf + " on an emulated ATmega2560").c_str());
    if (!elf.empty()) {
#ifdef OMNI_HAVE_AVR
      const int status = serve_board(*board, master, duration_s);
      ::unlink(link_path.c_str());
      ::close(slave);
      ::close(master);
      return status;
#else
      throw std::invalid_argument("--avr " + elf + ": this build has no firmware-in-the-loop part "
                                  "(it needs simavr: bash scripts/setup.sh, then configure again)");
#endif
    }

    // The host build of the firmware core on the simulated robot.
    omni::plant::SimRobot robot(robot_read.config);
    RobotTarget target{robot};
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
      read_for(master, std::chrono::duration_cast<std::chrono::microseconds>(pacer.next_tick() - now),
               [&](std::uint8_t byte) {
                 if (decoder.feed(byte)) {
                   (void)serial::dispatch<double>(decoder, target);
                 }
               });
    }
    ::unlink(link_path.c_str());
    ::close(slave);
    ::close(master);
    std::fprintf(stderr, "omni-fake-firmware: %llu ticks, %u bad frames\n",
                 static_cast<unsigned long long>(robot.ticks()), decoder.errors());
    return 0;
  });
}
