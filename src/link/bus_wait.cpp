#include "omni/link/bus_wait.hpp"

#include <sys/select.h>

#include <algorithm>
#include <cerrno>

namespace omni::link {

void handle_until(lcm::LCM& bus, std::chrono::steady_clock::time_point until, const std::atomic<bool>& stop) {
  const int fd = bus.getFileno();
  while (!stop) {
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(until - std::chrono::steady_clock::now());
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

}  // namespace omni::link
