#include "draw.hpp"

#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <vector>

#include "omni/bench/run_output.hpp"

namespace omni::view::app {
namespace {

// One wheel's speeds over the history: setpoint, measured and (where simulated) true, against an
// axis in rad/s with its tick labels on the left.
void draw_wheel_plot(const ViewState& s, std::size_t wheel, float height_px) {
  const auto& samples = s.plots();
  double lo = 0.0;
  double hi = 0.0;
  for (const PlotSample& x : samples) {
    lo = std::min({lo, double{x.setpoint[wheel]}, double{x.measured[wheel]}});
    hi = std::max({hi, double{x.setpoint[wheel]}, double{x.measured[wheel]}});
    if (x.has_truth) {
      lo = std::min(lo, double{x.truth[wheel]});
      hi = std::max(hi, double{x.truth[wheel]});
    }
  }
  const AxisScale axis = axis_scale(lo, hi, 4);
  constexpr float kLabelWidth = 40.0F;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x;
  ImGui::Dummy(ImVec2(width, height_px));
  ImDrawList& dl = *ImGui::GetWindowDrawList();
  const float x0 = origin.x + kLabelWidth;
  const float x1 = origin.x + width;
  const float y_top = origin.y + 6.0F;
  const float y_bottom = origin.y + height_px - 6.0F;
  const auto y_of = [&](double v) {
    return static_cast<float>(y_bottom - (v - axis.lo) / (axis.hi - axis.lo) * (y_bottom - y_top));
  };
  dl.AddRectFilled(ImVec2(x0, y_top), ImVec2(x1, y_bottom), colour(kBackground));
  for (const double v : axis.ticks) {
    const float y = y_of(v);
    dl.AddLine(ImVec2(x0, y), ImVec2(x1, y), colour(kGrid));
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", axis.decimals, v);
    const ImVec2 size = ImGui::CalcTextSize(text);
    dl.AddText(ImVec2(x0 - 4.0F - size.x, y - size.y / 2.0F), IM_COL32(200, 200, 200, 255), text);
  }
  const std::size_t capacity = std::max<std::size_t>({samples.size(), s.history(), 2});
  const auto line = [&](auto value, Rgb c, bool truth_only) {
    std::vector<ImVec2> points;
    points.reserve(samples.size());
    for (std::size_t j = 0; j < samples.size(); ++j) {
      if (truth_only && !samples[j].has_truth) {
        continue;
      }
      const float x = x0 + (x1 - x0) * static_cast<float>(j) / static_cast<float>(capacity - 1);
      points.emplace_back(x, y_of(value(samples[j])));
    }
    if (points.size() > 1) {
      dl.AddPolyline(points.data(), static_cast<int>(points.size()), colour(c), 0, 1.5F);
    }
  };
  line([wheel](const PlotSample& x) { return double{x.measured[wheel]}; }, kMeasuredLine, false);
  line([wheel](const PlotSample& x) { return double{x.truth[wheel]}; }, kTrueLine, true);
  line([wheel](const PlotSample& x) { return double{x.setpoint[wheel]}; }, kSetpointLine, false);
}

void legend_entry(const char* name, Rgb c) {
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const float h = ImGui::GetTextLineHeight();
  ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(at.x, at.y + h * 0.4F), ImVec2(at.x + 16.0F, at.y + h * 0.6F),
                                            colour(c));
  ImGui::Dummy(ImVec2(20.0F, h));
  ImGui::SameLine();
  ImGui::TextUnformatted(name);
  ImGui::SameLine();
}

void draw_wheel_plots(const ViewState& s) {
  const auto& samples = s.plots();
  if (samples.empty()) {
    ImGui::TextUnformatted("wheels: no telemetry yet");
    return;
  }
  ImGui::Text("wheel speeds, rad/s, over the last %zu ticks (%.1f s)", s.history(),
              static_cast<double>(s.history()) * s.info().period_s);
  legend_entry("set", kSetpointLine);
  legend_entry("measured", kMeasuredLine);
  if (s.truth()) {
    legend_entry("true", kTrueLine);
  }
  ImGui::NewLine();
  const float per_wheel = std::max(60.0F, (ImGui::GetContentRegionAvail().y - 8.0F) / 3.0F);
  const PlotSample& last = samples.back();
  for (std::size_t i = 0; i < 3; ++i) {
    ImGui::Text("wheel %zu: set %.2f, measured %.2f rad/s, PWM %.0f", i + 1,
                static_cast<double>(last.setpoint[i]), static_cast<double>(last.measured[i]),
                static_cast<double>(last.pwm[i]));
    draw_wheel_plot(s, i, per_wheel - ImGui::GetTextLineHeightWithSpacing() - 4.0F);
  }
}

}  // namespace

