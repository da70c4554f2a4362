#include "omni/link/lcm_link.hpp"

#include <unistd.h>

#include <algorithm>
#include <optional>
#include <random>
#include <stdexcept>
#include <thread>

#include "omni/params_t.hpp"
#include "omni/step_reply_t.hpp"
#include "omni/step_request_t.hpp"

namespace omni::link {
namespace {

std::chrono::steady_clock::time_point after(double seconds) {
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
             std::chrono::duration<double>(seconds));
}

// A client id that no other bench on the bus will draw: random bits, the process and the clock.
// One per process: the links of one bench's cases share it, so that a command of the last case
// still in flight is not taken for another bench's.
std::int64_t draw_client() {
  std::random_device device;
  const std::uint64_t bits = (std::uint64_t{device()} << 32) ^ std::uint64_t{device()} ^
                             (static_cast<std::uint64_t>(::getpid()) << 16) ^
                             static_cast<std::uint64_t>(wall_utime());
  return static_cast<std::int64_t>(bits & 0x7fffffffffffffffULL) | 1;  // never 0: 0 is "none"
}

std::string hex(std::int64_t client) {
  char text[24];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(client));
  return text;
}

}  // namespace

LcmLink::LcmLink(lcm::LCM& bus, Options options)
    : bus_(bus), options_(std::move(options)), channels_(channels_for(options_.name)), subscriptions_(bus) {
  if (options_.client == 0) {
    static const std::int64_t kProcessClient = draw_client();
    options_.client = kProcessClient;
  }
  subscriptions_.add(channels_.telemetry, &LcmLink::on_telemetry, this);
  subscriptions_.add(channels_.ground_truth, &LcmLink::on_truth, this);
  subscriptions_.add(channels_.status, &LcmLink::on_status, this);
  subscriptions_.add(channels_.step_reply, &LcmLink::on_step_reply, this);
  subscriptions_.add(channels_.command, &LcmLink::on_command, this);
  subscriptions_.add(channels_.step, &LcmLink::on_step, this);
  subscriptions_.add(channels_.pose, &LcmLink::on_pose, this);
  subscriptions_.add(channels_.waypoints, &LcmLink::on_waypoints, this);
  // Any parameter update is answered with a status: an empty one asks who is there, and changes
  // nothing, so that a robot another bench drives is not reset under it.
  ask(params_message(), "no robot answered", true);
  const auto busy = [this] {
    return !options_.watch && driver_client_ != 0 && driver_client_ != options_.client &&
           driver_idle_s_ >= 0.0 && driver_idle_s_ < kBusyS;
  };
  if (busy()) {  // perhaps a bench that ended without a word: once its commands are a second old
    std::this_thread::sleep_for(std::chrono::duration<double>(kBusyS - driver_idle_s_ + 0.05));
    ask(params_message(), "no robot answered", true);
  }
  if (busy()) {
    throw LinkSetupError("the robot on " + channels_.status + " ('" + info_.name +
                         "') is being driven by another bench (client " + hex(driver_client_) +
                         ", its last command " + std::to_string(driver_idle_s_).substr(0, 5) +
                         " s ago): two benches cannot drive one robot; give each its own robot "
                         "(omni-sim --name) and --name, or wait for the other run to end");
  }
  // Before any reset: one meant for a robot alone would rebuild a team's world under its bench.
  const std::string who = "the robot on " + channels_.status + " ('" + info_.name + "')";
  if (!options_.watch && !info_.world.empty() && !options_.world_member) {
    throw LinkSetupError(who + " is a member of the team's world '" + info_.world +
                         "' (omni-sim --world): its world steps it with the others, never alone; run the "
                         "world's team scenario (omni-bench run TEAM.yaml --link lcm), or serve the robot "
                         "alone (omni-sim --name)");
  }
  if (options_.world_member && info_.world.empty()) {
    throw LinkSetupError(who + " is a robot alone, not a member of a team's world: serve the team with "
                                 "omni-sim --world TEAM.yaml");
  }
  check_identity_after_handshake();  // before the reset too: a refused bench changes nothing
  if (options_.reset && !options_.watch) {
    const std::int32_t before = epoch_;
    omni::params_t reset = params_message();
    encode_setup(*options_.reset, reset);
    ask(reset, "the robot did not answer its reset");
    reset_applied_ = epoch_ > before;
  }
  fresh_.reset();  // telemetry from before the first command is not the run's
  started_ = true;
}

