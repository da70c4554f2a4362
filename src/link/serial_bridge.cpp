#include "omni/link/serial_bridge.hpp"

#include <fcntl.h>
#include <sys/select.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>

#include "omni/params_t.hpp"

namespace omni::link {
namespace {

speed_t speed_of(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 57600:
      return B57600;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return B115200;
  }
}

}  // namespace

SerialBridge::SerialBridge(lcm::LCM& bus, Options options)
    : options_(std::move(options)),
      server_(bus, *this, RobotServer::Options{options_.name, false, "omni-bridge"}) {}

SerialBridge::~SerialBridge() { close_port(); }

bool SerialBridge::open_port() {
  const int fd = ::open(options_.port.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    return false;
  }
  termios tio{};
  if (tcgetattr(fd, &tio) == 0) {
    cfmakeraw(&tio);
    cfsetispeed(&tio, speed_of(options_.baud));
    cfsetospeed(&tio, speed_of(options_.baud));
    (void)tcsetattr(fd, TCSANOW, &tio);
  }
  fd_ = fd;
  have_time_ = false;
  return true;
}

void SerialBridge::close_port() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

void SerialBridge::run(const std::atomic<bool>& stop) {
  while (!stop && poll(0.05)) {
  }
}

bool SerialBridge::poll(double timeout_s) {
  using Clock = std::chrono::steady_clock;
  lcm::LCM& bus = server_.bus();
  const int lcm_fd = bus.getFileno();
  const auto now = Clock::now();
  if (fd_ < 0 && now >= next_open_) {
    if (open_port()) {
      reconnects_ += ever_open_ ? 1 : 0;
      ever_open_ = true;
    } else {
      next_open_ = now + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(options_.reopen_s));
    }
  }
  if (now >= next_status_) {
    server_.publish_status(wall_utime());
    next_status_ += std::chrono::seconds(1);
  }
  fd_set fds;
  FD_ZERO(&fds);
  int top = -1;
  if (lcm_fd >= 0) {
    FD_SET(lcm_fd, &fds);
    top = lcm_fd;
  }
  if (fd_ >= 0) {
    FD_SET(fd_, &fds);
    top = std::max(top, fd_);
  }
  const auto us = static_cast<long>(timeout_s * 1e6);
  timeval tv{us / 1000000, static_cast<suseconds_t>(us % 1000000)};
  const int ready = select(top + 1, &fds, nullptr, nullptr, &tv);
  if (ready < 0) {
    return errno == EINTR;
  }
  if (lcm_fd >= 0 && FD_ISSET(lcm_fd, &fds)) {
    bus.handle();
  } else if (lcm_fd < 0) {
    (void)bus.handleTimeout(0);  // a provider without a descriptor (memq://)
  }
  if (fd_ >= 0 && FD_ISSET(fd_, &fds)) {
    std::uint8_t buffer[512];
    const long n = ::read(fd_, buffer, sizeof buffer);
    if (n > 0) {
      on_bytes(buffer, n);
    } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
      close_port();  // the port vanished: reopen it later
      next_open_ = Clock::now();
    }
  }
  return true;
}

void SerialBridge::on_bytes(const std::uint8_t* data, long n) {
  const std::uint32_t errors_before = decoder_.errors();
  for (long i = 0; i < n; ++i) {
    if (!decoder_.feed(data[i]) || decoder_.id() != firmware::serial::MessageId::kTelemetry) {
      continue;
    }
    Telemetry t;
    if (!firmware::serial::decode_telemetry(decoder_.payload(), decoder_.payload_size(), t)) {
      server_.count_dropped();
      continue;
    }
    // A tick number that does not move on is a firmware that started again (an Arduino resets when
    // its port opens): a new epoch, and its clock from zero.
    if (have_time_ && static_cast<std::int32_t>(t.sequence - last_sequence_) <= 0) {
      server_.new_epoch();
      have_time_ = false;
      wraps_ = 0;
      kicks_ = 0;
      last_kick_bits_ = 0;
    }
    // The frame carries the kicks modulo 16 (docs/serial-protocol.md): count them on. A kicker
    // fires at most once a recharge time, so 16 cannot pass between two frames that arrive.
    const auto bits = static_cast<std::uint16_t>(t.kicks & 15U);
    kicks_ = static_cast<std::uint16_t>(kicks_ + ((bits - last_kick_bits_) & 15U));
    last_kick_bits_ = bits;
    t.kicks = kicks_;
    // The firmware's clock is 32 bits of microseconds: unwrap it.
    if (have_time_ && t.time_us < last_time_us_) {
      ++wraps_;
    }
    have_time_ = true;
    last_time_us_ = t.time_us;
    last_sequence_ = t.sequence;
    server_.publish_tick(t, wraps_ * 4294967296LL + static_cast<std::int64_t>(t.time_us),
                         std::nullopt);
  }
  for (std::uint32_t k = errors_before; k != decoder_.errors(); ++k) {
    server_.count_dropped();  // frames that failed COBS, length or CRC
  }
}

void SerialBridge::write_frame(const std::uint8_t* frame, int n) {
  if (fd_ < 0 || ::write(fd_, frame, static_cast<std::size_t>(n)) != n) {
    server_.count_dropped();
  }
}

RobotInfo SerialBridge::describe() const {
  RobotInfo info = options_.info;
  info.simulated = false;
  return info;
}

void SerialBridge::command(const Command& c) {
  std::uint8_t frame[firmware::serial::kMaxEncoded];
  write_frame(frame, firmware::serial::encode_command(c, frame));
}

bool SerialBridge::set_pose(const Pose2& X_WB) {
  std::uint8_t frame[firmware::serial::kMaxEncoded];
  write_frame(frame, firmware::serial::encode_pose(static_cast<float>(X_WB.x),
                                                   static_cast<float>(X_WB.y),
                                                   static_cast<float>(X_WB.theta), frame));
  return true;  // a failed write is counted there; the firmware refuses non-finite values itself
}

bool SerialBridge::set_waypoints(const std::vector<std::array<double, 2>>& xy) {
  const std::vector<std::vector<std::uint8_t>> frames = waypoint_frames(xy);
  for (const auto& frame : frames) {
    write_frame(frame.data(), static_cast<int>(frame.size()));
  }
  return !frames.empty();
}

bool SerialBridge::set_gains(double kp, double ki) {
  std::uint8_t frame[firmware::serial::kMaxEncoded];
  write_frame(frame, firmware::serial::encode_params(static_cast<float>(kp),
                                                     static_cast<float>(ki), frame));
  return true;
}

bool SerialBridge::set_period(double period_s) {
  std::uint8_t frame[firmware::serial::kMaxEncoded];
  write_frame(frame, firmware::serial::encode_period(static_cast<float>(period_s), frame));
  return true;
}

bool SerialBridge::reset(const RobotSetup& setup) {
  // Hardware cannot redraw itself: of a case's settings only the gains go through.
  if (setup.kp && setup.ki) {
    (void)set_gains(*setup.kp, *setup.ki);
  }
  return false;
}

}  // namespace omni::link
