#pragma once
// A wheel-speed controller of one's own: the paper's velocity PI plus a velocity feedforward,
//   u_k = PI_k(e) + kff * setpoint_k,
// so that the PWM a speed needs at steady state is there from the first sample and the PI only
// corrects what the feedforward gets wrong. Written under the firmware's rules (C++11, no heap, no
// exceptions, no standard library), so the same file compiles into the Arduino sketch:
//   static PiFeedforward<float> wheels(kKff);
//   static omni::firmware::FirmwareCore<float, ArduinoHal> core(config, hal, &wheels);

#include "omni/firmware/velocity_pi.hpp"
#include "omni/firmware/wheel_controller.hpp"

template <typename Scalar>
class PiFeedforward final : public omni::firmware::WheelController<Scalar> {
 public:
  explicit PiFeedforward(Scalar kff) : kff_(kff) {}

  void step(const omni::firmware::WheelControlInput<Scalar>& in, Scalar pwm_out[3]) {
    for (int i = 0; i < 3; ++i) {
      // The PI corrects what the feedforward gets wrong; the core clamps the sum to the PWM limit.
      pi_[i].set_gains(in.kp, in.ki);
      const Scalar ff = kff_ * in.setpoint_rad_s[i];
      if (in.cut_at_zero_setpoint && in.setpoint_rad_s[i] == Scalar(0)) {
        pi_[i].reset();
        pwm_out[i] = Scalar(0);
        continue;
      }
      pwm_out[i] = pi_[i].step(in.setpoint_rad_s[i], in.measured_rad_s[i]) + ff;
    }
  }

  void reset() {
    for (int i = 0; i < 3; ++i) {
      pi_[i].reset();
    }
  }

 private:
  static omni::firmware::VelocityPiConfig<Scalar> pi_config() {
    omni::firmware::VelocityPiConfig<Scalar> c;
    c.cut_at_zero_setpoint = false;  // handled above, with the feedforward
    return c;
  }

  Scalar kff_;
  omni::firmware::VelocityPi<Scalar> pi_[3] = {omni::firmware::VelocityPi<Scalar>(pi_config()),
                                               omni::firmware::VelocityPi<Scalar>(pi_config()),
                                               omni::firmware::VelocityPi<Scalar>(pi_config())};
};
