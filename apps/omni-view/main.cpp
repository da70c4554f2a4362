// omni-view: a live top-down view of any robot (the built-in simulator, a robot on the LCM bus,
// or an LCM log), with plots of its wheels, gain tuning and keyboard teleop. Dear ImGui on GLFW
// and OpenGL 3; the ticks come from omni::view::TickSource, the drawing from draw.cpp.
// docs/viewer.md.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "../app_main.hpp"
#include "../cli_checks.hpp"
#include "draw.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/rig/rig.hpp"

namespace {

constexpr int kExitBadUsage = 2;
constexpr float kPanelWidth = 400.0F;

// Runs the scenario file at path in process on its own robot (robot_override when given, as
// omni-bench run --robot-config does), and selects it in the list under label. A team's scenario
// runs its whole team in one world (TickSource::run_team), as omni-bench run does.
void run_scenario_file(omni::view::TickSource& source, omni::view::ScenarioList& list,
                       const std::string& path, const std::string& label, const std::string& robot_override) {
  const omni::bench::Scenario scenario = omni::config::load_scenario(path);
  if (!scenario.team.empty()) {
    source.run_team(omni::view::sim_team(path, robot_override));
    list.select_file(path, label);
    return;
  }
  const std::string robot =
      robot_override.empty() ? omni::config::resolve_robot_path(scenario.robot, path) : robot_override;
  const omni::plant::RobotConfig config = omni::apps::load_robot_saying("omni-view", robot).config;
  source.run(scenario, omni::view::sim_case_factory(config), scenario.seed, omni::rig::motion_setup(config));
  list.select_file(path, label);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"omni-view: a live top-down view, plots, gain tuning and teleop for any robot"};
  bool sim = false;
  std::string link, log_file, robot_file, scenario_arg, team_arg, screenshot;
  std::vector<std::string> names;
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  int frames = 0, width = 1280, height = 800;
  double speed = 1.0;
  bool no_follow = false;
  auto* sim_opt = app.add_flag("--sim", sim, "the built-in simulator (the default)");
  auto* link_opt = app.add_option("--link", link, "lcm: attach to a robot on the bus")->check(CLI::IsMember({"lcm"}));
  auto* log_opt = app.add_option("--log", log_file, "replay an LCM log")->check(CLI::ExistingFile);
  sim_opt->excludes(link_opt)->excludes(log_opt);
  link_opt->excludes(log_opt);
  app.add_option("--name", names,
                 "with --link lcm or --log: the robot's name (channel prefix); with --link lcm, give it again "
                 "for each of several robots watched at once (a team's world, omni-sim --world --name WORLD: "
                 "each member as WORLD/MEMBER, and the world's ball is drawn)");
  app.add_option("--lcm-url", url, "with --link lcm: the LCM provider")->check(omni::apps::lcm_url())->capture_default_str();
  app.add_option("--robot-config", robot_file,
                 "the simulator's robot (and a scenario's, as omni-bench run takes it); with --link lcm or "
                 "--log, the robot assumed where it sends no configuration (default: robots/paper.yaml)")
      ->transform(omni::apps::robot_file());
  auto* scenario_opt =
      app.add_option("--scenario", scenario_arg, "with --sim: run this scenario (a name or a file) at start");
  auto* team_opt = app.add_option("--team", team_arg,
                                  "with --sim: a team's scenario (a name or a file) whose world stands at its start "
                                  "for teleop of one member, without running it");
  team_opt->excludes(scenario_opt);
  app.add_option("--speed", speed, "times real time (not for a real-time robot)")
      ->check(omni::apps::finite_in(0.01, 1000.0, "x"))->capture_default_str();
  app.add_option("--screenshot", screenshot, "write the window as a PNG after --frames frames, and exit");
  app.add_option("--frames", frames, "with --screenshot: frames to draw first")->check(CLI::Range(1, 1000000));
  app.add_flag("--no-follow", no_follow, "keep the view on the origin instead of on the robot");
  app.add_option("--width", width, "window width, pixels")->check(CLI::Range(640, 8192))->capture_default_str();
  app.add_option("--height", height, "window height, pixels")->check(CLI::Range(480, 8192))->capture_default_str();
  try {
    app.parse(argc, argv);
    if (!screenshot.empty() && frames == 0) {
      throw CLI::ValidationError("--screenshot", "needs --frames N");
    }
    if (names.size() > 1 && !log_file.empty()) {
      throw CLI::ValidationError("--name", "--log replays one robot: give one --name (several are for --link lcm)");
    }
    if ((!link.empty() || !log_file.empty()) && (!scenario_arg.empty() || !team_arg.empty())) {
      throw CLI::ValidationError(!scenario_arg.empty() ? "--scenario" : "--team",
                                 "runs in process only (--sim): the view runs no scenario, and no team, over "
                                 "--link lcm or from --log");
    }
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadUsage;
  }

