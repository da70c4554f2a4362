// omni-view: a live top-down view of any robot (the built-in simulator, a robot on the LCM bus,
// or an LCM log), with plots of its wheels, gain tuning and keyboard teleop. Dear ImGui on GLFW
// and OpenGL 3. docs/viewer.md.

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <stb/stb_image_write.h>

#include "../cli_checks.hpp"
#include "omni/bench/experiment.hpp"
#include "omni/bench/run_output.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/log_replay.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/params_t.hpp"
#include "omni/plant/sim_robot.hpp"
#include "omni/step_request_t.hpp"
#include "omni/view/view_model.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using omni::view::Rgb;

constexpr int kExitBadUsage = 2;
constexpr float kPanelWidth = 380.0F;

ImU32 colour(Rgb c, int alpha = 255) { return IM_COL32(c.r, c.g, c.b, alpha); }

struct Tick {
  omni::link::Telemetry telemetry;
  std::optional<omni::link::TruthSample> truth;
};

// What every source hands the window: ticks as they happen, and the controls it obeys.
class Source {
 public:
  virtual ~Source() = default;
  [[nodiscard]] virtual const omni::link::RobotInfo& info() const = 0;
  /// The ticks since the last call.
  virtual std::vector<Tick> take() = 0;
  /// Body twist teleop (m/s, m/s, rad/s); ignored while a scenario drives.
  virtual void teleop(double vx, double vy, double omega) = 0;
  virtual void set_gains(double kp, double ki) = 0;
  /// A new firmware period, s (in [0.0005, 1]); ignored where it cannot be changed.
  virtual void set_period(double period_s) = 0;
  virtual void set_paused(bool paused) { (void)paused; }
  virtual void step_once() {}
  [[nodiscard]] virtual bool can_pause() const { return false; }
  [[nodiscard]] virtual std::string status() const = 0;
};

// The in-process simulator, on a worker thread paced by the wall clock (x speed): teleop, or a
// scenario run through the bench's own runner.
class SimSource final : public Source {
 public:
  SimSource(omni::plant::RobotConfig config, double speed)
      : config_(std::move(config)), speed_(speed), info_(omni::link::robot_info(config_)) {
    worker_ = std::thread([this] { teleop_loop(); });
  }
  ~SimSource() override { stop_worker(); }

  [[nodiscard]] const omni::link::RobotInfo& info() const override { return info_; }

