#pragma once
// The field table of every RobotConfig section: key, member, unit, range, doc line, one line each.
// plant::validate() checks the ranges from here; omni::config reads and writes robot files from
// here and renders the key table of docs/robot-config.md from here (a test compares the two).
// Defaults are the members' own initialisers (RobotConfig{}), not restated.
//
// To add a parameter: add the member (with its default) to its struct in robot_config.hpp and one
// line below. A rule across fields goes in validate() and in the line's `rule` text.

#include <array>
#include <cstdint>
#include <map>
#include <numbers>
#include <string>
#include <optional>
#include <span>
#include <variant>
#include <vector>

#include "omni/core/field_table.hpp"
#include "omni/core/kinematics.hpp"
#include "omni/core/se2.hpp"
#include "omni/firmware/firmware_core.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::plant {

/// The kinds of member a robot table points at. A Pose2 or a list of boxes or circles is a nested
/// map (or a list of maps) in the file, read with its own table (fields_of<T>()).
template <typename S>
using RobotMember =
    std::variant<double S::*, int S::*, bool S::*, std::uint64_t S::*, std::optional<double> S::*,
                 PerWheel S::*, std::optional<PerWheel> S::*, std::array<double, 2> S::*, ZeroPwm S::*,
                 Pose2 S::*, std::vector<StaticBox> S::*, std::vector<StaticCircle> S::*,
                 std::string S::*, std::map<std::string, double> S::*>;

template <typename S>
using RobotField = Field<S, RobotMember<S>>;

/// The bounds of a firmware rule.
constexpr Bounds bounds_of(const firmware::FieldRule& rule) {
  return {rule.lo, rule.hi, rule.lo_open};
}

/// Drive-direction error allowed per wheel, rad (about 10 deg).
inline constexpr double kMaxMountToleranceRad = 0.1745;

// clang-format off
inline constexpr RobotField<OmniGeometry> kGeometryFields[] = {
    {.key = "wheel_radius_m", .member = &OmniGeometry::wheel_radius_m, .unit = "m",
     .bounds = above(0.0, kMaxWheelRadiusM), .doc = "nominal wheel radius r",
     .checked_by = CheckedBy::kElsewhere},
    {.key = "wheel_radii_m", .member = &OmniGeometry::wheel_radii_m, .unit = "m",
     .bounds = above(0.0, kMaxWheelRadiusM),
     .doc = "per-wheel radii r_i in place of wheel_radius_m, wheel by wheel (a calibration's result): "
            "what the firmware's kinematics and the odometry take; the true radius is r_i times "
            "`tolerances.wheel_radius_scale`",
     .checked_by = CheckedBy::kElsewhere},
    {.key = "base_radius_m", .member = &OmniGeometry::base_radius_m, .unit = "m",
     .bounds = above(0.0, kMaxBaseRadiusM), .doc = "centre to wheel contact, R",
     .checked_by = CheckedBy::kElsewhere},
    {.key = "wheel_angles_deg", .member = &OmniGeometry::wheel_angles_rad, .unit = "rad",
     .bounds = closed(-kMaxWheelAngleRad, kMaxWheelAngleRad),
     .doc = "where the three wheels sit, counter-clockwise from x_B (exactly three: the robot has three)",
     .rule = "each 1 deg or more from the others, a well-conditioned layout",
     .name = "wheel_angles_rad", .in_degrees = true, .checked_by = CheckedBy::kElsewhere},
};

inline constexpr RobotField<ChassisConfig> kChassisFields[] = {
    {"mass_kg", &ChassisConfig::mass_kg, "kg", above(0, 100), "the whole robot"},
    {"yaw_inertia_kg_m2", &ChassisConfig::yaw_inertia_kg_m2, "kg m^2", above(0, 100), "about the centre of mass"},
    {.key = "com_offset_m", .member = &ChassisConfig::com_offset_m, .unit = "m", .bounds = std::nullopt,
     .doc = "centre of mass in the body frame; sets the wheel loads",
     .rule = "each in [-R, R], and inside the triangle of the wheel contacts",
     .checked_by = CheckedBy::kRule},
    {"collision_radius_m", &ChassisConfig::collision_radius_m, "m", above(0, 2), "the circle that touches walls"},
};

