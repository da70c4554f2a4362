#pragma once
// The floor as omni-view draws it (the arena, the traces, the robot), on a Dear ImGui draw list,
// and the same drawing rendered without any display or GPU: FloorImage rasterises the draw lists
// on the CPU into an RGB image (what the Python module's render gives, docs/python.md). Needs Dear
// ImGui (Debian's libimgui-dev), nothing of GLFW or OpenGL.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <imgui.h>

#include "omni/view/view_model.hpp"

namespace omni::view {

/// A view colour as Dear ImGui's.
[[nodiscard]] inline ImU32 colour(Rgb c, int alpha = 255) { return IM_COL32(c.r, c.g, c.b, alpha); }

/// A floor point (m) on the screen.
[[nodiscard]] inline ImVec2 on_screen(const Projection& p, double x_m, double y_m) {
  const auto q = p.to_screen(x_m, y_m);
  return {static_cast<float>(q[0]), static_cast<float>(q[1])};
}

/// The floor, the arena's walls and obstacles, the traces and the robot, on dl in p's region.
void draw_floor(ImDrawList& dl, const Projection& p, const ViewState& state);
/// The same for a world of robots: every member's traces, then the ball's path (kBall), every
/// member's robot in its member_colour, the ball; in a team of more than one, each member's name
/// above it in its colour and a ring (kSelected) around the selected one. A member without a tick
/// yet is not drawn.
void draw_floor(ImDrawList& dl, const Projection& p, const TeamView& team);

/// The floor drawn by draw_floor into a width x height RGB image, rasterised on the CPU (a Dear
/// ImGui context of its own, used under a lock: any thread may render).
class FloorImage {
 public:
  /// @throws std::invalid_argument unless 16 <= width, height <= 4096.
  FloorImage(int width, int height);
  ~FloorImage();
  FloorImage(const FloorImage&) = delete;
  FloorImage& operator=(const FloorImage&) = delete;

  /// The state drawn with p (its region should be the image's), as rows of RGB bytes, top first.
  [[nodiscard]] std::vector<std::uint8_t> render(const ViewState& state, const Projection& p);
  /// The team drawn with p, as render's.
  [[nodiscard]] std::vector<std::uint8_t> render(const TeamView& team, const Projection& p);

  [[nodiscard]] int width() const noexcept { return width_; }
  [[nodiscard]] int height() const noexcept { return height_; }

 private:
  std::vector<std::uint8_t> render_with(const std::function<void(ImDrawList&)>& draw);
  int width_;
  int height_;
  ImGuiContext* context_ = nullptr;
};

}  // namespace omni::view
