#pragma once
// The firmware's control loop, the same code on the Arduino and in the simulator. Every period T it
// reads the encoder counters, estimates the wheel speeds, turns the command in force into wheel
// setpoints, runs one velocity PI per wheel and writes the PWM; a watchdog stops the wheels when
// commands stop coming.
//
// The hardware is reached through a HAL type given as a template parameter (no virtual calls on the
// robot), with these members:
//   void read_counts(int32_t counts[3]);  // free-running encoder counters
//   void write_pwm(const int16_t pwm[3]); // signed duty, counts in [-pwm_limit, pwm_limit]
//   uint32_t micros();                    // the clock, microseconds, wrapping
//   Scalar battery_v();                   // supply voltage
// omni::plant's simulated HAL and firmware/arduino's sketch both implement it.

#include "messages.hpp"
#include "portable.hpp"
#include "speed_estimator.hpp"
#include "twist_map.hpp"
#include "velocity_pi.hpp"

namespace omni {
namespace firmware {

/// Which FirmwareConfig field is out of range.
enum class FirmwareConfigError : uint8_t {
  kNone,
  kPeriod,
  kKp,
  kKi,
  kPwmLimit,
  kCountsPerRev,
  kCommandTimeout,
  kMaxWheelSpeed,
  kTwistMap,
};

/// What a rule allows: a finite number, a whole number, or something else said in words.
enum class RuleKind : uint8_t { kNumber, kWholeNumber, kOther };

/// One rule of the firmware's configuration as plain numbers, for host code to build a message
/// from (and a file loader to show in the file's units): the value is finite and in [lo, hi]
/// ((lo, hi] when lo_open). A kOther rule says itself in note.
struct FieldRule {
  const char* field;  ///< dotted name as a robot file spells it, "firmware.period_s"
  RuleKind kind;
  double lo;
  double hi;
  bool lo_open;
  const char* unit;   ///< "" when the value has none
  const char* note;   ///< what the rule adds in words, or ""
};

/// The firmware's rules, stated once: check(), set_period() and set_gains() use them, and so do the
/// host's robot validation and its scenario overrides.
constexpr FieldRule kPeriodRule = {"firmware.period_s", RuleKind::kNumber, 0.0005, 1.0, false,
                                   "s", ""};
constexpr FieldRule kKpRule = {"firmware.kp", RuleKind::kNumber, 0.0, 1000.0, false,
                               "PWM counts per rad/s", ""};
constexpr FieldRule kKiRule = {"firmware.ki", RuleKind::kNumber, 0.0, 1000.0, false,
                               "PWM counts per rad/s per sample", ""};
constexpr FieldRule kPwmLimitRule = {"firmware.pwm_limit", RuleKind::kWholeNumber, 1.0, 32767.0,
                                     false, "counts", ""};
constexpr FieldRule kCountsPerRevRule = {"firmware.counts_per_rev", RuleKind::kNumber, 1.0, 1e7,
                                         false, "counts", ""};
constexpr FieldRule kCommandTimeoutRule = {"firmware.command_timeout_s", RuleKind::kNumber, 0.0,
                                           60.0, false, "s", "0 disables the watchdog"};
constexpr FieldRule kMaxWheelSpeedRule = {"firmware.max_wheel_speed_rad_s", RuleKind::kNumber, 0.0,
                                          1000.0, true, "rad/s", ""};
constexpr FieldRule kTwistMapRule = {"firmware.twist_map", RuleKind::kOther, 0.0, 0.0, false, "",
                                     "must hold nine finite numbers"};

/// True when value keeps a kNumber or kWholeNumber rule's range (and is finite).
template <typename Scalar>
inline bool obeys(const FieldRule& rule, Scalar value) {
  return is_finite(value) && (rule.lo_open ? value > Scalar(rule.lo) : !(value < Scalar(rule.lo))) &&
         !(value > Scalar(rule.hi));
}

/// The rule an error broke; for kNone a kOther rule with an empty field and the note "valid".
inline FieldRule rule_of(FirmwareConfigError error) {
  switch (error) {
    case FirmwareConfigError::kNone:
      break;
    case FirmwareConfigError::kPeriod:
      return kPeriodRule;
    case FirmwareConfigError::kKp:
      return kKpRule;
    case FirmwareConfigError::kKi:
      return kKiRule;
    case FirmwareConfigError::kPwmLimit:
      return kPwmLimitRule;
    case FirmwareConfigError::kCountsPerRev:
      return kCountsPerRevRule;
    case FirmwareConfigError::kCommandTimeout:
      return kCommandTimeoutRule;
    case FirmwareConfigError::kMaxWheelSpeed:
      return kMaxWheelSpeedRule;
    case FirmwareConfigError::kTwistMap:
      return kTwistMapRule;
  }
  const FieldRule valid = {"", RuleKind::kOther, 0.0, 0.0, false, "", "valid"};
  return valid;
}

/// Everything the firmware needs, as plain numbers.
template <typename Scalar>
struct FirmwareConfig {
  Scalar period_s = Scalar(0.015);            ///< sample period T, s
  Scalar kp = Scalar(0.1);                    ///< PWM counts per rad/s
  Scalar ki = Scalar(0.3);                    ///< PWM counts per rad/s per sample
  bool cut_at_zero_setpoint = true;           ///< zero setpoint: PWM 0 and PI reset
  int16_t pwm_limit = 255;                    ///< |PWM| <= pwm_limit, counts
  Scalar counts_per_rev = Scalar(550);        ///< encoder counts per wheel revolution
  Scalar command_timeout_s = Scalar(0.5);     ///< watchdog; 0 disables it
  Scalar max_wheel_speed_rad_s = Scalar(30);  ///< setpoints beyond this are scaled back
  TwistMap<Scalar> twist_map = {{{Scalar(0)}}};  ///< wheel = m * (vx, vy, omega): core's matrix
};

/// The control loop over a HAL.
template <typename Scalar, typename Hal>
class FirmwareCore {
 public:
  typedef FirmwareConfig<Scalar> Config;

