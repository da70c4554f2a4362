#pragma once
// Wheel speed from integer encoder counts over one firmware period (paper section 3.3).

#include "portable.hpp"

namespace omni {
namespace firmware {

/// Which estimator parameter is out of range (kNone when both are valid).
enum class EstimatorConfigError : uint8_t { kNone, kCountsPerRev, kPeriod };

/// One line naming the field and its allowed range.
inline const char* describe(EstimatorConfigError error) {
  switch (error) {
    case EstimatorConfigError::kNone:
      return "valid";
    case EstimatorConfigError::kCountsPerRev:
      return "encoder.counts_per_rev must be finite and in [1, 1e7] counts";
    case EstimatorConfigError::kPeriod:
      return "estimator.period_s must be finite and in (0, 10] s";
  }
  return "unknown";
}

/// Speed estimate omega_k = (c_k - c_{k-1}) 2 pi / (CPR T) from a free-running counter c sampled
/// every period T. The difference is taken modulo the counter width, so it stays right across wrap
/// as long as fewer than half the counter's range pass in one period. The estimate of sample k is the
/// mean speed over the period that ends at tick k (it lags the true speed by T/2).
template <typename Scalar, typename Counter = int32_t>
class SpeedEstimator {
 public:
  /// kNone when the parameters are valid.
  static EstimatorConfigError check(Scalar counts_per_rev, Scalar period_s) {
    if (!is_finite(counts_per_rev) || counts_per_rev < Scalar(1) ||
        counts_per_rev > Scalar(1e7)) {
      return EstimatorConfigError::kCountsPerRev;
    }
    if (!is_finite(period_s) || !(period_s > Scalar(0)) || period_s > Scalar(10)) {
      return EstimatorConfigError::kPeriod;
    }
    return EstimatorConfigError::kNone;
  }

  /// Precondition: check(counts_per_rev, period_s) == kNone. initial_counts primes c_{k-1}.
  SpeedEstimator(Scalar counts_per_rev, Scalar period_s, Counter initial_counts = 0)
      : scale_(static_cast<Scalar>(kTwoPi) / (counts_per_rev * period_s)),
        previous_(initial_counts) {}

  /// Takes the counter value read at this tick; returns the speed in rad/s over the last period.
  OMNI_NODISCARD Scalar update(Counter counts) noexcept {
    last_delta_ = count_delta(counts, previous_);
    previous_ = counts;
    return static_cast<Scalar>(last_delta_) * scale_;
  }

  /// Restarts from counter value counts (the next update() measures from here).
  void reset(Counter counts) noexcept {
    previous_ = counts;
    last_delta_ = 0;
  }

  /// Counts in the last period.
  OMNI_NODISCARD Counter last_delta() const noexcept { return last_delta_; }
  /// rad/s per count per period: 2 pi / (CPR T).
  OMNI_NODISCARD Scalar resolution_rad_s() const noexcept { return scale_; }

 private:
  Scalar scale_;
  Counter previous_;
  Counter last_delta_ = 0;
};

}  // namespace firmware
}  // namespace omni
