#include "omni/view/tick_source.hpp"

#include <array>
#include <cstddef>
#include <exception>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>

#include "omni/bench/experiment.hpp"
#include "omni/bench/team.hpp"
#include "omni/firmware/messages.hpp"
#include "omni/plant/sim_world.hpp"
#include "omni/rig/rig.hpp"
#include "omni/rig/team.hpp"

namespace omni::view {
namespace {

// The points of the plan ahead of the robot that a motion tick carries for the view to draw.
constexpr std::size_t kPlanAheadPoints = 128;

}  // namespace

// The link the runner (or the teleop loop) drives: the robot's own, each tick shown, paced, paused
// and stepped by its owner; where it stands among the robots the source watches at once (place).
class TickSource::PacedLink final : public link::RobotLink {
 public:
  PacedLink(TickSource& owner, ViewedRobot robot, const std::string& label, Place place = {})
      : owner_(owner), robot_(std::move(robot)), place_(std::move(place)) {
    run_ = owner_.begin_run(robot_, label, place_);
    resets_ = robot_.controls.resets_followed ? robot_.controls.resets_followed() : 0;
  }
  [[nodiscard]] const link::RobotInfo& info() const override { return robot_.link->info(); }
  link::LinkStatus send(const link::Command& c) override { return robot_.link->send(c); }
  link::LinkStatus next(link::TickSample& t) override { return owner_.paced_next(*this, t); }
  bool set_gains(double kp, double ki) override { return robot_.link->set_gains(kp, ki); }
  bool set_pose(const Pose2& X_WB) override { return robot_.link->set_pose(X_WB); }
  bool send_waypoints(const std::vector<std::array<double, 2>>& xy) override { return robot_.link->send_waypoints(xy); }
  bool set_period(double period_s) override { return robot_.link->set_period(period_s); }
  bool set_conditions(const link::Conditions& c) override { return robot_.link->set_conditions(c); }
  [[nodiscard]] std::string why_lost() const override { return robot_.link->why_lost(); }
  [[nodiscard]] const ViewedRobot& robot() const noexcept { return robot_; }

 private:
  friend class TickSource;
  TickSource& owner_;
  ViewedRobot robot_;
  Place place_;
  std::shared_ptr<const RunInfo> run_;
  std::int32_t resets_ = 0;
};

TickSource::TickSource(ViewedRobot robot, Options options)
    : options_(options), playback_(options.speed) {
  const std::string label = robot.command_from_start ? "teleop" : "watching";
  auto paced = std::make_unique<PacedLink>(*this, std::move(robot), label);
  worker_ = std::thread([this, p = std::move(paced)]() mutable { drive(std::move(p)); });
}

TickSource::TickSource(std::vector<ViewedRobot> robots, Options options)
    : options_(options), playback_(options.speed) {
  if (robots.empty()) {
    throw std::invalid_argument("a tick source of no robots");
  }
  std::vector<std::unique_ptr<PacedLink>> paced;
  bool all_self_paced = true;
  std::optional<std::size_t> pacer;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    all_self_paced = all_self_paced && robots[i].self_paced;
    if (!pacer && !robots[i].self_paced) {
      pacer = i;
    }
  }
  std::uint32_t world = 0;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    world = ++worlds_;
  }
  for (std::size_t i = 0; i < robots.size(); ++i) {
    Place place;
    place.world = world;
    place.member = i;
    place.members = robots.size();
    place.name = robots[i].name;
    place.paces = pacer == i;
    place.decides_pace = false;
    paced.push_back(std::make_unique<PacedLink>(*this, std::move(robots[i]), "watching", place));
  }
  self_paced_ = all_self_paced;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    run_ = paced.front()->run_;
    activity_ = "watching " + std::to_string(paced.size()) + " robots";
  }
  worker_ = std::thread([this, p = std::move(paced)]() mutable { drive_all(std::move(p)); });
}

