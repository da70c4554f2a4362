#include "omni/view/floor_draw.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace omni::view {
namespace {

void draw_arena(ImDrawList& dl, const Projection& p, const plant::ArenaConfig& arena) {
  for (const plant::StaticBox& box : arena.boxes) {
    const auto c = box_corners(box);
    dl.AddQuadFilled(on_screen(p, c[0][0], c[0][1]), on_screen(p, c[1][0], c[1][1]),
                     on_screen(p, c[2][0], c[2][1]), on_screen(p, c[3][0], c[3][1]), colour(kWall));
  }
  for (const plant::StaticCircle& post : arena.circles) {
    dl.AddCircleFilled(on_screen(p, post.x_m, post.y_m),
                       static_cast<float>(post.radius_m * p.pixels_per_m), colour(kWall), 48);
  }
}

// One Dear ImGui context is current at a time, process-wide: renders take turns.
std::mutex& imgui_lock() {
  static std::mutex lock;
  return lock;
}

struct Rgba {
  float r, g, b, a;
};

Rgba unpack(ImU32 c) {
  return {static_cast<float>((c >> IM_COL32_R_SHIFT) & 0xFF) / 255.0F,
          static_cast<float>((c >> IM_COL32_G_SHIFT) & 0xFF) / 255.0F,
          static_cast<float>((c >> IM_COL32_B_SHIFT) & 0xFF) / 255.0F,
          static_cast<float>((c >> IM_COL32_A_SHIFT) & 0xFF) / 255.0F};
}

// The font atlas as Dear ImGui bakes it (alpha only): what a vertex's UV samples, as the GPU
// would (nearest texel). Shapes sample its white texel; thick anti-aliased lines its line texels.
struct Atlas {
  const unsigned char* alpha = nullptr;
  int width = 0;
  int height = 0;
  [[nodiscard]] float at(float u, float v) const {
    const int x = std::clamp(static_cast<int>(u * static_cast<float>(width)), 0, width - 1);
    const int y = std::clamp(static_cast<int>(v * static_cast<float>(height)), 0, height - 1);
    return static_cast<float>(alpha[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                                    static_cast<std::size_t>(x)]) /
           255.0F;
  }
};

// One triangle of a draw list into the image (RGB floats), blended over it as Dear ImGui's
// OpenGL backend blends (source alpha, one minus source alpha), each pixel's centre sampled, the
// colour and UV interpolated across it.
void fill(std::vector<float>& image, int width, int height, const ImDrawVert& a, const ImDrawVert& b,
          const ImDrawVert& c, const ImVec4& clip, const Atlas& atlas) {
  const auto edge = [](const ImVec2& p, const ImVec2& q, float x, float y) {
    return (q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x);
  };
  const float area = edge(a.pos, b.pos, c.pos.x, c.pos.y);
  if (std::abs(area) < 1e-9F) {
    return;
  }
  const float x_lo = std::max({0.0F, clip.x, std::min({a.pos.x, b.pos.x, c.pos.x})});
  const float y_lo = std::max({0.0F, clip.y, std::min({a.pos.y, b.pos.y, c.pos.y})});
  const float x_hi = std::min({static_cast<float>(width), clip.z, std::max({a.pos.x, b.pos.x, c.pos.x})});
  const float y_hi = std::min({static_cast<float>(height), clip.w, std::max({a.pos.y, b.pos.y, c.pos.y})});
  const Rgba ca = unpack(a.col);
  const Rgba cb = unpack(b.col);
  const Rgba cc = unpack(c.col);
  for (int y = static_cast<int>(std::floor(y_lo)); y < static_cast<int>(std::ceil(y_hi)); ++y) {
    const float py = static_cast<float>(y) + 0.5F;
    for (int x = static_cast<int>(std::floor(x_lo)); x < static_cast<int>(std::ceil(x_hi)); ++x) {
      const float px = static_cast<float>(x) + 0.5F;
      const float wa = edge(b.pos, c.pos, px, py) / area;
      const float wb = edge(c.pos, a.pos, px, py) / area;
      const float wc = 1.0F - wa - wb;
      if (wa < 0.0F || wb < 0.0F || wc < 0.0F) {
        continue;
      }
      const float u = wa * a.uv.x + wb * b.uv.x + wc * c.uv.x;
      const float v = wa * a.uv.y + wb * b.uv.y + wc * c.uv.y;
      const float alpha = (wa * ca.a + wb * cb.a + wc * cc.a) * atlas.at(u, v);
      if (alpha <= 0.0F) {
        continue;
      }
      float* out = &image[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3];
      out[0] += (wa * ca.r + wb * cb.r + wc * cc.r - out[0]) * alpha;
      out[1] += (wa * ca.g + wb * cb.g + wc * cc.g - out[1]) * alpha;
      out[2] += (wa * ca.b + wb * cb.b + wc * cc.b - out[2]) * alpha;
    }
  }
}

}  // namespace