  std::vector<Tick> take() override {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Tick> out(ticks_.begin(), ticks_.end());
    ticks_.clear();
    return out;
  }
  void teleop(double vx, double vy, double omega) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    twist_ = {vx, vy, omega};
  }
  void set_gains(double kp, double ki) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    gains_ = std::pair{kp, ki};
  }
  void set_period(double period_s) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    period_ = period_s;
  }
  void set_paused(bool paused) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    paused_ = paused;
    wake_.notify_all();
  }
  void step_once() override {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++steps_allowed_;
    wake_.notify_all();
  }
  [[nodiscard]] bool can_pause() const override { return true; }
  [[nodiscard]] std::string status() const override {
    const std::lock_guard<std::mutex> lock(mutex_);
    return scenario_name_.empty() ? "simulator, teleop" : "simulator, " + scenario_name_ + status_;
  }

  /// Runs a scenario in place of the teleop, on a robot of its own; when it ends, its robot stays
  /// where it stopped (the teleop does not come back: that would be another robot).
  void run(const omni::bench::Scenario& scenario) {
    stop_worker();
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      scenario_name_ = scenario.name;
      status_.clear();
    }
    stop_ = false;
    worker_ = std::thread([this, scenario] {
      const auto factory = [this](const omni::bench::Case& c, std::uint64_t seed) {
        return std::unique_ptr<omni::link::RobotLink>(
            new TapLink(*this, omni::config::robot_for_case(config_, c, seed)));
      };
      const auto result = omni::bench::run_scenario(scenario, factory, scenario.seed, {}, &stop_);
      // The robot stays where the scenario left it, for the user to look at.
      const std::lock_guard<std::mutex> lock(mutex_);
      status_ = result.complete() ? " (done)" : " (stopped)";
    });
  }

 private:
  // The runner's link: the simulator, with each tick shown, paced, paused and stepped.
  class TapLink final : public omni::link::RobotLink {
   public:
    TapLink(SimSource& owner, const omni::plant::RobotConfig& config) : owner_(owner), sim_(config) {}
    [[nodiscard]] const omni::link::RobotInfo& info() const override { return sim_.info(); }
    omni::link::LinkStatus send(const omni::link::Command& c) override { return sim_.send(c); }
    omni::link::LinkStatus next(omni::link::Telemetry& t) override {
      owner_.before_tick(sim_);
      const auto status = sim_.next(t);
      owner_.after_tick(t, sim_.ground_truth(), sim_.info().period_s);
      return status;
    }
    [[nodiscard]] std::uint64_t time_us() const override { return sim_.time_us(); }
    [[nodiscard]] std::optional<omni::link::TruthSample> ground_truth() const override {
      return sim_.ground_truth();
    }
    bool set_conditions(const omni::link::Conditions& c) override { return sim_.set_conditions(c); }

   private:
    SimSource& owner_;
    omni::link::SimLink sim_;
  };

  void stop_worker() {
    stop_ = true;
    wake_.notify_all();
    if (worker_.joinable()) {
      worker_.join();
    }
  }

  // Waits for the tick's wall-clock time (or a step while paused), applies new gains.
  void before_tick(omni::link::SimLink& sim) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (gains_) {
      (void)sim.robot().set_gains(gains_->first, gains_->second);
      gains_.reset();
    }
    if (period_) {
      (void)sim.set_period(*period_);  // a period that is no whole number of physics steps is refused
      period_.reset();
    }
    wake_.wait(lock, [this] { return stop_ || !paused_ || steps_allowed_ > 0; });
    if (paused_ && steps_allowed_ > 0) {
      --steps_allowed_;
      return;
    }
    const auto due = start_ + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(sim_time_s_ / speed_));
    if (due > Clock::now() + std::chrono::seconds(1)) {
      start_ = Clock::now();  // resumed after a pause: the clock starts again
      sim_time_s_ = 0.0;
    }
    wake_.wait_until(lock, due, [this] { return stop_.load(); });
  }
  void after_tick(const omni::link::Telemetry& t, std::optional<omni::link::TruthSample> truth,
                  double period_s) {
    const std::lock_guard<std::mutex> lock(mutex_);
    sim_time_s_ += period_s;
    ticks_.push_back({t, std::move(truth)});
    if (ticks_.size() > 100000) {
      ticks_.pop_front();  // nobody is drawing: keep the newest
    }
  }

  void teleop_loop() {
    omni::link::SimLink sim(config_);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      start_ = Clock::now();
      sim_time_s_ = 0.0;
    }
    std::uint32_t sequence = 0;
    while (!stop_) {
      std::array<double, 3> twist{};
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        twist = twist_;
      }
      (void)sim.send(omni::firmware::make_command(omni::firmware::Mode::kBodyTwist, twist[0],
                                                  twist[1], twist[2], ++sequence));
      before_tick(sim);
      if (stop_) {
        break;
      }
      omni::link::Telemetry t;
      (void)sim.next(t);
      after_tick(t, sim.ground_truth(), sim.info().period_s);
    }
  }

  omni::plant::RobotConfig config_;
  double speed_;
  omni::link::RobotInfo info_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Tick> ticks_;
  std::array<double, 3> twist_{};
  std::optional<std::pair<double, double>> gains_;
  std::optional<double> period_;
  bool paused_ = false;
  int steps_allowed_ = 0;
  Clock::time_point start_ = Clock::now();
  double sim_time_s_ = 0.0;
  std::atomic<bool> stop_{false};
  std::string scenario_name_;
  std::string status_;
  std::thread worker_;
};

