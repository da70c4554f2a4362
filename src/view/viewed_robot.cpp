#include "omni/view/viewed_robot.hpp"

#include <lcm/lcm-cpp.hpp>

#include <stdexcept>
#include <utility>

#include "omni/config/robot_file.hpp"
#include "omni/link/lcm_bus.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/lcm_link.hpp"
#include "omni/link/log_replay.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/params_t.hpp"
#include "omni/plant/sim_robot.hpp"
#include "omni/rig/rig.hpp"

namespace omni::view {
namespace {

// params_t sequences of the view's own period updates: far above those LcmLink numbers its own
// updates with, so that a status echoing one is never taken for the answer to the other's.
constexpr std::int32_t kFirstPeriodSequence = 1 << 30;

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
    ViewedRobot robot = sim_robot(link::configured(base, rig::setup_for_case(c, seed, base)));
    robot.config.source = "the scenario's robot file, with the case's settings";
    return robot;
  };
}

ViewedRobot lcm_robot(std::shared_ptr<lcm::LCM> bus, const std::string& name, double timeout_s,
                      const plant::RobotConfig& fallback, const std::string& fallback_file) {
  link::LcmLink::Options options;
  options.name = name;
  options.timeout_s = timeout_s;
  options.watch = true;
  std::unique_ptr<link::LcmLink> lcm_link;
  try {
    lcm_link = std::make_unique<link::LcmLink>(*bus, options);
  } catch (const link::LinkSetupError&) {
    // The robot runs in lockstep (a watcher has no preference: it follows the robot's mode).
    options.lockstep = true;
    lcm_link = std::make_unique<link::LcmLink>(*bus, options);
  }
  link::LcmLink* raw = lcm_link.get();
  ViewedRobot out;
  out.self_paced = !raw->info().lockstep;
  out.command_from_start = false;
  out.config = config_of(raw->info(), fallback, fallback_file);
  out.origin = "on the bus as '" + name + "' (" + (raw->info().source.empty() ? "?" : raw->info().source) +
               (out.self_paced ? ", real time)" : ", lockstep)");
  out.controls.set_gains = [raw](double kp, double ki) {
    raw->set_gains(kp, ki);
    return true;  // the robot counts a refusal; the view cannot tell
  };
  // LcmLink has no period update of its own: the view sends the params_t omni-bench would.
  const std::string params_channel = link::channels_for(name).params;
  out.controls.set_period = [bus = bus.get(), raw, params_channel,
                             sequence = kFirstPeriodSequence](double period_s) mutable {
    omni::params_t m{};
    m.utime = link::wall_utime();
    m.client = raw->client();
    m.sequence = sequence++;
    m.lifted = -1;
    m.set_period = true;
    m.period_s = period_s;
    bus->publish(params_channel, &m);
    return true;
  };
  out.controls.resets_followed = [raw] { return raw->resets_followed(); };
  out.link = std::move(lcm_link);
  out.keep_alive = std::move(bus);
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

}  // namespace omni::view
