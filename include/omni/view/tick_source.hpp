#pragma once
// The view's tick source: one worker thread that drives any robot behind RobotLink and hands the
// view its ticks as they come. It paces a robot that the view advances (the built-in simulator, a
// lockstep robot on the bus, a recording) at the wall clock's pace times a speed factor, following
// the robot's own clock (Playback), and pauses and steps it; a real-time robot keeps its own time.
// It drives the robot by teleop, or runs a scenario on it through the bench's runner
// (bench::run_scenario), each tick shown, paced and stepped the same way. Gains and period updates
// reach the robot between its ticks, from the worker: a link is only ever used by one thread.
// A team's scenario runs through bench::run_team in the rig's team world, paced by the world's
// steps; once it ends (or from the start, standing) the world stays for teleop of one member.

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
#include "omni/bench/experiment.hpp"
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
  /// Watches several robots at once (lcm_robots: each on the bus by its name), each a member of
  /// one world (RunInfo::world; member, members and member_name its place and ViewedRobot::name),
  /// driven round in turn on one worker: a lockstep one is stepped a tick per turn, the first of
  /// them paced, paused and stepped as one robot is and the others a tick each behind it; a
  /// real-time one's newest tick is taken in its turn. Teleop goes to the selected member
  /// (select_member) only, from the first non-zero teleop on; gains and period too.
  /// @throws std::invalid_argument for no robots or a speed outside (0, 1000].
  TickSource(std::vector<ViewedRobot> robots, Options options);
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

  /// Runs a team's scenario in place of whatever runs now: bench::run_team over the rig's team
  /// world (rig::make_team_world), as omni-bench run runs it, so with the same numbers. Each
  /// member's ticks are a run of its own in one world (RunInfo::world, member, members), each
  /// carrying the ball after the step that made it; the world is paced by its robots' time, paused
  /// and stepped a firmware tick at a time as one robot is. A member whose case ended first stays in
  /// the world, stopped, and its ticks still come. When the run ends the world stands as it is, for
  /// teleop (stand_team's).
  void run_team(ViewedTeam team);
  /// A team's world standing at its start, in place of whatever runs now: the members' robots (each
  /// its case's settings and seed) at their start poses and the ball. The selected member
  /// (select_member) is driven by teleop, a body twist every tick; every other member is sent
  /// firmware::Mode::kStop (no drive: it can be pushed). Robots collide and push the ball.
  void stand_team(ViewedTeam team);
  /// The team member that teleop, gains and period go to from its next tick on (0 for a robot
  /// alone; one past the team's last is the last).
  void select_member(std::size_t member);
  /// The result of the last scenario's run (a robot's or a team's) once it ended; empty before,
  /// and while one runs.
  [[nodiscard]] std::optional<bench::ScenarioResult> result() const;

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
  // Where a robot stands among the robots of its world: for one robot alone, a world of its own
  // per run (world 0), the source's pace and pause its own.
  struct Place {
    std::uint32_t world = 0;   // 0: a fresh one for each run
    std::size_t member = 0;
    std::size_t members = 1;
    std::string name;
    bool paces = true;         // its ticks pace the source (and it waits while paused)
    bool decides_pace = true;  // its run sets whether the source is self-paced, and its status
  };
  class PacedLink;
  class PacedTeam;
  class MemberLink;
  void drive(std::unique_ptr<PacedLink> paced);
  void drive_all(std::vector<std::unique_ptr<PacedLink>> paced);
  void team_worker(ViewedTeam team, bool run);
  void start_team(ViewedTeam team, bool run);
  void run_worker(bench::Scenario scenario, ViewedRobotFactory factory, std::uint64_t seed,
                  std::optional<bench::MotionSetup> motion);
  std::shared_ptr<const RunInfo> begin_run(const ViewedRobot& robot, const std::string& label, const Place& place);
  // One tick of robot: applies pending settings, waits while paused, advances the link, waits for
  // the tick's time to show it, then queues it. kLost when the link is or stop_ was set.
  link::LinkStatus paced_next(PacedLink& paced, link::TickSample& sample);
  void apply_settings(const Controls& controls);
  void stop_worker();

  Options options_;
  std::atomic<bool> self_paced_{false};  // of the robot driven now
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  Playback playback_;
  std::deque<Tick> ticks_;
  std::shared_ptr<const RunInfo> run_;
  std::uint32_t runs_ = 0;
  std::uint32_t worlds_ = 0;
  std::size_t member_ = 0;  // the team member teleop and settings go to
  std::optional<bench::ScenarioResult> result_;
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