inline constexpr RobotField<MotorConfig> kMotorFields[] = {
    {"torque_constant_nm_per_a", &MotorConfig::torque_constant_nm_per_a, "N m/A", above(0, 100), "K, after the gearbox (N m/A = V s/rad)"},
    {"resistance_ohm", &MotorConfig::resistance_ohm, "ohm", above(0, 1000), "armature resistance"},
    {"gear_ratio", &MotorConfig::gear_ratio, "", closed(1, 1000), "motor turns per wheel turn (sets the encoder counts)"},
    {"efficiency", &MotorConfig::efficiency, "", above(0, 1), "gearbox efficiency on the motor torque"},
    {"coulomb_friction_nm", &MotorConfig::coulomb_friction_nm, "N m", closed(0, 10), "gearbox dry friction at the wheel"},
    {"viscous_friction_nm_s", &MotorConfig::viscous_friction_nm_s, "N m s/rad", closed(0, 10), "gearbox viscous friction"},
    {"wheel_inertia_kg_m2", &MotorConfig::wheel_inertia_kg_m2, "kg m^2", above(0, 1), "rotor (reflected through the gearbox), gearbox and wheel"},
    {"current_limit_a", &MotorConfig::current_limit_a, "A", above(0, 100), "driver current limit"},
    {"driver_drop_v", &MotorConfig::driver_drop_v, "V", closed(0, 10), "H-bridge voltage drop"},
    {"pwm_full_scale", &MotorConfig::pwm_full_scale, "counts", closed(1, 65535), "the PWM count that means 100 % duty"},
    {"zero_pwm", &MotorConfig::zero_pwm, "", std::nullopt, "the bridge at zero duty: `brake` shorts the motor (slow decay, PWM on the direction pins), `coast` leaves it open (PWM on an L298N's enable pin)"},
};

// In the motor section of a file, in place of torque_constant_nm_per_a and resistance_ohm.
inline constexpr RobotField<MotorDatasheet> kMotorDatasheetFields[] = {
    {.key = "rated_voltage_v", .member = &MotorDatasheet::rated_voltage_v, .unit = "V", .bounds = above(0, 50),
     .doc = "datasheet: the voltage its numbers are given at; K = rated_voltage_v / no_load_speed_rad_s",
     .rule = "with no_load_speed_rad_s and one of stall_current_a, stall_torque_nm; not with torque_constant_nm_per_a or resistance_ohm"},
    {.key = "no_load_speed_rad_s", .member = &MotorDatasheet::no_load_speed_rad_s, .unit = "rad/s", .bounds = above(0, 1000),
     .doc = "datasheet: no-load speed at the wheel (after the gearbox)"},
    {.key = "stall_current_a", .member = &MotorDatasheet::stall_current_a, .unit = "A", .bounds = above(0, 1000),
     .doc = "datasheet: stall current; R = rated_voltage_v / stall_current_a", .rule = "or stall_torque_nm, not both"},
    {.key = "stall_torque_nm", .member = &MotorDatasheet::stall_torque_nm, .unit = "N m", .bounds = above(0, 1000),
     .doc = "datasheet: stall torque at the wheel; R = efficiency K rated_voltage_v / stall_torque_nm", .rule = "or stall_current_a, not both"},
};

inline constexpr RobotField<TractionConfig> kTractionFields[] = {
    {"mu", &TractionConfig::mu, "", above(0, 2), "friction along the drive direction: the force is capped at mu N"},
    {"rolling_resistance", &TractionConfig::rolling_resistance, "", closed(0, 1), "drive-direction rolling resistance, as a fraction of N, on the wheel spin"},
    {"roller_resistance", &TractionConfig::roller_resistance, "", closed(0, 1), "resistance of the free rollers across the wheel, fraction of N"},
};

inline constexpr RobotField<EncoderConfig> kEncoderFields[] = {
    {"pulses_per_motor_rev", &EncoderConfig::pulses_per_motor_rev, "edges", closed(1, 10000), "edges counted per motor turn on one channel"},
    {"quadrature", &EncoderConfig::quadrature, "", std::nullopt, "count four edges of two channels (x4)"},
    {.key = "counts_per_rev", .member = &EncoderConfig::counts_per_rev, .unit = "counts",
     .bounds = bounds_of(firmware::kCountsPerRevRule),
     .doc = "counts per wheel turn as a datasheet gives them (e.g. 1440), in place of pulses x gear ratio (x4)",
     .rule = "not with `pulses_per_motor_rev` or `quadrature`"},
    {"missed_edge_probability", &EncoderConfig::missed_edge_probability, "", closed(0, 1), "chance that an edge is not counted"},
    {"spurious_edge_probability", &EncoderConfig::spurious_edge_probability, "", closed(0, 1), "chance that an edge is counted twice"},
};

