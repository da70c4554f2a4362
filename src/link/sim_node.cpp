#include "omni/link/sim_node.hpp"

#include <cmath>

#include "omni/params_t.hpp"
#include "omni/plant/sim_robot.hpp"
#include "omni/step_reply_t.hpp"
#include "omni/step_request_t.hpp"

namespace omni::link {
namespace {

// Telemetry bursts (a lockstep step of many ticks, or a slow reader) must not overflow LCM's default
// queue of 30 messages per subscription.
constexpr int kQueueCapacity = 1000;
// A step request runs at most this many ticks (15 s at T = 15 ms): a hostile or broken request
// must not hold the robot for minutes (found by fuzz/fuzz_lcm_command.cpp).
constexpr std::int32_t kMaxTicksPerStep = 1000;

}  // namespace

SimNode::SimNode(lcm::LCM& bus, const plant::RobotConfig& config, Options options)
    : bus_(bus),
      options_(std::move(options)),
      channels_(channels_for(options_.name)),
      config_(config),
      robot_(std::make_unique<SimLink>(config)) {
  subscriptions_[0] = bus_.subscribe(channels_.command, &SimNode::on_command, this);
  subscriptions_[1] = bus_.subscribe(channels_.params, &SimNode::on_params, this);
  subscriptions_[2] = bus_.subscribe(channels_.step, &SimNode::on_step, this);
  for (lcm::Subscription* s : subscriptions_) {
    s->setQueueCapacity(kQueueCapacity);
  }
}

SimNode::~SimNode() {
  for (lcm::Subscription* s : subscriptions_) {
    if (s != nullptr) {
      bus_.unsubscribe(s);
    }
  }
}

void SimNode::tick() {
  Telemetry telemetry;
  (void)robot_->next(telemetry);
  ++ticks_;
  const auto utime = static_cast<std::int64_t>(robot_->time_us());
  const omni::telemetry_t t = encode_telemetry(telemetry, utime);
  bus_.publish(channels_.telemetry, &t);
  if (const auto truth = robot_->ground_truth()) {
    const omni::ground_truth_t g = encode_ground_truth(*truth, t.sequence);
    bus_.publish(channels_.ground_truth, &g);
  }
}

void SimNode::publish_status(std::int64_t utime) {
  omni::status_t s{};
  s.utime = utime;
  s.source = options_.source;
  s.lockstep = options_.lockstep;
  s.ticks = ticks_;
  s.commands_received = commands_received_;
  s.messages_dropped = dropped_;
  s.params_sequence = params_sequence_;
  encode_info(robot_->info(), s);
  bus_.publish(channels_.status, &s);
}

void SimNode::on_command(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::command_t m{};
  Command command;
  if (!decode_bytes(rbuf->data, rbuf->data_size, m) || !decode_command(m, command)) {
    ++dropped_;
    return;
  }
  ++commands_received_;
  (void)robot_->send(command);
}

void SimNode::on_params(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::params_t m{};
  if (!decode_bytes(rbuf->data, rbuf->data_size, m)) {
    ++dropped_;
    return;
  }
  params_sequence_ = m.sequence;
  if (m.reset) {
    reset(m);
  } else {
    if (m.set_gains && !robot_->robot().set_gains(m.kp, m.ki)) {
      ++dropped_;
    }
    if (m.set_period && !robot_->set_period(m.period_s)) {
      ++dropped_;
    }
  }
  if (m.set_conditions) {
    Conditions c;
    c.battery_v = m.battery_v;
    for (std::size_t i = 0; i < 3; ++i) {
      c.rolling_resistance_scale[i] = m.rolling_resistance_scale[i];
      c.motor_open[i] = m.motor_open[i];
      c.encoder_stuck[i] = m.encoder_stuck[i];
    }
    if (std::isfinite(c.battery_v) && c.battery_v > 0.0 && c.battery_v <= 50.0) {
      (void)robot_->set_conditions(c);
    } else {
      ++dropped_;
    }
  }
  publish_status(static_cast<std::int64_t>(robot_->time_us()));  // every update is answered
}

void SimNode::reset(const omni::params_t& m) {
  // The same robot a fresh in-process run would build: the configuration with the run's seed,
  // condition, period and gains, at rest at its start pose.
  plant::RobotConfig config = config_;
  config.sim.seed = static_cast<std::uint64_t>(m.seed);
  if (m.lifted >= 0) {
    config.sim.lifted = m.lifted != 0;
  }
  if (m.period_s != 0.0) {
    config.firmware.period_s = m.period_s;
  }
  if (m.set_gains) {
    config.firmware.kp = m.kp;
    config.firmware.ki = m.ki;
  }
  try {
    plant::validate(config);
    robot_ = std::make_unique<SimLink>(config);
    ++resets_;
  } catch (const std::exception&) {
    ++dropped_;  // out of range: the robot goes on as it was
  }
}

void SimNode::on_step(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::step_request_t m{};
  if (!decode_bytes(rbuf->data, rbuf->data_size, m) || m.ticks < 1 ||
      m.ticks > kMaxTicksPerStep) {
    ++dropped_;
    return;
  }
  for (std::int32_t k = 0; k < m.ticks; ++k) {
    tick();
  }
  omni::step_reply_t reply{};
  reply.utime = static_cast<std::int64_t>(robot_->time_us());
  reply.sequence = m.sequence;
  reply.ticks_done = m.ticks;
  reply.tick = ticks_;
  bus_.publish(channels_.step_reply, &reply);
}

}  // namespace omni::link
