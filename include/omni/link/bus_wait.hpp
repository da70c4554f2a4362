#pragma once
// Waiting on an LCM bus in a real-time loop (omni-sim's robot and world): its messages handled as
// they come until an instant, or what it holds now.

#include <atomic>
#include <chrono>

#include <lcm/lcm-cpp.hpp>

namespace omni::link {

/// Handles the bus's messages until `until` (steady_clock) or stop: microsecond resolution through
/// select on its file descriptor where the provider has one, milliseconds through handleTimeout
/// where not (memq).
void handle_until(lcm::LCM& bus, std::chrono::steady_clock::time_point until, const std::atomic<bool>& stop);
/// Handles what the bus holds now, without waiting.
void handle_pending(lcm::LCM& bus);

}  // namespace omni::link
