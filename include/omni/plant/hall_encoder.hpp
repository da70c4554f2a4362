#pragma once
// A Hall-effect encoder: integer counts from the wheel angle, with an optional phase, missed and
// spurious edges for fault studies.

#include <cstdint>
#include <random>

namespace omni::plant {

/// Counts edges of the magnet ring as the wheel turns: the ideal count is
/// floor(angle CPR / (2 pi) + phase) - floor(phase), signed by the direction of rotation. With
/// fault probabilities above zero each ideal edge may be missed or doubled (drawn from its own
/// seeded stream).
class HallEncoder {
 public:
  /// @param counts_per_rev counts per wheel revolution (> 0).
  /// @param phase where the first edge sits, in counts, [0, 1).
  HallEncoder(double counts_per_rev, double phase, double missed_edge_probability,
              double spurious_edge_probability, std::uint64_t seed);

  /// Follows the wheel to angle_rad (its total angle since the start). Valid immediately.
  void update(double angle_rad) noexcept;

  /// The counter the firmware reads.
  [[nodiscard]] std::int64_t counts() const noexcept { return counts_; }
  /// Where the first edge sits, in counts, [0, 1).
  [[nodiscard]] double phase() const noexcept { return phase_; }
  /// Edges an ideal encoder would have counted.
  [[nodiscard]] std::int64_t ideal_counts() const noexcept { return ideal_ - origin_; }

 private:
  double counts_per_rad_;
  double phase_;
  double p_missed_;
  double p_spurious_;
  std::mt19937_64 rng_;
  std::int64_t origin_;
  std::int64_t ideal_;
  std::int64_t counts_ = 0;
};

}  // namespace omni::plant