LcmLink::~LcmLink() {
  if (started_ && !options_.watch) {
    omni::params_t bye = params_message();
    bye.release = true;
    bus_.publish(channels_.params, &bye);
  }
}

void LcmLink::ask(omni::params_t m, const char* what, bool again) {
  answered_ = false;
  hello_sequence_ = m.sequence;
  // Who else is on the bus, for the message when no robot answers to this name: every robot's
  // status (a robot alone's, a team world member's) comes at least once a second.
  std::optional<Subscriptions> others;
  if (again) {
    others.emplace(bus_);
    others->add(".*STATUS", &LcmLink::on_other_status, this);
  }
  bus_.publish(channels_.params, &m);
  const auto deadline = after(options_.timeout_s);
  // An update that changes nothing goes again every 0.2 s until answered: a robot that was still
  // starting (omni-sim started with the bench) did not hear the first. A reset goes once.
  while (again && !answered_ && std::chrono::steady_clock::now() < deadline) {
    if (!wait([this] { return answered_; }, std::min(deadline, after(0.2))) && !answered_) {
      bus_.publish(channels_.params, &m);
    }
  }
  if (!wait([this] { return answered_; }, deadline)) {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%g", options_.timeout_s);
    std::sort(heard_.begin(), heard_.end());
    const std::string message =
        std::string(what) + " on " + channels_.status + " within " + seconds + " s" +
        (options_.timeout_option.empty() ? std::string() : " (" + options_.timeout_option + ")") +
        heard_on_the_bus(heard_);
    throw NoAnswerError(message, std::move(heard_));
  }
  heard_.clear();
}

std::string heard_on_the_bus(const std::vector<std::string>& heard) {
  std::string names;
  for (const std::string& name : heard) {
    names += (names.empty() ? "" : ", ") + (name.empty() ? std::string("(no name)") : name);
  }
  return names.empty() ? std::string() : "; robots heard on the bus, by the name to give: " + names;
}

void LcmLink::on_other_status(const lcm::ReceiveBuffer* /*rbuf*/, const std::string& channel) {
  if (channel == channels_.status) {
    return;
  }
  const std::string prefix = channel.size() > 7 ? channel.substr(0, channel.size() - 7) : std::string();  // "/STATUS"
  if ((channel == "STATUS" || channel.ends_with("/STATUS")) &&
      std::find(heard_.begin(), heard_.end(), prefix) == heard_.end()) {
    heard_.push_back(prefix);
  }
}

void LcmLink::check_identity_after_handshake() {
  if (options_.watch) {
    options_.lockstep = info_.lockstep;  // a watcher runs the robot as it is
  }
  const std::string robot = "the robot on " + channels_.status + " ('" + info_.name + "', " +
                            (info_.source.empty() ? std::string("?") : info_.source) + ")";
  if (info_.lockstep && !options_.lockstep) {
    throw LinkSetupError(robot + " runs in lockstep: it ticks only when asked; pass --lockstep");
  }
  if (!info_.lockstep && options_.lockstep) {
    throw LinkSetupError(robot + " runs in real time: drop --lockstep (or start it with "
                                 "omni-sim --lockstep)");
  }
  if (const auto& r = options_.reset; r && !info_.simulated) {
    if (r->lifted || r->period_s) {  // hardware ignores resets
      throw LinkSetupError(robot + " is not simulated: it cannot be lifted or given another "
                                   "period from the bench (a case's lifted or period_s)");
    }
  }
}

