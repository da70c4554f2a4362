// omni-sim: the simulated robot as an LCM node, on the channels of the real one. Parses the
// command line, builds the robot, serves it until SIGINT or SIGTERM (omni::link::SimNode::run).

#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "../app_main.hpp"
#include "../cli_checks.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/link/pacer.hpp"
#include "omni/link/sim_node.hpp"
#include "omni/link/world_node.hpp"
#include "omni/rig/loaded.hpp"

#ifdef OMNI_HAVE_AVR
#include "omni/avr/avr_link.hpp"
#endif

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int /*signal*/) { g_stop = true; }

// omni-sim --world: the team scenario's robots and ball in one world on the bus.
int serve_world(const std::string& file, const std::string& robot_file, const std::string& url,
                const std::string& name, bool lockstep, double duration_s, int rt_priority, const std::string& elf) {
  if (!elf.empty()) {
    throw std::invalid_argument("--avr " + elf + ": with --world every robot runs the host build of the firmware "
                                "core (a team's world has no emulated boards)");
  }
  const omni::rig::Loaded loaded = omni::rig::load(file, robot_file);
  if (loaded.scenario.team.empty()) {
    throw std::invalid_argument("--world " + loaded.path + ": not a team's scenario (it has no team: list; "
                                "docs/scenarios.md, \"Teams\"): serve one robot without --world");
  }
  for (const std::string& line : omni::rig::assumptions(loaded)) {
    std::fprintf(stderr, "omni-sim: %s\n", line.c_str());
  }
  const omni::rig::TeamSetup team = omni::rig::team_setup(loaded);
  std::vector<omni::link::WorldNode::Member> members;
  for (std::size_t i = 0; i < team.robots.size(); ++i) {
    members.push_back({loaded.scenario.team[i].name, team.robots[i]});
  }
  omni::link::WorldNode::Options options;
  options.name = name;
  options.lockstep = lockstep;
  options.source = "omni-sim --world " + loaded.path;
  if (team.ball) {
    options.ball = omni::link::WorldNode::Ball{team.ball->ball, team.ball->x_m, team.ball->y_m};
  }
  options.describe_config = [](const omni::plant::RobotConfig& c) { return omni::config::to_yaml(c); };
  const std::string scheduling = lockstep ? std::string() : ", " + omni::link::use_realtime_scheduling(rt_priority);
  lcm::LCM bus(url);
  if (!bus.good()) {
    throw std::invalid_argument("--lcm-url " + url + ": cannot open this LCM provider");
  }
  omni::link::WorldNode node(bus, members, options);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::string who;
  for (std::size_t i = 0; i < members.size(); ++i) {
    who += (i ? ", " : "") + omni::link::member_channel_name(name, members[i].name);
  }
  std::fprintf(stderr, "omni-sim: the team's world of %s on %s%s: %zu robots (%s)%s, %s%s\n", loaded.path.c_str(),
               url.c_str(), name.empty() ? "" : (" as " + name).c_str(), members.size(), who.c_str(),
               team.ball ? " and a ball" : "", lockstep ? "lockstep (WORLD_STEP)" : "real time", scheduling.c_str());
  node.run(g_stop, duration_s);
  long long commands = 0;
  long long dropped = node.messages_dropped();
  for (std::size_t i = 0; i < node.size(); ++i) {
    commands += node.server(i).commands_received();
    dropped += node.server(i).messages_dropped();
  }
  std::fprintf(stderr, "omni-sim: stopped after %lld physics steps of the world's last build, %lld commands, "
               "%lld messages dropped\n", static_cast<long long>(node.steps()), commands, dropped);
  if (const omni::link::Lateness::Summary p = node.pacing(); p.count > 0) {
    std::fprintf(stderr, "omni-sim: steps with a tick began after their instants by p50 %.0f us, p99 %.0f us, "
                 "max %.0f us (the last %lld)\n", p.p50_us, p.p99_us, p.max_us, static_cast<long long>(p.count));
  }
  return 0;
}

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
  std::string world;
  app.add_option("--lcm-url", url, "LCM provider URL")->check(omni::apps::lcm_url())->capture_default_str();
  app.add_option("--name", name, "robot name: channels are prefixed NAME/ (none by default); with --world, the "
                                 "world's name: its members' channels are prefixed NAME/MEMBER/");
  app.add_option("--robot-config", robot_file,
                                      "robot file (default: the shipped robots/paper.yaml); with --world, the "
                                      "robot of the members that name none")
      ->transform(omni::apps::robot_file());
  auto* seed_option = app.add_option("--seed", seed, "master seed instead of the robot file's")
                          ->check(omni::apps::seed_value())
                          ->each([&seed_given](const std::string&) { seed_given = true; });
  auto* world_option =
      app.add_option("--world", world,
                     "serve a team's world: every robot of this team scenario (a shipped name or a file with a "
                     "team: list, docs/scenarios.md) and its ball in one Box2D world, each robot on its own "
                     "channels by its name, the world stepped as one (docs/lcm.md, \"A team's world\")");

  auto* ls = app.add_flag("--lockstep", lockstep, "advance one firmware tick per step request");
  auto* rt = app.add_flag("--realtime", realtime, "tick by the wall clock, as the hardware (default)");
  ls->excludes(rt);
  auto* rt_priority_option = app.add_option("--rt-priority", rt_priority,
                 "in real time: run in the real-time scheduling class (SCHED_FIFO) at this priority, "
                 "where the user may (root, CAP_SYS_NICE, an rtprio limit), to keep the hardware's "
                 "pace on a loaded machine; 0: the default class (run the bench in that class too: "
                 "docs/lcm.md)")
      ->capture_default_str()->check(CLI::Range(0, 99));
  rt_priority_option->excludes(ls);  // lockstep is paced by the bench's step requests, not the clock
  app.add_option("--duration", duration_s, "stop after this many wall-clock seconds (0: run until signalled)")
      ->check(omni::apps::finite_in(0.0, 1e7, "s"));
  app.add_option("--avr", elf,
                 "run the sketch's own Mega 2560 ELF on an emulated board as the robot's firmware "
                 "(firmware-in-the-loop; 'built': the one this build made)");
  world_option->excludes(seed_option);
  if (const auto status = omni::apps::parse(app, argc, argv)) {
    return *status;
  }
  if (!world.empty()) {
    return omni::apps::run("omni-sim", [&] { return serve_world(world, robot_file, url, name, lockstep, duration_s,
                                                                rt_priority, elf); });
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
    std::fprintf(stderr, "omni-sim: stopped after %lld tick%s, %d command%s, %d message%s dropped\n",
                 static_cast<long long>(node.ticks()), node.ticks() == 1 ? "" : "s", node.commands_received(),
                 node.commands_received() == 1 ? "" : "s", node.messages_dropped(),
                 node.messages_dropped() == 1 ? "" : "s");
    if (const omni::link::SimNode::Pacing p = node.pacing(); p.ticks > 0) {
      std::fprintf(stderr, "omni-sim: ticks began after their instants by p50 %.0f us, p99 %.0f us, "
                   "max %.0f us (the last %lld ticks)\n", p.p50_us, p.p99_us, p.max_us,
                   static_cast<long long>(p.ticks));
    }
    return 0;
  });
}
