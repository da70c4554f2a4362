#include "omni/plant/hall_encoder.hpp"

#include <cmath>
#include <numbers>

#include "omni/core/random.hpp"

namespace omni::plant {
namespace {

// static_cast<std::int64_t>(std::floor(x)) for x within the int64 range, without the call to floor
// that baseline x86-64 makes of it: truncation toward zero, one less where that rounded a negative
// x up. Exact: both steps are integer-valued, and an integer below 2^63 converts to double and
// compares with x exactly below 2^53; beyond, x is integral and t is x itself.
std::int64_t floor_to_int(double x) noexcept {
  const auto t = static_cast<std::int64_t>(x);
  return static_cast<double>(t) > x ? t - 1 : t;
}

}  // namespace

HallEncoder::HallEncoder(double counts_per_rev, double phase, double missed_edge_probability,
                         double spurious_edge_probability, std::uint64_t seed)
    : counts_per_rad_(counts_per_rev / (2.0 * std::numbers::pi)),
      phase_(phase),
      p_missed_(missed_edge_probability),
      p_spurious_(spurious_edge_probability),
      rng_(seed),
      origin_(static_cast<std::int64_t>(std::floor(phase))),
      ideal_(origin_) {}

void HallEncoder::update(double angle_rad) noexcept {
  const std::int64_t ideal = floor_to_int(angle_rad * counts_per_rad_ + phase_);
  std::int64_t edges = ideal - ideal_;
  ideal_ = ideal;
  if (edges == 0) {
    return;
  }
  if (p_missed_ <= 0.0 && p_spurious_ <= 0.0) {
    counts_ += edges;
    return;
  }
  const std::int64_t sign = edges > 0 ? 1 : -1;
  for (std::int64_t k = 0; k < edges * sign; ++k) {
    if (uniform01(rng_) >= p_missed_) {
      counts_ += sign;
    }
    if (uniform01(rng_) < p_spurious_) {
      counts_ += sign;
    }
  }
}

}  // namespace omni::plant