namespace {

// The floor's region: the background, a 0.5 m grid, the arena's walls and obstacles.
void draw_ground(ImDrawList& dl, const Projection& p, const plant::ArenaConfig& arena) {
  const ImVec2 lo(static_cast<float>(p.region_x_px), static_cast<float>(p.region_y_px));
  const ImVec2 hi(static_cast<float>(p.region_x_px + p.region_w_px),
                  static_cast<float>(p.region_y_px + p.region_h_px));
  dl.AddRectFilled(lo, hi, colour(kBackground));
  // A 0.5 m grid.
  const auto a = p.to_floor(lo.x, hi.y);
  const auto b = p.to_floor(hi.x, lo.y);
  for (double x = std::floor(a[0] * 2.0) / 2.0; x <= b[0]; x += 0.5) {
    const float sx = on_screen(p, x, a[1]).x;
    dl.AddLine(ImVec2(sx, lo.y), ImVec2(sx, hi.y), colour(kGrid));
  }
  for (double y = std::floor(a[1] * 2.0) / 2.0; y <= b[1]; y += 0.5) {
    const float sy = on_screen(p, a[0], y).y;
    dl.AddLine(ImVec2(lo.x, sy), ImVec2(hi.x, sy), colour(kGrid));
  }
  draw_arena(dl, p, arena);
}

// One robot's traces: its motion reference and plan, its odometry's path and its true path.
void draw_traces(ImDrawList& dl, const Projection& p, const ViewState& s) {
  const auto trace = [&dl, &p](const std::vector<Pose2>& points, Rgb c) {
    std::vector<ImVec2> pts;
    pts.reserve(points.size());
    for (const Pose2& q : points) {
      pts.push_back(on_screen(p, q.x, q.y));
    }
    if (pts.size() > 1) {
      dl.AddPolyline(pts.data(), static_cast<int>(pts.size()), colour(c), 0, 2.0F);
    }
  };
  trace(s.reference_trace(), kReference);
  if (s.plan_ahead() && s.plan_ahead()->size() > 1) {  // where the reference goes from here, thin
    std::vector<ImVec2> pts;
    pts.reserve(s.plan_ahead()->size());
    for (const auto& q : *s.plan_ahead()) {
      pts.push_back(on_screen(p, q[0], q[1]));
    }
    dl.AddPolyline(pts.data(), static_cast<int>(pts.size()), colour(kPlan), 0, 1.0F);
  }
  trace(s.odometry_trace(), kOdometryTrace);
  trace(s.truth_trace(), kTruthTrace);
  if (s.goal()) {  // a cross where the motion segment's reference ends
    const ImVec2 g = on_screen(p, s.goal()->x, s.goal()->y);
    dl.AddLine(ImVec2(g.x - 7, g.y - 7), ImVec2(g.x + 7, g.y + 7), colour(kReference), 2.0F);
    dl.AddLine(ImVec2(g.x - 7, g.y + 7), ImVec2(g.x + 7, g.y - 7), colour(kReference), 2.0F);
  }
  if (s.target()) {  // an intercept's ball
    dl.AddCircleFilled(on_screen(p, (*s.target())[0], (*s.target())[1]), 6.0F, colour(kTarget), 20);
  }
}

// The robot: its body in body_colour, a heading mark, and each wheel coloured by its PWM.
void draw_robot(ImDrawList& dl, const Projection& p, const ViewState& s, Rgb body_colour) {
  const Pose2 pose = s.robot_pose();
  const double base = s.info().geometry.base_radius_m;
  dl.AddCircleFilled(on_screen(p, pose.x, pose.y), static_cast<float>(base * 1.15 * p.pixels_per_m),
                     colour(body_colour), 48);
  const auto at = [&](double along, double across) {  // a body-frame point on the screen
    return on_screen(p, pose.x + std::cos(pose.theta) * along - std::sin(pose.theta) * across,
                     pose.y + std::sin(pose.theta) * along + std::cos(pose.theta) * across);
  };
  // "Forward" in the paper is -x of the body frame (docs/kinematics.md).
  dl.AddLine(at(-0.5 * base, 0.0), at(-1.1 * base, 0.0), IM_COL32(20, 20, 20, 255), 3.0F);
  const auto& telemetry = s.telemetry();
  const double r = s.info().geometry.wheel_radius_m;
  for (std::size_t i = 0; i < 3; ++i) {
    const double alpha = s.info().geometry.wheel_angles_rad[i];
    const double cx = base * std::cos(alpha);
    const double cy = base * std::sin(alpha);
    // The wheel lies along its drive direction, (-sin a, cos a).
    const double dx = -std::sin(alpha) * r;
    const double dy = std::cos(alpha) * r;
    const Rgb wc = pwm_colour(telemetry ? telemetry->pwm[i] : 0.0);
    dl.AddLine(at(cx - dx, cy - dy), at(cx + dx, cy + dy), colour(wc), 7.0F);
    // Slip (where simulated): a line along the drive direction, 0.3 m per m/s of slip.
    if (const auto& truth = s.truth()) {
      const double slip = truth->slip_m_s[i] * 0.3 / r;
      if (std::abs(slip * r) > 0.002) {
        dl.AddLine(at(cx, cy), at(cx + dx * slip, cy + dy * slip), colour(kSlip), 3.0F);
      }
    }
  }
}

}  // namespace

