#pragma once
// What the session fuzzers share: a broken promise ends the run loudly, the input is read a byte at
// a time (zeros once it is used up), and the bus is drained of what is pending.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "omni/command_t.hpp"

namespace omni::fuzz {

/// Reports the promise a run broke and aborts, so that libFuzzer keeps the input.
[[noreturn]] inline void broken(const char* promise) {
  std::fprintf(stderr, "broken promise: %s\n", promise);
  std::abort();
}

/// The fuzzer's input as the values a session is made of.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  [[nodiscard]] bool done() const { return pos_ >= size_; }
  std::uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() << 8 | u8()); }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      v = (v << 8) | u8();
    }
    return v;
  }
  /// A value from a small table of the interesting (0, limits, beyond them, NaN, infinity) or a
  /// scaled byte.
  double value() {
    static const double kSpecial[] = {0.0,  1.0,   -1.0,  15.0,    1000.0, 1e9,   -1e9,
                                      NAN,  INFINITY, 0.015, 0.03, 0.0155, 255.0, 32767.0,
                                      0.3,  0.0004};
    const std::uint8_t pick = u8();
    if (pick < 2 * sizeof kSpecial / sizeof kSpecial[0]) {
      return kSpecial[pick / 2];
    }
    return (static_cast<double>(u8()) - 128.0) / 8.0;
  }
  /// Up to n raw bytes.
  std::string raw(std::size_t n) {
    std::string out;
    while (n-- > 0 && !done()) {
      out += static_cast<char>(u8());
    }
    return out;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// A command as the input says: any client of three, any mode (valid or one past either end), any
/// values.
inline omni::command_t command_from(Bytes& in, std::int32_t sequence) {
  omni::command_t m{};
  m.client = in.u8() % 3;
  m.sequence = sequence;
  m.mode = static_cast<std::int8_t>(in.u8() % 6) - 1;
  for (double& v : m.values) {
    v = in.value();
  }
  return m;
}

/// Publishes up to 63 raw bytes on one of three channels, as the input says.
inline void publish_raw(lcm::LCM& bus, Bytes& in, const char* const (&channels)[3]) {
  const std::string bytes = in.raw(in.u8() % 64);
  bus.publish(channels[in.u8() % 3], bytes.data(), static_cast<unsigned>(bytes.size()));
}

/// Handles every message pending on bus.
inline void drain(lcm::LCM& bus) {
  while (bus.handleTimeout(0) > 0) {
  }
}

}  // namespace omni::fuzz
