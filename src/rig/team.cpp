#include "omni/rig/team.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <coroutine>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include <lcm/lcm-cpp.hpp>

#include "omni/config/robot_file.hpp"
#include "omni/link/lcm_bus.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/lcm_link.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/plant/sim_world.hpp"
#include "omni/plant/team_tally.hpp"
#include "omni/rig/rig.hpp"
#include "omni/world_step_t.hpp"
#include "omni/world_t.hpp"

namespace omni::rig {
namespace {

// What a team's world tallied, however it was stepped (in process or on the bus).
struct TeamFigures {
  std::size_t robots = 0;
  double least_separation_m = 0.0;
  int robot_contacts = 0;
  double robot_contact_time_s = 0.0;
  double max_impulse_n_s = 0.0;
  std::optional<double> ball_distance_m;  // where there is a ball
  int ball_kicks = 0;
  double ball_x_m = 0.0;                  // where it is now
  double ball_y_m = 0.0;
  std::vector<int> ball_touches;          // by member
};

// The team's case's metrics, each member's touches under its case's name.
bench::Metrics team_metrics(const TeamFigures& f, const std::vector<std::string>& names) {
  bench::Metrics m;
  if (f.robots > 1) {
    m.set("least_separation_m", f.least_separation_m);
  } else {
    m.set_missing("least_separation_m", "a team of one robot");
  }
  m.set("robot_contacts.count", static_cast<double>(f.robot_contacts));
  m.set("robot_contacts.time_s", f.robot_contact_time_s);
  m.set("robot_contacts.max_impulse_n_s", f.max_impulse_n_s);
  if (f.ball_distance_m) {
    m.set("ball.distance_m", *f.ball_distance_m);
    int touches = 0;  // every robot's, each counted as its own (two at once are two)
    for (std::size_t i = 0; i < names.size(); ++i) {
      const int t = i < f.ball_touches.size() ? f.ball_touches[i] : 0;
      m.set("ball.touches." + names[i], static_cast<double>(t));
      touches += t;
    }
    m.set("ball.touches", static_cast<double>(touches));
    m.set("ball.kicks", static_cast<double>(f.ball_kicks));
    m.set("ball.end.x_m", f.ball_x_m);
    m.set("ball.end.y_m", f.ball_y_m);
  }
  return m;
}

class SimTeam final : public bench::TeamWorld {
 public:
  SimTeam(std::vector<plant::RobotConfig> members, const std::optional<BallPlacement>& ball, TeamStepWatch watch)
      : members_(std::move(members)), watch_(std::move(watch)) {
    if (members_.empty()) {
      throw std::invalid_argument("a team: no members");
    }
    plant::check_team(members_);
    const plant::RobotConfig& first = members_.front();
    world_ = plant::SimWorld::team(first.arena, first.sim.physics_dt_s);
    ball_ = ball;
  }

  std::unique_ptr<link::RobotLink> make_link(std::size_t member, const bench::Case& c, std::uint64_t seed) override {
    auto link = std::make_unique<link::SimLink>(case_robot(members_.at(member), c, seed), *world_);
    names_.resize(std::max(names_.size(), member + 1));
    names_[member] = c.name;
    if (ball_ && world_->balls().empty() && world_->robots().size() == members_.size()) {
      (void)world_->add_ball(ball_->ball, ball_->x_m, ball_->y_m);  // once every robot is in
    }
    return link;
  }

  void step() override {
    world_->step();
    tally_.observe(*world_);
    if (watch_) {
      watch_(*world_);
    }
  }

  [[nodiscard]] bench::Metrics metrics() const override {
    TeamFigures f;
    f.robots = world_->robots().size();
    f.least_separation_m = tally_.least_separation_m();
    f.robot_contacts = tally_.robot_contacts();
    f.robot_contact_time_s = tally_.robot_contact_time_s();
    f.max_impulse_n_s = tally_.max_impulse_n_s();
    if (!world_->balls().empty()) {
      const plant::Ball& ball = *world_->balls().front();
      f.ball_distance_m = ball.distance_m();
      f.ball_kicks = ball.kicks();
      f.ball_x_m = ball.x_m();
      f.ball_y_m = ball.y_m();
    }
    for (std::size_t i = 0; i < names_.size(); ++i) {
      f.ball_touches.push_back(tally_.ball_touches(i));
    }
    return team_metrics(f, names_);
  }

 private:
  std::vector<plant::RobotConfig> members_;
  std::optional<BallPlacement> ball_;
  TeamStepWatch watch_;
  std::unique_ptr<plant::SimWorld> world_;
  plant::TeamTally tally_;
  std::vector<std::string> names_;  // each member's case name, by member
};

// A team's world on the bus (omni-sim --world): each member an LcmLink on its own channels that its
// world's steps tick (LcmLink::Options::world_member), the world stepped with world_step_t and its
// figures read from the world_t that answers.
class LcmTeam final : public bench::TeamWorld {
 public:
  LcmTeam(lcm::LCM& bus, LcmTeamSpec spec)
      : bus_(bus), spec_(std::move(spec)), channels_(link::world_channels_for(spec_.world)), subscriptions_(bus) {
    if (spec_.members.empty() || spec_.members.size() != spec_.robots.size() ||
        spec_.members.size() != spec_.robot_files.size()) {
      throw std::invalid_argument("a team's world on the bus: members, robots and robot files do not match");
    }
    links_.assign(spec_.members.size(), nullptr);
    names_.assign(spec_.members.size(), std::string());
    subscriptions_.add(channels_.world, &LcmTeam::on_world, this);
  }

