#pragma once
// Configuration of one simulated robot: geometry, chassis, motors, traction, encoders, firmware,
// manufacturing tolerances, simulation settings, the arena and the limits and gains of its motion
// control. Plain aggregates with defaulted
// members: the defaults are the calibrated paper robot with perfect wheels, named "built-in
// defaults" (robots/paper.yaml is the same robot as built, with its per-wheel deviations). Every
// field, its unit and its range: robot_config_fields.hpp and docs/robot-config.md. No Box2D here:
// file loaders and apps include this header alone.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "omni/core/kinematics.hpp"
#include "omni/core/se2.hpp"
#include "omni/motion/settings.hpp"

namespace omni::plant {

/// Three values, one per wheel, in wheel order.
using PerWheel = std::array<double, kNumWheels>;

/// The rigid chassis (one Box2D body).
struct ChassisConfig {
  double mass_kg = 3.0;                      ///< whole robot; (0, 100] kg
  double yaw_inertia_kg_m2 = 0.028;          ///< about the centre of mass; (0, 100] kg m^2
  std::array<double, 2> com_offset_m{0, 0};  ///< centre of mass in the body frame; inside the wheels
  double collision_radius_m = 0.16;          ///< circle used for contacts with walls; (0, 2] m
};

/// What the H-bridge does with the motor at zero duty.
enum class ZeroPwm {
  kBrake,  ///< shorts it (slow decay, PWM on the direction pins): back-EMF brakes the wheel
  kCoast,  ///< leaves it open (PWM on an L298N's enable pin): the wheel runs free
};

/// "brake" or "coast", as robot files spell it.
[[nodiscard]] const char* to_string(ZeroPwm mode) noexcept;
/// Sets out from "brake" or "coast"; false, leaving out alone, for any other text.
[[nodiscard]] bool parse_zero_pwm(const std::string& text, ZeroPwm& out) noexcept;

/// One DC gear motor with its driver, referred to the wheel shaft (after the gearbox).
struct MotorConfig {
  double torque_constant_nm_per_a = 0.54;  ///< K = back-EMF constant, V s/rad; (0, 100]
  double resistance_ohm = 8.0;             ///< armature resistance; (0, 1000] ohm
  double gear_ratio = 50.0;                ///< motor turns per wheel turn; [1, 1000]
  double efficiency = 0.7;                 ///< gearbox efficiency on the motor torque; (0, 1]
  double coulomb_friction_nm = 0.02;       ///< gearbox dry friction at the wheel; [0, 10] N m
  double viscous_friction_nm_s = 0.0013;   ///< gearbox viscous friction; [0, 10] N m s/rad
  double wheel_inertia_kg_m2 = 2.66e-3;    ///< rotor (reflected) + gearbox + wheel; (0, 1] kg m^2
  double current_limit_a = 2.0;            ///< driver current limit; (0, 100] A
  double driver_drop_v = 0.0;              ///< H-bridge voltage drop; [0, 10] V
  double pwm_full_scale = 255.0;           ///< PWM count that means 100 % duty; [1, 65535]
  ZeroPwm zero_pwm = ZeroPwm::kBrake;      ///< the bridge at zero duty
};

/// A motor as its datasheet states it, referred to the wheel shaft (after the gearbox): a robot
/// file may give these in place of torque_constant_nm_per_a and resistance_ohm. Each is optional
/// here so that a loader can say which are missing; motor_constants() needs the rated voltage, the
/// no-load speed and one of the stall current or the stall torque.
struct MotorDatasheet {
  std::optional<double> rated_voltage_v;      ///< (0, 50] V
  std::optional<double> no_load_speed_rad_s;  ///< at the wheel, at rated voltage; (0, 1000] rad/s
  std::optional<double> stall_current_a;      ///< at rated voltage; (0, 1000] A
  std::optional<double> stall_torque_nm;      ///< at the wheel, at rated voltage; (0, 1000] N m
};

/// K and R of a motor, wheel side.
struct MotorConstants {
  double torque_constant_nm_per_a = 0.0;
  double resistance_ohm = 0.0;
};

/// Checks a datasheet's ranges and that it is complete: rated voltage, no-load speed, and exactly
/// one of stall current or stall torque. Fields are named "motor.<key>".
/// @throws omni::ConfigError naming the field (or "motor" for a missing one) and what is allowed.
void validate(const MotorDatasheet& datasheet);

/// K and R from a validated datasheet:
///   K = V / w0             friction neglected at no load (the whole rated voltage is back-EMF),
///   R = V / I_stall        or, from the stall torque,
///   R = eta K V / T_stall  the datasheet's torque is at the output shaft, after the gearbox, where
///                          the motor model gives eta K I (eta = efficiency, the gearbox's).
/// @throws omni::ConfigError naming motor.torque_constant_nm_per_a or motor.resistance_ohm when
/// the result leaves its range.
[[nodiscard]] MotorConstants motor_constants(const MotorDatasheet& datasheet, double efficiency);

/// Contact between each omni wheel and the floor.
struct TractionConfig {
  double mu = 0.5;                   ///< friction coefficient along the drive direction; (0, 2]
  double rolling_resistance = 0.06;  ///< drive-direction rolling resistance / N; [0, 1]
  double roller_resistance = 0.005;  ///< resistance of the free rollers across the wheel / N; [0, 1]
};

/// A Hall-effect encoder on each motor shaft.
struct EncoderConfig {
  int pulses_per_motor_rev = 11;         ///< edges counted per motor turn, one channel; [1, 10000]
  bool quadrature = false;               ///< count all four edges of two channels (x4)
  /// Counts per wheel turn given directly, as a datasheet states them (e.g. 1440); when set it
  /// replaces pulses x gear ratio (x4), which a robot file may then not give. [1, 1e7]
  std::optional<double> counts_per_rev;
  double missed_edge_probability = 0.0;  ///< chance an edge is not counted; [0, 1]
  double spurious_edge_probability = 0.0;  ///< chance an edge is counted twice; [0, 1]
};

/// The firmware's settings (the PI, its period, the watchdog).
struct FirmwareSettings {
  double period_s = 0.015;                ///< sample period T; a whole multiple of physics_dt_s
  double kp = 0.1;                        ///< PWM counts per rad/s; [0, 1000]
  double ki = 0.3;                        ///< PWM counts per rad/s per sample; [0, 1000]
  bool cut_at_zero_setpoint = true;       ///< a zero setpoint cuts the PWM and resets the PI
  int pwm_limit = 255;                    ///< |PWM| <= pwm_limit; [1, 32767] counts
  double command_timeout_s = 0.5;         ///< watchdog; [0, 60] s, 0 disables it
  double max_wheel_speed_rad_s = 30.0;    ///< setpoints beyond this are scaled back; (0, 1000]
  std::string wheel_controller = "pi";    ///< the built-in PI, or one registered (controllers.hpp)
  std::string body_controller = "track";  ///< the built-in tracker, or one registered
  std::map<std::string, double> controller_params;  ///< the chosen controllers' parameters
};

/// How the robot as built differs from its drawing, wheel by wheel, and how much a seeded instance
/// varies (relative standard deviations, drawn once per robot from the kRobotInstance stream).
struct ToleranceConfig {
  PerWheel wheel_radius_scale{1, 1, 1};    ///< actual r_i / nominal r; each [0.8, 1.2]
  PerWheel motor_constant_scale{1, 1, 1};  ///< actual K_i / K; each [0.5, 1.5]
  PerWheel resistance_scale{1, 1, 1};      ///< actual R_i / R; each [0.5, 1.5]
  PerWheel mount_offset_rad{0, 0, 0};      ///< drive direction error; each [-0.1745, 0.1745] rad
  double base_radius_scale = 1.0;          ///< actual R / nominal R; [0.8, 1.2]
  double wheel_radius_sd = 0.0;            ///< relative; [0, 0.05]
  double motor_constant_sd = 0.0;          ///< relative; [0, 0.2]
  double resistance_sd = 0.0;              ///< relative; [0, 0.2]
  double mount_offset_sd_rad = 0.0;        ///< [0, 0.05] rad
};

/// Simulation settings.
struct SimSettings {
  double physics_dt_s = 0.001;  ///< physics step; [0.0001, 0.01] s, a whole number of microseconds
  double battery_v = 12.0;      ///< supply voltage; (0, 50] V
  bool lifted = false;          ///< on a stand: wheels in the air, chassis held still
  std::uint64_t seed = 1;       ///< master seed of every random stream
  Pose2 start_pose;             ///< X_WB at t = 0
};

/// A static box in the arena (a wall), world frame.
struct StaticBox {
  double x_m = 0.0;
  double y_m = 0.0;
  double half_width_m = 0.5;   ///< (0, 100] m
  double half_height_m = 0.05; ///< (0, 100] m
  double angle_rad = 0.0;
};

/// A static round obstacle, world frame.
struct StaticCircle {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.1;  ///< (0, 100] m
};

/// The arena: static walls and obstacles (none by default: an open floor).
struct ArenaConfig {
  std::vector<StaticBox> boxes;
  std::vector<StaticCircle> circles;
};

/// A kicker (an optional part, the robot file's `kicker:` section): a solenoid whose plunger
/// strikes a ball lying just ahead of the robot's front, -x_B (the paper's "forward",
/// docs/kinematics.md). The firmware fires it (firmware::Command::kick, charged again after
/// recharge_s); the plant gives the ball in its zone impulse_n_s along -x_B and the chassis the
/// opposite impulse (docs/simulator.md, "A kicker").
struct KickerConfig {
  double impulse_n_s = 0.1;  ///< given to the ball along -x_B; (0, 10] N s
  double recharge_s = 1.0;   ///< after a kick, the firmware fires no other for this long; (0, 60] s
  double reach_m = 0.02;     ///< the ball's surface at most this far ahead of the chassis' circle; [0, 1] m
  double width_m = 0.08;     ///< the zone's width across x_B, centred on it; (0, 2] m
};

/// Everything about one simulated robot.
struct RobotConfig {
  /// A label for reports. The built-in defaults are not a robot anyone built: their name says so
  /// (robots/paper.yaml is the paper's robot as built, named paper).
  std::string name = "built-in defaults";
  OmniGeometry geometry;  ///< nominal: what the firmware and the odometry believe
  ChassisConfig chassis;
  MotorConfig motor;
  TractionConfig traction;
  EncoderConfig encoder;
  FirmwareSettings firmware;
  ToleranceConfig tolerances;
  SimSettings sim;
  ArenaConfig arena;
  motion::Settings motion;  ///< what the bench's tracker keeps to (docs/motion.md)
  std::optional<KickerConfig> kicker;  ///< none unless the robot file has a `kicker:` section

