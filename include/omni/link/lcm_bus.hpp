#pragma once
// What every user of the LCM bus in omnibench shares: the wall clock messages are stamped with, the
// queue depth every subscription gets, and subscriptions that unsubscribe themselves.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

namespace omni::link {

/// LCM keeps 30 messages per subscription by default; telemetry bursts (a lockstep step of many
/// ticks, a slow reader) must not overflow it.
inline constexpr int kQueueCapacity = 1000;

/// The wall clock, microseconds since the Unix epoch: the utime of messages that have no robot time.
[[nodiscard]] inline std::int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// Subscriptions on one bus, each with kQueueCapacity, unsubscribed when this goes.
class Subscriptions {
 public:
  explicit Subscriptions(lcm::LCM& bus) : bus_(bus) {}
  ~Subscriptions() {
    for (lcm::Subscription* s : subscriptions_) {
      bus_.unsubscribe(s);
    }
  }
  Subscriptions(const Subscriptions&) = delete;
  Subscriptions& operator=(const Subscriptions&) = delete;

  /// Subscribes handler (a member function of owner) to channel.
  template <class Owner>
  void add(const std::string& channel,
           void (Owner::*handler)(const lcm::ReceiveBuffer*, const std::string&), Owner* owner) {
    lcm::Subscription* s = bus_.subscribe(channel, handler, owner);
    s->setQueueCapacity(kQueueCapacity);
    subscriptions_.push_back(s);
  }

 private:
  lcm::LCM& bus_;
  std::vector<lcm::Subscription*> subscriptions_;
};

}  // namespace omni::link