  std::unique_ptr<link::RobotLink> make_link(std::size_t member, const bench::Case& c, std::uint64_t seed) override {
    const plant::RobotConfig& base = spec_.robots.at(member);
    link::LcmLink::Options o{link::member_channel_name(spec_.world, spec_.members[member]), spec_.lockstep,
                             spec_.timeout_s, setup_for_case(c, seed, base), 0};
    o.world_member = true;
    auto lcm_link = std::make_unique<link::LcmLink>(bus_, o);
    if (!lcm_link->reset_applied()) {
      throw std::runtime_error("team member " + std::to_string(member + 1) + " (" + spec_.members[member] +
                               ") on " + o.name + "/: its world did not take its reset (a member joins the "
                               "world in member order, after member 1's reset began a new one: is another "
                               "bench resetting this world?)");
    }
    const plant::RobotConfig ran = case_robot(base, c, seed);
    link::RobotInfo want = link::robot_info(ran);
    want.config_yaml = config::to_yaml(ran);
    refuse_another_robot(want, lcm_link->info(), spec_.robot_files[member]);
    client_ = lcm_link->client();
    links_[member] = lcm_link.get();
    names_[member] = c.name;
    return lcm_link;
  }

  void step() override {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(spec_.timeout_s));
    const std::int32_t last = answered_;
    if (spec_.lockstep) {
      omni::world_step_t request{};
      request.utime = link::wall_utime();
      request.client = client_;
      request.sequence = ++sequence_;
      request.max_steps = link::kMaxWorldSteps;
      bus_.publish(channels_.step, &request);
    }
    const auto arrived = [&] { return spec_.lockstep ? answered_ == sequence_ : answered_ != last; };
    std::string lost;
    while (!arrived() && lost.empty()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        lost = "the team's world on " + channels_.world + " did not answer within " +
               std::to_string(spec_.timeout_s).substr(0, 4) + " s (--link-timeout): is omni-sim --world still running?";
      } else {
        (void)bus_.handleTimeout(static_cast<int>(left.count()));
      }
    }
    if (lost.empty() && !last_.complete) {
      lost = "the team's world on " + channels_.world + " is not complete: a member's reset did not reach it (is "
             "another bench resetting this world?)";
    }
    if (!lost.empty()) {  // every member's run ends, each with what it has (a stop, INCOMPLETE)
      for (link::LcmLink* l : links_) {
        if (l != nullptr) {
          l->mark_lost(lost);
        }
      }
      std::fill(last_.ticked.begin(), last_.ticked.end(), std::int8_t{1});
      last_.ticked.resize(links_.size(), 1);
    }
    // Each member that ticked takes its tick, in member order, as the world's on_tick calls in process.
    for (std::size_t i = 0; i < links_.size() && i < last_.ticked.size(); ++i) {
      if (last_.ticked[i] != 0 && links_[i] != nullptr) {
        link::TickGate& gate = *links_[i]->tick_gate();
        gate.ready = true;
        if (const std::coroutine_handle<> waiting = std::exchange(gate.waiting, nullptr)) {
          waiting.resume();
        }
      }
    }
  }

  [[nodiscard]] bench::Metrics metrics() const override {
    TeamFigures f;
    f.robots = static_cast<std::size_t>(last_.members);
    f.least_separation_m = last_.least_separation_m;
    f.robot_contacts = last_.robot_contacts;
    f.robot_contact_time_s = last_.robot_contact_time_s;
    f.max_impulse_n_s = last_.max_impulse_n_s;
    if (last_.ball) {
      f.ball_distance_m = last_.ball_distance_m;
      f.ball_kicks = last_.ball_kicks;
      f.ball_x_m = last_.ball_x_m;
      f.ball_y_m = last_.ball_y_m;
    }
    f.ball_touches.assign(last_.ball_touches.begin(), last_.ball_touches.end());
    return team_metrics(f, names_);
  }

 private:
  void on_world(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
    omni::world_t m{};
    if (!link::decode_bytes(rbuf->data, rbuf->data_size, m) || m.members != static_cast<std::int16_t>(links_.size())) {
      return;
    }
    // In lockstep the answer to this bench's request; in real time the world's word after a step
    // (not its once-a-second status, which repeats the last step's ticks: they were taken).
    if (spec_.lockstep ? (m.client == client_ && m.sequence == sequence_) : (m.client == 0 && m.steps_done > 0)) {
      last_ = std::move(m);
      answered_ = spec_.lockstep ? last_.sequence : answered_ + 1;
    }
  }

  lcm::LCM& bus_;
  LcmTeamSpec spec_;
  link::WorldChannels channels_;
  std::vector<link::LcmLink*> links_;  // each member's, owned by its run
  std::vector<std::string> names_;     // each member's case name
  std::int64_t client_ = 0;
  std::int32_t sequence_ = 0;
  std::int32_t answered_ = 0;
  omni::world_t last_{};
  link::Subscriptions subscriptions_;
};

}  // namespace

std::unique_ptr<bench::TeamWorld> make_lcm_team_world(lcm::LCM& bus, LcmTeamSpec spec) {
  return std::make_unique<LcmTeam>(bus, std::move(spec));
}

std::unique_ptr<bench::TeamWorld> make_team_world(std::vector<plant::RobotConfig> members,
                                                  std::optional<BallPlacement> ball, TeamStepWatch watch) {
  if (ball) {
    plant::validate(ball->ball);
  }
  return std::make_unique<SimTeam>(std::move(members), ball, std::move(watch));
}

}  // namespace omni::rig