  /// kNone when config is valid, else the first field out of range.
  static FirmwareConfigError check(const Config& c) {
    if (!obeys(kPeriodRule, c.period_s)) {
      return FirmwareConfigError::kPeriod;
    }
    if (!obeys(kKpRule, c.kp)) {
      return FirmwareConfigError::kKp;
    }
    if (!obeys(kKiRule, c.ki)) {
      return FirmwareConfigError::kKi;
    }
    if (!obeys(kPwmLimitRule, static_cast<Scalar>(c.pwm_limit))) {
      return FirmwareConfigError::kPwmLimit;
    }
    if (!obeys(kCountsPerRevRule, c.counts_per_rev)) {
      return FirmwareConfigError::kCountsPerRev;
    }
    if (!obeys(kCommandTimeoutRule, c.command_timeout_s)) {
      return FirmwareConfigError::kCommandTimeout;
    }
    if (!obeys(kMaxWheelSpeedRule, c.max_wheel_speed_rad_s)) {
      return FirmwareConfigError::kMaxWheelSpeed;
    }
    for (int i = 0; i < kWheels; ++i) {
      for (int j = 0; j < kWheels; ++j) {
        if (!is_finite(c.twist_map.m[i][j])) {
          return FirmwareConfigError::kTwistMap;
        }
      }
    }
    return FirmwareConfigError::kNone;
  }

  /// Precondition: check(config) == kNone. Reads the counters once to prime the estimators.
  FirmwareCore(const Config& config, Hal& hal)
      : config_(config),
        hal_(hal),
        period_us_(static_cast<uint32_t>(config.period_s * Scalar(1e6) + Scalar(0.5))),
        timeout_us_(static_cast<uint32_t>(config.command_timeout_s * Scalar(1e6) + Scalar(0.5))),
        pi_{VelocityPi<Scalar>(pi_config(config)), VelocityPi<Scalar>(pi_config(config)),
            VelocityPi<Scalar>(pi_config(config))},
        estimator_{SpeedEstimator<Scalar>(config.counts_per_rev, config.period_s),
                   SpeedEstimator<Scalar>(config.counts_per_rev, config.period_s),
                   SpeedEstimator<Scalar>(config.counts_per_rev, config.period_s)} {
    int32_t counts[kWheels] = {0, 0, 0};
    hal_.read_counts(counts);
    for (int i = 0; i < kWheels; ++i) {
      estimator_[i].reset(counts[i]);
    }
    next_tick_us_ = hal_.micros();
    last_command_us_ = next_tick_us_;
  }

