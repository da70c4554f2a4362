#include "omni/view/tick_source.hpp"

#include <array>
#include <cstddef>
#include <exception>
#include <iterator>
#include <utility>

#include "omni/bench/experiment.hpp"
#include "omni/firmware/messages.hpp"

namespace omni::view {
namespace {

// The points of the plan ahead of the robot that a motion tick carries for the view to draw.
constexpr std::size_t kPlanAheadPoints = 128;

}  // namespace

// The link the runner (or the teleop loop) drives: the robot's own, each tick shown, paced, paused
// and stepped by its owner.
class TickSource::PacedLink final : public link::RobotLink {
 public:
  PacedLink(TickSource& owner, ViewedRobot robot, const std::string& label)
      : owner_(owner), robot_(std::move(robot)) {
    run_ = owner_.begin_run(robot_, label);
    resets_ = robot_.controls.resets_followed ? robot_.controls.resets_followed() : 0;
  }
  [[nodiscard]] const link::RobotInfo& info() const override { return robot_.link->info(); }
  link::LinkStatus send(const link::Command& c) override { return robot_.link->send(c); }
  link::LinkStatus next(link::TickSample& t) override { return owner_.paced_next(robot_, run_, resets_, t); }
  bool set_gains(double kp, double ki) override { return robot_.link->set_gains(kp, ki); }
  bool set_pose(const Pose2& X_WB) override { return robot_.link->set_pose(X_WB); }
  bool send_waypoints(const std::vector<std::array<double, 2>>& xy) override { return robot_.link->send_waypoints(xy); }
  bool set_period(double period_s) override { return robot_.link->set_period(period_s); }
  bool set_conditions(const link::Conditions& c) override { return robot_.link->set_conditions(c); }
  [[nodiscard]] std::string why_lost() const override { return robot_.link->why_lost(); }
  [[nodiscard]] const ViewedRobot& robot() const noexcept { return robot_; }

 private:
  TickSource& owner_;
  ViewedRobot robot_;
  std::shared_ptr<const RunInfo> run_;
  std::int32_t resets_ = 0;
};

TickSource::TickSource(ViewedRobot robot, Options options)
    : options_(options), playback_(options.speed) {
  const std::string label = robot.command_from_start ? "teleop" : "watching";
  auto paced = std::make_unique<PacedLink>(*this, std::move(robot), label);
  worker_ = std::thread([this, p = std::move(paced)]() mutable { drive(std::move(p)); });
}

TickSource::~TickSource() { stop_worker(); }

void TickSource::stop_worker() {
  stop_ = true;
  wake_.notify_all();
  if (worker_.joinable()) {
    worker_.join();
  }
}

std::shared_ptr<const RunInfo> TickSource::begin_run(const ViewedRobot& robot, const std::string& label) {
  auto run = std::make_shared<RunInfo>();
  run->info = robot.link->info();
  run->origin = robot.origin;
  run->config = robot.config.config;
  run->config_known = robot.config.known;
  run->config_source = robot.config.source;
  run->label = label;
  self_paced_ = robot.self_paced;
  const std::lock_guard<std::mutex> lock(mutex_);
  run->number = ++runs_;
  run_ = run;
  activity_ = label;
  if (robot.self_paced) {
    playback_.set_paused(false);  // a robot that keeps its own time cannot be held
  }
  return run;
}

void TickSource::drive(std::unique_ptr<PacedLink> paced) {
  std::uint32_t sequence = 0;
  const bool command_from_start = paced->robot().command_from_start;
  const bool end_when_lost = paced->robot().end_when_lost;
  while (!stop_) {
    std::array<double, 3> twist{};
    bool send = command_from_start;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      twist = twist_;
      send = send || teleop_touched_;
    }
    if (send) {
      (void)paced->send(firmware::make_command(firmware::Mode::kBodyTwist, twist[0], twist[1],
                                               twist[2], ++sequence));
    }
    link::TickSample t;
    if (paced->next(t) == link::LinkStatus::kOk || stop_) {
      continue;
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    if (end_when_lost) {
      activity_ = "at the end of the recording";
      ended_ = true;
      return;
    }
    activity_ = "no telemetry";  // a robot on the bus that fell silent: go on waiting for it
  }
}

void TickSource::run(const bench::Scenario& scenario, ViewedRobotFactory factory, std::uint64_t seed,
                     std::optional<bench::MotionSetup> motion) {
  stop_worker();
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    scenario_driving_ = true;
    ended_ = false;
    activity_ = scenario.name + " (starting)";
  }
  stop_ = false;
  worker_ = std::thread([this, scenario, f = std::move(factory), seed, motion]() mutable {
    run_worker(std::move(scenario), std::move(f), seed, motion);
  });
}

