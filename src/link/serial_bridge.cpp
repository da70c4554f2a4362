#include "omni/link/serial_bridge.hpp"

#include <fcntl.h>
#include <sys/select.h>
#include <termios.h>
#include <unistd.h>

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

std::int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

SerialBridge::SerialBridge(lcm::LCM& bus, Options options)
    : bus_(bus), options_(std::move(options)), channels_(channels_for(options_.name)) {
  subscriptions_[0] = bus_.subscribe(channels_.command, &SerialBridge::on_command, this);
  subscriptions_[1] = bus_.subscribe(channels_.params, &SerialBridge::on_params, this);
}

SerialBridge::~SerialBridge() {
  close_port();
  for (lcm::Subscription* s : subscriptions_) {
    if (s != nullptr) {
      bus_.unsubscribe(s);
    }
  }
}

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
  using Clock = std::chrono::steady_clock;
  auto next_status = Clock::now();
  auto next_open = Clock::now();
  bool ever_open = false;
  const int lcm_fd = bus_.getFileno();
  while (!stop) {
    const auto now = Clock::now();
    if (fd_ < 0 && now >= next_open) {
      if (open_port()) {
        reconnects_ += ever_open ? 1 : 0;
        ever_open = true;
      } else {
        next_open = now + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(options_.reopen_s));
      }
    }
    if (now >= next_status) {
      publish_status();
      next_status += std::chrono::seconds(1);
    }
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(lcm_fd, &fds);
    int top = lcm_fd;
    if (fd_ >= 0) {
      FD_SET(fd_, &fds);
      top = std::max(top, fd_);
    }
    timeval tv{0, 50000};
    const int ready = select(top + 1, &fds, nullptr, nullptr, &tv);
    if (ready < 0) {
      if (errno == EINTR) {
        continue;
      }
      break;
    }
    if (FD_ISSET(lcm_fd, &fds)) {
      bus_.handle();
    }
    if (fd_ >= 0 && FD_ISSET(fd_, &fds)) {
      std::uint8_t buffer[512];
      const long n = ::read(fd_, buffer, sizeof buffer);
      if (n > 0) {
        on_bytes(buffer, n);
      } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
        close_port();  // the port vanished: reopen it later
        next_open = Clock::now();
      }
    }
  }
}

void SerialBridge::on_bytes(const std::uint8_t* data, long n) {
  for (long i = 0; i < n; ++i) {
    if (!decoder_.feed(data[i]) || decoder_.id() != firmware::serial::MessageId::kTelemetry) {
      continue;
    }
    Telemetry t;
    if (!firmware::serial::decode_telemetry(decoder_.payload(), decoder_.payload_size(), t)) {
      ++dropped_;
      continue;
    }
    // The firmware's clock is 32 bits of microseconds: unwrap it.
    if (have_time_ && t.time_us < last_time_us_) {
      ++wraps_;
    }
    have_time_ = true;
    last_time_us_ = t.time_us;
    ++ticks_;
    const omni::telemetry_t m =
        encode_telemetry(t, wraps_ * 4294967296LL + static_cast<std::int64_t>(t.time_us));
    bus_.publish(channels_.telemetry, &m);
  }
}

void SerialBridge::write_frame(const std::uint8_t* frame, int n) {
  if (fd_ < 0) {
    ++dropped_;
    return;
  }
  const long written = ::write(fd_, frame, static_cast<std::size_t>(n));
  if (written != n) {
    ++dropped_;
  }
}

void SerialBridge::publish_status() {
  omni::status_t s{};
  s.utime = wall_utime();
  s.source = "omni-bridge";
  s.lockstep = false;
  s.ticks = ticks_;
  s.commands_received = commands_;
  s.messages_dropped = dropped_ + static_cast<std::int32_t>(decoder_.errors());
  s.params_sequence = params_sequence_;
  RobotInfo info = options_.info;
  info.simulated = false;
  encode_info(info, s);
  bus_.publish(channels_.status, &s);
}

void SerialBridge::on_command(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::command_t m{};
  Command c;
  if (!decode_bytes(rbuf->data, rbuf->data_size, m) || !decode_command(m, c)) {
    ++dropped_;
    return;
  }
  ++commands_;
  std::uint8_t frame[firmware::serial::kMaxEncoded];
  write_frame(frame, firmware::serial::encode_command(c, frame));
}

void SerialBridge::on_params(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  omni::params_t m{};
  if (!decode_bytes(rbuf->data, rbuf->data_size, m)) {
    ++dropped_;
    return;
  }
  params_sequence_ = m.sequence;
  // A reset is for simulated robots: hardware cannot redraw itself. Gains and period go through.
  if (m.set_gains) {
    std::uint8_t frame[firmware::serial::kMaxEncoded];
    write_frame(frame, firmware::serial::encode_params(static_cast<float>(m.kp),
                                                       static_cast<float>(m.ki), frame));
  }
  if (m.set_period && !m.reset) {
    std::uint8_t frame[firmware::serial::kMaxEncoded];
    write_frame(frame, firmware::serial::encode_period(static_cast<float>(m.period_s), frame));
  }
  publish_status();  // every update is answered
}

}  // namespace omni::link
