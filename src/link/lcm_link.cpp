#include "omni/link/lcm_link.hpp"

#include <algorithm>
#include <stdexcept>

#include "omni/params_t.hpp"
#include "omni/step_reply_t.hpp"
#include "omni/step_request_t.hpp"

namespace omni::link {
namespace {

constexpr int kQueueCapacity = 1000;

std::int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::chrono::steady_clock::time_point after(double seconds) {
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
             std::chrono::duration<double>(seconds));
}

}  // namespace

LcmLink::LcmLink(lcm::LCM& bus, Options options)
    : bus_(bus), options_(std::move(options)), channels_(channels_for(options_.name)) {
  subscriptions_[0] = bus_.subscribe(channels_.telemetry, &LcmLink::on_telemetry, this);
  subscriptions_[1] = bus_.subscribe(channels_.ground_truth, &LcmLink::on_truth, this);
  subscriptions_[2] = bus_.subscribe(channels_.status, &LcmLink::on_status, this);
  subscriptions_[3] = bus_.subscribe(channels_.step_reply, &LcmLink::on_step_reply, this);
  for (lcm::Subscription* s : subscriptions_) {
    s->setQueueCapacity(kQueueCapacity);
  }
  // Any parameter update is answered with a status: an empty one asks who is there.
  omni::params_t hello{};
  hello.utime = wall_utime();
  // Unique enough to tell this link's answer from a status sent for an earlier run's link.
  hello.sequence = static_cast<std::int32_t>(hello.utime & 0x3fffffff) | 1;
  if (const auto& r = options_.reset) {
    hello.reset = true;
    hello.seed = static_cast<std::int64_t>(r->seed);
    hello.lifted = static_cast<std::int8_t>(r->lifted ? (*r->lifted ? 1 : 0) : -1);
    hello.period_s = r->period_s;
    if (r->kp && r->ki) {
      hello.set_gains = true;
      hello.kp = *r->kp;
      hello.ki = *r->ki;
    }
  }
  bus_.publish(channels_.params, &hello);
  const std::int32_t asked = hello.sequence;
  if (!wait([this, asked] { return have_status_ && answered_sequence_ == asked; },
            after(options_.timeout_s))) {
    throw std::runtime_error("no robot answered on " + channels_.status + " within " +
                             std::to_string(options_.timeout_s) + " s");
  }
  if (const auto& r = options_.reset; r && !info_.simulated) {
    if (r->lifted || r->period_s != 0.0) {  // hardware ignores resets
      throw std::runtime_error("the robot on " + channels_.status +
                               " is not simulated: it cannot be lifted or given another period "
                               "from the bench");
    }
  }
  fresh_.reset();  // telemetry from before the first command is not the run's

}

LcmLink::~LcmLink() {
  for (lcm::Subscription* s : subscriptions_) {
    if (s != nullptr) {
      bus_.unsubscribe(s);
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

LinkStatus LcmLink::send(const Command& command) {
  const omni::command_t m = encode_command(command, wall_utime());
  bus_.publish(channels_.command, &m);
  ++sent_;
  return LinkStatus::kOk;
}

LinkStatus LcmLink::next(Telemetry& telemetry) {
  const auto deadline = after(options_.timeout_s);
  if (options_.lockstep) {
    omni::step_request_t request{};
    request.utime = wall_utime();
    request.sequence = ++step_sequence_;
    request.ticks = 1;
    bus_.publish(channels_.step, &request);
    // The reply comes after the tick's telemetry and ground truth.
    if (!wait([this] { return replied_sequence_ == step_sequence_; }, deadline) || !fresh_) {
      return LinkStatus::kLost;
    }
  } else if (!wait([this] { return fresh_.has_value(); }, deadline)) {
    return LinkStatus::kLost;
  }
  telemetry = *fresh_;
  time_us_ = static_cast<std::uint64_t>(fresh_utime_);
  delivered_sequence_ = static_cast<std::int32_t>(fresh_->sequence);
  fresh_.reset();
  if (!options_.lockstep && info_.simulated) {
    // A simulator publishes a tick's ground truth right after its telemetry and before the next
    // tick's: wait for it until the next telemetry shows (then it was lost) or the deadline. (A
    // fixed 20 ms wait lost the truth of a tick on a loaded machine under ASan.)
    const std::int32_t tick = delivered_sequence_;
    (void)wait([this, tick] { return truth_sequence_ >= tick || fresh_.has_value(); }, deadline);
  }
  return LinkStatus::kOk;
}

std::optional<TruthSample> LcmLink::ground_truth() const {
  if (truth_ && truth_sequence_ == delivered_sequence_) {
    return truth_;
  }
  return std::nullopt;
}

bool LcmLink::set_conditions(const Conditions& conditions) {
  if (!info_.simulated) {
    return false;
  }
  omni::params_t m{};
  m.utime = wall_utime();
  m.sequence = ++sent_;
  m.set_gains = false;
  m.kp = 0.0;
  m.ki = 0.0;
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

void LcmLink::set_gains(double kp, double ki) {
  omni::params_t m{};
  m.utime = wall_utime();
  m.sequence = ++sent_;
  m.set_gains = true;
  m.kp = kp;
  m.ki = ki;
  m.set_conditions = false;
  m.battery_v = 0.0;
  bus_.publish(channels_.params, &m);
}

void LcmLink::on_telemetry(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::telemetry_t m{};
  if (!decode_bytes(rbuf->data, rbuf->data_size, m)) {
    ++stale_;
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
  if (decode_bytes(rbuf->data, rbuf->data_size, m)) {
    truth_ = decode_ground_truth(m);
    truth_sequence_ = m.sequence;
  }
}

void LcmLink::on_status(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::status_t m{};
  if (decode_bytes(rbuf->data, rbuf->data_size, m)) {
    info_ = decode_info(m);
    answered_sequence_ = m.params_sequence;
    have_status_ = true;
  }
}

void LcmLink::on_step_reply(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::step_reply_t m{};
  if (decode_bytes(rbuf->data, rbuf->data_size, m)) {
    replied_sequence_ = m.sequence;
  }
}

}  // namespace omni::link
