// omni-sim: the simulated robot as an LCM node, on the channels of the real one. Parses the
// command line, builds the robot, serves it until SIGINT or SIGTERM (omni::link::SimNode::run).

#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "../app_main.hpp"
#include "../cli_checks.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/link/pacer.hpp"
#include "omni/link/sim_node.hpp"

#ifdef OMNI_HAVE_AVR
#include "omni/avr/avr_link.hpp"
#endif

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int /*signal*/) { g_stop = true; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"omni-sim: a simulated three-omni-wheel robot on the LCM bus, speaking the channels "
               "of the real robot (docs/lcm.md)"};
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  std::string name;
  std::string robot_file;
  std::uint64_t seed = 0;
  bool seed_given = false;
  bool lockstep = false;
  bool realtime = false;
  double duration_s = 0.0;
  int rt_priority = 0;
  std::string elf;
  app.add_option("--lcm-url", url, "LCM provider URL")->check(omni::apps::lcm_url())->capture_default_str();
  app.add_option("--name", name, "robot name: channels are prefixed NAME/ (none by default)");
  app.add_option("--robot-config", robot_file, "robot file (default: the shipped robots/paper.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--seed", seed, "master seed instead of the robot file's")
      ->check(omni::apps::seed_value())
      ->each([&seed_given](const std::string&) { seed_given = true; });
  auto* ls = app.add_flag("--lockstep", lockstep, "advance one firmware tick per step request");
  auto* rt = app.add_flag("--realtime", realtime, "tick by the wall clock, as the hardware (default)");
  ls->excludes(rt);
  app.add_option("--rt-priority", rt_priority,
                 "in real time: run in the real-time scheduling class (SCHED_FIFO) at this priority, "
                 "where the user may (root, CAP_SYS_NICE, an rtprio limit), to keep the hardware's "
                 "pace on a loaded machine; 0: the default class (run the bench in that class too: "
                 "docs/lcm.md)")
      ->capture_default_str()->check(CLI::Range(0, 99));
  app.add_option("--duration", duration_s, "stop after this many wall-clock seconds (0: run until signalled)")
      ->check(omni::apps::finite_in(0.0, 1e7, "s"));
  app.add_option("--avr", elf,
                 "run the sketch's own Mega 2560 ELF on an emulated board as the robot's firmware "
                 "(firmware-in-the-loop; 'built': the one this build made)");
  if (const auto status = omni::apps::parse(app, argc, argv)) {
    return *status;
  }
  return omni::apps::run("omni-sim", [&] {
    const omni::config::RobotFile robot = omni::apps::load_robot_saying("omni-sim", robot_file);
    const std::string& file = robot.source;
    omni::plant::RobotConfig config = robot.config;
    if (seed_given) {
      config.sim.seed = seed;
    }
    // Before the bus: LCM's receive thread inherits the class, so commands are not starved either.
    const std::string scheduling =
        lockstep ? std::string() : ", " + omni::link::use_realtime_scheduling(rt_priority);
    lcm::LCM bus(url);
    if (!bus.good()) {
      throw std::invalid_argument("--lcm-url " + url + ": cannot open this LCM provider");
    }
    omni::link::SimNode::Options options;
    options.name = name;
    options.lockstep = lockstep;
    options.describe_config = [](const omni::plant::RobotConfig& c) { return omni::config::to_yaml(c); };
    if (!elf.empty()) {
#ifdef OMNI_HAVE_AVR
      if (elf == "built") {
        elf = omni::avr::built_sketch_elf();
        if (elf.empty()) {
          throw std::invalid_argument("--avr built: this build made no sketch ELF (no avr-g++)");
        }
      }
      options.source = "omni-sim --avr " + elf;
      options.make_robot = [elf](const omni::plant::RobotConfig& c) {
        return std::make_unique<omni::avr::AvrLink>(c, elf);
      };
#else
      throw std::invalid_argument("--avr " + elf + ": this build has no firmware-in-the-loop part "
                                  "(it needs simavr: bash scripts/setup.sh, then configure again)");
#endif
    }
    omni::link::SimNode node(bus, config, options);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::fprintf(stderr, "omni-sim: robot '%s' (%s) on %s%s, %s%s%s\n", config.name.c_str(), file.c_str(),
                 url.c_str(), name.empty() ? "" : (" as " + name).c_str(),
                 lockstep ? "lockstep" : "real time", scheduling.c_str(),
                 elf.empty() ? "" : (", firmware: the ELF " + elf + " on an emulated ATmega2560").c_str());
    node.run(g_stop, duration_s);
    std::fprintf(stderr, "omni-sim: stopped after %lld ticks, %d commands, %d messages dropped\n",
                 static_cast<long long>(node.ticks()), node.commands_received(),
                 node.messages_dropped());
    if (const omni::link::SimNode::Pacing p = node.pacing(); p.ticks > 0) {
      std::fprintf(stderr, "omni-sim: ticks began after their instants by p50 %.0f us, p99 %.0f us, "
                   "max %.0f us (the last %lld ticks)\n", p.p50_us, p.p99_us, p.max_us,
                   static_cast<long long>(p.ticks));
    }
    return 0;
  });
}
