#pragma once
// The user's own wheel-speed controller: the extension point the firmware core calls at its tick in
// place of its velocity PI (velocity_pi.hpp), in the simulator and on the Arduino alike. Under the
// firmware's rules: no heap, no exceptions, no standard library; C++11. docs/own-controller.md.
//
// On the robot a controller is a static object handed to the core:
//   static MyController wheels;
//   static FirmwareCore<float, Hal> core(config, hal, &wheels);
// In the simulator it is registered by name (omni/plant/controllers.hpp) and chosen by the robot
// file's firmware.wheel_controller.

#include "messages.hpp"
#include "portable.hpp"

namespace omni {
namespace firmware {

/// What the core hands a wheel controller each tick.
template <typename Scalar>
struct WheelControlInput {
  Scalar setpoint_rad_s[kWheels];  ///< after the firmware's speed limit (max_wheel_speed_rad_s)
  Scalar measured_rad_s[kWheels];  ///< from the encoder counts over the last period
  Scalar period_s;                 ///< the firmware's sample period T, s
  Scalar pwm_limit;                ///< the core clamps the output to +-pwm_limit, counts
  Scalar kp;                       ///< the robot's firmware.kp (changed by a gains message)
  Scalar ki;                       ///< the robot's firmware.ki (changed by a gains message)
  /// The robot's firmware.cut_at_zero_setpoint: the built-in PI resets a wheel and writes 0 while
  /// its setpoint is 0; a controller of one's own may do the same or not.
  bool cut_at_zero_setpoint;
};

/// A wheel-speed controller: PWM counts per wheel from setpoints and measured speeds.
template <typename Scalar>
class WheelController {
 public:
  /// One sample: pwm_out[i] in counts, held for the period that starts at this tick. The core
  /// clamps it to +-pwm_limit and rounds it; a non-finite output is written as 0.
  virtual void step(const WheelControlInput<Scalar>& in, Scalar pwm_out[kWheels]) = 0;

  /// Forgets the past. The core calls it where it resets its PI: a stop, the watchdog, a change of
  /// mode family (wheel speeds vs body twists) and a new sample period.
  virtual void reset() = 0;

 protected:
  ~WheelController() {}  // not deleted through this interface: objects on the robot are static
};

}  // namespace firmware
}  // namespace omni
