#include "omni/plant/robot_warnings.hpp"

#include <algorithm>
#include <utility>
#include <numbers>
#include <sstream>
#include <string>

#include "omni/core/checks.hpp"
#include "omni/plant/dc_motor.hpp"

namespace omni::plant {

double top_wheel_speed(const RobotConfig& c) {
  const MotorConfig& m = c.motor;
  const DcMotorParams motor{m.torque_constant_nm_per_a, m.resistance_ohm, m.efficiency, m.current_limit_a};
  return free_speed(motor, terminal_voltage(1.0, c.sim.battery_v, m.driver_drop_v), m.coulomb_friction_nm,
                    m.viscous_friction_nm_s);
}

std::vector<ConfigWarning> plausibility_warnings(const RobotConfig& c) {
  std::vector<ConfigWarning> out;
  // A wheel as large as the robot is a unit slip (a 30 mm wheel typed as 0.3 m) more often than a
  // design: each wheel's centre is base_radius_m from the robot's.
  if (c.geometry.wheel_radius_m > c.geometry.base_radius_m) {
    out.push_back({"geometry.wheel_radius_m",
                   "the wheels (radius " + warning_number(c.geometry.wheel_radius_m) + " m) are larger than the robot "
                       "they sit on (geometry.base_radius_m = " + warning_number(c.geometry.base_radius_m) +
                       " m from its centre): a unit slip?"});
  }
  // Rubber rollers on a floor grip at 0.3 to 1; below 0.1 the robot drives as on ice.
  constexpr double kIceMu = 0.1;
  if (!c.sim.lifted && c.traction.mu < kIceMu) {
    out.push_back({"traction.mu", "traction.mu = " + warning_number(c.traction.mu) + " is below " +
                                      warning_number(kIceMu) + ": the wheels slip as on ice (rubber on a floor: 0.3 to 1)"});
  }
  if (c.geometry.base_radius_m > c.chassis.collision_radius_m) {
    out.push_back({"geometry.base_radius_m",
                   "the wheel contacts (" + warning_number(c.geometry.base_radius_m) +
                       " m from the centre) lie outside chassis.collision_radius_m = " +
                       warning_number(c.chassis.collision_radius_m) +
                       " m: walls reach the wheels before the collision circle touches them"});
  }

  const MotorConfig& m = c.motor;
  const DcMotorParams motor{m.torque_constant_nm_per_a, m.resistance_ohm, m.efficiency,
                            m.current_limit_a};
  const double full_v = terminal_voltage(1.0, c.sim.battery_v, m.driver_drop_v);
  const double stall_nm = motor_torque(motor, motor_current(motor, full_v, 0.0));
  const RobotInstance instance = resolve_instance(c);
  double friction_nm = 0.0;
  for (int i = 0; i < kNumWheels; ++i) {
    const double rolling =
        c.sim.lifted ? 0.0
                     : c.traction.rolling_resistance *
                           instance.normal_load_n[static_cast<std::size_t>(i)] *
                           c.geometry.radius_of(i);
    friction_nm = std::max(friction_nm, m.coulomb_friction_nm + rolling);
  }
  if (!(stall_nm > friction_nm)) {
    out.push_back({"motor", "at full PWM the stall torque " + warning_number(stall_nm) +
                                " N m does not beat the friction of " + warning_number(friction_nm) +
                                " N m (gearbox" + (c.sim.lifted ? "" : " and rolling resistance") +
                                "): the wheels cannot start"});
  }

  const double top_rad_s = top_wheel_speed(c);
  const double counts_per_period =
      top_rad_s * c.firmware.period_s * c.counts_per_rev() / (2.0 * std::numbers::pi);
  if (top_rad_s > 0.0 && counts_per_period < kMinCountsPerPeriodAtTopSpeed) {
    out.push_back({"encoder", "at the motor's top speed (" + warning_number(top_rad_s) + " rad/s) the encoder "
                              "gives " + warning_number(counts_per_period) + " counts per firmware period (" +
                              warning_number(c.counts_per_rev()) +
                              " per wheel turn): the PI sees speed in steps of " +
                              warning_number(2.0 * std::numbers::pi / (c.counts_per_rev() * c.firmware.period_s)) +
                              " rad/s. Is the gear ratio in the counts?"});
  }

  if (c.firmware.pwm_limit > m.pwm_full_scale) {
    out.push_back({"firmware.pwm_limit",
                   "firmware.pwm_limit = " + std::to_string(c.firmware.pwm_limit) +
                       " is beyond motor.pwm_full_scale = " + warning_number(m.pwm_full_scale) +
                       ": PWM above full scale is full duty too, so the top of the PI's range does "
                       "nothing"});
  }
  if (c.firmware.command_timeout_s > 0.0 && c.firmware.command_timeout_s < c.firmware.period_s) {
    out.push_back({"firmware.command_timeout_s",
                   "the watchdog (" + warning_number(c.firmware.command_timeout_s) +
                       " s) is shorter than one firmware period (" + warning_number(c.firmware.period_s) +
                       " s): it trips between commands sent once a period"});
  }
  // The tracker's gains against the lag it leads for: on the paper's robot (lead 0.6 s) gotos were
  // finished at 1 and 2 1/s and left unfinished at 3 1/s and more (goto-square: 1 of 5 timed out
  // at 3, 3 at 5 and 8; docs/motion.md), k x lead from 1.8 up.
  constexpr double kMaxGainTimesLead = 1.5;
  const motion::Settings& ms = c.motion;
  for (const auto& [key, gain] : {std::pair{"motion.k_position_per_s", ms.k_position_per_s},
                                  std::pair{"motion.k_heading_per_s", ms.k_heading_per_s}}) {
    const double lag_s = std::max(ms.lead_s, c.firmware.period_s);
    if (gain * lag_s > kMaxGainTimesLead) {
      out.push_back({key, std::string(key) + " = " + warning_number(gain) + " 1/s times the wheels' lag (motion.lead_s = " +
                              warning_number(ms.lead_s) + " s) is " + warning_number(gain * lag_s) +
                              ", above 1.5: the tracker corrects faster than the wheels follow and the robot "
                              "oscillates (on the paper's robot, lead 0.6 s, gotos timed out from 3 1/s up: a product of 1.8)"});
    }
  }
  return out;
}

std::string warning_number(double value) {
  std::ostringstream text;
  text.precision(4);
  text << value;
  return text.str();
}

}  // namespace omni::plant