inline constexpr RobotField<FirmwareSettings> kFirmwareFields[] = {
    {.key = "period_s", .member = &FirmwareSettings::period_s, .unit = "s",
     .bounds = bounds_of(firmware::kPeriodRule), .doc = "PI sample period T",
     .rule = "a whole multiple of `sim.physics_dt_s`", .checked_by = CheckedBy::kElsewhere},
    {.key = "kp", .member = &FirmwareSettings::kp, .unit = "PWM counts per rad/s",
     .bounds = bounds_of(firmware::kKpRule), .doc = "proportional gain of eq. 11",
     .checked_by = CheckedBy::kElsewhere},
    {.key = "ki", .member = &FirmwareSettings::ki, .unit = "PWM counts per rad/s per sample",
     .bounds = bounds_of(firmware::kKiRule), .doc = "integral gain of eq. 11 (per sample of T)",
     .checked_by = CheckedBy::kElsewhere},
    {"cut_at_zero_setpoint", &FirmwareSettings::cut_at_zero_setpoint, "", std::nullopt, "a zero setpoint cuts the PWM and resets the PI"},
    {.key = "pwm_limit", .member = &FirmwareSettings::pwm_limit, .unit = "counts",
     .bounds = bounds_of(firmware::kPwmLimitRule),
     .doc = "the PI output and raw PWM are clamped to +-pwm_limit",
     .checked_by = CheckedBy::kElsewhere},
    {.key = "command_timeout_s", .member = &FirmwareSettings::command_timeout_s, .unit = "s",
     .bounds = bounds_of(firmware::kCommandTimeoutRule),
     .doc = "watchdog: no command for this long cuts the PWM; 0 disables it",
     .checked_by = CheckedBy::kElsewhere},
    {.key = "max_wheel_speed_rad_s", .member = &FirmwareSettings::max_wheel_speed_rad_s,
     .unit = "rad/s", .bounds = bounds_of(firmware::kMaxWheelSpeedRule),
     .doc = "setpoints beyond this are scaled back together", .checked_by = CheckedBy::kElsewhere},
    {.key = "wheel_controller", .member = &FirmwareSettings::wheel_controller, .unit = "", .bounds = std::nullopt,
     .doc = "the wheel-speed controller: `pi` (the paper's PI) or one the running program registered (docs/own-controller.md)",
     .rule = "a registered name", .checked_by = CheckedBy::kElsewhere},
    {.key = "body_controller", .member = &FirmwareSettings::body_controller, .unit = "", .bounds = std::nullopt,
     .doc = "the motion modes' tracker: `track` (docs/motion.md) or one the running program registered",
     .rule = "a registered name", .checked_by = CheckedBy::kElsewhere},
    {.key = "controller_params", .member = &FirmwareSettings::controller_params, .unit = "", .bounds = std::nullopt,
     .doc = "the chosen controllers' parameters by key, e.g. `{kff: 0.9}`; left out: their defaults",
     .rule = "the keys and ranges the controllers registered", .checked_by = CheckedBy::kElsewhere},
};

inline constexpr RobotField<ToleranceConfig> kToleranceFields[] = {
    {"wheel_radius_scale", &ToleranceConfig::wheel_radius_scale, "", closed(0.8, 1.2), "actual r_i / nominal r"},
    {"motor_constant_scale", &ToleranceConfig::motor_constant_scale, "", closed(0.5, 1.5), "actual K_i / K"},
    {"resistance_scale", &ToleranceConfig::resistance_scale, "", closed(0.5, 1.5), "actual R_i / R"},
    {.key = "mount_offset_deg", .member = &ToleranceConfig::mount_offset_rad, .unit = "rad",
     .bounds = closed(-kMaxMountToleranceRad, kMaxMountToleranceRad),
     .doc = "drive direction error of each wheel", .name = "mount_offset_rad", .in_degrees = true},
    {"base_radius_scale", &ToleranceConfig::base_radius_scale, "", closed(0.8, 1.2),
     "actual R / nominal R: the wheel contacts' true distance from the centre"},
    {"wheel_radius_sd", &ToleranceConfig::wheel_radius_sd, "", closed(0, 0.05), "seeded relative variation of each radius"},
    {"motor_constant_sd", &ToleranceConfig::motor_constant_sd, "", closed(0, 0.2), "seeded relative variation of each K"},
    {"resistance_sd", &ToleranceConfig::resistance_sd, "", closed(0, 0.2), "seeded relative variation of each R"},
    {.key = "mount_offset_sd_deg", .member = &ToleranceConfig::mount_offset_sd_rad, .unit = "rad",
     .bounds = closed(0, 0.05), .doc = "seeded variation of each mounting angle",
     .name = "mount_offset_sd_rad", .in_degrees = true},
};