  /// Encoder counts per wheel revolution: encoder.counts_per_rev when given, else pulses x gear
  /// ratio (x4 with quadrature).
  [[nodiscard]] double counts_per_rev() const noexcept {
    return encoder.counts_per_rev.value_or(encoder.pulses_per_motor_rev * motor.gear_ratio *
                                           (encoder.quadrature ? 4.0 : 1.0));
  }
  /// Physics steps per firmware period (valid after validate()).
  [[nodiscard]] int steps_per_tick() const noexcept;
};

/// Standard gravity, m/s^2.
inline constexpr double kGravity = 9.80665;

/// Checks every rule. @throws omni::ConfigError naming the field (dotted path) and allowed range.
void validate(const RobotConfig& config);

/// The robot as built: per-wheel values after tolerances and the seeded instance variation.
struct RobotInstance {
  OmniGeometry geometry;        ///< actual radii and mounting offsets
  PerWheel torque_constant{};   ///< N m/A (= V s/rad)
  PerWheel resistance_ohm{};
  PerWheel normal_load_n{};     ///< from the mass and the centre of mass
};

/// Resolves the instance of a validated config (deterministic in config.sim.seed).
/// @throws omni::ConfigError if the centre of mass leaves a wheel unloaded.
[[nodiscard]] RobotInstance resolve_instance(const RobotConfig& config);

}  // namespace omni::plant