void draw_floor(ImDrawList& dl, const Projection& p, const ViewState& s) {
  draw_ground(dl, p, s.run().config.arena);
  draw_traces(dl, p, s);
  draw_robot(dl, p, s, kRobot);
}

void draw_floor(ImDrawList& dl, const Projection& p, const TeamView& team) {
  draw_ground(dl, p, team.shown().run().config.arena);  // a team shares one arena
  // A member not heard from yet (its world just began) is not drawn; a robot alone always is.
  const auto drawn = [&team](std::size_t i) { return team.size() == 1 || team.member(i).ticks() > 0; };
  for (std::size_t i = 0; i < team.size(); ++i) {
    if (drawn(i)) {
      draw_traces(dl, p, team.member(i));
    }
  }
  if (team.ball_trace().size() > 1) {
    std::vector<ImVec2> pts;
    pts.reserve(team.ball_trace().size());
    for (const FloorPoint& q : team.ball_trace()) {
      pts.push_back(on_screen(p, q[0], q[1]));
    }
    dl.AddPolyline(pts.data(), static_cast<int>(pts.size()), colour(kBall, 160), 0, 1.5F);
  }
  for (std::size_t i = 0; i < team.size(); ++i) {
    if (drawn(i)) {
      draw_robot(dl, p, team.member(i), member_colour(i));
    }
  }
  if (team.size() > 1) {  // each member's name above it, the selected one ringed
    for (std::size_t i = 0; i < team.size(); ++i) {
      if (!drawn(i)) {
        continue;
      }
      const ViewState& m = team.member(i);
      const Pose2 pose = m.robot_pose();
      const float body_px = static_cast<float>(m.info().geometry.base_radius_m * 1.15 * p.pixels_per_m);
      const ImVec2 c = on_screen(p, pose.x, pose.y);
      if (i == team.selected()) {
        dl.AddCircle(c, body_px + 4.0F, colour(kSelected), 48, 2.0F);
      }
      const std::string name = team.name(i);
      const ImVec2 size = ImGui::CalcTextSize(name.c_str());
      dl.AddText(ImVec2(c.x - size.x / 2.0F, c.y - body_px - 8.0F - size.y), colour(member_colour(i)), name.c_str());
    }
  }
  if (const auto& ball = team.ball()) {
    dl.AddCircleFilled(on_screen(p, ball->x_m, ball->y_m),
                       std::max(3.0F, static_cast<float>(ball->radius_m * p.pixels_per_m)), colour(kBall), 24);
  }
}