// Any robot on the bus: its telemetry and ground truth as they come; teleop and gains go out as
// command_t and params_t, as omni-bench sends them.
class LcmSource final : public Source {
 public:
  LcmSource(const std::string& url, const std::string& name, double timeout_s)
      : bus_(url), channels_(omni::link::channels_for(name)) {
    if (!bus_.good()) {
      throw std::invalid_argument("--lcm-url " + url + ": cannot open this LCM provider");
    }
    bus_.subscribe(channels_.telemetry, &LcmSource::on_telemetry, this);
    bus_.subscribe(channels_.ground_truth, &LcmSource::on_truth, this);
    bus_.subscribe(channels_.status, &LcmSource::on_status, this);
    omni::params_t hello{};
    hello.sequence = 1;
    bus_.publish(channels_.params, &hello);  // every robot answers with its status
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(timeout_s));
    while (!have_status_ && Clock::now() < deadline) {
      (void)bus_.handleTimeout(20);
    }
    if (!have_status_) {
      throw std::runtime_error("no robot answered on " + channels_.status);
    }
  }
  [[nodiscard]] const omni::link::RobotInfo& info() const override { return info_; }
  std::vector<Tick> take() override {
    if (lockstep_ && !paused_) {
      const double due = std::chrono::duration<double>(Clock::now() - start_).count() * speed_ /
                         info_.period_s;
      const auto behind = static_cast<std::int64_t>(due) - (requested_ - requested_at_start_);
      if (behind > 0) {
        request(static_cast<std::int32_t>(std::min<std::int64_t>(behind, 100)));
      }
    }
    while (bus_.handleTimeout(0) > 0) {
    }
    if (pending_) {  // the last tick's ground truth may still be on its way
      ticks_.push_back(std::move(*pending_));
      pending_.reset();
    }
    std::vector<Tick> out;
    out.swap(ticks_);
    if (teleop_on_) {
      const omni::command_t m = omni::link::encode_command(
          omni::firmware::make_command(omni::firmware::Mode::kBodyTwist, twist_[0], twist_[1],
                                       twist_[2], ++sequence_),
          0);
      bus_.publish(channels_.command, &m);
    }
    return out;
  }
  void teleop(double vx, double vy, double omega) override {
    twist_ = {vx, vy, omega};
    teleop_on_ = teleop_on_ || vx != 0.0 || vy != 0.0 || omega != 0.0;
  }
  void set_gains(double kp, double ki) override {
    omni::params_t m{};
    m.sequence = ++params_sequence_;
    m.set_gains = true;
    m.kp = kp;
    m.ki = ki;
    bus_.publish(channels_.params, &m);
  }
  void set_period(double period_s) override {
    omni::params_t m{};
    m.sequence = ++params_sequence_;
    m.set_period = true;
    m.period_s = period_s;
    bus_.publish(channels_.params, &m);
  }
  // A lockstep robot advances only when asked: the view asks, at the wall clock's pace (x speed),
  // unless paused; "step" asks for one tick.
  void set_paused(bool paused) override {
    paused_ = paused;
    if (!paused) {
      start_ = Clock::now();
      requested_at_start_ = requested_;
    }
  }
  void step_once() override { request(1); }
  [[nodiscard]] bool can_pause() const override { return lockstep_; }
  [[nodiscard]] std::string status() const override {
    return "on the bus: " + info_.name + (info_.simulated ? " (simulated)" : "") +
           (lockstep_ ? ", lockstep" : "") + (teleop_on_ ? ", teleop" : ", watching");
  }
  void set_speed(double speed) { speed_ = speed; }

 private:
  void request(std::int32_t ticks) {
    omni::step_request_t m{};
    m.sequence = ++step_sequence_;
    m.ticks = ticks;
    bus_.publish(channels_.step, &m);
    requested_ += ticks;
  }

  void on_telemetry(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    omni::telemetry_t m{};
    if (omni::link::decode_bytes(rbuf->data, rbuf->data_size, m)) {
      if (pending_) {
        ticks_.push_back(std::move(*pending_));
      }
      pending_ = Tick{omni::link::decode_telemetry(m), std::nullopt};
      pending_sequence_ = m.sequence;
    }
  }
  void on_truth(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    omni::ground_truth_t m{};
    if (omni::link::decode_bytes(rbuf->data, rbuf->data_size, m) && pending_ &&
        m.sequence == pending_sequence_) {
      pending_->truth = omni::link::decode_ground_truth(m);
      ticks_.push_back(std::move(*pending_));
      pending_.reset();
    }
  }
  void on_status(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    omni::status_t m{};
    if (omni::link::decode_bytes(rbuf->data, rbuf->data_size, m)) {
      info_ = omni::link::decode_info(m);
      lockstep_ = m.lockstep;
      have_status_ = true;
    }
  }

  lcm::LCM bus_;
  omni::link::Channels channels_;
  omni::link::RobotInfo info_;
  bool have_status_ = false;
  std::vector<Tick> ticks_;
  std::optional<Tick> pending_;
  std::int32_t pending_sequence_ = 0;
  std::array<double, 3> twist_{};
  bool teleop_on_ = false;
  std::uint32_t sequence_ = 0;
  std::int32_t params_sequence_ = 1;
  bool lockstep_ = false;  // the robot advances only on step requests
  bool paused_ = false;
  double speed_ = 1.0;
  Clock::time_point start_ = Clock::now();
  std::int64_t requested_ = 0;
  std::int64_t requested_at_start_ = 0;
  std::int32_t step_sequence_ = 0;
};

