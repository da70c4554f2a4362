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
//
// The wheel-speed controller is the built-in velocity PI unless a WheelController of one's own is
// given, and the motion modes' tracker is track() unless a motion::BodyController is given
// (wheel_controller.hpp, motion/body_controller.hpp; docs/own-controller.md).

#include "../motion/follower.hpp"
#include "dead_reckoning.hpp"
#include "messages.hpp"
#include "portable.hpp"
#include "speed_estimator.hpp"
#include "twist_map.hpp"
#include "velocity_pi.hpp"
#include "wheel_controller.hpp"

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
  kOdometryMap,
  kMotion,
  kKickRecharge,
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

constexpr FieldRule kOdometryMapRule = {"firmware.odometry_map", RuleKind::kOther, 0.0, 0.0, false,
                                        "", "must hold nine finite numbers"};
constexpr FieldRule kMotionRule = {"motion", RuleKind::kOther, 0.0, 0.0, false, "",
                                   "must be all zero (motion modes off), or limits above 0, gains, "
                                   "lead and replanning threshold finite and not negative, and "
                                   "each gain times the period at most 1"};

/// The kicker's recharge time: 0 for a robot without a kicker, else how long after a kick the
/// firmware fires no other (the solenoid's capacitor charging).
constexpr FieldRule kKickRechargeRule = {"kicker.recharge_s", RuleKind::kNumber, 0.0, 60.0, false,
                                         "s", "0: no kicker"};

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
    case FirmwareConfigError::kOdometryMap:
      return kOdometryMapRule;
    case FirmwareConfigError::kMotion:
      return kMotionRule;
    case FirmwareConfigError::kKickRecharge:
      return kKickRechargeRule;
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
  /// body displacement = m * count increments: the core's forward matrix times 2 pi / counts_per_rev
  OdometryMap<Scalar> odometry_map = {{{Scalar(0)}}};
  /// The motion modes' limits and tracker (the robot file's motion: section); all zero: the robot
  /// refuses motion modes.
  motion::FollowerConfig<Scalar> motion = {{Scalar(0), Scalar(0), Scalar(0), Scalar(0)},
                                           {Scalar(0), Scalar(0)}, Scalar(0), Scalar(0), Scalar(0)};
  /// The kicker (kKickRechargeRule): 0, none fitted (kick requests are ignored); else the time
  /// after a kick before the next may fire, s. Last, so that the fields before it keep their
  /// places in the sketch's RAM (omni::avr reads them there).
  Scalar kick_recharge_s = Scalar(0);
};

/// True when a motion config is all zero: motion modes off.
template <typename Scalar>
inline bool motion_off(const motion::FollowerConfig<Scalar>& m) {
  const Scalar z = Scalar(0);
  return m.limits.v_max == z && m.limits.a_max == z && m.limits.omega_max == z &&
         m.limits.alpha_max == z && m.gains.k_position == z && m.gains.k_heading == z &&
         m.lead_s == z && m.replan_threshold_m == z;
}

