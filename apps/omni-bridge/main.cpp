// omni-bridge: the robot's serial link to and from LCM. Parses the command line, builds the bridge,
// runs it until SIGINT or SIGTERM.

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include <lcm/lcm-cpp.hpp>

#include "../app_main.hpp"
#include "../cli_checks.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/link/serial_bridge.hpp"
#include "omni/link/sim_link.hpp"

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
                 "the robot's file: geometry, encoder and period for the bench (default: the shipped robots/paper.yaml)")
      ->transform(omni::apps::robot_file());
  if (const auto status = omni::apps::parse(app, argc, argv)) {
    return *status;
  }
  return omni::apps::run("omni-bridge", [&] {
    const omni::config::RobotFile robot_file_read = omni::apps::load_robot_saying("omni-bridge", robot_file);
    const std::string& file = robot_file_read.source;
    const omni::plant::RobotConfig& robot = robot_file_read.config;
    lcm::LCM bus(url);
    if (!bus.good()) {
      throw std::invalid_argument("--lcm-url " + url + ": cannot open this LCM provider");
    }
    omni::link::SerialBridge::Options options;
    options.port = port;
    options.baud = baud;
    options.name = name;
    // What the robot is, as its robot file says: a real robot cannot report its configuration.
    options.info = omni::link::robot_info(robot);
    options.info.simulated = false;
    options.info.config_yaml = omni::config::to_yaml(robot);
    options.info.config_source = "omni-bridge --robot-config " + file +
                                 ": the robot file the bridge was given, not read off the robot";
    omni::link::SerialBridge bridge(bus, options);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGPIPE, SIG_IGN);
    std::fprintf(stderr, "omni-bridge: %s <-> %s, robot '%s' (%s)\n", port.c_str(), url.c_str(),
                 robot.name.c_str(), file.c_str());
    bridge.run(g_stop);
    std::fprintf(stderr, "omni-bridge: %u frames, %u bad frames, %d reconnects\n", bridge.frames(),
                 bridge.crc_errors(), bridge.reconnects());
    return 0;
  });
}
