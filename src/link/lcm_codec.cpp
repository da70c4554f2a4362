#include "omni/link/lcm_codec.hpp"

#include <algorithm>

namespace omni::link {

Channels channels_for(const std::string& name) {
  const std::string prefix = name.empty() ? std::string() : name + "/";
  return {prefix + "COMMAND", prefix + "TELEMETRY", prefix + "GROUND_TRUTH", prefix + "PARAMS",
          prefix + "STEP",    prefix + "STEP_REPLY", prefix + "STATUS",       prefix + "POSE",
          prefix + "WAYPOINTS"};
}

std::string member_channel_name(const std::string& world, const std::string& member) {
  return world.empty() ? member : world + "/" + member;
}

WorldChannels world_channels_for(const std::string& world) {
  const std::string prefix = world.empty() ? std::string() : world + "/";
  return {prefix + "WORLD_STEP", prefix + "WORLD"};
}

omni::command_t encode_command(const Command& command, std::int64_t utime, std::int64_t client) {
  omni::command_t m{};
  m.utime = utime;
  m.client = client;
  m.sequence = static_cast<std::int32_t>(command.sequence);
  m.mode = static_cast<std::int8_t>(command.mode);
  for (int i = 0; i < 3; ++i) {
    m.values[i] = command.values[i];
  }
  m.kick = command.kick;
  return m;
}

bool decode_command(const omni::command_t& m, Command& out) {
  if (m.mode < 0 || !firmware::is_valid_mode(static_cast<std::uint8_t>(m.mode))) {
    return false;
  }
  out.mode = static_cast<firmware::Mode>(m.mode);
  out.sequence = static_cast<std::uint32_t>(m.sequence);
  for (int i = 0; i < 3; ++i) {
    out.values[i] = m.values[i];
  }
  out.kick = m.kick;
  return true;
}

omni::telemetry_t encode_telemetry(const Telemetry& t, std::int64_t utime, std::int32_t epoch) {
  omni::telemetry_t m{};
  m.utime = utime;
  m.epoch = epoch;
  m.sequence = static_cast<std::int32_t>(t.sequence);
  for (int i = 0; i < 3; ++i) {
    m.counts[i] = t.counts[i];
    m.measured_rad_s[i] = t.measured_rad_s[i];
    m.setpoint_rad_s[i] = t.setpoint_rad_s[i];
    m.pwm[i] = t.pwm[i];
  }
  m.battery_v = t.battery_v;
  m.mode = static_cast<std::int8_t>(t.mode);
  m.watchdog_tripped = t.watchdog_tripped;
  m.command_sequence = static_cast<std::int32_t>(t.command_sequence);
  m.commands_clamped = t.commands_clamped;
  m.commands_rejected = t.commands_rejected;
  for (int i = 0; i < 3; ++i) {
    m.pose[i] = t.pose[i];
    m.reference[i] = t.reference[i];
  }
  m.motion_state = static_cast<std::int8_t>(t.motion_state);
  m.replans = t.replans;
  m.kicker = static_cast<std::int8_t>(t.kicker);
  m.kicks = t.kicks;
  return m;
}

Telemetry decode_telemetry(const omni::telemetry_t& m) {
  Telemetry t;
  t.time_us = static_cast<std::uint32_t>(static_cast<std::uint64_t>(m.utime));
  t.sequence = static_cast<std::uint32_t>(m.sequence);
  for (int i = 0; i < 3; ++i) {
    t.counts[i] = m.counts[i];
    t.measured_rad_s[i] = m.measured_rad_s[i];
    t.setpoint_rad_s[i] = m.setpoint_rad_s[i];
    t.pwm[i] = m.pwm[i];
  }
  t.battery_v = m.battery_v;
  t.mode = firmware::is_valid_mode(static_cast<std::uint8_t>(m.mode))
               ? static_cast<firmware::Mode>(m.mode)
               : firmware::Mode::kStop;
  t.watchdog_tripped = m.watchdog_tripped != 0;
  t.command_sequence = static_cast<std::uint32_t>(m.command_sequence);
  t.commands_clamped = static_cast<std::uint16_t>(m.commands_clamped);
  t.commands_rejected = static_cast<std::uint16_t>(m.commands_rejected);
  for (int i = 0; i < 3; ++i) {
    t.pose[i] = m.pose[i];
    t.reference[i] = m.reference[i];
  }
  t.motion_state = m.motion_state >= 0 &&
                           m.motion_state <= static_cast<std::int8_t>(firmware::MotionState::kNoPlan)
                       ? static_cast<firmware::MotionState>(m.motion_state)
                       : firmware::MotionState::kIdle;
  t.replans = static_cast<std::uint16_t>(m.replans);
  t.kicker = m.kicker >= 0 && m.kicker <= static_cast<std::int8_t>(firmware::KickerState::kReady)
                 ? static_cast<firmware::KickerState>(m.kicker)
                 : firmware::KickerState::kNone;
  t.kicks = static_cast<std::uint16_t>(m.kicks);
  return t;
}

omni::pose_t encode_pose(const Pose2& X_WB, std::int64_t utime, std::int64_t client) {
  omni::pose_t m{};
  m.utime = utime;
  m.client = client;
  m.x_m = X_WB.x;
  m.y_m = X_WB.y;
  m.theta_rad = X_WB.theta;
  return m;
}

Pose2 decode_pose(const omni::pose_t& m) { return {m.x_m, m.y_m, m.theta_rad}; }

omni::waypoints_t encode_waypoints(const std::vector<std::array<double, 2>>& xy, std::int64_t utime,
                                   std::int64_t client) {
  omni::waypoints_t m{};
  m.utime = utime;
  m.client = client;
  m.count = static_cast<std::int16_t>(xy.size());
  m.x_m.reserve(xy.size());
  m.y_m.reserve(xy.size());
  for (const auto& p : xy) {
    m.x_m.push_back(p[0]);
    m.y_m.push_back(p[1]);
  }
  return m;
}

bool decode_waypoints(const omni::waypoints_t& m, std::vector<std::array<double, 2>>& out) {
  const auto n = static_cast<std::size_t>(std::max<std::int16_t>(m.count, 0));
  if (m.count < 1 || m.count > firmware::kMaxPathPoints || m.x_m.size() < n || m.y_m.size() < n) {
    return false;
  }
  out.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    out[k] = {m.x_m[k], m.y_m[k]};
  }
  return true;
}