TickSource::~TickSource() { stop_worker(); }

void TickSource::stop_worker() {
  stop_ = true;
  wake_.notify_all();
  if (worker_.joinable()) {
    worker_.join();
  }
}

std::shared_ptr<const RunInfo> TickSource::begin_run(const ViewedRobot& robot, const std::string& label,
                                                     const Place& place) {
  auto run = std::make_shared<RunInfo>();
  run->info = robot.link->info();
  run->origin = robot.origin;
  run->config = robot.config.config;
  run->config_known = robot.config.known;
  run->config_source = robot.config.source;
  run->label = label;
  run->member = place.member;
  run->members = place.members;
  run->member_name = place.name;
  const std::lock_guard<std::mutex> lock(mutex_);
  run->number = ++runs_;
  run->world = place.world != 0 ? place.world : ++worlds_;
  if (!place.decides_pace) {  // one of several watched at once: the source as a whole is as it was
    return run;
  }
  self_paced_ = robot.self_paced;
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

void TickSource::drive_all(std::vector<std::unique_ptr<PacedLink>> paced) {
  std::vector<std::uint32_t> sequences(paced.size(), 0);
  while (!stop_) {
    for (std::size_t i = 0; i < paced.size() && !stop_; ++i) {
      std::array<double, 3> twist{};
      bool send = false;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        twist = twist_;
        send = teleop_touched_ && std::min(member_, paced.size() - 1) == i;
      }
      PacedLink& p = *paced[i];
      if (send) {  // the selected robot only, from the first teleop on
        (void)p.send(firmware::make_command(firmware::Mode::kBodyTwist, twist[0], twist[1], twist[2],
                                            ++sequences[i]));
      }
      link::TickSample t;
      if (p.next(t) == link::LinkStatus::kOk || stop_) {
        continue;
      }
      const std::lock_guard<std::mutex> lock(mutex_);
      activity_ = "no telemetry from '" + p.place_.name + "'";  // go on waiting for it, and the others
    }
  }
}

void TickSource::run(const bench::Scenario& scenario, ViewedRobotFactory factory, std::uint64_t seed,
                     std::optional<bench::MotionSetup> motion) {
  stop_worker();
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    scenario_driving_ = true;
    ended_ = false;
    result_.reset();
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
    auto result = bench::run_scenario(scenario, make, seed, options);
    outcome = result.complete() ? " (done)" : " (stopped)";
    const std::lock_guard<std::mutex> lock(mutex_);
    result_ = std::move(result);
  } catch (const std::exception& e) {  // a case the robot cannot take (a setting out of range)
    outcome = std::string(" (refused: ") + e.what() + ")";
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  activity_ = scenario.name + outcome;
  ended_ = true;
}

// A team member's link as the runner drives it: the rig world's own, each tick it takes handed to
// the team to show.
class TickSource::MemberLink final : public link::RobotLink {
 public:
  MemberLink(PacedTeam& team, std::size_t member, std::shared_ptr<link::RobotLink> link)
      : team_(team), member_(member), link_(std::move(link)) {}
  [[nodiscard]] const link::RobotInfo& info() const override { return link_->info(); }
  link::LinkStatus send(const link::Command& c) override { return link_->send(c); }
  link::LinkStatus next(link::TickSample& t) override;
  [[nodiscard]] link::TickGate* tick_gate() noexcept override { return link_->tick_gate(); }
  bool set_gains(double kp, double ki) override { return link_->set_gains(kp, ki); }
  bool set_pose(const Pose2& X_WB) override { return link_->set_pose(X_WB); }
  bool send_waypoints(const std::vector<std::array<double, 2>>& xy) override { return link_->send_waypoints(xy); }
  bool set_period(double period_s) override { return link_->set_period(period_s); }
  bool set_conditions(const link::Conditions& c) override { return link_->set_conditions(c); }
  [[nodiscard]] std::string why_lost() const override { return link_->why_lost(); }
  [[nodiscard]] std::optional<link::TickSample> current() const override { return link_->current(); }
  [[nodiscard]] std::vector<std::pair<std::string, double>> measurements() const override {
    return link_->measurements();
  }

