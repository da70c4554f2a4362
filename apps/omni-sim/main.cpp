// omni-sim: the simulated robot as an LCM node, on the channels of the real one. Parses the
// command line, builds the robot, runs the node until SIGINT or SIGTERM.

#include <sys/select.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "../cli_checks.hpp"
#include <lcm/lcm-cpp.hpp>

#include "omni/config/robot_file.hpp"
#include "omni/core/checks.hpp"
#include "omni/link/sim_node.hpp"

namespace {

constexpr int kExitBadUsage = 2;
constexpr const char* kDefaultUrl = "udpm://239.255.76.67:7667?ttl=0";

std::atomic<bool> g_stop{false};

void on_signal(int /*signal*/) { g_stop = true; }

using Clock = std::chrono::steady_clock;

std::int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Handles LCM messages until `until` (microsecond resolution through select on LCM's fd).
void handle_until(lcm::LCM& bus, Clock::time_point until) {
  const int fd = bus.getFileno();
  while (!g_stop) {
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(until - Clock::now());
    if (left.count() <= 0) {
      return;
    }
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(fd, &fds);
    timeval tv{static_cast<time_t>(left.count() / 1000000),
               static_cast<suseconds_t>(left.count() % 1000000)};
    const int ready = select(fd + 1, &fds, nullptr, nullptr, &tv);
    if (ready > 0) {
      bus.handle();
    } else if (ready < 0 && errno != EINTR) {
      return;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"omni-sim: a simulated three-omni-wheel robot on the LCM bus, speaking the channels "
               "of the real robot (docs/lcm.md)"};
  std::string url = kDefaultUrl;
  std::string name;
  std::string robot_file;
  std::uint64_t seed = 0;
  bool seed_given = false;
  bool lockstep = false;
  bool realtime = false;
  double duration_s = 0.0;
  app.add_option("--lcm-url", url, "LCM provider URL")->check(omni::apps::lcm_url())->capture_default_str();
  app.add_option("--name", name, "robot name: channels are prefixed NAME/ (none by default)");
  app.add_option("--robot-config", robot_file, "robot file (default: the built-in paper robot)")
      ->check(CLI::ExistingFile);
  app.add_option("--seed", seed, "master seed instead of the robot file's")
      ->check(omni::apps::seed_value())
      ->each([&seed_given](const std::string&) { seed_given = true; });
  auto* ls = app.add_flag("--lockstep", lockstep, "advance one firmware tick per step request");
  auto* rt = app.add_flag("--realtime", realtime, "tick by the wall clock, as the hardware (default)");
  ls->excludes(rt);
  app.add_option("--duration", duration_s, "stop after this many wall-clock seconds (0: run until signalled)")
      ->check(omni::apps::finite_in(0.0, 1e7, "s"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadUsage;
  }

  try {
    omni::plant::RobotConfig config = omni::config::load_robot_or_default(robot_file);
    if (seed_given) {
      config.sim.seed = seed;
    }
    lcm::LCM bus(url);
    if (!bus.good()) {
      std::cerr << "omni-sim: --lcm-url " << url << ": cannot open this LCM provider\n";
      return kExitBadUsage;
    }
    omni::link::SimNode node(bus, config, omni::link::SimNode::Options{name, lockstep, "omni-sim"});
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::fprintf(stderr, "omni-sim: robot '%s' on %s%s, %s\n", config.name.c_str(), url.c_str(),
                 name.empty() ? "" : (" as " + name).c_str(), lockstep ? "lockstep" : "real time");

    const auto start = Clock::now();
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(config.firmware.period_s));
    auto next_tick = start + period;
    auto next_status = start;
    while (!g_stop) {
      const auto now = Clock::now();
      if (duration_s > 0.0 && now - start >= std::chrono::duration<double>(duration_s)) {
        break;
      }
      if (now >= next_status) {
        node.publish_status(wall_utime());
        next_status += std::chrono::seconds(1);
      }
      if (lockstep) {
        handle_until(bus, std::min(next_status, now + std::chrono::milliseconds(100)));
        continue;
      }
      handle_until(bus, std::min(next_tick, next_status));
      if (Clock::now() >= next_tick) {
        node.tick();
        next_tick += period;
      }
    }
    node.publish_status(wall_utime());
    std::fprintf(stderr, "omni-sim: stopped after %lld ticks, %d commands, %d messages dropped\n",
                 static_cast<long long>(node.ticks()), node.commands_received(),
                 node.messages_dropped());
  } catch (const omni::config::FileError& e) {
    std::cerr << "omni-sim: " << e.what() << '\n';
    return kExitBadUsage;
  } catch (const std::invalid_argument& e) {
    std::cerr << "omni-sim: " << e.what() << '\n';
    return kExitBadUsage;
  } catch (const std::exception& e) {
    std::cerr << "omni-sim: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
