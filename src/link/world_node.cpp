#include "omni/link/world_node.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "omni/link/bus_wait.hpp"
#include "omni/link/pacer.hpp"
#include "omni/world_step_t.hpp"

namespace omni::link {

// One member on its own channels: a RobotServer over its robot in the world (a SimLink, whose tick
// gate the world's step opens). Between a rebuild and its join it has no robot.
class WorldNode::MemberNode final : private RobotBackend {
 public:
  MemberNode(WorldNode& world, std::size_t index, Member member)
      : world_(world),
        index_(index),
        member_(std::move(member)),
        running_(member_.robot),
        server_(world.bus_, *this,
                RobotServer::Options{member_channel_name(world.options_.name, member_.name), world.options_.lockstep,
                                     world.options_.source, true}) {}

  // Into the world as config (the world is empty of it).
  void join(const plant::RobotConfig& config) {
    link_.reset();
    running_ = config;
    config_yaml_ = world_.options_.describe_config ? world_.options_.describe_config(running_) : std::string();
    link_ = std::make_unique<SimLink>(running_, *world_.world_);
  }
  void leave() noexcept { link_.reset(); }

  // After a world step: publishes the tick it made, if any. True if it ticked.
  bool publish_if_ticked() {
    if (!link_ || !link_->tick_gate()->ready) {
      return false;
    }
    TickSample tick;
    (void)link_->next(tick);
    server_.publish_tick(tick.telemetry, static_cast<std::int64_t>(tick.utime_us), tick.truth);
    return true;
  }
  void publish_current() {
    if (const std::optional<TickSample> now = link_ ? link_->current() : std::nullopt) {
      server_.publish_tick(now->telemetry, static_cast<std::int64_t>(now->utime_us), now->truth);
    }
  }
  void publish_status() { server_.publish_status(utime()); }
  [[nodiscard]] const RobotServer& server() const noexcept { return server_; }
  [[nodiscard]] const plant::RobotConfig& base() const noexcept { return member_.robot; }
  [[nodiscard]] const std::string& name() const noexcept { return member_.name; }

 private:
  RobotInfo describe() const override {
    RobotInfo info = robot_info(running_);
    info.config_yaml = config_yaml_;
    if (!config_yaml_.empty()) {
      info.config_source = world_.options_.source + ": the simulated robot's resolved configuration";
    }
    info.world = world_.options_.name.empty() ? std::string(kUnnamedWorld) : world_.options_.name;
    return info;
  }
  void command(const Command& command) override {
    if (link_) {
      (void)link_->send(command);
    }
  }
  bool set_pose(const Pose2& X_WB) override { return link_ && link_->set_pose(X_WB); }
  bool set_waypoints(const std::vector<std::array<double, 2>>& xy) override {
    return link_ && link_->send_waypoints(xy);
  }
  bool set_gains(double kp, double ki) override { return link_ && link_->set_gains(kp, ki); }
  bool set_period(double period_s) override { return link_ && link_->set_period(period_s); }
  bool set_conditions(const Conditions& conditions) override {
    return link_ && link_->set_conditions(conditions);
  }
  bool reset(const RobotSetup& setup) override {
    // The robot a fresh in-process run would build (link::configured), joining the world in order.
    try {
      return world_.join(index_, configured(member_.robot, setup));
    } catch (const std::exception&) {
      return false;  // out of range: the member goes on as it was
    }
  }
  void started() override { publish_current(); }
  void step_tick() override {}  // never called: a member's own step requests are dropped
  std::int64_t utime() const override { return link_ ? static_cast<std::int64_t>(link_->time_us()) : 0; }