omni::ground_truth_t encode_ground_truth(const TruthSample& g, std::int32_t epoch,
                                         std::int32_t sequence) {
  omni::ground_truth_t m{};
  m.utime = static_cast<std::int64_t>(g.time_us);
  m.epoch = epoch;
  m.sequence = sequence;
  m.x_m = g.X_WB.x;
  m.y_m = g.X_WB.y;
  m.theta_rad = g.X_WB.theta;
  m.vx_mps = g.twist_B.vx;
  m.vy_mps = g.twist_B.vy;
  m.omega_rad_s = g.twist_B.omega;
  for (std::size_t i = 0; i < 3; ++i) {
    m.wheel_speed_rad_s[i] = g.wheel_speed_rad_s[i];
    m.slip_m_s[i] = g.slip_m_s[i];
    m.current_a[i] = g.current_a[i];
    m.voltage_v[i] = g.voltage_v[i];
  }
  m.energy_j = g.energy_j;
  m.contact = g.contact;
  m.contact_impulse_n_s = g.contact_impulse_n_s;
  return m;
}

TruthSample decode_ground_truth(const omni::ground_truth_t& m) {
  TruthSample g;
  g.time_us = static_cast<std::uint64_t>(m.utime);
  g.X_WB = {m.x_m, m.y_m, m.theta_rad};
  g.twist_B = {m.vx_mps, m.vy_mps, m.omega_rad_s};
  for (std::size_t i = 0; i < 3; ++i) {
    g.wheel_speed_rad_s[i] = m.wheel_speed_rad_s[i];
    g.slip_m_s[i] = m.slip_m_s[i];
    g.current_a[i] = m.current_a[i];
    g.voltage_v[i] = m.voltage_v[i];
  }
  g.energy_j = m.energy_j;
  g.contact = m.contact != 0;
  g.contact_impulse_n_s = m.contact_impulse_n_s;
  return g;
}

void encode_info(const RobotInfo& info, omni::status_t& m) {
  m.name = info.bus_name;
  m.robot = info.name;
  m.source = info.source;
  m.config_yaml = info.config_yaml;
  m.config_source = info.config_source;
  m.world = info.world;
  m.config_hash = info.config_yaml.empty() ? std::string() : config_hash(info.config_yaml);
  m.simulated = info.simulated;
  m.lockstep = info.lockstep;
  m.period_s = info.period_s;
  m.counts_per_rev = info.counts_per_rev;
  m.wheel_radius_m = info.geometry.wheel_radius_m;
  m.base_radius_m = info.geometry.base_radius_m;
  for (std::size_t i = 0; i < 3; ++i) {
    m.wheel_angles_rad[i] = info.geometry.wheel_angles_rad[i];
  }
  m.battery_v = info.battery_v;
}

RobotInfo decode_info(const omni::status_t& m) {
  RobotInfo info;
  info.bus_name = m.name;
  info.name = m.robot;
  info.source = m.source;
  info.config_yaml = m.config_yaml;
  info.config_source = m.config_source;
  info.world = m.world;
  info.config_hash = m.config_hash;
  info.simulated = m.simulated != 0;
  info.lockstep = m.lockstep != 0;
  info.period_s = m.period_s;
  info.counts_per_rev = m.counts_per_rev;
  info.geometry.wheel_radius_m = m.wheel_radius_m;
  info.geometry.base_radius_m = m.base_radius_m;
  for (std::size_t i = 0; i < 3; ++i) {
    info.geometry.wheel_angles_rad[i] = m.wheel_angles_rad[i];
  }
  info.battery_v = m.battery_v;
  return info;
}

void encode_setup(const RobotSetup& setup, omni::params_t& m) {
  m.reset = true;
  m.seed = static_cast<std::int64_t>(setup.seed);
  m.lifted = static_cast<std::int8_t>(setup.lifted ? (*setup.lifted ? 1 : 0) : -1);
  m.period_s = setup.period_s.value_or(0.0);
  m.set_gains = setup.kp.has_value() && setup.ki.has_value();
  m.kp = m.set_gains ? *setup.kp : 0.0;
  m.ki = m.set_gains ? *setup.ki : 0.0;
}

RobotSetup decode_setup(const omni::params_t& m) {
  RobotSetup setup;
  setup.seed = static_cast<std::uint64_t>(m.seed);
  if (m.lifted >= 0) {
    setup.lifted = m.lifted != 0;
  }
  if (m.period_s != 0.0) {
    setup.period_s = m.period_s;
  }
  if (m.set_gains) {
    setup.kp = m.kp;
    setup.ki = m.ki;
  }
  return setup;
}

}  // namespace omni::link