  /// Takes a command; it is applied from the next tick on. Non-finite values or an unknown mode
  /// are rejected (the last command holds); wheel setpoints beyond max_wheel_speed_rad_s are scaled
  /// back together (keeping the direction of motion) and raw PWM clamped to pwm_limit.
  CommandStatus on_command(const Command<Scalar>& command) noexcept {
    if (!is_valid_mode(static_cast<uint8_t>(command.mode))) {
      ++telemetry_.commands_rejected;
      return CommandStatus::kRejected;
    }
    for (int i = 0; i < kWheels; ++i) {
      if (!is_finite(command.values[i])) {
        ++telemetry_.commands_rejected;
        return CommandStatus::kRejected;
      }
    }
    if (command.mode != command_.mode) {
      reset_controllers();
    }
    command_ = command;
    last_command_us_ = hal_.micros();
    telemetry_.watchdog_tripped = false;
    have_command_ = true;
    return CommandStatus::kAccepted;
  }

  /// For the Arduino loop: runs tick() when a period has passed since the last one. Returns true
  /// when it ticked.
  bool poll() noexcept {
    const uint32_t now = hal_.micros();
    if (static_cast<int32_t>(now - next_tick_us_) < 0) {
      return false;
    }
    next_tick_us_ += period_us_;
    tick();
    return true;
  }

  /// One firmware period: counters -> speeds -> setpoints -> PI -> PWM -> telemetry. The PWM
  /// written holds until the next tick; telemetry() is valid from the return.
  void tick() noexcept {
    int32_t counts[kWheels] = {0, 0, 0};
    hal_.read_counts(counts);
    const uint32_t now = hal_.micros();
    Scalar measured[kWheels];
    for (int i = 0; i < kWheels; ++i) {
      measured[i] = estimator_[i].update(counts[i]);
    }

    if (timeout_us_ > 0 && have_command_ && !telemetry_.watchdog_tripped &&
        static_cast<uint32_t>(now - last_command_us_) > timeout_us_) {
      telemetry_.watchdog_tripped = true;
      reset_controllers();
    }

    Scalar setpoint[kWheels] = {Scalar(0), Scalar(0), Scalar(0)};
    int16_t pwm[kWheels] = {0, 0, 0};
    bool clamped = false;
    if (!telemetry_.watchdog_tripped) {
      switch (command_.mode) {
        case Mode::kStop:
          reset_controllers();
          break;
        case Mode::kWheelSpeeds:
          for (int i = 0; i < kWheels; ++i) {
            setpoint[i] = command_.values[i];
          }
          clamped = limit_setpoints(setpoint);
          run_pi(setpoint, measured, pwm);
          break;
        case Mode::kBodyTwist:
          config_.twist_map.apply(command_.values[0], command_.values[1], command_.values[2],
                                  setpoint);
          clamped = limit_setpoints(setpoint);
          run_pi(setpoint, measured, pwm);
          break;
        case Mode::kRawPwm:
          for (int i = 0; i < kWheels; ++i) {
            Scalar u = command_.values[i];
            const Scalar lim = static_cast<Scalar>(config_.pwm_limit);
            if (u > lim || u < -lim) {
              clamped = true;
              u = u > lim ? lim : -lim;
            }
            pwm[i] = round_pwm(u);
          }
          break;
      }
    }
    if (clamped && command_.sequence != last_clamped_sequence_) {
      ++telemetry_.commands_clamped;  // once per command, not once per tick
      last_clamped_sequence_ = command_.sequence;
    }
    hal_.write_pwm(pwm);

    telemetry_.time_us = now;
    ++telemetry_.sequence;
    for (int i = 0; i < kWheels; ++i) {
      telemetry_.counts[i] = counts[i];
      telemetry_.measured_rad_s[i] = measured[i];
      telemetry_.setpoint_rad_s[i] = setpoint[i];
      telemetry_.pwm[i] = pwm[i];
    }
    telemetry_.battery_v = hal_.battery_v();
    telemetry_.mode = command_.mode;
    telemetry_.command_sequence = command_.sequence;
  }

