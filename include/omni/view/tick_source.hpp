#pragma once
// The view's tick source: one worker thread that drives any robot behind RobotLink and hands the
// view its ticks as they come. It paces a robot that the view advances (the built-in simulator, a
// lockstep robot on the bus, a recording) at the wall clock's pace times a speed factor, following
// the robot's own clock (Playback), and pauses and steps it; a real-time robot keeps its own time.
// It drives the robot by teleop, or runs a scenario on it through the bench's runner
// (bench::run_scenario), each tick shown, paced and stepped the same way. Gains and period updates
// reach the robot between its ticks, from the worker: a link is only ever used by one thread.

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "omni/bench/motion_reference.hpp"
#include "omni/bench/scenario.hpp"
#include "omni/view/playback.hpp"
#include "omni/view/tick.hpp"
#include "omni/view/viewed_robot.hpp"

namespace omni::view {

class TickSource {
 public:
  /// How the source shows ticks.
  struct Options {
    double speed = 1.0;  ///< robot seconds per wall-clock second, (0, 1000]; not for self-paced robots
    /// Ticks kept for a view that does not take them (a window that stopped drawing): the oldest
    /// go first.
    std::size_t max_pending = 100000;
  };

  /// Starts driving robot by teleop (a zero twist until teleop() says otherwise) on a worker thread.
  /// @throws std::invalid_argument for a speed outside (0, 1000].
  TickSource(ViewedRobot robot, Options options);
  /// Stops the worker (a scenario in progress ends incomplete, its robot commanded to stop) and
  /// waits for it: at most one link timeout.
  ~TickSource();
  TickSource(const TickSource&) = delete;
  TickSource& operator=(const TickSource&) = delete;

  /// Runs scenario with seed in place of whatever runs now (the robot driven until now is let go):
  /// every case on a robot of its own from factory, through bench::run_scenario. When it ends, its
  /// last robot stays where it stopped and no more ticks come (the teleop does not come back: that
  /// would be another robot). motion: the robot's motion settings, for motion commands.
  void run(const bench::Scenario& scenario, ViewedRobotFactory factory, std::uint64_t seed,
           std::optional<bench::MotionSetup> motion = std::nullopt);

  /// The ticks since the last call, oldest first.
  [[nodiscard]] std::vector<Tick> take();
  /// The run of the robot the source drives now.
  [[nodiscard]] std::shared_ptr<const RunInfo> run_info() const;

  /// Teleop: a body twist (vx_B m/s, vy_B m/s, omega rad/s) sent with every tick, from the next on;
  /// ignored while a scenario drives.
  void teleop(double vx_m_s, double vy_m_s, double omega_rad_s);
  /// New PI gains, applied before the robot's next tick (Controls::set_gains).
  void set_gains(double kp, double ki);
  /// A new firmware period, s, applied before the robot's next tick (Controls::set_period).
  void set_period(double period_s);
  /// Pauses or resumes the robot (see Playback); ignored for a self-paced robot.
  void set_paused(bool paused);
  /// While paused: advances the robot by one tick.
  void step_once();
  /// A new speed factor from the next tick on. @throws std::invalid_argument outside (0, 1000].
  void set_speed(double speed);

  /// Whether the robot can be paused and stepped from here (not a self-paced one).
  [[nodiscard]] bool can_pause() const noexcept { return !self_paced_.load(); }
  /// What the source is doing, in words: "teleop", "watching", "fig9-forward: forward (running)",
  /// "fig9-forward (done)", "at the end of the recording", "no telemetry", ", paused".
  [[nodiscard]] std::string status() const;
  /// No more ticks will come: a recording at its end, a scenario that ended.
  [[nodiscard]] bool ended() const;
  /// Gain and period updates the robot refused (or could not take), so far.
  [[nodiscard]] std::int64_t refused_settings() const;

 private:
  class PacedLink;
  void drive(std::unique_ptr<PacedLink> paced);
  void run_worker(bench::Scenario scenario, ViewedRobotFactory factory, std::uint64_t seed,
                  std::optional<bench::MotionSetup> motion);
  std::shared_ptr<const RunInfo> begin_run(const ViewedRobot& robot, const std::string& label);
  // One tick of robot: applies pending settings, waits while paused, advances the link, waits for
  // the tick's time to show it, then queues it. kLost when the link is or stop_ was set.
  link::LinkStatus paced_next(ViewedRobot& robot, std::shared_ptr<const RunInfo>& run,
                              std::int32_t& resets, link::TickSample& sample);
  void apply_settings(ViewedRobot& robot);
  void stop_worker();

  Options options_;
  std::atomic<bool> self_paced_{false};  // of the robot driven now
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  Playback playback_;
  std::deque<Tick> ticks_;
  std::shared_ptr<const RunInfo> run_;
  std::uint32_t runs_ = 0;
  std::array<double, 3> twist_{};  // vx_B m/s, vy_B m/s, omega rad/s
  bool teleop_touched_ = false;
  bool scenario_driving_ = false;
  std::optional<std::pair<double, double>> gains_;
  std::optional<double> period_s_;
  std::int64_t refused_ = 0;
  std::string activity_;
  bool ended_ = false;
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

}  // namespace omni::view
