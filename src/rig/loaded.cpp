#include "omni/rig/loaded.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "omni/config/robot_file_warnings.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/config/scenario_warnings.hpp"
#include "omni/core/se2.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/plant/plant_world.hpp"
#include "omni/rig/rig.hpp"

namespace omni::rig {

Loaded load(const std::string& name_or_path, const std::string& robot_override) {
  Loaded l;
  l.path = config::resolve_scenario_path(name_or_path);
  l.scenario = config::load_scenario(l.path);
  l.robot_path = robot_override.empty() ? config::resolve_robot_path(l.scenario.robot, l.path)
                                        : robot_override;
  l.robot_file = config::load_robot_file(l.robot_path);
  l.robot = l.robot_file.config;
  return l;
}

std::vector<std::string> robot_assumptions(const std::string& robot_path, const config::RobotFile& file) {
  std::vector<std::string> lines;
  if (std::string line = config::defaults_line(file); !line.empty()) {
    lines.push_back(std::move(line));
  }
  for (const plant::ConfigWarning& w : config::robot_file_warnings(file)) {
    lines.push_back("warning: " + robot_path + ": " + w.field + ": " + w.text);
  }
  return lines;
}

std::vector<std::string> assumptions(const Loaded& l) {
  std::vector<std::string> lines = robot_assumptions(l.robot_path, l.robot_file);
  for (const plant::ConfigWarning& w : config::scenario_warnings(l.scenario, l.robot)) {
    lines.push_back("warning: " + l.path + ": " + w.field + ": " + w.text);
  }
  // A team member's own robot file, each once (one that is not there is team_setup's to refuse).
  std::vector<std::string> seen = {l.robot_path};
  for (const bench::TeamMember& m : l.scenario.team) {
    if (m.robot.empty()) {
      continue;
    }
    std::string path;
    try {
      path = config::resolve_robot_path(m.robot, l.path);
    } catch (const std::exception&) {
      continue;
    }
    if (std::find(seen.begin(), seen.end(), path) != seen.end()) {
      continue;
    }
    seen.push_back(path);
    const config::RobotFile file = config::load_robot_file(path);
    for (std::string& line : robot_assumptions(path, file)) {
      lines.push_back(std::move(line));
    }
  }
  return lines;
}

TeamSetup team_setup(const Loaded& l) {
  TeamSetup t;
  const auto member = [&l](std::size_t i) {
    return l.path + ": team[" + std::to_string(i) + "] (" + l.scenario.team[i].name + ")";
  };
  for (std::size_t i = 0; i < l.scenario.team.size(); ++i) {
    const bench::TeamMember& m = l.scenario.team[i];
    if (m.robot.empty()) {
      t.files.push_back(l.robot_file);
      t.robot_paths.push_back(l.robot_path);
    } else {
      std::string path;
      try {
        path = config::resolve_robot_path(m.robot, l.path);
      } catch (const std::exception&) {
        throw config::FileError(member(i) + ".robot: '" + m.robot + "' names no robot file (a name in robots/ or a "
                        "path from the scenario's folder)");
      }
      t.files.push_back(config::load_robot_file(path));
      t.robot_paths.push_back(path);
    }
    plant::RobotConfig c = t.files.back().config;
    if (m.start_pose) {
      c.sim.start_pose = {m.start_pose->x_m, m.start_pose->y_m, deg_to_rad(m.start_pose->theta_deg)};
    }
    const plant::RobotConfig& first = i == 0 ? c : t.robots.front();
    if (c.sim.physics_dt_s != first.sim.physics_dt_s) {
      char steps[96];
      std::snprintf(steps, sizeof steps, "(%g s) is not team[0]'s (%g s)", c.sim.physics_dt_s, first.sim.physics_dt_s);
      throw std::invalid_argument(member(i) + ": its robot's sim.physics_dt_s " + steps +
                                  ": a team steps together; give its robots one physics step");
    }
    if (!plant::same_arena(c.arena, first.arena)) {
      throw std::invalid_argument(member(i) + ": its robot's arena is not team[0]'s: a team shares one floor; give "
                                  "its robots the same arena");
    }
    for (std::size_t j = 0; j < i; ++j) {
      const plant::RobotConfig& o = t.robots[j];
      const double apart = std::hypot(c.sim.start_pose.x - o.sim.start_pose.x, c.sim.start_pose.y - o.sim.start_pose.y);
      const double room = c.chassis.collision_radius_m + o.chassis.collision_radius_m;
      if (apart < room) {
        char numbers[160];
        std::snprintf(numbers, sizeof numbers, "%.3g m from team[%zu]'s centre, less than their collision radii's %.3g m",
                      apart, j, room);
        throw std::invalid_argument(member(i) + ".start_pose: " + numbers + ": they would start overlapping (" +
                                    l.scenario.team[j].name + ")");
      }
    }
    t.robots.push_back(c);
  }
  if (l.scenario.ball) {
    const bench::BallSpec& b = *l.scenario.ball;
    t.ball = BallPlacement{{b.mass_kg, b.radius_m, b.rolling_resistance, b.restitution, b.friction}, b.x_m, b.y_m};
    for (std::size_t i = 0; i < t.robots.size(); ++i) {  // Box2D would push it out, a path that never was
      const plant::RobotConfig& c = t.robots[i];
      const double apart = std::hypot(b.x_m - c.sim.start_pose.x, b.y_m - c.sim.start_pose.y);
      const double room = c.chassis.collision_radius_m + b.radius_m;
      if (apart < room) {
        char numbers[200];
        std::snprintf(numbers, sizeof numbers, "the ball at (%g, %g) m is %.3g m from team[%zu]'s centre, less than "
                      "its collision radius and the ball's radius, %.3g m", b.x_m, b.y_m, apart, i, room);
        throw std::invalid_argument(l.path + ": ball: " + numbers + ": they would start overlapping (" +
                                    l.scenario.team[i].name + ")");
      }
    }
  }
  return t;
}

LcmTeamSpec lcm_team_spec(const Loaded& l, const TeamSetup& team, const std::string& world, bool lockstep,
                          double timeout_s) {
  LcmTeamSpec spec;
  spec.world = world;
  spec.lockstep = lockstep;
  spec.timeout_s = timeout_s;
  for (const bench::TeamMember& m : l.scenario.team) {
    spec.members.push_back(m.name);
  }
  spec.robots = team.robots;
  spec.robot_files = team.robot_paths;
  return spec;
}

bench::ScenarioResult run_team_scenario(const Loaded& l, const TeamSetup& team, std::uint64_t seed,
                                        const bench::ScenarioOptions& options, bench::TeamWorld* world) {
  const std::unique_ptr<bench::TeamWorld> own = world == nullptr ? team.make_world() : nullptr;
  const std::vector<bench::Case> members = bench::cases_of(l.scenario);
  const std::vector<std::uint64_t> seeds = bench::team_seeds(l.scenario, seed);
  bench::ScenarioResult result =
      bench::run_team(l.scenario, members, seeds, world == nullptr ? *own : *world, seed, options);
  if (world == nullptr) {
    result.firmware = "the host build of the firmware core, in process, a robot for each of the team";
  } else {
    result.firmware = "a team's world on the bus";
    if (!result.cases.empty() && !result.cases.front().run.info.source.empty()) {
      result.firmware += ", served by " + result.cases.front().run.info.source;
    }
    // What the robots that answered say of themselves against the scenario's (as Rig::warnings).
    for (std::size_t i = 0; i < members.size() && i < result.cases.size(); ++i) {
      const plant::RobotConfig ran = case_robot(team.robots[i], members[i], seeds[i]);
      link::RobotInfo want = link::robot_info(ran);
      want.config_yaml = config::to_yaml(ran);
      for (const std::string& w : compare_robots(want, result.cases[i].run.info, team.robot_paths[i]).warnings) {
        result.warnings.push_back("case " + members[i].name + ": " + w);
      }
    }
  }
  return result;
}

bench::ScenarioResult run_in_process(const Loaded& l, std::uint64_t seed, bench::ScenarioOptions options) {
  if (!options.motion) {
    options.motion = motion_setup(l.robot);
  }
  if (!l.scenario.team.empty()) {
    return run_team_scenario(l, team_setup(l), seed, options);
  }
  const Rig rig(LinkSpec{}, l.robot_file);
  bench::ScenarioResult result = bench::run_scenario(l.scenario, rig.factory(), seed, options);
  result.warnings = rig.warnings(result);
  result.firmware = "the host build of the firmware core, in process";
  return result;
}

}  // namespace omni::rig