  /// A new sample period T from the next tick on, within kPeriodRule (false, changing nothing,
  /// outside): the speed estimators restart from the present counts and the PI controllers from
  /// rest, since their state belongs to the old period.
  bool set_period(Scalar period_s) noexcept {
    if (!obeys(kPeriodRule, period_s)) {
      return false;
    }
    config_.period_s = period_s;
    period_us_ = static_cast<uint32_t>(period_s * Scalar(1e6) + Scalar(0.5));
    int32_t counts[kWheels] = {0, 0, 0};
    hal_.read_counts(counts);
    for (int i = 0; i < kWheels; ++i) {
      estimator_[i] = SpeedEstimator<Scalar>(config_.counts_per_rev, period_s, counts[i]);
      pi_[i] = VelocityPi<Scalar>(pi_config(config_));
    }
    return true;
  }

  /// Changes the PI gains of all wheels between ticks (bumpless). Returns false, changing nothing,
  /// for gains outside kKpRule / kKiRule.
  bool set_gains(Scalar kp, Scalar ki) noexcept {
    if (!obeys(kKpRule, kp) || !obeys(kKiRule, ki)) {
      return false;
    }
    config_.kp = kp;
    config_.ki = ki;
    for (int i = 0; i < kWheels; ++i) {
      pi_[i].set_gains(kp, ki);
    }
    return true;
  }

  OMNI_NODISCARD const Telemetry<Scalar>& telemetry() const noexcept { return telemetry_; }
  OMNI_NODISCARD const Config& config() const noexcept { return config_; }
  OMNI_NODISCARD uint32_t period_us() const noexcept { return period_us_; }

 private:
  static typename VelocityPi<Scalar>::Config pi_config(const Config& c) {
    typename VelocityPi<Scalar>::Config p;
    p.kp = c.kp;
    p.ki = c.ki;
    p.output_limit = static_cast<Scalar>(c.pwm_limit);
    p.period_s = c.period_s;
    p.cut_at_zero_setpoint = c.cut_at_zero_setpoint;
    return p;
  }

  static int16_t round_pwm(Scalar u) {
    return static_cast<int16_t>(u >= Scalar(0) ? u + Scalar(0.5) : u - Scalar(0.5));
  }

  // Scales all setpoints by one factor so that none exceeds max_wheel_speed_rad_s.
  bool limit_setpoints(Scalar setpoint[kWheels]) const {
    Scalar peak = Scalar(0);
    for (int i = 0; i < kWheels; ++i) {
      const Scalar a = setpoint[i] < Scalar(0) ? -setpoint[i] : setpoint[i];
      peak = a > peak ? a : peak;
    }
    if (!(peak > config_.max_wheel_speed_rad_s)) {
      return false;
    }
    const Scalar scale = config_.max_wheel_speed_rad_s / peak;
    for (int i = 0; i < kWheels; ++i) {
      setpoint[i] *= scale;
    }
    return true;
  }

  void run_pi(const Scalar setpoint[kWheels], const Scalar measured[kWheels],
              int16_t pwm[kWheels]) {
    for (int i = 0; i < kWheels; ++i) {
      pwm[i] = round_pwm(pi_[i].step(setpoint[i], measured[i]));
    }
  }

  void reset_controllers() {
    for (int i = 0; i < kWheels; ++i) {
      pi_[i].reset();
    }
  }

  Config config_;
  Hal& hal_;
  uint32_t period_us_;
  uint32_t timeout_us_;
  VelocityPi<Scalar> pi_[kWheels];
  SpeedEstimator<Scalar> estimator_[kWheels];
  Command<Scalar> command_;
  Telemetry<Scalar> telemetry_;
  uint32_t next_tick_us_ = 0;
  uint32_t last_command_us_ = 0;
  uint32_t last_clamped_sequence_ = 0xFFFFFFFFu;
  bool have_command_ = false;
};

}  // namespace firmware
}  // namespace omni