  const bool in_process = link.empty() && log_file.empty();
  std::unique_ptr<omni::view::TickSource> source;
  omni::view::ScenarioList scenarios(in_process ? omni::config::shipped_scenarios() : std::vector<std::string>{},
                                     omni::config::data_dir() + "/scenarios");
  try {
    const omni::config::RobotFile robot_on_file = omni::apps::load_robot_saying("omni-view", robot_file);
    const std::string& robot_path = robot_on_file.source;
    const omni::plant::RobotConfig& robot = robot_on_file.config;
    const std::string name = names.empty() ? std::string() : names.front();
    omni::view::ViewedRobot viewed;
    if (link == "lcm") {
      auto bus = std::make_shared<lcm::LCM>(url);
      if (!bus->good()) {
        throw std::invalid_argument("--lcm-url " + url + ": cannot open this LCM provider");
      }
      if (names.size() > 1) {  // several robots at once, each its turn; a silent one holds it 0.25 s
        source = std::make_unique<omni::view::TickSource>(
            omni::view::lcm_robots(bus, names, 2.0, 0.25, robot, robot_path), omni::view::TickSource::Options{speed});
      } else {
        viewed = omni::view::lcm_robot(bus, name, 2.0, robot, robot_path);
      }
    } else if (!log_file.empty()) {
      viewed = omni::view::log_robot(log_file, name, robot, robot_path);
    } else {
      viewed = omni::view::sim_robot(robot);
    }
    if (!source) {
      source = std::make_unique<omni::view::TickSource>(std::move(viewed), omni::view::TickSource::Options{speed});
    }
    if (in_process && !scenario_arg.empty()) {
      const std::string path = omni::config::resolve_scenario_path(scenario_arg);
      run_scenario_file(*source, scenarios, path, omni::config::load_scenario(path).name + " (" + scenario_arg + ")",
                        robot_file);
    }
    if (in_process && !team_arg.empty()) {
      const std::string path = omni::config::resolve_scenario_path(team_arg);
      source->stand_team(omni::view::sim_team(path, robot_file));
      scenarios.select_file(path, omni::config::load_scenario(path).name + " (" + team_arg + ")");
    }
  } catch (const omni::config::FileError& e) {
    std::fprintf(stderr, "omni-view: %s\n", e.what());
    return kExitBadUsage;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "omni-view: %s\n", e.what());
    return kExitBadUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omni-view: %s\n", e.what());
    return 1;
  }

  GLFWwindow* window = omni::view::app::open_window(width, height);
  if (window == nullptr) {
    return 1;
  }
  omni::view::TeamView team(source->run_info());
  omni::view::Projection projection;
  omni::view::app::PanelValues values;
  values.follow = !no_follow;
  int exit_code = 0;
  for (int frame = 1; glfwWindowShouldClose(window) == 0; ++frame) {
    omni::view::app::begin_frame();
    for (const omni::view::Tick& t : source->take()) {
      team.on_tick(t);
    }
    const omni::view::ViewState& state = team.shown();
    omni::view::app::follow_run(state, values);
    const float view_w = ImGui::GetIO().DisplaySize.x - kPanelWidth;
    omni::view::app::teleop_from_keys(window, *source, values);
    omni::view::app::update_projection(projection, view_w, state, values);
    omni::view::app::draw_floor(*ImGui::GetBackgroundDrawList(), projection, team);
    const int run = omni::view::app::draw_panel(view_w, kPanelWidth, *source, team, values,
                                                in_process ? &scenarios : nullptr);
    if (run >= 0) {
      const omni::view::ScenarioChoice choice = scenarios.choices()[static_cast<std::size_t>(run)];
      try {
        run_scenario_file(*source, scenarios, choice.path, choice.label, robot_file);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "omni-view: %s\n", e.what());
      }
    }
    const auto [fb_w, fb_h] = omni::view::app::render_frame(window);
    if (!screenshot.empty() && frame >= frames) {
      const omni::view::ScenarioChoice* chosen = scenarios.selected_choice();
      const nlohmann::json extra = {{"scenario", chosen ? chosen->label : ""},
                                    {"scenario_path", chosen ? chosen->path : ""}};
      if (!omni::view::app::write_screenshot(screenshot, fb_w, fb_h, projection, team, values, extra)) {
        std::fprintf(stderr, "omni-view: cannot write %s\n", screenshot.c_str());
        exit_code = 1;
      }
      break;
    }
    glfwSwapBuffers(window);
  }
  source.reset();
  omni::view::app::close_window(window);
  return exit_code;
}
