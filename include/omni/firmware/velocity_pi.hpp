#pragma once
// The discrete velocity PI of the paper (section 3.3, eqs. 11-12), as it runs on the robot.

#include "portable.hpp"

namespace omni {
namespace firmware {

/// Which field of a VelocityPiConfig is out of range (kNone when all are valid).
enum class PiConfigError : uint8_t { kNone, kKp, kKi, kOutputLimit, kPeriod };

/// One line naming the field and its allowed range, for host code to turn into an exception.
inline const char* describe(PiConfigError error) {
  switch (error) {
    case PiConfigError::kNone:
      return "valid";
    case PiConfigError::kKp:
      return "pi.kp must be finite and in [0, 1000] PWM counts per rad/s";
    case PiConfigError::kKi:
      return "pi.ki must be finite and in [0, 1000] PWM counts per rad/s per sample";
    case PiConfigError::kOutputLimit:
      return "pi.output_limit must be finite and in (0, 65535] PWM counts";
    case PiConfigError::kPeriod:
      return "pi.period_s must be finite and in (0, 10] s";
  }
  return "unknown";
}

/// Gains, limit and period of one wheel's velocity PI. Defaults: the paper's chosen tuning.
template <typename Scalar>
struct VelocityPiConfig {
  Scalar kp = Scalar(0.1);              ///< proportional gain, PWM counts per rad/s
  Scalar ki = Scalar(0.3);              ///< integral gain, PWM counts per rad/s per sample
  Scalar output_limit = Scalar(255);    ///< |u| <= output_limit, PWM counts
  Scalar period_s = Scalar(0.015);      ///< sample period T, s (the gains are per sample of T)
  bool cut_at_zero_setpoint = true;     ///< a zero setpoint resets the PI and outputs 0
};

/// Velocity-form PI: u_k = u_{k-1} + Kp (e_k - e_{k-1}) + Ki e_k with e_k = setpoint_k - measured_k
/// (paper eq. 11), u_k clamped to [-output_limit, output_limit] and the clamped value kept as
/// u_{k-1} for the next sample, which is anti-windup by construction. The period is fixed at
/// construction; the gains are per sample of that period (the integral rate is Ki / T per second).
template <typename Scalar>
class VelocityPi {
 public:
  typedef VelocityPiConfig<Scalar> Config;

  /// kNone when config is valid, else the first field out of range.
  static PiConfigError check(const Config& config) {
    if (!is_finite(config.kp) || config.kp < Scalar(0) || config.kp > Scalar(1000)) {
      return PiConfigError::kKp;
    }
    if (!is_finite(config.ki) || config.ki < Scalar(0) || config.ki > Scalar(1000)) {
      return PiConfigError::kKi;
    }
    if (!is_finite(config.output_limit) || !(config.output_limit > Scalar(0)) ||
        config.output_limit > Scalar(65535)) {
      return PiConfigError::kOutputLimit;
    }
    if (!is_finite(config.period_s) || !(config.period_s > Scalar(0)) ||
        config.period_s > Scalar(10)) {
      return PiConfigError::kPeriod;
    }
    return PiConfigError::kNone;
  }

  /// Precondition: check(config) == PiConfigError::kNone (host code checks and throws first).
  explicit VelocityPi(const Config& config) : config_(config) {}

  /// One sample: returns u_k in PWM counts, valid for the interval that starts at this tick.
  /// With cut_at_zero_setpoint and setpoint == 0: resets and returns 0. A non-finite setpoint or
  /// measurement leaves the state unchanged, returns u_{k-1} and is counted in rejected_inputs().
  OMNI_NODISCARD Scalar step(Scalar setpoint_rad_s, Scalar measured_rad_s) noexcept {
    if (!is_finite(setpoint_rad_s) || !is_finite(measured_rad_s)) {
      ++rejected_inputs_;
      return u_prev_;
    }
    if (config_.cut_at_zero_setpoint && setpoint_rad_s == Scalar(0)) {
      reset();
      return Scalar(0);
    }
    const Scalar e = setpoint_rad_s - measured_rad_s;
    Scalar u = u_prev_ + config_.kp * (e - e_prev_) + config_.ki * e;
    if (u > config_.output_limit) {
      u = config_.output_limit;
    } else if (u < -config_.output_limit) {
      u = -config_.output_limit;
    }
    u_prev_ = u;
    e_prev_ = e;
    return u;
  }

  /// Forgets the past: u_{k-1} = 0 and e_{k-1} = 0.
  void reset() noexcept {
    u_prev_ = Scalar(0);
    e_prev_ = Scalar(0);
  }

  /// Changes the gains between samples, keeping u_{k-1} and e_{k-1} (bumpless). Precondition: the
  /// gains pass check().
  void set_gains(Scalar kp, Scalar ki) noexcept {
    config_.kp = kp;
    config_.ki = ki;
  }

  OMNI_NODISCARD Scalar output() const noexcept { return u_prev_; }
  OMNI_NODISCARD Scalar last_error() const noexcept { return e_prev_; }
  OMNI_NODISCARD Scalar period_s() const noexcept { return config_.period_s; }
  OMNI_NODISCARD const Config& config() const noexcept { return config_; }
  OMNI_NODISCARD uint32_t rejected_inputs() const noexcept { return rejected_inputs_; }

 private:
  Config config_;
  Scalar u_prev_ = Scalar(0);
  Scalar e_prev_ = Scalar(0);
  uint32_t rejected_inputs_ = 0;
};

}  // namespace firmware
}  // namespace omni