template <typename Done>
bool LcmLink::wait(Done done, std::chrono::steady_clock::time_point deadline) {
  while (!done()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      return done();
    }
    // A signal (Ctrl-C) interrupts the wait: go on waiting; the caller decides what it means.
    (void)bus_.handleTimeout(static_cast<int>(left.count()));
  }
  return true;
}

omni::params_t LcmLink::params_message() {
  omni::params_t m{};
  m.utime = wall_utime();
  m.client = options_.client;
  m.sequence = ++sent_;
  m.lifted = -1;
  return m;
}

LinkStatus LcmLink::send(const Command& command) {
  const omni::command_t m = encode_command(command, wall_utime(), options_.client);
  bus_.publish(channels_.command, &m);
  return conflict_.empty() ? LinkStatus::kOk : LinkStatus::kLost;
}

LinkStatus LcmLink::next(TickSample& tick) {
  const auto deadline = after(options_.timeout_s);
  const auto lost_or_conflict = [this] { return !conflict_.empty(); };
  if (!conflict_.empty()) {
    return LinkStatus::kLost;
  }
  if (options_.world_member) {
    // The world's step brought the tick (telemetry, then ground truth, then the world's answer).
    if (!gate_.ready || !fresh_) {
      return LinkStatus::kLost;
    }
    gate_.ready = false;
  } else if (options_.lockstep && info_.world.empty()) {  // a world's member watched: its world steps it
    omni::step_request_t request{};
    request.utime = wall_utime();
    request.client = options_.client;
    request.sequence = ++step_sequence_;
    request.ticks = 1;
    bus_.publish(channels_.step, &request);
    // The reply comes after the tick's telemetry and ground truth.
    if (!wait([&] { return replied_sequence_ == step_sequence_ || lost_or_conflict(); }, deadline) ||
        !conflict_.empty() || !fresh_) {
      return LinkStatus::kLost;
    }
  } else if (!wait([&] { return fresh_.has_value() || lost_or_conflict(); }, deadline) ||
             !conflict_.empty()) {
    return LinkStatus::kLost;
  }
  tick.telemetry = *fresh_;
  tick.utime_us = static_cast<std::uint64_t>(fresh_utime_);
  delivered_sequence_ = static_cast<std::int32_t>(fresh_->sequence);
  fresh_.reset();
  if ((!options_.lockstep || !info_.world.empty()) && !options_.world_member && info_.simulated) {
    // A simulator publishes a tick's ground truth right after its telemetry and before the next
    // tick's: wait for it until the next telemetry shows (then it was lost) or the deadline. (A
    // fixed 20 ms wait lost the truth of a tick on a loaded machine under ASan.)
    const std::int32_t sequence = delivered_sequence_;
    (void)wait([this, sequence] { return truth_sequence_ >= sequence || fresh_.has_value(); },
               deadline);
  }
  tick.truth = truth_ && truth_sequence_ == delivered_sequence_ ? truth_ : std::nullopt;
  return LinkStatus::kOk;
}

bool LcmLink::set_conditions(const Conditions& conditions) {
  if (!info_.simulated) {
    return false;
  }
  omni::params_t m = params_message();
  m.set_conditions = true;
  m.battery_v = conditions.battery_v;
  for (std::size_t i = 0; i < 3; ++i) {
    m.rolling_resistance_scale[i] = conditions.rolling_resistance_scale[i];
    m.motor_open[i] = conditions.motor_open[i];
    m.encoder_stuck[i] = conditions.encoder_stuck[i];
  }
  bus_.publish(channels_.params, &m);
  return true;
}

bool LcmLink::set_gains(double kp, double ki) {
  omni::params_t m = params_message();
  m.set_gains = true;
  m.kp = kp;
  m.ki = ki;
  bus_.publish(channels_.params, &m);
  return true;
}

// Published like a command, before the step request that must see them: the robot applies them in
// the order they were sent (RobotServer), so in lockstep the next tick runs with them.
bool LcmLink::set_pose(const Pose2& X_WB) {
  const omni::pose_t m = encode_pose(X_WB, wall_utime(), options_.client);
  bus_.publish(channels_.pose, &m);
  return true;
}