void TickSource::run_worker(bench::Scenario scenario, ViewedRobotFactory factory, std::uint64_t seed,
                            std::optional<bench::MotionSetup> motion) {
  std::string outcome;
  try {
    const bench::LinkFactory make = [&](const bench::Case& c, std::uint64_t case_seed) {
      // A scenario without cases runs one the runner calls "default": the scenario's name says it.
      const std::string label = scenario.cases.empty() ? scenario.name : scenario.name + ": " + c.name;
      return std::unique_ptr<link::RobotLink>(new PacedLink(*this, factory(c, case_seed), label));
    };
    bench::ScenarioOptions options;
    options.cancel = &stop_;
    options.motion = motion;
    options.plan_ahead_points = kPlanAheadPoints;
    // The runner records a motion segment's reference just after the tick came: put it on that tick
    // while it waits to be taken.
    options.tick_callback_for = [this](const bench::Case&) {
      return bench::TickCallback([this](const bench::CaseRun&, const bench::TickRecord& rec) {
        if (!rec.motion) {
          return;
        }
        const std::lock_guard<std::mutex> lock(mutex_);
        for (auto it = ticks_.rbegin(); it != ticks_.rend(); ++it) {
          if (it->telemetry.sequence == rec.telemetry.sequence) {
            it->motion = rec.motion;
            break;
          }
        }
      });
    };
    const auto result = bench::run_scenario(scenario, make, seed, options);
    outcome = result.complete() ? " (done)" : " (stopped)";
  } catch (const std::exception& e) {  // a case the robot cannot take (a setting out of range)
    outcome = std::string(" (refused: ") + e.what() + ")";
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  activity_ = scenario.name + outcome;
  ended_ = true;
}

void TickSource::apply_settings(ViewedRobot& robot) {
  std::optional<std::pair<double, double>> gains;
  std::optional<double> period_s;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    gains.swap(gains_);
    period_s.swap(period_s_);
  }
  int refused = 0;
  if (gains && !(robot.controls.set_gains && robot.controls.set_gains(gains->first, gains->second))) {
    ++refused;
  }
  if (period_s && !(robot.controls.set_period && robot.controls.set_period(*period_s))) {
    ++refused;
  }
  if (refused > 0) {
    const std::lock_guard<std::mutex> lock(mutex_);
    refused_ += refused;
  }
}

link::LinkStatus TickSource::paced_next(ViewedRobot& robot, std::shared_ptr<const RunInfo>& run,
                                        std::int32_t& resets, link::TickSample& sample) {
  apply_settings(robot);
  {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [&] { return stop_ || robot.self_paced || playback_.may_advance(); });
    if (stop_) {
      return link::LinkStatus::kLost;
    }
  }
  const link::LinkStatus status = robot.link->next(sample);
  if (status != link::LinkStatus::kOk) {
    return status;
  }
  if (robot.controls.resets_followed) {
    if (const std::int32_t now = robot.controls.resets_followed(); now != resets) {
      resets = now;
      run = begin_run(robot, run->label);  // the robot starts afresh: a new run
    }
  }
  Tick tick{sample.telemetry, sample.truth, run};
  std::unique_lock<std::mutex> lock(mutex_);
  if (!robot.self_paced) {
    const auto due = playback_.on_tick(sample.utime_us, Playback::Clock::now());
    wake_.wait_until(lock, due, [this] { return stop_.load(); });
  }
  ticks_.push_back(std::move(tick));
  while (ticks_.size() > options_.max_pending) {
    ticks_.pop_front();
  }
  if (activity_ == "no telemetry") {
    activity_ = run->label;
  }
  return link::LinkStatus::kOk;
}

std::vector<Tick> TickSource::take() {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Tick> out(std::make_move_iterator(ticks_.begin()), std::make_move_iterator(ticks_.end()));
  ticks_.clear();
  return out;
}

std::shared_ptr<const RunInfo> TickSource::run_info() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return run_;
}

void TickSource::teleop(double vx_m_s, double vy_m_s, double omega_rad_s) {
  const std::lock_guard<std::mutex> lock(mutex_);
  twist_ = {vx_m_s, vy_m_s, omega_rad_s};
  teleop_touched_ = teleop_touched_ || vx_m_s != 0.0 || vy_m_s != 0.0 || omega_rad_s != 0.0;
}

void TickSource::set_gains(double kp, double ki) {
  const std::lock_guard<std::mutex> lock(mutex_);
  gains_ = std::pair{kp, ki};
}

void TickSource::set_period(double period_s) {
  const std::lock_guard<std::mutex> lock(mutex_);
  period_s_ = period_s;
}

void TickSource::set_paused(bool paused) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!self_paced_) {
    playback_.set_paused(paused);
  }
  wake_.notify_all();
}

void TickSource::step_once() {
  const std::lock_guard<std::mutex> lock(mutex_);
  playback_.step_once();
  wake_.notify_all();
}

void TickSource::set_speed(double speed) {
  const std::lock_guard<std::mutex> lock(mutex_);
  playback_.set_speed(speed);
  wake_.notify_all();
}

std::string TickSource::status() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::string text = activity_;
  if (text == "watching" && teleop_touched_) {
    text = "teleop";
  }
  return playback_.paused() && !ended_ ? text + ", paused" : text;
}

bool TickSource::ended() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return ended_;
}

std::int64_t TickSource::refused_settings() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return refused_;
}

}  // namespace omni::view