inline constexpr RobotField<Pose2> kStartPoseFields[] = {
    {.key = "x_m", .member = &Pose2::x, .unit = "m", .bounds = closed(-1e4, 1e4), .doc = "x of the start, world frame", .name = "x"},
    {.key = "y_m", .member = &Pose2::y, .unit = "m", .bounds = closed(-1e4, 1e4), .doc = "y of the start, world frame", .name = "y"},
    {.key = "theta_deg", .member = &Pose2::theta, .unit = "rad", .bounds = closed(-1e3, 1e3),
     .doc = "heading at the start", .name = "theta", .in_degrees = true},
};

inline constexpr RobotField<SimSettings> kSimFields[] = {
    {.key = "physics_dt_s", .member = &SimSettings::physics_dt_s, .unit = "s",
     .bounds = closed(1e-4, 1e-2), .doc = "physics step", .rule = "a whole number of microseconds"},
    {"battery_v", &SimSettings::battery_v, "V", above(0, 50), "supply voltage"},
    {"lifted", &SimSettings::lifted, "", std::nullopt, "on a stand: wheels in the air, chassis held still (the paper's \"no load\")"},
    {"seed", &SimSettings::seed, "", std::nullopt, "master seed of every random stream"},
    {"start_pose", &SimSettings::start_pose, "", std::nullopt, "pose at t = 0"},
};

inline constexpr RobotField<StaticBox> kBoxFields[] = {
    {"x_m", &StaticBox::x_m, "m", closed(-1e4, 1e4), "centre x, world frame"},
    {"y_m", &StaticBox::y_m, "m", closed(-1e4, 1e4), "centre y, world frame"},
    {"half_width_m", &StaticBox::half_width_m, "m", above(0, 100), "half its size along its x"},
    {"half_height_m", &StaticBox::half_height_m, "m", above(0, 100), "half its size along its y"},
    {.key = "angle_deg", .member = &StaticBox::angle_rad, .unit = "rad", .bounds = closed(-1e3, 1e3),
     .doc = "its turn from the world's x", .name = "angle_rad", .in_degrees = true},
};

inline constexpr RobotField<StaticCircle> kCircleFields[] = {
    {"x_m", &StaticCircle::x_m, "m", closed(-1e4, 1e4), "centre x, world frame"},
    {"y_m", &StaticCircle::y_m, "m", closed(-1e4, 1e4), "centre y, world frame"},
    {"radius_m", &StaticCircle::radius_m, "m", above(0, 100), "its radius"},
};

inline constexpr RobotField<ArenaConfig> kArenaFields[] = {
    {"boxes", &ArenaConfig::boxes, "", std::nullopt, "walls"},
    {"circles", &ArenaConfig::circles, "", std::nullopt, "posts (round obstacles)"},
};
inline constexpr RobotField<motion::Settings> kMotionFields[] = {
    {"top_speed_mps", &motion::Settings::top_speed_mps, "m/s", above(0, 100), "top linear speed (Table 3: 1.13)"},
    {"top_acceleration_mps2", &motion::Settings::top_acceleration_mps2, "m/s^2", above(0, 100), "top linear acceleration (Table 3: 0.869)"},
    {"top_turn_rate_rad_s", &motion::Settings::top_turn_rate_rad_s, "rad/s", above(0, 1000), "top turn rate (Table 3: 7.5)"},
    {"top_angular_acceleration_rad_s2", &motion::Settings::top_angular_acceleration_rad_s2, "rad/s^2", above(0, 1000), "top angular acceleration (Table 3: 6.63)"},
    {"margin", &motion::Settings::margin, "", closed(0, 0.95), "plans keep (1 - margin) of each top value, headroom for the tracker's corrections"},
    {.key = "k_position_per_s", .member = &motion::Settings::k_position_per_s, .unit = "1/s",
     .bounds = closed(0, 50), .doc = "tracker gain on the world-frame position error",
     .rule = "times `firmware.period_s` at most 1"},
    {.key = "k_heading_per_s", .member = &motion::Settings::k_heading_per_s, .unit = "1/s",
     .bounds = closed(0, 50), .doc = "tracker gain on the heading error",
     .rule = "times `firmware.period_s` at most 1"},
    {"lead_s", &motion::Settings::lead_s, "s", closed(0, 5), "the feedforward velocity is the reference's this far ahead: the lag of the wheels' velocity loop"},
    {"replan_threshold_m", &motion::Settings::replan_threshold_m, "m", above(0, 100), "a goal or an intercept is planned again from the estimate when the reference is this far from it"},
};
inline constexpr RobotField<KickerConfig> kKickerFields[] = {
    {"impulse_n_s", &KickerConfig::impulse_n_s, "N s", above(0, 10), "given to a ball in the zone along the robot's front, -x_B (the chassis takes the opposite)"},
    {"recharge_s", &KickerConfig::recharge_s, "s", above(0, 60), "after a kick the firmware fires no other for this long"},
    {"reach_m", &KickerConfig::reach_m, "m", closed(0, 1), "the zone's depth: the ball's surface at most this far ahead of the chassis' collision circle"},
    {"width_m", &KickerConfig::width_m, "m", above(0, 2), "the zone's width across x_B, centred on it"},
};
// clang-format on