 private:
  PacedTeam& team_;
  std::size_t member_;
  std::shared_ptr<link::RobotLink> link_;
};

// The rig's team world (rig::make_team_world) as the view steps it: every physics step waits while
// paused, a step that made a tick is shown when its robot time is due (Playback), and the ticks of
// members no run takes (a case that ended, a world standing for teleop) are taken here. It keeps
// every member's link, so the robots stay in the world after run_team lets its links go.
class TickSource::PacedTeam final : public bench::TeamWorld {
 public:
  PacedTeam(TickSource& owner, const ViewedTeam& team) : owner_(owner), team_(team) {
    world_ = rig::make_team_world(team.robots, team.ball, [this](const plant::SimWorld& w) {
      if (!w.balls().empty()) {
        const plant::Ball& b = *w.balls().front();
        ball_ = BallSample{b.x_m(), b.y_m(), b.config().radius_m};
      }
    });
    const std::lock_guard<std::mutex> lock(owner_.mutex_);
    world_number_ = ++owner_.worlds_;
  }

  std::unique_ptr<link::RobotLink> make_link(std::size_t member, const bench::Case& c,
                                             std::uint64_t seed) override {
    std::shared_ptr<link::RobotLink> link = world_->make_link(member, c, seed);
    if (members_.size() <= member) {
      members_.resize(member + 1);
    }
    Member& m = members_[member];
    m.link = link;
    m.controls.set_gains = [l = link.get()](double kp, double ki) { return l->set_gains(kp, ki); };
    m.controls.set_period = [l = link.get()](double period_s) { return l->set_period(period_s); };
    auto run = std::make_shared<RunInfo>();
    run->info = link->info();
    run->origin = "in process, in " + team_.scenario.name + "'s world";
    run->config = rig::case_robot(team_.robots.at(member), c, seed);
    run->config_known = true;
    run->config_source = team_.source;
    run->label = team_.scenario.name + ": " + c.name;
    run->world = world_number_;
    run->member = member;
    run->members = team_.members.size();
    run->member_name = c.name;
    {
      const std::lock_guard<std::mutex> lock(owner_.mutex_);
      run->number = ++owner_.runs_;
      if (member == 0) {
        owner_.run_ = run;
      }
    }
    m.run = std::move(run);
    return std::make_unique<MemberLink>(*this, member, std::move(link));
  }

  void step() override {
    if (!owner_.stop_ && !members_.empty()) {
      std::size_t selected = 0;
      {
        const std::lock_guard<std::mutex> lock(owner_.mutex_);
        selected = std::min(owner_.member_, members_.size() - 1);
      }
      owner_.apply_settings(members_[selected].controls);
      std::unique_lock<std::mutex> lock(owner_.mutex_);
      owner_.wake_.wait(lock, [this] { return owner_.stop_ || owner_.playback_.may_advance(); });
    }
    world_->step();
    for (std::size_t i = 0; i < members_.size(); ++i) {  // the ticks no run waited for
      if (!members_[i].link) {
        continue;
      }
      const link::TickGate* gate = members_[i].link->tick_gate();
      if (gate != nullptr && gate->ready) {
        link::TickSample t;
        if (members_[i].link->next(t) == link::LinkStatus::kOk) {
          stage(i, t);
          if (standing_) {
            command(i);
          }
        }
      }
    }
    if (staged_.empty()) {
      return;
    }
    std::unique_lock<std::mutex> lock(owner_.mutex_);
    if (!owner_.stop_) {
      const auto due = owner_.playback_.on_tick(staged_utime_us_, Playback::Clock::now());
      owner_.wake_.wait_until(lock, due, [this] { return owner_.stop_.load(); });
    }
    for (Tick& t : staged_) {
      t.ball = ball_;
      owner_.ticks_.push_back(std::move(t));
    }
    while (owner_.ticks_.size() > owner_.options_.max_pending) {
      owner_.ticks_.pop_front();
    }
    staged_.clear();
  }

