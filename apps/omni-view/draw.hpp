#pragma once
// omni-view's window with Dear ImGui on GLFW and OpenGL 3: opening and closing it, the user's
// keys and mouse, the floor (arena, traces, robot), the side panel (status, scenario list, pause
// and step, gains, period, teleop, wheel plots) and the screenshot. What is drawn comes from
// omni::view's display-free model (view_model.hpp); docs/viewer.md.

#include <array>
#include <string>

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include "omni/view/floor_draw.hpp"
#include "omni/view/scenario_list.hpp"
#include "omni/view/tick_source.hpp"
#include "omni/view/view_model.hpp"

namespace omni::view::app {

/// What the panel's widgets hold between frames.
struct PanelValues {
  bool follow = true;              ///< keep the robot in the middle of the floor view
  bool paused = false;
  float kp = 0.0F;                 ///< the sliders: PWM counts per rad/s
  float ki = 0.0F;                 ///< PWM counts per rad/s per sample
  int period_ms = 15;              ///< firmware period slider, ms
  float teleop_speed_m_s = 0.5F;   ///< W/S and A/D speed; Q/E turn at 3 rad/s per m/s of it
  std::uint32_t shown_run = 0;     ///< the run the sliders were last set from
};

/// Opens a width x height window with an OpenGL 3 context and Dear ImGui on it; prints why and
/// returns nullptr when it cannot (no display).
[[nodiscard]] GLFWwindow* open_window(int width, int height);
/// Closes what open_window opened.
void close_window(GLFWwindow* window);
/// Starts a frame: polls the window's events and begins Dear ImGui's frame.
void begin_frame();
/// Renders the frame's draw lists into the back buffer; returns the framebuffer's size in pixels.
std::array<int, 2> render_frame(GLFWwindow* window);

/// Teleop from the keys held (W/S forward and back along the paper's forward, -x of the body
/// frame; A/D sideways; Q/E turn), at the panel's teleop speed, unless a widget has the keyboard.
void teleop_from_keys(GLFWwindow* window, TickSource& source, const PanelValues& values);
/// The floor's region left of the panel (view_w_px wide); dragging pans it (and stops following
/// the robot), the wheel zooms about the cursor; following keeps the robot in the middle.
void update_projection(Projection& p, float view_w_px, const ViewState& state, PanelValues& values);

/// Sets the sliders from the robot of the state's run (its configuration's gains, its period),
/// once per run.
void follow_run(const ViewState& state, PanelValues& values);

/// The floor, the arena's walls and obstacles, the traces and the robot (omni/view/floor_draw.hpp).
using omni::view::draw_floor;

/// The side panel at x_px, width_px wide and the window's height: in a team, the member it shows
/// (a combo; the choice goes to team and source); the source's status, the shown robot's pose, the
/// scenario list (when scenarios is not null), pause and step, gains, period, teleop speed and
/// its wheel plots. Sends what the user changes to source. @returns the index of the scenario
/// whose "run" was pressed, or -1.
int draw_panel(float x_px, float width_px, TickSource& source, TeamView& team,
               PanelValues& values, ScenarioList* scenarios);

/// Writes the window's back buffer (width x height) as a PNG at path and, beside it, path.json with
/// the shown robot's pose, its pixel and colour, every member's (name, pose, pixel, colour, ticks)
/// and the ball's (where there is one), the selected member, the projection's parameters, the wall
/// colour, the selected scenario and the gains the sliders hold, and extra's keys. False if it
/// cannot write.
bool write_screenshot(const std::string& path, int width, int height, const Projection& p,
                      const TeamView& team, const PanelValues& values, const nlohmann::json& extra);

}  // namespace omni::view::app
