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

  /// Follows the wheel to angle_rad (its total angle since the start). Valid immediately. Inline:
  /// the plant calls it for every wheel every step, and most steps cross no edge.
  void update(double angle_rad) noexcept {
    const std::int64_t ideal = floor_to_int(angle_rad * counts_per_rad_ + phase_);
    const std::int64_t edges = ideal - ideal_;
    ideal_ = ideal;
    if (edges != 0) {
      count(edges);
    }
  }

  /// The counter the firmware reads.
  [[nodiscard]] std::int64_t counts() const noexcept { return counts_; }
  /// Where the first edge sits, in counts, [0, 1).
  [[nodiscard]] double phase() const noexcept { return phase_; }
  /// Edges an ideal encoder would have counted.
  [[nodiscard]] std::int64_t ideal_counts() const noexcept { return ideal_ - origin_; }

 private:
  // static_cast<std::int64_t>(std::floor(x)) for x within the int64 range, without the call to
  // floor that baseline x86-64 makes of it: truncation toward zero, one less where that rounded a
  // negative x up. Exact: both steps are integer-valued, and an integer below 2^63 converts to
  // double and compares with x exactly below 2^53; beyond, x is integral and t is x itself.
  static std::int64_t floor_to_int(double x) noexcept {
    const auto t = static_cast<std::int64_t>(x);
    return static_cast<double>(t) > x ? t - 1 : t;
  }
  // Counts the ideal edges just crossed (signed), each missed or doubled with the fault
  // probabilities.
  void count(std::int64_t edges) noexcept;

  double counts_per_rad_;
  double phase_;
  double p_missed_;
  double p_spurious_;
  std::int64_t origin_;
  std::int64_t ideal_;
  std::int64_t counts_ = 0;
  std::mt19937_64 rng_;  // last: what a step reads sits together before its 2.5 KB
};

}  // namespace omni::plant
