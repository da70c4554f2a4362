#pragma once
// A permanent-magnet DC gear motor, quasi-static in its current (the armature's electrical time
// constant, L/R ~ 1 ms, is below the firmware period), referred to the wheel shaft:
//   I = clamp((V - K omega) / R, -I_max, I_max),   tau = eta K I
// with the driver's average terminal voltage V = duty V_batt less the bridge drop.

#include <algorithm>
#include <cmath>

namespace omni::plant {

/// Parameters of one motor as built, wheel side.
struct DcMotorParams {
  double torque_constant = 0.54;   ///< K, N m/A = V s/rad (after the gearbox)
  double resistance_ohm = 8.0;     ///< R
  double efficiency = 0.7;         ///< eta, on the output torque
  double current_limit_a = 2.0;    ///< I_max
};

/// Average terminal voltage of an H-bridge at duty in [-1, 1]: sign(duty) max(0, |duty| V_batt -
/// drop). Slow decay (the bridge shorts the motor in the off phase), so zero duty brakes.
/// Inline: a physics step takes it for every wheel.
[[nodiscard]] inline double terminal_voltage(double duty, double battery_v, double drop_v) noexcept {
  const double magnitude = std::max(0.0, std::abs(duty) * battery_v - drop_v);
  return duty < 0.0 ? -magnitude : magnitude;
}

/// Armature current, A, at terminal voltage v and wheel speed omega_rad_s (current-limited).
[[nodiscard]] double motor_current(const DcMotorParams& p, double v, double omega_rad_s) noexcept;

/// Output torque at the wheel, N m, for a current: eta K I.
[[nodiscard]] double motor_torque(const DcMotorParams& p, double current_a) noexcept;

/// Steady speed, rad/s, of a motor at terminal voltage v driving only its own friction
/// (Coulomb c, viscous b): eta K (v - K w) / R = c sign(w) + b w, when not current-limited.
/// Zero when the stall torque does not beat c.
[[nodiscard]] double free_speed(const DcMotorParams& p, double v, double coulomb_nm,
                                double viscous_nm_s) noexcept;

}  // namespace omni::plant