  [[nodiscard]] bench::Metrics metrics() const override { return world_->metrics(); }

  // A tick member took: shown after the step that made it.
  void stage(std::size_t member, const link::TickSample& t) {
    staged_utime_us_ = t.utime_us;
    staged_.push_back(Tick{t.telemetry, t.truth, members_.at(member).run});
  }

  // The runner's record of a motion segment's reference for a tick of member's (just taken).
  void add_motion(const std::string& member_name, const bench::TickRecord& rec) {
    for (auto it = staged_.rbegin(); it != staged_.rend(); ++it) {
      if (it->run->member_name == member_name && it->telemetry.sequence == rec.telemetry.sequence) {
        it->motion = rec.motion;
        return;
      }
    }
  }

  // From now on every member's tick is taken here and answered with its next command: teleop for
  // the selected member, stop for the others.
  void stand() {
    standing_ = true;
    for (std::size_t i = 0; i < members_.size(); ++i) {
      command(i);
    }
  }

 private:
  struct Member {
    std::shared_ptr<link::RobotLink> link;
    Controls controls;
    std::shared_ptr<const RunInfo> run;
    std::uint32_t sequence = 0;
  };

  void command(std::size_t i) {
    std::array<double, 3> twist{};
    std::size_t selected = 0;
    {
      const std::lock_guard<std::mutex> lock(owner_.mutex_);
      twist = owner_.twist_;
      selected = std::min(owner_.member_, members_.size() - 1);
    }
    Member& m = members_[i];
    if (!m.link) {
      return;
    }
    (void)m.link->send(i == selected ? firmware::make_command(firmware::Mode::kBodyTwist, twist[0], twist[1],
                                                              twist[2], ++m.sequence)
                                     : firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, ++m.sequence));
  }

  TickSource& owner_;
  const ViewedTeam& team_;
  std::unique_ptr<bench::TeamWorld> world_;
  std::uint32_t world_number_ = 0;
  std::vector<Member> members_;
  std::vector<Tick> staged_;
  std::uint64_t staged_utime_us_ = 0;
  std::optional<BallSample> ball_;
  bool standing_ = false;
};

link::LinkStatus TickSource::MemberLink::next(link::TickSample& t) {
  const link::LinkStatus status = link_->next(t);
  if (status == link::LinkStatus::kOk) {
    team_.stage(member_, t);
  }
  return status;
}

void TickSource::run_team(ViewedTeam team) { start_team(std::move(team), true); }

void TickSource::stand_team(ViewedTeam team) { start_team(std::move(team), false); }

void TickSource::start_team(ViewedTeam team, bool run) {
  if (team.members.empty() || team.robots.size() != team.members.size() || team.seeds.size() != team.members.size()) {
    throw std::invalid_argument("a team for the view: its members, robots and seeds must be as many, and some");
  }
  stop_worker();
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    scenario_driving_ = run;
    ended_ = false;
    result_.reset();
    activity_ = team.scenario.name + (run ? " (starting)" : ": teleop");
  }
  self_paced_ = false;
  stop_ = false;
  worker_ = std::thread([this, t = std::move(team), run]() mutable { team_worker(std::move(t), run); });
}