// A recording, played at the wall clock's pace (x speed).
class LogSource final : public Source {
 public:
  LogSource(const std::string& path, const std::string& name, double speed)
      : log_(path, name), speed_(speed) {}
  [[nodiscard]] const omni::link::RobotInfo& info() const override { return log_.info(); }
  std::vector<Tick> take() override {
    std::vector<Tick> out;
    out.swap(pending_);
    const double now_s = std::chrono::duration<double>(Clock::now() - start_).count() * speed_;
    while (!paused_ && played_s_ <= now_s) {
      omni::link::Telemetry t;
      if (log_.next(t) != omni::link::LinkStatus::kOk) {
        done_ = true;
        break;
      }
      out.push_back({t, log_.ground_truth()});
      played_s_ += log_.info().period_s;
    }
    return out;
  }
  void teleop(double, double, double) override {}
  void set_gains(double, double) override {}
  void set_period(double) override {}
  void set_paused(bool paused) override {
    paused_ = paused;
    if (!paused) {
      start_ = Clock::now() - std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(played_s_ / speed_));
    }
  }
  void step_once() override {
    omni::link::Telemetry t;
    if (paused_ && log_.next(t) == omni::link::LinkStatus::kOk) {
      pending_.push_back({t, log_.ground_truth()});
      played_s_ += log_.info().period_s;
    }
  }
  [[nodiscard]] bool can_pause() const override { return true; }
  [[nodiscard]] std::string status() const override {
    return std::string("log, ") + (done_ ? "at its end" : paused_ ? "paused" : "playing");
  }

 private:
  omni::link::LogReplayLink log_;
  double speed_;
  Clock::time_point start_ = Clock::now();
  double played_s_ = 0.0;
  bool paused_ = false;
  bool done_ = false;
  std::vector<Tick> pending_;
};

