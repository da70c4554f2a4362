#include "omni/plant/hall_encoder.hpp"

#include <cmath>
#include <numbers>

#include "omni/core/random.hpp"

namespace omni::plant {

HallEncoder::HallEncoder(double counts_per_rev, double phase, double missed_edge_probability,
                         double spurious_edge_probability, std::uint64_t seed)
    : counts_per_rad_(counts_per_rev / (2.0 * std::numbers::pi)),
      phase_(phase),
      p_missed_(missed_edge_probability),
      p_spurious_(spurious_edge_probability),
      origin_(static_cast<std::int64_t>(std::floor(phase))),
      ideal_(origin_),
      rng_(seed) {}

void HallEncoder::count(std::int64_t edges) noexcept {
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
