#include "omni/link/pacer.hpp"

#include <sched.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <vector>

namespace omni::link {

void sleep_until(std::chrono::steady_clock::time_point t) noexcept {
  // libstdc++'s steady_clock is CLOCK_MONOTONIC: the same time line.
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(ns / 1000000000);
  deadline.tv_nsec = static_cast<long>(ns % 1000000000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
}

std::string use_realtime_scheduling(int priority) {
  if (priority <= 0) {
    return "the default scheduler (--rt-priority 0)";
  }
  (void)prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);  // wake-ups to the nanosecond, not 50 us
  sched_param param{};
  param.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
    return std::string("the default scheduler (SCHED_FIFO priority ") + std::to_string(priority) +
           " refused: " + std::strerror(errno) + ")";
  }
  return "SCHED_FIFO priority " + std::to_string(priority);
}

Lateness::Summary Lateness::summary() const {
  Summary s;
  const std::size_t n = std::min<std::size_t>(count_, us_.size());
  s.count = static_cast<std::int64_t>(n);
  if (n == 0) {
    return s;
  }
  std::vector<float> v(us_.begin(), us_.begin() + static_cast<std::ptrdiff_t>(n));
  std::sort(v.begin(), v.end());
  const auto at = [&v](double q) {
    return static_cast<double>(v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]);
  };
  s.p50_us = at(0.5);
  s.p99_us = at(0.99);
  s.max_us = static_cast<double>(v.back());
  return s;
}

}  // namespace omni::link