/// True when a motion config can be followed with twists held period_s.
template <typename Scalar>
inline bool motion_valid(const motion::FollowerConfig<Scalar>& m, Scalar period_s) {
  const Scalar z = Scalar(0);
  const Scalar limits[4] = {m.limits.v_max, m.limits.a_max, m.limits.omega_max, m.limits.alpha_max};
  for (int i = 0; i < 4; ++i) {
    if (!is_finite(limits[i]) || !(limits[i] > z)) {
      return false;
    }
  }
  const Scalar rest[4] = {m.gains.k_position, m.gains.k_heading, m.lead_s, m.replan_threshold_m};
  for (int i = 0; i < 4; ++i) {
    if (!is_finite(rest[i]) || rest[i] < z) {
      return false;
    }
  }
  return !(m.gains.k_position * period_s > Scalar(1)) && !(m.gains.k_heading * period_s > Scalar(1));
}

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
    for (int i = 0; i < kWheels; ++i) {
      for (int j = 0; j < kWheels; ++j) {
        if (!is_finite(c.odometry_map.m[i][j])) {
          return FirmwareConfigError::kOdometryMap;
        }
      }
    }
    if (!motion_off(c.motion) && !motion_valid(c.motion, c.period_s)) {
      return FirmwareConfigError::kMotion;
    }
    if (!obeys(kKickRechargeRule, c.kick_recharge_s)) {
      return FirmwareConfigError::kKickRecharge;
    }
    return FirmwareConfigError::kNone;
  }

  /// Precondition: check(config) == kNone. Reads the counters once to prime the estimators. wheels
  /// and body, when given, replace the built-in PI and tracker; they are not owned and must outlive
  /// the core.
  FirmwareCore(const Config& config, Hal& hal, WheelController<Scalar>* wheels = 0,
               motion::BodyController<Scalar>* body = 0)
      : config_(config),
        hal_(hal),
        wheels_(wheels),
        period_us_(static_cast<uint32_t>(config.period_s * Scalar(1e6) + Scalar(0.5))),
        timeout_us_(static_cast<uint32_t>(config.command_timeout_s * Scalar(1e6) + Scalar(0.5))),
        kick_recharge_us_(static_cast<uint32_t>(config.kick_recharge_s * Scalar(1e6) + Scalar(0.5))),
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
    odometry_ = DeadReckoning<Scalar>(config.odometry_map, counts);
    config_.motion.period_s = config.period_s;
    follower_.set_tracker(body);
    next_tick_us_ = hal_.micros();
    last_command_us_ = next_tick_us_;
  }

  /// Takes a command; it is applied from the next tick on. Non-finite values or an unknown mode
  /// are rejected (the last command holds); wheel setpoints beyond max_wheel_speed_rad_s are scaled
  /// back together (keeping the direction of motion) and raw PWM clamped to pwm_limit.
  CommandStatus on_command(const Command<Scalar>& command) noexcept {
    finish_tick();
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
    const bool motion = is_motion_mode(command.mode);
    if (motion && (motion_off(config_.motion) || !odometry_on_)) {
      ++telemetry_.commands_rejected;  // no motion settings, or no pose given: no frame for a goal
      return CommandStatus::kRejected;
    }
    if (command.mode == Mode::kPath && !path_complete(command.values[2])) {
      ++telemetry_.commands_rejected;  // its waypoints have not all arrived
      return CommandStatus::kRejected;
    }
    if (family(command.mode) != family(command_.mode)) {
      reset_controllers();
    }
    const bool replan = motion && (!motion_running_ || command.mode != command_.mode ||
                                   path_changed_ || command.values[0] != command_.values[0] ||
                                   command.values[1] != command_.values[1] ||
                                   command.values[2] != command_.values[2]);
    command_ = command;
    last_command_us_ = hal_.micros();
    telemetry_.watchdog_tripped = false;
    have_command_ = true;
    if (!motion) {
      motion_running_ = false;
    } else if (replan) {
      start_motion();
    }
    return CommandStatus::kAccepted;
  }

  /// Takes n waypoints (x, y) of a path of count, from index first on (a path arrives in pieces on
  /// the serial wire). A piece with first 0 starts a new path. False, changing nothing, when the
  /// piece does not fit the path or holds a non-finite number.
  bool on_waypoints(uint8_t first, uint8_t count, const Scalar (*xy)[2], uint8_t n) noexcept {
    if (count < 1 || count > kMaxPathPoints || static_cast<int>(first) + n > count ||
        (first > 0 && count != path_count_)) {
      return false;
    }
    for (int i = 0; i < n; ++i) {
      if (!is_finite(xy[i][0]) || !is_finite(xy[i][1])) {
        return false;
      }
    }
    if (first == 0) {
      path_count_ = count;
      path_received_ = 0;
    }
    for (int i = 0; i < n; ++i) {
      path_xy_[first + i][0] = xy[i][0];
      path_xy_[first + i][1] = xy[i][1];
      path_received_ |= static_cast<uint32_t>(1) << (first + i);
    }
    path_changed_ = true;
    return true;
  }

  /// The odometry's pose from now on (its frame: where a goal's coordinates are). False, changing
  /// nothing, for a non-finite number.
  bool set_pose(Scalar x, Scalar y, Scalar theta) noexcept {
    if (!is_finite(x) || !is_finite(y) || !is_finite(theta)) {
      return false;
    }
    finish_tick();  // the last tick's step belongs to the old frame
    const Pose<Scalar> pose = {x, y, theta};
    odometry_.rebase(telemetry_.counts);  // the pose is the robot's at the last tick's counts
    odometry_.set_pose(pose);
    odometry_on_ = true;
    telemetry_.pose[0] = x;
    telemetry_.pose[1] = y;
    telemetry_.pose[2] = theta;
    halt_motion();  // a plan from the old frame means nothing in the new one
    return true;
  }

  /// For the Arduino loop: runs tick() when a period has passed since the last one. Returns true
  /// when it ticked. A tick a whole period or more late (the loop held up: a curve's plan takes
  /// 217-343 ms on the Mega) starts the schedule again from now: catching the missed ticks up one
  /// after another would run them 11 ms apart where the speeds and the plan's clock take 15, and
  /// the robot drove 27 % faster than it measured for a second (docs/arduino.md, "Agreement").
  bool poll() noexcept {
    const uint32_t now = hal_.micros();
    if (static_cast<int32_t>(now - next_tick_us_) < 0) {
      return false;
    }
    next_tick_us_ += period_us_;
    if (static_cast<int32_t>(now - next_tick_us_) >= 0) {
      next_tick_us_ = now + period_us_;
    }
    tick();
    return true;
  }

  /// One firmware period: counters -> speeds -> setpoints -> PI -> PWM -> telemetry. The PWM
  /// written holds until the next tick; telemetry() is valid from the return.
  void tick() noexcept {
    finish_tick();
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
      halt_motion();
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
        case Mode::kGoto:
        case Mode::kPath:
        case Mode::kCircle:
        case Mode::kFigureEight:
          // The twist the tracker chose at the last tick (or when the command came).
          config_.twist_map.apply(held_twist_[0], held_twist_[1], held_twist_[2], setpoint);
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
    run_kicker(now);
    // After the PWM is out, so that its trigonometry does not delay it; outside a motion mode not
    // before the telemetry is out either (finish_tick()).
    for (int i = 0; i < kWheels; ++i) {
      pending_counts_[i] = counts[i];
    }
    odometry_pending_ = odometry_on_;
    const bool following = motion_running_ && !telemetry_.watchdog_tripped && is_motion_mode(command_.mode);
    if (following) {
      finish_odometry();
    }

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
    const Pose<Scalar>& pose = odometry_.pose();
    telemetry_.pose[0] = pose.x;
    telemetry_.pose[1] = pose.y;
    telemetry_.pose[2] = pose.theta;
    // After the PWM is out: the tracker's time does not delay it. Its twist holds from the next
    // tick, as a twist the bench sends after this tick's telemetry would.
    if (following) {
      ++motion_ticks_;
      follow(static_cast<Scalar>(motion_ticks_) * config_.period_s);
    } else {
      report_idle();
    }
  }

  /// The work of the last tick that may wait until its telemetry is on the wire: the odometry's
  /// step outside the motion modes, and in them the tracker's twist for the next tick (a replan
  /// among it). The sketch calls it right after writing the telemetry frame, so that neither delays
  /// the frame nor, through it, the bench's answer (docs/serial-protocol.md); the next tick and every
  /// message call it first, so a caller that never does (the simulator) gets the same numbers.
  void finish_tick() noexcept {
    finish_odometry();
    if (twist_pending_) {
      twist_pending_ = false;
      const Pose<Scalar>& p = odometry_.pose();
      const motion::State2<Scalar> estimate = {p.x, p.y, p.theta};
      const motion::State2<Scalar> twist = follower_.command(pending_t_s_, estimate);
      held_twist_[0] = twist.x;
      held_twist_[1] = twist.y;
      held_twist_[2] = twist.theta;
      prefetch_reference();
    }
  }

  /// A new sample period T from the next tick on, within kPeriodRule (false, changing nothing,
  /// outside): the speed estimators restart from the present counts and the PI controllers from
  /// rest, since their state belongs to the old period.
  bool set_period(Scalar period_s) noexcept {
    if (!obeys(kPeriodRule, period_s)) {
      return false;
    }
    finish_tick();
    config_.period_s = period_s;
    config_.motion.period_s = period_s;
    halt_motion();  // the plan's clock counts the old period's ticks
    period_us_ = static_cast<uint32_t>(period_s * Scalar(1e6) + Scalar(0.5));
    int32_t counts[kWheels] = {0, 0, 0};
    hal_.read_counts(counts);
    for (int i = 0; i < kWheels; ++i) {
      estimator_[i] = SpeedEstimator<Scalar>(config_.counts_per_rev, period_s, counts[i]);
      pi_[i] = VelocityPi<Scalar>(pi_config(config_));
    }
    if (wheels_ != 0) {
      wheels_->reset();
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
    if (wheels_ == 0) {
      for (int i = 0; i < kWheels; ++i) {
        pwm[i] = round_pwm(pi_[i].step(setpoint[i], measured[i]));
      }
      return;
    }
    WheelControlInput<Scalar> in;
    for (int i = 0; i < kWheels; ++i) {
      in.setpoint_rad_s[i] = setpoint[i];
      in.measured_rad_s[i] = measured[i];
    }
    in.period_s = config_.period_s;
    in.pwm_limit = static_cast<Scalar>(config_.pwm_limit);
    in.kp = config_.kp;
    in.ki = config_.ki;
    in.cut_at_zero_setpoint = config_.cut_at_zero_setpoint;
    Scalar u[kWheels] = {Scalar(0), Scalar(0), Scalar(0)};
    wheels_->step(in, u);
    for (int i = 0; i < kWheels; ++i) {
      if (!is_finite(u[i])) {
        u[i] = Scalar(0);  // a controller's NaN stops its wheel, never reaches the motor
      }
      u[i] = u[i] > in.pwm_limit ? in.pwm_limit : (u[i] < -in.pwm_limit ? -in.pwm_limit : u[i]);
      pwm[i] = round_pwm(u[i]);
    }
  }

  void reset_controllers() {
    for (int i = 0; i < kWheels; ++i) {
      pi_[i].reset();
    }
    if (wheels_ != 0) {
      wheels_->reset();
    }
  }

  // Modes whose PI state carries over between them: a body twist and the motion modes (which send
  // the PI body twists) are one family, so that a goto after a twist, or after another goto, is
  // bumpless as the bench's twists are.
  static uint8_t family(Mode mode) {
    return is_motion_mode(mode) ? static_cast<uint8_t>(Mode::kBodyTwist) : static_cast<uint8_t>(mode);
  }

  bool path_complete(Scalar count) const {
    const Scalar n = static_cast<Scalar>(path_count_);
    const uint32_t all = path_count_ >= 32 ? 0xFFFFFFFFu
                                           : (static_cast<uint32_t>(1) << path_count_) - 1u;
    return path_count_ > 0 && count == n && path_received_ == all;
  }

  // Plans the command in force from the pose now, and the twist for the next tick (t = 0).
  void start_motion() {
    const Pose<Scalar>& p = odometry_.pose();
    const motion::State2<Scalar> from = {p.x, p.y, p.theta};
    const Scalar* v = command_.values;
    bool planned = true;
    switch (command_.mode) {
      case Mode::kGoto: {
        const motion::State2<Scalar> goal = {v[0], v[1], v[2]};
        follower_.start_goal(config_.motion, from, goal);
        break;
      }
      case Mode::kPath:
        planned = follower_.start_path(config_.motion, from, path_xy_, path_count_, v[0], v[1]);
        break;
      case Mode::kCircle:
        planned = follower_.start_curve(config_.motion, from, motion::kCircle, v[0], v[2], v[1]);
        break;
      case Mode::kFigureEight:
        planned = follower_.start_curve(config_.motion, from, motion::kFigureEight, v[0], v[2], v[1]);
        break;
      default:
        planned = false;
        break;
    }
    if (!planned) {
      follower_.hold(config_.motion, from);
    }
    motion_running_ = true;
    path_changed_ = false;
    motion_ticks_ = 0;
    const motion::State2<Scalar> twist = follower_.command(Scalar(0), from);
    held_twist_[0] = twist.x;
    held_twist_[1] = twist.y;
    held_twist_[2] = twist.theta;
    prefetch_reference();
  }

  // The reference at the next tick (the time follow() will ask for), evaluated now: the follower
  // keeps it, so the next tick's telemetry does not wait for it. On the Arduino that evaluation
  // took some 1 ms of the motion tick before its frame (docs/arduino.md); the numbers are the
  // same, only computed earlier.
  void prefetch_reference() {
    motion::State2<Scalar> reference;
    motion::State2<Scalar> velocity;
    follower_.state(static_cast<Scalar>(motion_ticks_ + 1) * config_.period_s, reference, velocity);
  }

  // One tick of the tracker at t_s into the plan: the reference for telemetry, then the twist.
  void follow(Scalar t_s) {
    motion::State2<Scalar> reference;
    motion::State2<Scalar> velocity;
    follower_.state(t_s, reference, velocity);
    telemetry_.reference[0] = reference.x;
    telemetry_.reference[1] = reference.y;
    telemetry_.reference[2] = reference.theta;
    telemetry_.motion_state = follower_.kind() == motion::kFollowNothing ? MotionState::kNoPlan
                              : t_s >= follower_.end_s() ? MotionState::kEnded
                                                         : MotionState::kFollowing;
    telemetry_.replans = static_cast<uint16_t>(follower_.replans());
    pending_t_s_ = t_s;  // the twist for the next tick: finish_tick()
    twist_pending_ = true;
  }

  void finish_odometry() {
    if (odometry_pending_) {
      odometry_pending_ = false;
      odometry_.update(pending_counts_);
    }
  }

  // Until the next command plans again, a motion mode holds the wheels still.
  void halt_motion() {
    motion_running_ = false;
    twist_pending_ = false;
    held_twist_[0] = Scalar(0);
    held_twist_[1] = Scalar(0);
    held_twist_[2] = Scalar(0);
  }

  // The kicker, after the PWM is out: fires at this tick when the command in force asks for a kick
  // (and the watchdog has not tripped) and it is charged: kick_recharge_us_ or more since the last
  // kick (charged from the start). The host or the sketch sees the kick as telemetry's kicks
  // moving on, and strikes (the plant's impulse, the sketch's solenoid pin).
  void run_kicker(uint32_t now) {
    if (kick_recharge_us_ == 0) {
      telemetry_.kicker = KickerState::kNone;
      return;
    }
    if (!kick_charged_ && static_cast<uint32_t>(now - last_kick_us_) >= kick_recharge_us_) {
      kick_charged_ = true;  // latched: the clock's wrap cannot uncharge it
    }
    if (kick_charged_ && command_.kick && !telemetry_.watchdog_tripped) {
      ++telemetry_.kicks;
      kick_charged_ = false;
      last_kick_us_ = now;
    }
    telemetry_.kicker = kick_charged_ ? KickerState::kReady : KickerState::kCharging;
  }

  void report_idle() {
    for (int i = 0; i < 3; ++i) {
      telemetry_.reference[i] = telemetry_.pose[i];
    }
    telemetry_.motion_state = MotionState::kIdle;
    telemetry_.replans = 0;
  }

  Config config_;
  Hal& hal_;
  WheelController<Scalar>* wheels_;  // 0: the built-in PI
  uint32_t period_us_;
  uint32_t timeout_us_;
  uint32_t kick_recharge_us_;  // 0: no kicker
  VelocityPi<Scalar> pi_[kWheels];
  SpeedEstimator<Scalar> estimator_[kWheels];
  Command<Scalar> command_;
  Telemetry<Scalar> telemetry_;
  uint32_t next_tick_us_ = 0;
  uint32_t last_command_us_ = 0;
  uint32_t last_clamped_sequence_ = 0xFFFFFFFFu;
  bool have_command_ = false;
  DeadReckoning<Scalar> odometry_;
  motion::Follower<Scalar, kMaxPathPoints> follower_;
  Scalar path_xy_[kMaxPathPoints][2];
  uint8_t path_count_ = 0;
  uint32_t path_received_ = 0;  // bit i: waypoint i has arrived
  bool path_changed_ = false;   // waypoints came since the last plan
  bool motion_running_ = false;
  uint32_t motion_ticks_ = 0;   // ticks since the plan started
  Scalar held_twist_[3] = {Scalar(0), Scalar(0), Scalar(0)};
  int32_t pending_counts_[3] = {0, 0, 0};  // the last tick's counts, for its odometry step
  bool odometry_pending_ = false;
  bool odometry_on_ = false;               // from the first pose message on: the odometry's frame
  bool twist_pending_ = false;             // the tracker's twist for the next tick is still to come
  Scalar pending_t_s_ = Scalar(0);         // at this time into the plan
  bool kick_charged_ = true;               // the kicker may fire
  uint32_t last_kick_us_ = 0;              // when it last fired
};

}  // namespace firmware
}  // namespace omni
