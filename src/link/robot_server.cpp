#include "omni/link/robot_server.hpp"

#include <cmath>

#include "omni/params_t.hpp"
#include "omni/step_reply_t.hpp"
#include "omni/step_request_t.hpp"

namespace omni::link {
namespace {

// A step request runs at most this many ticks (15 s at T = 15 ms): a hostile or broken request
// must not hold the robot for minutes (found by fuzz/fuzz_lcm_command.cpp).
constexpr std::int32_t kMaxTicksPerStep = 1000;
// The supply voltages a conditions update may set, V.
constexpr double kMaxBatteryV = 50.0;

}  // namespace

RobotServer::RobotServer(lcm::LCM& bus, RobotBackend& backend, Options options)
    : bus_(bus),
      backend_(backend),
      options_(std::move(options)),
      channels_(channels_for(options_.name)),
      subscriptions_(bus) {
  subscriptions_.add(channels_.command, &RobotServer::on_command, this);
  subscriptions_.add(channels_.pose, &RobotServer::on_pose, this);
  subscriptions_.add(channels_.waypoints, &RobotServer::on_waypoints, this);
  subscriptions_.add(channels_.params, &RobotServer::on_params, this);
  subscriptions_.add(channels_.step, &RobotServer::on_step, this);
}

void RobotServer::publish_tick(const Telemetry& telemetry, std::int64_t utime,
                               const std::optional<TruthSample>& truth) {
  ++ticks_;
  const omni::telemetry_t t = encode_telemetry(telemetry, utime, epoch_);
  bus_.publish(channels_.telemetry, &t);
  if (truth) {
    const omni::ground_truth_t g = encode_ground_truth(*truth, epoch_, t.sequence);
    bus_.publish(channels_.ground_truth, &g);
  }
}

void RobotServer::publish_status(std::int64_t utime) {
  omni::status_t s{};
  RobotInfo info = backend_.describe();
  info.bus_name = options_.name;
  info.lockstep = options_.lockstep;
  info.source = options_.source;
  encode_info(info, s);
  s.utime = utime;
  s.epoch = epoch_;
  s.ticks = ticks_;
  s.commands_received = commands_received_;
  s.messages_dropped = dropped_;
  s.driver_client = driver_client_;
  s.driver_idle_s = driver_client_ == 0 ? -1.0 : static_cast<double>(wall_utime() - driver_wall_us_) * 1e-6;
  s.params_client = params_client_;
  s.params_sequence = params_sequence_;
  bus_.publish(channels_.status, &s);
}

void RobotServer::on_command(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::command_t m{};
  Command command;
  if (!decode_bytes(rbuf->data, rbuf->data_size, m) || !decode_command(m, command)) {
    ++dropped_;
    return;
  }
  ++commands_received_;
  driver_client_ = m.client;
  driver_wall_us_ = wall_utime();
  backend_.command(command);
}

// A pose and waypoints are taken as commands are, from any client (a bench notices another one's on
// its robot and stops): they make their sender the robot's driver. LCM hands a subscriber the
// messages of one sender in the order they were published, whatever their channels, so a pose or
// waypoints published before a step request (or a command) is applied before it.
void RobotServer::on_pose(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::pose_t m{};
  if (!decode_bytes(rbuf->data, rbuf->data_size, m)) {
    ++dropped_;
    return;
  }
  driver_client_ = m.client;
  driver_wall_us_ = wall_utime();
  if (!backend_.set_pose(decode_pose(m))) {
    ++dropped_;
  }
}

void RobotServer::on_waypoints(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::waypoints_t m{};
  std::vector<std::array<double, 2>> xy;
  if (!decode_bytes(rbuf->data, rbuf->data_size, m) || !decode_waypoints(m, xy)) {
    ++dropped_;
    return;
  }
  driver_client_ = m.client;
  driver_wall_us_ = wall_utime();
  if (!backend_.set_waypoints(xy)) {
    ++dropped_;
  }
}

void RobotServer::on_params(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::params_t m{};
  if (!decode_bytes(rbuf->data, rbuf->data_size, m)) {
    ++dropped_;
    return;
  }
  params_client_ = m.client;
  params_sequence_ = m.sequence;
  if (m.release && m.client == driver_client_) {
    driver_client_ = 0;  // free for another bench
  }
  if (m.reset) {
    if (backend_.reset(decode_setup(m))) {
      new_epoch();
      ++resets_;
      backend_.started();
    }
  } else {
    if (m.set_gains && !backend_.set_gains(m.kp, m.ki)) {
      ++dropped_;
    }
    if (m.set_period && !backend_.set_period(m.period_s)) {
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
    if (!(std::isfinite(c.battery_v) && c.battery_v > 0.0 && c.battery_v <= kMaxBatteryV) ||
        !backend_.set_conditions(c)) {
      ++dropped_;
    }
  }
  publish_status(backend_.utime());  // every update is answered
}

void RobotServer::on_step(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::step_request_t m{};
  if (!options_.lockstep || options_.world_member || !decode_bytes(rbuf->data, rbuf->data_size, m) || m.ticks < 1 ||
      m.ticks > kMaxTicksPerStep) {
    ++dropped_;
    return;
  }
  driver_client_ = m.client;
  driver_wall_us_ = wall_utime();
  for (std::int32_t k = 0; k < m.ticks; ++k) {
    backend_.step_tick();
  }
  omni::step_reply_t reply{};
  reply.utime = backend_.utime();
  reply.sequence = m.sequence;
  reply.ticks_done = m.ticks;
  reply.tick = ticks_;
  bus_.publish(channels_.step_reply, &reply);
}

}  // namespace omni::link