bool LcmLink::send_waypoints(const std::vector<std::array<double, 2>>& xy) {
  if (xy.empty() || xy.size() > static_cast<std::size_t>(firmware::kMaxPathPoints)) {
    return false;
  }
  const omni::waypoints_t m = encode_waypoints(xy, wall_utime(), options_.client);
  bus_.publish(channels_.waypoints, &m);
  return true;
}

bool LcmLink::set_period(double period_s) {
  omni::params_t m = params_message();
  m.set_period = true;
  m.period_s = period_s;
  bus_.publish(channels_.params, &m);
  return true;
}

void LcmLink::on_telemetry(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::telemetry_t m{};
  if (!decode_bytes(rbuf->data, rbuf->data_size, m)) {
    ++stale_;
    return;
  }
  if (options_.watch && started_ && m.epoch > epoch_) {
    epoch_ = m.epoch;  // the robot was reset: a watcher follows it
    last_sequence_.reset();
    ++resets_followed_;
  }
  if (m.epoch != epoch_) {
    ++foreign_;  // before the handshake, or from before a reset arriving late: not this run's
    return;
  }
  if (last_sequence_ && m.sequence <= *last_sequence_) {
    ++stale_;  // a duplicate or a late one: never counted twice in the odometry
    return;
  }
  last_sequence_ = m.sequence;
  fresh_ = decode_telemetry(m);
  fresh_utime_ = m.utime;
}

void LcmLink::on_truth(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::ground_truth_t m{};
  if (decode_bytes(rbuf->data, rbuf->data_size, m) && m.epoch == epoch_) {
    truth_ = decode_ground_truth(m);
    truth_sequence_ = m.sequence;
  }
}

void LcmLink::on_status(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::status_t m{};
  if (!decode_bytes(rbuf->data, rbuf->data_size, m)) {
    return;
  }
  if (!answered_) {
    if (m.params_client == options_.client && m.params_sequence == hello_sequence_) {
      info_ = decode_info(m);
      epoch_ = m.epoch;
      driver_client_ = m.driver_client;
      driver_idle_s_ = m.driver_idle_s;
      answered_ = true;
    }
    return;
  }
  if (options_.watch) {
    if (m.epoch >= epoch_) {
      info_ = decode_info(m);  // a reset may have brought another period or configuration
    }
    return;
  }
  if (m.epoch != epoch_ && conflict_.empty()) {
    conflict_ = "the robot on " + channels_.status + " was reset by another client (" +
                hex(m.params_client) + ") during the run: is another bench using it?";
  }
}

void LcmLink::on_step_reply(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::step_reply_t m{};
  if (decode_bytes(rbuf->data, rbuf->data_size, m)) {
    replied_sequence_ = m.sequence;
  }
}

void LcmLink::notice(std::int64_t client, const char* doing, const std::string& channel) {
  if (started_ && !options_.watch && client != options_.client && conflict_.empty()) {
    conflict_ = "another bench (client " + hex(client) + ") is " + doing + " the robot on " +
                channel + ": two benches cannot drive one robot; give each its own "
                "robot (omni-sim --name) and --name";
  }
}

void LcmLink::on_command(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::command_t m{};
  if (decode_bytes(rbuf->data, rbuf->data_size, m)) {
    notice(m.client, "commanding", channels_.command);
  }
}

void LcmLink::on_step(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::step_request_t m{};
  if (decode_bytes(rbuf->data, rbuf->data_size, m)) {
    notice(m.client, "stepping", channels_.step);
  }
}

void LcmLink::on_pose(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::pose_t m{};
  if (decode_bytes(rbuf->data, rbuf->data_size, m)) {
    notice(m.client, "setting the pose of", channels_.pose);
  }
}

void LcmLink::on_waypoints(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::waypoints_t m{};
  if (decode_bytes(rbuf->data, rbuf->data_size, m)) {
    notice(m.client, "sending waypoints to", channels_.waypoints);
  }
}

}  // namespace omni::link