// The floor, the traces and the robot, on the window's background.
void draw_floor(ImDrawList& dl, const omni::view::Projection& p, const omni::view::ViewState& s) {
  const ImVec2 lo(static_cast<float>(p.region_x_px), static_cast<float>(p.region_y_px));
  const ImVec2 hi(static_cast<float>(p.region_x_px + p.region_w_px),
                  static_cast<float>(p.region_y_px + p.region_h_px));
  dl.AddRectFilled(lo, hi, colour(omni::view::kBackground));
  // A 0.5 m grid.
  const auto a = p.to_floor(lo.x, hi.y);
  const auto b = p.to_floor(hi.x, lo.y);
  for (double x = std::floor(a[0] * 2.0) / 2.0; x <= b[0]; x += 0.5) {
    const auto s0 = p.to_screen(x, a[1]);
    dl.AddLine(ImVec2(static_cast<float>(s0[0]), lo.y), ImVec2(static_cast<float>(s0[0]), hi.y),
               colour(omni::view::kGrid));
  }
  for (double y = std::floor(a[1] * 2.0) / 2.0; y <= b[1]; y += 0.5) {
    const auto s0 = p.to_screen(a[0], y);
    dl.AddLine(ImVec2(lo.x, static_cast<float>(s0[1])), ImVec2(hi.x, static_cast<float>(s0[1])),
               colour(omni::view::kGrid));
  }
  const auto trace = [&dl, &p](const std::vector<omni::Pose2>& points, Rgb c) {
    std::vector<ImVec2> pts;
    pts.reserve(points.size());
    for (const omni::Pose2& q : points) {
      const auto sp = p.to_screen(q.x, q.y);
      pts.emplace_back(static_cast<float>(sp[0]), static_cast<float>(sp[1]));
    }
    if (pts.size() > 1) {
      dl.AddPolyline(pts.data(), static_cast<int>(pts.size()), colour(c), 0, 2.0F);
    }
  };
  trace(s.odometry_trace(), omni::view::kOdometryTrace);
  trace(s.truth_trace(), omni::view::kTruthTrace);

  // The robot: its body, a heading mark, and each wheel coloured by its PWM.
  const omni::Pose2 pose = s.robot_pose();
  const auto c = p.to_screen(pose.x, pose.y);
  const ImVec2 centre(static_cast<float>(c[0]), static_cast<float>(c[1]));
  const double base = s.info().geometry.base_radius_m;
  dl.AddCircleFilled(centre, static_cast<float>(base * 1.15 * p.pixels_per_m), colour(omni::view::kRobot), 48);
  const auto at = [&](double along, double across) {  // a body-frame point on the screen
    const double x = pose.x + std::cos(pose.theta) * along - std::sin(pose.theta) * across;
    const double y = pose.y + std::sin(pose.theta) * along + std::cos(pose.theta) * across;
    const auto q = p.to_screen(x, y);
    return ImVec2(static_cast<float>(q[0]), static_cast<float>(q[1]));
  };
  // "Forward" in the paper is -x of the body frame (docs/kinematics.md).
  dl.AddLine(at(-0.5 * base, 0.0), at(-1.1 * base, 0.0), IM_COL32(20, 20, 20, 255), 3.0F);
  const auto& telemetry = s.telemetry();
  const double r = s.info().geometry.wheel_radius_m;
  for (int i = 0; i < 3; ++i) {
    const double alpha = s.info().geometry.wheel_angles_rad[static_cast<std::size_t>(i)];
    const double cx = base * std::cos(alpha);
    const double cy = base * std::sin(alpha);
    // The wheel lies along its drive direction, (-sin a, cos a).
    const double dx = -std::sin(alpha) * r;
    const double dy = std::cos(alpha) * r;
    const Rgb wc = omni::view::pwm_colour(telemetry ? telemetry->pwm[i] : 0.0);
    dl.AddLine(at(cx - dx, cy - dy), at(cx + dx, cy + dy), colour(wc), 7.0F);
    // Slip (where simulated): a line along the drive direction, 0.3 m per m/s of slip.
    if (const auto& truth = s.truth()) {
      const double slip = truth->slip_m_s[static_cast<std::size_t>(i)] * 0.3 / r;
      if (std::abs(slip * r) > 0.002) {
        dl.AddLine(at(cx, cy), at(cx + dx * slip, cy + dy * slip), colour(omni::view::kSlip), 3.0F);
      }
    }
  }
}

void draw_plots(const omni::view::ViewState& s) {
  const auto& samples = s.plots();
  if (samples.empty()) {
    ImGui::TextUnformatted("no telemetry yet");
    return;
  }
  std::vector<float> buf(samples.size());
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto series = [&](auto member) {
      for (std::size_t j = 0; j < samples.size(); ++j) {
        buf[j] = (samples[j].*member)[k];
      }
    };
    float lo = 0.0F;
    float hi = 0.0F;
    for (const auto& x : samples) {
      lo = std::min({lo, x.setpoint[k], x.measured[k]});
      hi = std::max({hi, x.setpoint[k], x.measured[k]});
    }
    lo -= 1.0F;
    hi += 1.0F;
    char label[64];
    std::snprintf(label, sizeof label, "wheel %d set %.2f", i + 1, static_cast<double>(samples.back().setpoint[k]));
    series(&omni::view::PlotSample::setpoint);
    ImGui::PlotLines(label, buf.data(), static_cast<int>(buf.size()), 0, nullptr, lo, hi, ImVec2(0, 40));
    std::snprintf(label, sizeof label, "wheel %d measured %.2f", i + 1, static_cast<double>(samples.back().measured[k]));
    series(&omni::view::PlotSample::measured);
    ImGui::PlotLines(label, buf.data(), static_cast<int>(buf.size()), 0, nullptr, lo, hi, ImVec2(0, 40));
    std::snprintf(label, sizeof label, "wheel %d PWM %.0f", i + 1, static_cast<double>(samples.back().pwm[k]));
    series(&omni::view::PlotSample::pwm);
    ImGui::PlotLines(label, buf.data(), static_cast<int>(buf.size()), 0, nullptr, -255.0F, 255.0F, ImVec2(0, 40));
  }
}

