#pragma once
// The linear least-squares start of a fit (docs/fit.md, "Not built": the SysId start): each wheel's
// DC motor model with Coulomb friction, V = kS sign(w) + kV w + kA w', fitted to the ticks of records
// on a stand by linear least squares, as WPILib's SysId does (WPILib docs, "Introduction to System
// Identification" and "The Permanent-Magnet DC Motor Feedforward Equation"; no code of it is used),
// then turned into the robot-file values through the plant's own equations. Cheap (no replay: 20 ms
// for a 10 s record), it gives the simplex a start near the answer.
//
// The plant's wheel on a stand (omni_plant.cpp, step 1; dc_motor.hpp), all referred to the wheel
// shaft, the gear ratio already inside K, J, b and c (it enters only the encoder's counts per turn):
//   J w' = eta K (V - K w) / R - b w - c sign(w),   V = terminal_voltage(pwm / pwm_full_scale, V_batt)
// with K = torque_constant_nm_per_a x motor_constant_scale (Kt = Ke = K), R = resistance_ohm x
// resistance_scale, eta = motor.efficiency, b viscous, c Coulomb, J wheel_inertia. Divided by
// eta K / R, it is SysId's
//   V = kS sign(w) + kV w + kA w',   kS = R c / (eta K),   kV = K + R b / (eta K),   kA = R J / (eta K).
// The efficiency is the plant's: the torque is eta K I, the back-EMF K w (the brief's Kt = eta K).
//
// The regression. Between ticks k and k+1 the PWM is held (written at tick k), so V is constant and
// the speed relaxes to w_ss,k = (V_k - kS s) / kV, s = sign(w). The plant steps it implicitly (h =
// physics_dt_s, N = T / h steps a period): each step takes w - w_ss down by p = 1 / (1 + h / tau),
// tau = kA / kV, the period by a = p^N (e^(-T/tau) as h -> 0). The encoder gives only each interval's
// mean speed m_k = (counts_k+1 - counts_k) 2 pi / (CPR T), not the speed at a tick; with Q = (1/N)
// sum_i p^i, the share of w_k - w_ss left in the interval's mean, it is exactly
//   m_k+1 = a m_k + [(Q - a) V_k + (1 - Q) V_k+1] / kV - (1 - a) (kS / kV) s,
// over every pair of intervals in which the wheel turns one way, faster than kMinSpeedRadPerS and
// 1.5 counts a period, under a known voltage (not an open bridge, below the current limit). It is
// the discretised model WPILib's SysId regresses, x_k+1 = a x_k + b u_k + c sign(x_k), with a second
// voltage because the speeds here are interval means, not samples. It needs
// no differentiated speed, which a 550-count encoder at 15 ms would bury in steps of 0.76 rad/s a
// tick, but m_k in the regressors carries those steps too, and least squares is biased by them (kV
// +3 to +13 %, kS -30 to -70 % measured): so for each a, (1 / kV, kS / kV) by least squares, and a
// where the residual is orthogonal to an instrument, the mean speed the last estimate simulates
// from the voltages alone (instrumental variables; src/fit/sysid.cpp, regress). Then
//   kV = 1 / (its coefficient),  kS = kV (its coefficient of -s) / (1 - a),  kA = kV h / (a^(-1/N) - 1).
// On a robot with a fine encoder (1e6 counts a turn) the gains come back within 0.01 %; on the
// default 550-count one, from the 10 s excitation of tests/fit/excitation.yaml on a stand, the motor
// constants within 1.3 %, the Coulomb friction within 1.4 % and the wheel inertia within 3.4 % (the
// worst of ten seeds; sysid_test.cpp).
//
// Which values it gives (LinearStart::values and notes say it, value by value):
// - tolerances.motor_constant_scale[w] (and a mirrored pair [a~b]), from kV: K = (kV + sqrt(kV^2 -
//   4 R b / eta)) / 2 (the root near kV; the other, R b / (eta kV), would be a motor whose back-EMF
//   is below its friction), scale = start scale x K / the start's K;
// - motor.viscous_friction_nm_s, from the kV of the wheels whose motor constant is not free, b =
//   (kV - K) eta K / R with their start K. A wheel's kV alone cannot part K and b: where every
//   wheel's motor constant is free, b stays at start (noted) and the K above are taken with it;
// - motor.coulomb_friction_nm, from kS: c = kS eta K / R;
// - motor.wheel_inertia_kg_m2, from kA: J = kA eta K / R.
// The three motor.* values are one per robot: the mean over the wheels, weighted by ticks used.
// Only records on a stand (lifted) are used, all at the first one's firmware period and physics
// step (the others are noted): on the floor each wheel's torque also accelerates the
// chassis, which the three wheels share (kA is then a 3 x 3 matrix with the chassis's mass and yaw
// inertia in it), and its friction includes the rolling resistance (c + c_rr N r): the one-wheel
// model above is not the plant there. Not given, left at start: the resistance scale (R multiplies
// kS, kA and the viscous part of kV alongside c, J and b; without the current, which the telemetry
// lacks, voltages and speeds cannot part them), the wheel radius scale (it moves nothing a wheel in
// the air does), chassis, traction and battery values (the model has none; V uses the record's
// battery_v). Each value is clamped to its FreeParameter bounds (noted when it was).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "omni/fit/fit.hpp"
#include "omni/plant/free_parameters.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::fit {

/// A pair of intervals is used only where the wheel's mean speed is above this in both, rad/s:
/// a wheel that slow may stop within the interval (dry friction holds it), which the model has not.
inline constexpr double kMinSpeedRadPerS = 1.0;
/// A wheel needs this many pairs of intervals to be estimated.
inline constexpr std::size_t kMinTicks = 40;

/// One wheel's SysId gains, from the records on a stand (0 where not estimated).
struct WheelGains {
  bool estimated = false;
  double ks_v = 0.0;              ///< kS, V
  double kv_v_s_per_rad = 0.0;    ///< kV, V s/rad
  double ka_v_s2_per_rad = 0.0;   ///< kA, V s^2/rad
  double rms_residual_rad_s = 0.0;  ///< RMS of the one-interval prediction of the mean speed
  std::size_t ticks_used = 0;     ///< pairs of intervals in the regression
  std::string why_not;            ///< when not estimated
};

/// What linear_start did with one free value.
struct LinearValue {
  std::string key;     ///< the FreeParameter's key
  double start = 0.0;
  double value = 0.0;  ///< given, clamped to its bounds; the start when not given
  bool given = false;
  std::string why;     ///< how it was given (the gain it came from, clamped?), or why not
};

/// The SysId start: per wheel kS, kV, kA and the robot with the values they give.
struct LinearStart {
  std::array<WheelGains, 3> wheels;
  std::vector<LinearValue> values;  ///< one per free value, in free's order
  std::vector<std::string> notes;   ///< records not used, values not given, and why
  plant::RobotConfig robot;         ///< start with the given values
};

/// The SysId start: the free values that the linear motor model gives, where the records allow it
/// (a wheel turning under PWM in enough ticks of a record on a stand); values it cannot give
/// (chassis, traction, battery, resistance, wheel radius) stay at start, each with its reason.
/// Equations and rules: this header's opening.
/// @throws std::invalid_argument for no records or a record of another robot (check_same_robot).
[[nodiscard]] LinearStart linear_start(const std::vector<Record>& records, const plant::RobotConfig& start,
                                       const std::vector<plant::FreeParameter>& free);

}  // namespace omni::fit
