#include "omni/link/sim_node.hpp"

#include <sys/select.h>

#include <algorithm>
#include <cerrno>
#include <vector>

#include "omni/link/pacer.hpp"

namespace omni::link {
namespace {

using Clock = RealTimePacer::Clock;

// Handles the bus's messages until `until` or stop: microsecond resolution through select on its
// file descriptor where the provider has one, milliseconds through handleTimeout where not (memq).
void handle_until(lcm::LCM& bus, Clock::time_point until, const std::atomic<bool>& stop) {
  const int fd = bus.getFileno();
  while (!stop) {
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(until - Clock::now());
    if (left.count() <= 0) {
      return;
    }
    if (fd < 0) {
      (void)bus.handleTimeout(static_cast<int>(std::max<long long>(1, left.count() / 1000)));
      continue;
    }
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(fd, &fds);
    timeval tv{static_cast<time_t>(left.count() / 1000000),
               static_cast<suseconds_t>(left.count() % 1000000)};
    const int ready = select(fd + 1, &fds, nullptr, nullptr, &tv);
    if (ready > 0) {
      bus.handle();
    } else if (ready < 0 && errno != EINTR) {
      return;
    }
  }
}

// Handles what the bus holds now, without waiting.
void handle_pending(lcm::LCM& bus) {
  const int fd = bus.getFileno();
  if (fd < 0) {
    while (bus.handleTimeout(0) > 0) {
    }
    return;
  }
  for (;;) {
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(fd, &fds);
    timeval none{0, 0};
    if (select(fd + 1, &fds, nullptr, nullptr, &none) <= 0) {
      return;
    }
    bus.handle();
  }
}

// The real-time loop leaves select this long before a tick and sleeps to the tick's absolute
// instant (clock_nanosleep), so that a late return from select or a handler makes no tick late.
constexpr auto kWakeEarly = std::chrono::microseconds(300);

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
    lateness_us_[lateness_count_++ % lateness_us_.size()] =
        std::chrono::duration<float, std::micro>(Clock::now() - deadline).count();
    tick();
    pacer.ticked(period_s());  // the period in force now: a reset may have changed it
  }
  publish_status(wall_utime());
}

SimNode::Pacing SimNode::pacing() const {
  Pacing p;
  const std::size_t n = std::min<std::size_t>(lateness_count_, lateness_us_.size());
  p.ticks = static_cast<std::int64_t>(n);
  if (n == 0) {
    return p;
  }
  std::vector<float> v(lateness_us_.begin(), lateness_us_.begin() + static_cast<std::ptrdiff_t>(n));
  std::sort(v.begin(), v.end());
  const auto at = [&v](double q) { return static_cast<double>(v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]); };
  p.p50_us = at(0.5);
  p.p99_us = at(0.99);
  p.max_us = static_cast<double>(v.back());
  return p;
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