void TickSource::team_worker(ViewedTeam team, bool run) {
  std::optional<PacedTeam> world;
  try {
    world.emplace(*this, team);
    if (run) {
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        activity_ = team.scenario.name + " (running)";
      }
      bench::ScenarioOptions options;
      options.cancel = &stop_;
      options.motion = team.motion;
      options.plan_ahead_points = kPlanAheadPoints;
      options.tick_callback_for = [&world](const bench::Case& c) {
        return bench::TickCallback([&world, name = c.name](const bench::CaseRun&, const bench::TickRecord& rec) {
          if (rec.motion) {
            world->add_motion(name, rec);
          }
        });
      };
      auto result = bench::run_team(team.scenario, team.members, team.seeds, *world, team.seed, options);
      const std::lock_guard<std::mutex> lock(mutex_);
      activity_ = team.scenario.name + (result.complete() ? " (done)" : " (stopped)") + ": teleop";
      scenario_driving_ = false;
      result_ = std::move(result);
    } else {
      for (std::size_t i = 0; i < team.members.size(); ++i) {
        (void)world->make_link(i, team.members[i], team.seeds[i]);  // the world keeps the robot
      }
    }
  } catch (const std::exception& e) {  // a member the world refuses, a case setting out of range
    const std::lock_guard<std::mutex> lock(mutex_);
    activity_ = team.scenario.name + " (refused: " + e.what() + ")";
    ended_ = true;
    return;
  }
  world->stand();
  while (!stop_) {
    world->step();
  }
}

void TickSource::apply_settings(const Controls& controls) {
  std::optional<std::pair<double, double>> gains;
  std::optional<double> period_s;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    gains.swap(gains_);
    period_s.swap(period_s_);
  }
  int refused = 0;
  if (gains && !(controls.set_gains && controls.set_gains(gains->first, gains->second))) {
    ++refused;
  }
  if (period_s && !(controls.set_period && controls.set_period(*period_s))) {
    ++refused;
  }
  if (refused > 0) {
    const std::lock_guard<std::mutex> lock(mutex_);
    refused_ += refused;
  }
}

link::LinkStatus TickSource::paced_next(PacedLink& paced, link::TickSample& sample) {
  ViewedRobot& robot = paced.robot_;
  const Place& place = paced.place_;
  bool selected = true;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    selected = std::min(member_, place.members - 1) == place.member;
  }
  if (selected) {
    apply_settings(robot.controls);
  }
  // Of several robots watched at once, the one that paces waits while paused; the others follow it.
  const bool holds = !robot.self_paced && place.paces;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [&] { return stop_ || !holds || playback_.may_advance(); });
    if (stop_) {
      return link::LinkStatus::kLost;
    }
  }
  const link::LinkStatus status = robot.link->next(sample);
  if (status != link::LinkStatus::kOk) {
    return status;
  }
  if (robot.controls.resets_followed) {
    if (const std::int32_t now = robot.controls.resets_followed(); now != paced.resets_) {
      paced.resets_ = now;
      paced.run_ = begin_run(robot, paced.run_->label, place);  // the robot starts afresh: a new run
    }
  }
  Tick tick{sample.telemetry, sample.truth, paced.run_};
  if (robot.ball) {
    tick.ball = robot.ball();  // a member of a team's world on the bus
  }
  std::unique_lock<std::mutex> lock(mutex_);
  if (holds) {
    const auto due = playback_.on_tick(sample.utime_us, Playback::Clock::now());
    wake_.wait_until(lock, due, [this] { return stop_.load(); });
  }
  ticks_.push_back(std::move(tick));
  while (ticks_.size() > options_.max_pending) {
    ticks_.pop_front();
  }
  if (activity_.rfind("no telemetry", 0) == 0) {
    activity_ = place.members > 1 ? "watching " + std::to_string(place.members) + " robots" : paced.run_->label;
  }
  return link::LinkStatus::kOk;
}

std::vector<Tick> TickSource::take() {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Tick> out(std::make_move_iterator(ticks_.begin()), std::make_move_iterator(ticks_.end()));
  ticks_.clear();
  return out;
}

void TickSource::select_member(std::size_t member) {
  const std::lock_guard<std::mutex> lock(mutex_);
  member_ = member;
}

std::optional<bench::ScenarioResult> TickSource::result() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return result_;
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
