// omni-bridge: the robot's serial link to and from LCM. Parses the command line, builds the bridge,
// runs it until SIGINT or SIGTERM.

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "../cli_checks.hpp"
#include <lcm/lcm-cpp.hpp>

#include "omni/config/robot_file.hpp"
#include "omni/link/serial_bridge.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int /*signal*/) { g_stop = true; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"omni-bridge: the robot's serial frames (docs/serial-protocol.md) to and from LCM "
               "(docs/lcm.md); survives the port vanishing and coming back"};
  std::string port;
  int baud = 115200;
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  std::string name;
  std::string robot_file;
  app.add_option("--port", port, "serial device, e.g. /dev/ttyACM0")->required();
  app.add_option("--baud", baud, "baud rate")
      ->check(CLI::IsMember({9600, 57600, 115200, 230400, 460800, 921600}))
      ->capture_default_str();
  app.add_option("--lcm-url", url, "LCM provider URL")->check(omni::apps::lcm_url())->capture_default_str();
  app.add_option("--name", name, "robot name: channels are prefixed NAME/");
  app.add_option("--robot-config", robot_file,
                 "the robot's file: geometry, encoder and period for the bench (default: the paper robot)")
      ->check(CLI::ExistingFile);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    const omni::plant::RobotConfig robot = omni::config::load_robot_or_default(robot_file);
    lcm::LCM bus(url);
    if (!bus.good()) {
      std::cerr << "omni-bridge: --lcm-url " << url << ": cannot open this LCM provider\n";
      return 2;
    }
    omni::link::SerialBridge::Options options;
    options.port = port;
    options.baud = baud;
    options.name = name;
    options.info.name = robot.name;
    options.info.geometry = robot.geometry;
    options.info.counts_per_rev = robot.counts_per_rev();
    options.info.period_s = robot.firmware.period_s;
    options.info.battery_v = robot.sim.battery_v;
    omni::link::SerialBridge bridge(bus, options);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGPIPE, SIG_IGN);
    std::fprintf(stderr, "omni-bridge: %s <-> %s\n", port.c_str(), url.c_str());
    bridge.run(g_stop);
    std::fprintf(stderr, "omni-bridge: %u frames, %u bad frames, %d reconnects\n", bridge.frames(),
                 bridge.crc_errors(), bridge.reconnects());
  } catch (const omni::config::FileError& e) {
    std::cerr << "omni-bridge: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "omni-bridge: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
