#include "omni/view/viewed_robot.hpp"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "omni/config/robot_file.hpp"
#include "omni/link/lcm_bus.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/lcm_link.hpp"
#include "omni/link/log_replay.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/plant/sim_robot.hpp"
#include "omni/bench/team.hpp"
#include "omni/rig/loaded.hpp"
#include "omni/rig/rig.hpp"
#include "omni/world_t.hpp"

namespace omni::view {
namespace {

KnownConfig unknown(const plant::RobotConfig& fallback, const std::string& fallback_file,
                    const std::string& why) {
  return {fallback, false, "gains unknown (" + why + "): the sliders start at " + fallback_file + "'s"};
}

}  // namespace

KnownConfig config_of(const link::RobotInfo& info, const plant::RobotConfig& fallback,
                      const std::string& fallback_file) {
  if (info.config_yaml.empty()) {
    return unknown(fallback, fallback_file, "the robot sends no configuration");
  }
  const std::string source = info.config_source.empty() ? "the robot's status" : info.config_source;
  try {
    return {config::parse_robot_config(info.config_yaml, source), true, source};
  } catch (const std::exception& e) {  // FileError or ConfigError: a configuration we cannot read
    return unknown(fallback, fallback_file, "its configuration does not read: " + std::string(e.what()));
  }
}

ViewedRobot sim_robot(const plant::RobotConfig& config) {
  auto sim = std::make_unique<link::SimLink>(config);
  link::SimLink* raw = sim.get();
  ViewedRobot out;
  out.link = std::move(sim);
  out.controls.set_gains = [raw](double kp, double ki) { return raw->robot().set_gains(kp, ki); };
  out.controls.set_period = [raw](double period_s) { return raw->set_period(period_s); };
  out.config = {config, true, "the simulator's robot file"};
  out.origin = "in process";
  return out;
}

ViewedRobotFactory sim_case_factory(const plant::RobotConfig& base) {
  return [base](const bench::Case& c, std::uint64_t seed) {
    ViewedRobot robot = sim_robot(rig::case_robot(base, c, seed));
    robot.config.source = "the scenario's robot file, with the case's settings";
    return robot;
  };
}

namespace {

// The ball of a team's world on the bus, as its world_t on <world>/WORLD last said. The handler runs
// whenever the bus is read: inside the member's link, on the thread that drives it.
class WorldBall {
 public:
  WorldBall(std::shared_ptr<lcm::LCM> bus, const std::string& world)
      : bus_(std::move(bus)), subscriptions_(*bus_) {
    subscriptions_.add(link::world_channels_for(world == link::kUnnamedWorld ? std::string() : world).world,
                       &WorldBall::on_world, this);
  }

  [[nodiscard]] std::optional<BallSample> ball() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return ball_;
  }

 private:
  void on_world(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
    omni::world_t m{};
    if (!link::decode_bytes(rbuf->data, rbuf->data_size, m)) {
      return;
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    ball_ = m.ball ? std::optional<BallSample>(BallSample{m.ball_x_m, m.ball_y_m, m.ball_radius_m}) : std::nullopt;
  }

  std::shared_ptr<lcm::LCM> bus_;
  mutable std::mutex mutex_;
  std::optional<BallSample> ball_;
  link::Subscriptions subscriptions_;  // last: it unsubscribes before the rest goes
};

}  // namespace

ViewedRobot lcm_robot(std::shared_ptr<lcm::LCM> bus, const std::string& name, double timeout_s,
                      const plant::RobotConfig& fallback, const std::string& fallback_file) {
  link::LcmLink::Options options;
  options.name = name;
  options.timeout_s = timeout_s;
  options.watch = true;
  options.timeout_option.clear();  // omni-view waits 2 s: it has no option for it
  // A watcher runs the robot as it is: stepped a tick per next() if it is a lockstep robot.
  auto lcm_link = std::make_unique<link::LcmLink>(*bus, options);
  link::LcmLink* raw = lcm_link.get();
  ViewedRobot out;
  out.self_paced = !raw->info().lockstep;
  out.command_from_start = false;
  out.config = config_of(raw->info(), fallback, fallback_file);
  out.origin = "on the bus as '" + name + "' (" + (raw->info().source.empty() ? "?" : raw->info().source) +
               (out.self_paced ? ", real time)" : ", lockstep)");
  // The robot counts a refusal in its status; the view cannot tell.
  out.controls.set_gains = [raw](double kp, double ki) { return raw->set_gains(kp, ki); };
  out.controls.set_period = [raw](double period_s) { return raw->set_period(period_s); };
  out.controls.resets_followed = [raw] { return raw->resets_followed(); };
  if (!raw->info().world.empty()) {
    auto world = std::make_shared<WorldBall>(bus, raw->info().world);
    out.ball = [world] { return world->ball(); };
  }
  out.link = std::move(lcm_link);
  out.keep_alive = std::move(bus);
  out.name = name;
  return out;
}

std::vector<ViewedRobot> lcm_robots(const std::shared_ptr<lcm::LCM>& bus, const std::vector<std::string>& names,
                                    double answer_timeout_s, double tick_timeout_s,
                                    const plant::RobotConfig& fallback, const std::string& fallback_file) {
  if (names.empty()) {
    throw std::invalid_argument("robots to watch on the bus: no names");
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (names[j] == names[i]) {
        throw std::invalid_argument("--name " + names[i] + ": given twice; each robot on the bus is watched once");
      }
    }
  }
  std::vector<ViewedRobot> out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                                 std::chrono::duration<double>(answer_timeout_s));
    while (true) {
      try {
        out.push_back(lcm_robot(bus, names[i], tick_timeout_s, fallback, fallback_file));
        break;
      } catch (const link::NoAnswerError& e) {  // no answer yet (a robot that cannot be watched throws
                                                  // LinkSetupError: no second try)
        if (std::chrono::steady_clock::now() >= deadline) {
          char seconds[32];
          std::snprintf(seconds, sizeof seconds, "%g", answer_timeout_s);
          throw std::runtime_error("no robot '" + names[i] + "' answered on the bus within " + seconds + " s" +
                                   link::heard_on_the_bus(e.heard()));
        }
      }
    }
  }
  return out;
}

ViewedRobot log_robot(const std::string& path, const std::string& name,
                      const plant::RobotConfig& fallback, const std::string& fallback_file) {
  ViewedRobot out;
  out.link = std::make_unique<link::LogReplayLink>(path, name);
  out.config = config_of(out.link->info(), fallback, fallback_file);
  out.origin = "recorded in " + path;
  out.command_from_start = false;
  out.end_when_lost = true;
  return out;
}

ViewedTeam sim_team(const std::string& name_or_path, const std::string& robot_override) {
  const rig::Loaded l = rig::load(name_or_path, robot_override);
  if (l.scenario.team.empty()) {
    throw std::invalid_argument(l.path + ": no team: list: not a team's scenario (a robot alone runs with --scenario)");
  }
  rig::TeamSetup setup = rig::team_setup(l);
  ViewedTeam out;
  out.scenario = l.scenario;
  out.members = bench::cases_of(l.scenario);
  out.seed = l.scenario.seed;
  out.seeds = bench::team_seeds(l.scenario, out.seed);
  out.robots = std::move(setup.robots);
  out.ball = setup.ball;
  out.motion = rig::motion_setup(l.robot);
  out.source = "the team's robot files (" + l.path + ")";
  return out;
}

}  // namespace omni::view