  WorldNode& world_;
  std::size_t index_;
  Member member_;
  plant::RobotConfig running_;
  std::string config_yaml_;
  std::unique_ptr<SimLink> link_;
  RobotServer server_;
};

WorldNode::WorldNode(lcm::LCM& bus, std::vector<Member> members, Options options)
    : bus_(bus), options_(std::move(options)), channels_(world_channels_for(options_.name)), subscriptions_(bus) {
  if (members.empty()) {
    throw std::invalid_argument("a team's world: no members");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (!names.insert(members[i].name).second) {
      throw std::invalid_argument("a team's world: two members called '" + members[i].name + "'");
    }
    plant::validate(members[i].robot);
  }
  std::vector<plant::RobotConfig> robots;
  std::vector<std::string> member_names;
  for (const Member& m : members) {
    robots.push_back(m.robot);
    member_names.push_back(m.name);
  }
  plant::check_team(robots, member_names);
  if (options_.ball) {
    plant::validate(options_.ball->config);
  }
  ticked_.assign(members.size(), 0);
  for (std::size_t i = 0; i < members.size(); ++i) {
    members_.push_back(std::make_unique<MemberNode>(*this, i, std::move(members[i])));
  }
  epoch_ = -1;  // the first world, built by member 0's join, is epoch 0
  for (std::size_t i = 0; i < members_.size(); ++i) {
    (void)join(i, members_[i]->base());
  }
  subscriptions_.add(channels_.step, &WorldNode::on_world_step, this);
  for (const auto& m : members_) {
    m->publish_current();
  }
}

WorldNode::~WorldNode() {
  for (const auto& m : members_) {
    m->leave();  // before the world they are in
  }
}

const RobotServer& WorldNode::server(std::size_t i) const { return members_.at(i)->server(); }

void WorldNode::rebuild() {
  for (const auto& m : members_) {
    m->leave();
  }
  const plant::RobotConfig& first = members_.front()->base();
  world_ = plant::SimWorld::team(first.arena, first.sim.physics_dt_s);
  tally_ = plant::TeamTally{};
  joined_ = 0;
  steps_ = 0;
  ++epoch_;
  std::fill(ticked_.begin(), ticked_.end(), std::int8_t{0});
}

bool WorldNode::join(std::size_t member, const plant::RobotConfig& config) {
  if (member == 0) {
    rebuild();  // member 0's reset starts a new world, as a new run in process builds one
  } else if (member != joined_) {
    return false;  // out of order: the world it would join is not the one a run in process builds
  }
  members_[member]->join(config);
  joined_ = member + 1;
  if (complete() && options_.ball) {
    (void)world_->add_ball(options_.ball->config, options_.ball->x_m, options_.ball->y_m);  // once every robot is in
  }
  return true;
}

bool WorldNode::step() {
  if (!complete()) {
    return false;
  }
  world_->step();
  tally_.observe(*world_);
  ++steps_;
  bool any = false;
  for (std::size_t i = 0; i < members_.size(); ++i) {
    ticked_[i] = members_[i]->publish_if_ticked() ? 1 : 0;
    any = any || ticked_[i] != 0;
  }
  return any;
}

void WorldNode::on_world_step(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::world_step_t m{};
  if (!options_.lockstep || !decode_bytes(rbuf->data, rbuf->data_size, m) || m.max_steps < 1 ||
      m.max_steps > kMaxWorldSteps) {
    ++dropped_;
    return;
  }
  std::int32_t done = 0;
  if (!complete()) {
    ++dropped_;  // answered, with complete false and no step: the bench says what is missing
  } else {
    while (done < m.max_steps) {
      ++done;
      if (step()) {
        break;
      }
    }
  }
  publish_world(m.client, m.sequence, done);
}

void WorldNode::publish_world(std::int64_t client, std::int32_t sequence, std::int32_t steps_done) {
  omni::world_t w{};
  w.utime = static_cast<std::int64_t>(static_cast<double>(steps_) * world_->physics_dt_s() * 1e6 + 0.5);
  w.client = client;
  w.sequence = sequence;
  w.steps_done = steps_done;
  w.epoch = epoch_;
  w.steps = steps_;
  w.physics_dt_s = world_->physics_dt_s();
  w.lockstep = options_.lockstep;
  w.complete = complete();
  w.messages_dropped = dropped_;
  w.members = static_cast<std::int16_t>(members_.size());
  w.ticked = ticked_;
  w.ball_touches.resize(members_.size());
  for (std::size_t i = 0; i < members_.size(); ++i) {
    w.ball_touches[i] = tally_.ball_touches(i);
  }
  w.least_separation_m = tally_.least_separation_m();
  w.robot_contacts = tally_.robot_contacts();
  w.robot_contact_time_s = tally_.robot_contact_time_s();
  w.max_impulse_n_s = tally_.max_impulse_n_s();
  w.ball = !world_->balls().empty();
  if (w.ball) {
    const plant::Ball& b = *world_->balls().front();
    w.ball_x_m = b.x_m();
    w.ball_y_m = b.y_m();
    w.ball_radius_m = b.config().radius_m;
    w.ball_distance_m = b.distance_m();
    w.ball_kicks = b.kicks();
  }
  bus_.publish(channels_.world, &w);
}

void WorldNode::run(const std::atomic<bool>& stop, double duration_s) {
  using WorldClock = RealTimePacer::Clock;  // not Clock: a unity build meets sim_node.cpp's
  const auto start = WorldClock::now();
  const auto end = duration_s > 0.0 ? start + std::chrono::duration_cast<WorldClock::duration>(
                                                  std::chrono::duration<double>(duration_s))
                                    : WorldClock::time_point::max();
  const auto dt = std::chrono::duration_cast<WorldClock::duration>(std::chrono::duration<double>(world_->physics_dt_s()));
  auto next_status = start;
  auto next_step = start + dt;
  const auto publish_statuses = [this] {
    for (const auto& m : members_) {
      m->publish_status();
    }
    publish_world();
  };
  while (!stop && WorldClock::now() < end) {
    if (WorldClock::now() >= next_status) {
      publish_statuses();
      next_status += std::chrono::seconds(1);
    }
    if (options_.lockstep) {
      handle_until(bus_, std::min({next_status, end, WorldClock::now() + std::chrono::milliseconds(100)}), stop);
      continue;
    }
    if (!complete()) {  // a rebuild under way: the world waits for its members, then starts afresh
      handle_until(bus_, std::min({next_status, end, WorldClock::now() + std::chrono::milliseconds(10)}), stop);
      next_step = WorldClock::now() + dt;
      continue;
    }
    handle_until(bus_, std::min({next_status, end, next_step - kWakeEarly}), stop);
    const auto now = WorldClock::now();
    if (stop || now >= end || now >= next_status || now < next_step - kWakeEarly || !complete()) {
      continue;
    }
    sleep_until(next_step);
    handle_pending(bus_);
    const float late = std::chrono::duration<float, std::micro>(WorldClock::now() - next_step).count();
    if (complete() && step()) {
      lateness_.record(late);
      publish_world(0, 0, 1);  // one step ran: unlike the once-a-second status, its ticks are new
    }
    next_step += dt;  // behind, it catches up step by step: world time keeps to wall time
  }
  publish_statuses();
}

}  // namespace omni::link
