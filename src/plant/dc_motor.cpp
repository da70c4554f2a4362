#include "omni/plant/dc_motor.hpp"

#include <algorithm>
#include <cmath>

namespace omni::plant {

double motor_current(const DcMotorParams& p, double v, double omega_rad_s) noexcept {
  const double i = (v - p.torque_constant * omega_rad_s) / p.resistance_ohm;
  return std::clamp(i, -p.current_limit_a, p.current_limit_a);
}

double motor_torque(const DcMotorParams& p, double current_a) noexcept {
  return p.efficiency * p.torque_constant * current_a;
}

double free_speed(const DcMotorParams& p, double v, double coulomb_nm,
                  double viscous_nm_s) noexcept {
  const double gain = p.efficiency * p.torque_constant / p.resistance_ohm;  // N m per V
  const double drive = gain * std::abs(v) - coulomb_nm;
  if (drive <= 0.0) {
    return 0.0;
  }
  const double w = drive / (gain * p.torque_constant + viscous_nm_s);
  return v < 0.0 ? -w : w;
}

}  // namespace omni::plant