// Reads the window's pixels and writes them as a PNG, with a JSON beside it (FILE.json) that says
// where the robot was and how the floor was projected, so that a test can check the drawing.
bool write_screenshot(const std::string& path, int width, int height, const omni::view::Projection& p,
                      const omni::view::ViewState& s) {
  std::vector<unsigned char> pixels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
  std::vector<unsigned char> flipped(pixels.size());
  const auto row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y) {
    std::copy_n(pixels.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * row), row,
                flipped.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(height - 1 - y) * row));
  }
  const std::string temp = path + ".tmp.png";
  if (stbi_write_png(temp.c_str(), width, height, 3, flipped.data(), static_cast<int>(row)) == 0) {
    return false;
  }
  fs::rename(temp, path);
  const omni::Pose2 pose = s.robot_pose();
  const auto px = p.to_screen(pose.x, pose.y);
  nlohmann::json j;
  j["width"] = width;
  j["height"] = height;
  j["ticks"] = s.ticks();
  j["robot_pose"] = {pose.x, pose.y, pose.theta};
  j["robot_pixel"] = {px[0], px[1]};
  j["robot_colour"] = {omni::view::kRobot.r, omni::view::kRobot.g, omni::view::kRobot.b};
  j["projection"] = {{"centre_m", {p.centre_x_m, p.centre_y_m}},
                     {"pixels_per_m", p.pixels_per_m},
                     {"region_px", {p.region_x_px, p.region_y_px, p.region_w_px, p.region_h_px}}};
  omni::bench::write_file_atomic(path + ".json", j.dump(2) + "\n");
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"omni-view: a live top-down view, plots, gain tuning and teleop for any robot"};
  bool sim = false;
  std::string link;
  std::string log_file;
  std::string name;
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  std::string robot_file;
  std::string scenario_arg;
  std::string screenshot;
  int frames = 0;
  double speed = 1.0;
  bool no_follow = false;
  int width = 1280;
  int height = 800;
  auto* sim_opt = app.add_flag("--sim", sim, "the built-in simulator (the default)");
  auto* link_opt = app.add_option("--link", link, "lcm: attach to a robot on the bus")
                       ->check(CLI::IsMember({"lcm"}));
  auto* log_opt = app.add_option("--log", log_file, "replay an LCM log")->check(CLI::ExistingFile);
  sim_opt->excludes(link_opt)->excludes(log_opt);
  link_opt->excludes(log_opt);
  app.add_option("--name", name, "with --link lcm or --log: the robot's name (channel prefix)");
  app.add_option("--lcm-url", url, "with --link lcm: the LCM provider")
      ->check(omni::apps::lcm_url())
      ->capture_default_str();
  app.add_option("--robot-config", robot_file, "with --sim: the robot file (default: robots/paper.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--scenario", scenario_arg, "with --sim: run this scenario at start");
  app.add_option("--speed", speed, "with --sim or --log: times real time")
      ->check(omni::apps::finite_in(0.01, 1000.0, "x"))
      ->capture_default_str();
  app.add_option("--screenshot", screenshot, "write the window as a PNG after --frames frames, and exit");
  app.add_option("--frames", frames, "with --screenshot: frames to draw first")
      ->check(CLI::Range(1, 1000000));
  app.add_flag("--no-follow", no_follow, "keep the view on the origin instead of on the robot");
  app.add_option("--width", width, "window width, pixels")->check(CLI::Range(640, 8192))->capture_default_str();
  app.add_option("--height", height, "window height, pixels")->check(CLI::Range(480, 8192))->capture_default_str();
  try {
    app.parse(argc, argv);
    if (!screenshot.empty() && frames == 0) {
      throw CLI::ValidationError("--screenshot", "needs --frames N");
    }
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadUsage;
  }

  std::unique_ptr<Source> source;
  SimSource* sim_source = nullptr;
  int scenario_index = 0;
  std::vector<std::string> scenarios;
  try {
    if (link == "lcm") {
      auto s = std::make_unique<LcmSource>(url, name, 2.0);
      s->set_speed(speed);
      source = std::move(s);
    } else if (!log_file.empty()) {
      source = std::make_unique<LogSource>(log_file, name, speed);
    } else {
      const std::string path = robot_file.empty()
                                   ? omni::config::data_dir() + "/robots/paper.yaml"
                                   : robot_file;
      auto s = std::make_unique<SimSource>(omni::config::load_robot_config(path), speed);
      sim_source = s.get();
      source = std::move(s);
      scenarios = omni::config::shipped_scenarios();
      if (!scenario_arg.empty()) {
        const std::string stem = fs::path(scenario_arg).stem().string();
        for (std::size_t i = 0; i < scenarios.size(); ++i) {
          scenario_index = scenarios[i] == stem ? static_cast<int>(i) : scenario_index;
        }
        sim_source->run(omni::config::load_scenario(omni::config::resolve_scenario_path(scenario_arg)));
      }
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

  glfwSetErrorCallback([](int code, const char* what) { std::fprintf(stderr, "omni-view: GLFW %d: %s\n", code, what); });
  if (glfwInit() == 0) {
    std::fprintf(stderr, "omni-view: no display (set DISPLAY, or run under xvfb-run)\n");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
  GLFWwindow* window = glfwCreateWindow(width, height, "omni-view", nullptr, nullptr);
  if (window == nullptr) {
    std::fprintf(stderr, "omni-view: cannot open an OpenGL 3 window\n");
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 130");

  auto state_ptr = std::make_unique<omni::view::ViewState>(source->info());
  omni::view::Projection projection;
  bool follow = !no_follow;
  bool paused = false;
  float kp = 0.1F;
  float ki = 0.3F;
  int period_ms = static_cast<int>(std::lround(source->info().period_s * 1000.0));
  float teleop_speed = 0.5F;
  int frame = 0;
  int exit_code = 0;
  while (glfwWindowShouldClose(window) == 0) {
    glfwPollEvents();
    omni::view::ViewState& state = *state_ptr;
    for (const Tick& t : source->take()) {
      state.on_tick(t.telemetry, t.truth);
    }
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const ImGuiIO& io = ImGui::GetIO();
    const float view_w = io.DisplaySize.x - kPanelWidth;

    // Keyboard teleop (W/S forward and back along the paper's forward, A/D sideways, Q/E turn).
    if (!io.WantCaptureKeyboard) {
      const auto key = [window](int k) { return glfwGetKey(window, k) == GLFW_PRESS ? 1.0 : 0.0; };
      const double v = teleop_speed;
      source->teleop(v * (key(GLFW_KEY_S) - key(GLFW_KEY_W)), v * (key(GLFW_KEY_D) - key(GLFW_KEY_A)),
                     3.0 * v * (key(GLFW_KEY_Q) - key(GLFW_KEY_E)));
    }
    // Pan (drag) and zoom (wheel) over the floor.
    projection.region_x_px = 0.0;
    projection.region_y_px = 0.0;
    projection.region_w_px = view_w;
    projection.region_h_px = io.DisplaySize.y;
    if (!io.WantCaptureMouse && io.MousePos.x < view_w) {
      if (io.MouseWheel != 0.0F) {
        projection.zoom_about(std::pow(1.15, static_cast<double>(io.MouseWheel)), io.MousePos.x, io.MousePos.y);
      }
      if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
        follow = false;
        projection.centre_x_m -= static_cast<double>(io.MouseDelta.x) / projection.pixels_per_m;
        projection.centre_y_m += static_cast<double>(io.MouseDelta.y) / projection.pixels_per_m;
      }
    }
    if (follow) {
      const omni::Pose2 pose = state.robot_pose();
      projection.centre_x_m = pose.x;
      projection.centre_y_m = pose.y;
    }
    draw_floor(*ImGui::GetBackgroundDrawList(), projection, state);

    ImGui::SetNextWindowPos(ImVec2(view_w, 0));
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth, io.DisplaySize.y));
    ImGui::Begin("omni-view", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    ImGui::TextUnformatted(source->status().c_str());
    const omni::Pose2 pose = state.robot_pose();
    ImGui::Text("pose %.3f m, %.3f m, %.1f deg (%s)", pose.x, pose.y, pose.theta * 180.0 / std::numbers::pi,
                state.truth() ? "true" : "odometry");
    const omni::Pose2 odo = state.odometry_pose();
    ImGui::Text("odometry %.3f m, %.3f m, %.1f deg", odo.x, odo.y, odo.theta * 180.0 / std::numbers::pi);
    if (state.telemetry()) {
      ImGui::Text("battery %.2f V%s", state.telemetry()->battery_v,
                  state.telemetry()->watchdog_tripped ? ", WATCHDOG" : "");
    }
    ImGui::Checkbox("follow the robot", &follow);
    ImGui::SameLine();
    ImGui::TextUnformatted("(drag to pan, wheel to zoom)");
    if (sim_source != nullptr) {
      ImGui::Separator();
      ImGui::TextUnformatted("scenario");
      std::vector<const char*> names;
      for (const std::string& n : scenarios) {
        names.push_back(n.c_str());
      }
      if (!names.empty()) {
        ImGui::Combo("##scenario", &scenario_index, names.data(), static_cast<int>(names.size()));
        ImGui::SameLine();
        if (ImGui::Button("run")) {
          try {
            sim_source->run(omni::config::load_scenario(
                omni::config::resolve_scenario_path(scenarios[static_cast<std::size_t>(scenario_index)])));
            state_ptr = std::make_unique<omni::view::ViewState>(source->info());
          } catch (const std::exception& e) {
            std::fprintf(stderr, "omni-view: %s\n", e.what());
          }
        }
      }
    }
    if (source->can_pause()) {
      if (ImGui::Checkbox("pause", &paused)) {
        source->set_paused(paused);
      }
      ImGui::SameLine();
      if (ImGui::Button("step one tick")) {
        source->step_once();
      }
    }
    ImGui::Separator();
      ImGui::TextUnformatted("PI gains (all wheels)");
    bool gains = ImGui::SliderFloat("Kp", &kp, 0.0F, 1.0F, "%.3f");
    gains = ImGui::SliderFloat("Ki", &ki, 0.0F, 2.0F, "%.3f") || gains;
    if (gains) {
      source->set_gains(static_cast<double>(kp), static_cast<double>(ki));
    }
    ImGui::Separator();
    ImGui::TextUnformatted("firmware period");
    if (ImGui::SliderInt("ms", &period_ms, 1, 100)) {
      source->set_period(period_ms / 1000.0);
    }
    ImGui::Separator();
      ImGui::TextUnformatted("teleop: W/S forward, A/D sideways, Q/E turn");
    ImGui::SliderFloat("speed m/s", &teleop_speed, 0.05F, 1.2F, "%.2f");
    ImGui::Separator();
      ImGui::TextUnformatted("wheels");
    draw_plots(*state_ptr);
    ImGui::End();

    ImGui::Render();
    int fb_w = 0;
    int fb_h = 0;
    glfwGetFramebufferSize(window, &fb_w, &fb_h);
    glViewport(0, 0, fb_w, fb_h);
    glClearColor(0.09F, 0.10F, 0.12F, 1.0F);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    ++frame;
    if (!screenshot.empty() && frame >= frames) {
      if (!write_screenshot(screenshot, fb_w, fb_h, projection, *state_ptr)) {
        std::fprintf(stderr, "omni-view: cannot write %s\n", screenshot.c_str());
        exit_code = 1;
      }
      break;
    }
    glfwSwapBuffers(window);
  }
  source.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return exit_code;
}