/// The table of a struct that robot files hold (a section, a start pose, a box, a circle).
template <typename T>
constexpr std::span<const RobotField<T>> fields_of();
template <>
constexpr std::span<const RobotField<OmniGeometry>> fields_of() { return kGeometryFields; }
template <>
constexpr std::span<const RobotField<ChassisConfig>> fields_of() { return kChassisFields; }
template <>
constexpr std::span<const RobotField<MotorConfig>> fields_of() { return kMotorFields; }
template <>
constexpr std::span<const RobotField<MotorDatasheet>> fields_of() { return kMotorDatasheetFields; }
template <>
constexpr std::span<const RobotField<TractionConfig>> fields_of() { return kTractionFields; }
template <>
constexpr std::span<const RobotField<EncoderConfig>> fields_of() { return kEncoderFields; }
template <>
constexpr std::span<const RobotField<FirmwareSettings>> fields_of() { return kFirmwareFields; }
template <>
constexpr std::span<const RobotField<ToleranceConfig>> fields_of() { return kToleranceFields; }
template <>
constexpr std::span<const RobotField<Pose2>> fields_of() { return kStartPoseFields; }
template <>
constexpr std::span<const RobotField<SimSettings>> fields_of() { return kSimFields; }
template <>
constexpr std::span<const RobotField<StaticBox>> fields_of() { return kBoxFields; }
template <>
constexpr std::span<const RobotField<StaticCircle>> fields_of() { return kCircleFields; }
template <>
constexpr std::span<const RobotField<ArenaConfig>> fields_of() { return kArenaFields; }
template <>
constexpr std::span<const RobotField<motion::Settings>> fields_of() { return kMotionFields; }
template <>
constexpr std::span<const RobotField<KickerConfig>> fields_of() { return kKickerFields; }

/// The optional `kicker:` section: absent from a robot file (and from what one writes back) when
/// the robot has none, so no robot without a kicker reads or writes differently.
inline constexpr const char* kKickerSectionKey = "kicker";
inline constexpr const char* kKickerSectionDoc =
    "an optional solenoid kicker at the robot's front, -x_B (docs/simulator.md, \"A kicker\"); "
    "left out: the robot has none";

/// One section of a robot file: its key, what it is, and where RobotConfig holds it.
template <typename S>
struct Section {
  const char* key;
  const char* doc;
  S RobotConfig::*member;
};

/// Calls visit(section) for each section of a robot file, in file order (the name, a plain text
/// key, comes before them all and is no section).
template <typename Visit>
constexpr void for_each_section(Visit&& visit) {
  visit(Section<OmniGeometry>{"geometry", "what the firmware and the odometry believe (docs/kinematics.md)", &RobotConfig::geometry});
  visit(Section<ChassisConfig>{"chassis", "the rigid body", &RobotConfig::chassis});
  visit(Section<MotorConfig>{"motor", "one DC gear motor per wheel, referred to the wheel shaft", &RobotConfig::motor});
  visit(Section<TractionConfig>{"traction", "each wheel on the floor", &RobotConfig::traction});
  visit(Section<EncoderConfig>{"encoder", "a Hall encoder on each motor shaft", &RobotConfig::encoder});
  visit(Section<FirmwareSettings>{"firmware", "the firmware's settings", &RobotConfig::firmware});
  visit(Section<ToleranceConfig>{"tolerances", "the robot as built", &RobotConfig::tolerances});
  visit(Section<SimSettings>{"sim", "simulation settings", &RobotConfig::sim});
  visit(Section<ArenaConfig>{"arena", "static walls and obstacles; none by default", &RobotConfig::arena});
  visit(Section<motion::Settings>{"motion", "the limits and gains of the bench's motion control (docs/motion.md)", &RobotConfig::motion});
}

}  // namespace omni::plant
