#include "omni/link/sim_node.hpp"

#include <algorithm>
#include <vector>

#include "omni/link/bus_wait.hpp"
#include "omni/link/pacer.hpp"

namespace omni::link {
namespace {

using Clock = RealTimePacer::Clock;

std::unique_ptr<RobotLink> build(const SimNode::Options& options, const plant::RobotConfig& config) {
  if (options.make_robot) {
    return options.make_robot(config);
  }
  return std::make_unique<SimLink>(config);
}

}  // namespace

SimNode::SimNode(lcm::LCM& bus, const plant::RobotConfig& config, Options options)
    : options_(std::move(options)),
      config_(config),
      running_(config),
      config_yaml_(options_.describe_config ? options_.describe_config(config) : std::string()),
      robot_(build(options_, config)),
      server_(bus, *this, RobotServer::Options{options_.name, options_.lockstep, options_.source}) {
  publish_current();
}

void SimNode::tick() {
  TickSample tick;
  (void)robot_->next(tick);
  server_.publish_tick(tick.telemetry, static_cast<std::int64_t>(tick.utime_us), tick.truth);
}

void SimNode::run(const std::atomic<bool>& stop, double duration_s) {
  const auto start = Clock::now();
  const auto end = duration_s > 0.0 ? start + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(duration_s))
                                    : Clock::time_point::max();
  RealTimePacer pacer(period_s(), start);
  auto next_status = start;
  lcm::LCM& bus = server_.bus();
  while (!stop && Clock::now() < end) {
    if (Clock::now() >= next_status) {
      publish_status(wall_utime());
      next_status += std::chrono::seconds(1);
    }
    if (options_.lockstep) {
      handle_until(bus, std::min({next_status, end, Clock::now() + std::chrono::milliseconds(100)}), stop);
      continue;
    }
    const auto deadline = pacer.next_tick();
    handle_until(bus, std::min({next_status, end, deadline - kWakeEarly}), stop);
    const auto now = Clock::now();
    if (stop || now >= end || now >= next_status || now < deadline - kWakeEarly) {
      continue;
    }
    // The last stretch: an absolute sleep to the tick, what came meanwhile, then the tick.
    sleep_until(deadline);
    handle_pending(bus);
    lateness_.record(std::chrono::duration<float, std::micro>(Clock::now() - deadline).count());
    tick();
    pacer.ticked(period_s());  // the period in force now: a reset may have changed it
  }
  publish_status(wall_utime());
}

SimNode::Pacing SimNode::pacing() const {
  const Lateness::Summary s = lateness_.summary();
  return {s.count, s.p50_us, s.p99_us, s.max_us};
}

void SimNode::publish_current() {
  // The firmware's first tick ran at t = 0 when the robot was built: sequence 1 of the epoch.
  const TickSample now = current();
  server_.publish_tick(now.telemetry, static_cast<std::int64_t>(now.utime_us), now.truth);
}

RobotInfo SimNode::describe() const {
  RobotInfo info = robot_->info();
  info.config_yaml = config_yaml_;
  if (!config_yaml_.empty()) {
    info.config_source = options_.source + ": the simulated robot's resolved configuration";
  }
  return info;
}

void SimNode::command(const Command& command) { (void)robot_->send(command); }

bool SimNode::set_gains(double kp, double ki) { return robot_->set_gains(kp, ki); }

bool SimNode::set_period(double period_s) { return robot_->set_period(period_s); }

bool SimNode::set_conditions(const Conditions& conditions) {
  return robot_->set_conditions(conditions);
}

bool SimNode::reset(const RobotSetup& setup) {
  // The robot a fresh in-process run would build: link::configured, the one path for a case.
  try {
    running_ = configured(config_, setup);
    robot_ = build(options_, running_);
  } catch (const std::exception&) {
    server_.count_dropped();  // out of range: the robot goes on as it was
    return false;
  }
  config_yaml_ = options_.describe_config ? options_.describe_config(running_) : std::string();
  return true;
}

}  // namespace omni::link