GLFWwindow* open_window(int width, int height) {
  glfwSetErrorCallback([](int code, const char* what) { std::fprintf(stderr, "omni-view: GLFW %d: %s\n", code, what); });
  if (glfwInit() == 0) {
    std::fprintf(stderr, "omni-view: no display (set DISPLAY, or run under xvfb-run)\n");
    return nullptr;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
  GLFWwindow* window = glfwCreateWindow(width, height, "omni-view", nullptr, nullptr);
  if (window == nullptr) {
    std::fprintf(stderr, "omni-view: cannot open an OpenGL 3 window\n");
    glfwTerminate();
    return nullptr;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 130");
  return window;
}

void close_window(GLFWwindow* window) {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
}

void begin_frame() {
  glfwPollEvents();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

std::array<int, 2> render_frame(GLFWwindow* window) {
  ImGui::Render();
  int fb_w = 0;
  int fb_h = 0;
  glfwGetFramebufferSize(window, &fb_w, &fb_h);
  glViewport(0, 0, fb_w, fb_h);
  glClearColor(0.09F, 0.10F, 0.12F, 1.0F);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  return {fb_w, fb_h};
}

void teleop_from_keys(GLFWwindow* window, TickSource& source, const PanelValues& values) {
  if (ImGui::GetIO().WantCaptureKeyboard) {
    return;
  }
  const auto key = [window](int k) { return glfwGetKey(window, k) == GLFW_PRESS ? 1.0 : 0.0; };
  const double v = values.teleop_speed_m_s;
  source.teleop(v * (key(GLFW_KEY_S) - key(GLFW_KEY_W)), v * (key(GLFW_KEY_D) - key(GLFW_KEY_A)),
                3.0 * v * (key(GLFW_KEY_Q) - key(GLFW_KEY_E)));
}

void update_projection(Projection& p, float view_w_px, const ViewState& state, PanelValues& values) {
  const ImGuiIO& io = ImGui::GetIO();
  p.region_x_px = 0.0;
  p.region_y_px = 0.0;
  p.region_w_px = view_w_px;
  p.region_h_px = io.DisplaySize.y;
  if (!io.WantCaptureMouse && io.MousePos.x < view_w_px) {
    if (io.MouseWheel != 0.0F) {
      p.zoom_about(std::pow(1.15, static_cast<double>(io.MouseWheel)), io.MousePos.x, io.MousePos.y);
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
      values.follow = false;
      p.centre_x_m -= static_cast<double>(io.MouseDelta.x) / p.pixels_per_m;
      p.centre_y_m += static_cast<double>(io.MouseDelta.y) / p.pixels_per_m;
    }
  }
  if (values.follow) {
    p.centre_x_m = state.robot_pose().x;
    p.centre_y_m = state.robot_pose().y;
  }
}

void follow_run(const ViewState& state, PanelValues& values) {
  if (values.shown_run == state.run().number) {
    return;
  }
  values.shown_run = state.run().number;
  values.kp = static_cast<float>(state.run().config.firmware.kp);
  values.ki = static_cast<float>(state.run().config.firmware.ki);
  values.period_ms = static_cast<int>(std::lround(state.info().period_s * 1000.0));
}

int draw_panel(float x_px, float width_px, TickSource& source, TeamView& team,
               PanelValues& v, ScenarioList* scenarios) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(x_px, 0));
  ImGui::SetNextWindowSize(ImVec2(width_px, io.DisplaySize.y));
  ImGui::Begin("omni-view", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (team.size() > 1) {  // which member the panel shows and the teleop drives
    std::vector<std::string> names;
    for (std::size_t i = 0; i < team.size(); ++i) {
      names.push_back(team.name(i));
    }
    std::vector<const char*> labels;
    for (const std::string& n : names) {
      labels.push_back(n.c_str());
    }
    int selected = static_cast<int>(team.selected());
    ImGui::SetNextItemWidth(width_px - 130.0F);
    if (ImGui::Combo("robot shown", &selected, labels.data(), static_cast<int>(labels.size()))) {
      team.select(static_cast<std::size_t>(selected));
    }
    const Rgb c = member_colour(team.selected());
    ImGui::SameLine();
    ImGui::ColorButton("##colour", ImVec4(c.r / 255.0F, c.g / 255.0F, c.b / 255.0F, 1.0F), ImGuiColorEditFlags_NoTooltip);
  }
  source.select_member(team.selected());
  const ViewState& state = team.shown();
  ImGui::TextWrapped("'%s' %s: %s", state.info().name.c_str(), state.run().origin.c_str(),
                     source.status().c_str());
  const Pose2 pose = state.robot_pose();
  ImGui::Text("pose %.3f m, %.3f m, %.1f deg (%s)", pose.x, pose.y, pose.theta * 180.0 / std::numbers::pi,
              state.truth() ? "true" : "odometry");
  const Pose2 odo = state.odometry_pose();
  ImGui::Text("odometry %.3f m, %.3f m, %.1f deg", odo.x, odo.y, odo.theta * 180.0 / std::numbers::pi);
  if (state.telemetry()) {
    ImGui::Text("battery %.2f V%s", state.telemetry()->battery_v,
                state.telemetry()->watchdog_tripped ? ", WATCHDOG" : "");
  }
  ImGui::Checkbox("follow the robot", &v.follow);
  ImGui::SameLine();
  ImGui::TextUnformatted("(drag to pan, wheel to zoom)");
  int run = -1;
  if (scenarios != nullptr && !scenarios->choices().empty()) {
    std::vector<const char*> labels;
    for (const ScenarioChoice& c : scenarios->choices()) {
      labels.push_back(c.label.c_str());
    }
    int selected = scenarios->selected();
    ImGui::SetNextItemWidth(width_px - 70.0F);
    if (ImGui::Combo("##scenario", &selected, labels.data(), static_cast<int>(labels.size()))) {
      scenarios->select(selected);
    }
    ImGui::SameLine();
    if (ImGui::Button("run") && scenarios->selected() >= 0) {
      run = scenarios->selected();
    }
  }
  if (source.can_pause()) {
    if (ImGui::Checkbox("pause", &v.paused)) {
      source.set_paused(v.paused);
    }
    ImGui::SameLine();
    if (ImGui::Button("step one tick")) {
      source.step_once();
    }
  }
  ImGui::Separator();
  if (state.run().config_known) {
    ImGui::TextUnformatted("PI gains (all wheels)");
  } else {
    ImGui::TextWrapped("%s", state.run().config_source.c_str());
  }
  bool gains = ImGui::SliderFloat("Kp", &v.kp, 0.0F, 1.0F, "%.3f");
  gains = ImGui::SliderFloat("Ki", &v.ki, 0.0F, 2.0F, "%.3f") || gains;
  if (gains) {
    source.set_gains(static_cast<double>(v.kp), static_cast<double>(v.ki));
  }
  if (ImGui::SliderInt("period ms", &v.period_ms, 1, 100)) {
    source.set_period(v.period_ms / 1000.0);
  }
  if (source.refused_settings() > 0) {
    ImGui::Text("settings refused: %lld", static_cast<long long>(source.refused_settings()));
  }
  ImGui::SliderFloat("teleop m/s", &v.teleop_speed_m_s, 0.05F, 1.2F, "%.2f");
  ImGui::TextUnformatted("teleop: W/S forward, A/D sideways, Q/E turn");
  ImGui::Separator();
  draw_wheel_plots(state);
  ImGui::End();
  return run;
}

bool write_screenshot(const std::string& path, int width, int height, const Projection& p,
                      const TeamView& team, const PanelValues& values, const nlohmann::json& extra) {
  const ViewState& s = team.shown();
  std::vector<unsigned char> pixels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
  std::vector<unsigned char> flipped(pixels.size());
  const auto row = static_cast<std::size_t>(width) * 3;
  for (std::size_t y = 0; y < static_cast<std::size_t>(height); ++y) {
    std::copy_n(pixels.begin() + static_cast<std::ptrdiff_t>(y * row), row,
                flipped.begin() + static_cast<std::ptrdiff_t>((static_cast<std::size_t>(height) - 1 - y) * row));
  }
  const std::string temp = path + ".tmp.png";
  if (stbi_write_png(temp.c_str(), width, height, 3, flipped.data(), static_cast<int>(row)) == 0) {
    return false;
  }
  std::filesystem::rename(temp, path);
  const Pose2 pose = s.robot_pose();
  const auto px = p.to_screen(pose.x, pose.y);
  nlohmann::json j = extra;
  j["width"] = width;
  j["height"] = height;
  j["ticks"] = s.ticks();
  j["robot_pose"] = {pose.x, pose.y, pose.theta};
  j["robot_pixel"] = {px[0], px[1]};
  const Rgb shown = team.size() > 1 ? member_colour(team.selected()) : kRobot;
  j["robot_colour"] = {shown.r, shown.g, shown.b};
  j["selected"] = team.selected();
  j["members"] = nlohmann::json::array();
  for (std::size_t i = 0; i < team.size(); ++i) {
    const ViewState& m = team.member(i);
    const Pose2 q = m.robot_pose();
    const auto qx = p.to_screen(q.x, q.y);
    const Rgb c = team.size() > 1 ? member_colour(i) : kRobot;
    j["members"].push_back({{"name", team.name(i)},
                            {"pose", {q.x, q.y, q.theta}},
                            {"pixel", {qx[0], qx[1]}},
                            {"colour", {c.r, c.g, c.b}},
                            {"ticks", m.ticks()},
                            {"truth_points", m.truth_trace().size()},
                            {"odometry_points", m.odometry_trace().size()}});
  }
  if (const auto& ball = team.ball()) {
    const auto bx = p.to_screen(ball->x_m, ball->y_m);
    j["ball"] = {{"position", {ball->x_m, ball->y_m}},
                 {"radius_m", ball->radius_m},
                 {"pixel", {bx[0], bx[1]}},
                 {"colour", {kBall.r, kBall.g, kBall.b}},
                 {"path_points", team.ball_trace().size()}};
  }
  j["wall_colour"] = {kWall.r, kWall.g, kWall.b};
  j["gains"] = {{"kp", values.kp}, {"ki", values.ki}, {"known", s.run().config_known}};
  j["projection"] = {{"centre_m", {p.centre_x_m, p.centre_y_m}},
                     {"pixels_per_m", p.pixels_per_m},
                     {"region_px", {p.region_x_px, p.region_y_px, p.region_w_px, p.region_h_px}}};
  bench::write_file_atomic(path + ".json", j.dump(2) + "\n");
  return true;
}

}  // namespace omni::view::app