FloorImage::FloorImage(int width, int height) : width_(width), height_(height) {
  if (width < 16 || width > 4096 || height < 16 || height > 4096) {
    throw std::invalid_argument("an image of " + std::to_string(width) + " x " + std::to_string(height) +
                                " pixels: each side must be in [16, 4096]");
  }
  const std::lock_guard<std::mutex> lock(imgui_lock());
  ImGuiContext* before = ImGui::GetCurrentContext();
  context_ = ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  unsigned char* pixels = nullptr;
  int w = 0;
  int h = 0;
  io.Fonts->GetTexDataAsAlpha8(&pixels, &w, &h);  // bakes the atlas: its white and line texels
  ImGui::SetCurrentContext(before);
}

FloorImage::~FloorImage() {
  const std::lock_guard<std::mutex> lock(imgui_lock());
  ImGui::DestroyContext(context_);
}

std::vector<std::uint8_t> FloorImage::render(const ViewState& state, const Projection& p) {
  return render_with([&](ImDrawList& dl) { draw_floor(dl, p, state); });
}

std::vector<std::uint8_t> FloorImage::render(const TeamView& team, const Projection& p) {
  return render_with([&](ImDrawList& dl) { draw_floor(dl, p, team); });
}

std::vector<std::uint8_t> FloorImage::render_with(const std::function<void(ImDrawList&)>& draw) {
  const std::lock_guard<std::mutex> lock(imgui_lock());
  ImGuiContext* before = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width_), static_cast<float>(height_));
  io.DeltaTime = 1.0F / 30.0F;
  ImGui::NewFrame();
  draw(*ImGui::GetBackgroundDrawList());
  ImGui::Render();
  Atlas atlas;
  unsigned char* pixels = nullptr;
  io.Fonts->GetTexDataAsAlpha8(&pixels, &atlas.width, &atlas.height);
  atlas.alpha = pixels;
  std::vector<float> image(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3, 0.0F);
  const ImDrawData* data = ImGui::GetDrawData();
  for (int l = 0; l < data->CmdListsCount; ++l) {
    const ImDrawList* list = data->CmdLists[l];
    for (const ImDrawCmd& cmd : list->CmdBuffer) {
      if (cmd.UserCallback != nullptr) {
        continue;
      }
      for (unsigned int e = 0; e + 2 < cmd.ElemCount; e += 3) {
        const ImDrawIdx* idx = &list->IdxBuffer[static_cast<int>(cmd.IdxOffset + e)];
        fill(image, width_, height_, list->VtxBuffer[static_cast<int>(cmd.VtxOffset + idx[0])],
             list->VtxBuffer[static_cast<int>(cmd.VtxOffset + idx[1])],
             list->VtxBuffer[static_cast<int>(cmd.VtxOffset + idx[2])], cmd.ClipRect, atlas);
      }
    }
  }
  ImGui::SetCurrentContext(before);
  std::vector<std::uint8_t> rgb(image.size());
  std::transform(image.begin(), image.end(), rgb.begin(), [](float v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0F, 1.0F) * 255.0F));
  });
  return rgb;
}

}  // namespace omni::view
