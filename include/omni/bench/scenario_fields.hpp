#pragma once
// Field tables of the scenario's plain structs (omni/core/field_table.hpp): key, member, unit,
// range, doc line. bench::validate checks their ranges; omni::config reads, writes and documents
// scenario files from them (docs/scenarios.md's key table is rendered from here). The segments,
// their end conditions and the cases' overrides, which a file spells in several forms (values or
// speed and direction; exactly one end condition; optional gains), are read by hand.
//
// A table may cover part of a struct, read at its own place in the file: the fault link fields at
// faults, the cut at faults.cut, the battery sag at faults.battery_sag, all of Faults.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <variant>

#include "omni/bench/scenario.hpp"
#include "omni/core/field_table.hpp"

namespace omni::bench {

template <typename S>
using ScenarioMember =
    std::variant<double S::*, int S::*, bool S::*, std::uint64_t S::*, std::string S::*>;

template <typename S>
using ScenarioField = Field<S, ScenarioMember<S>>;

// clang-format off
inline constexpr ScenarioField<Scenario> kScenarioFields[] = {
    {.key = "name", .member = &Scenario::name, .unit = "", .bounds = std::nullopt, .doc = "what `omni-bench list` and reports call it", .rule = "required, not empty", .checked_by = CheckedBy::kRule},
    {"description", &Scenario::description, "", std::nullopt, "one line or more, printed by `omni-bench list`"},
    {"notes", &Scenario::notes, "", std::nullopt, "what the scenario chose where the paper is silent (goes into report.md)"},
    {"robot", &Scenario::robot, "", std::nullopt, "a robot in robots/ by name, or a path (relative to this file)"},
    {"seed", &Scenario::seed, "", std::nullopt, "master seed; `omni-bench run --seed` overrides it"},
    {"cycles", &Scenario::cycles, "", closed(1, 10000), "the sequence runs this many times"},
};

inline constexpr ScenarioField<Variation> kVariationFields[] = {
    {"battery_sd_v", &Variation::battery_sd_v, "V", closed(0, 2), "battery voltage per cycle ~ N(nominal, sd)"},
    {"rolling_resistance_sd", &Variation::rolling_resistance_sd, "", closed(0, 0.5), "each wheel's rolling resistance per segment ~ N(1, sd) x nominal"},
};

inline constexpr ScenarioField<Faults> kFaultFields[] = {
    {"command_loss_pct", &Faults::command_loss_pct, "%", closed(0, 100), "each command lost with this chance"},
    {"telemetry_loss_pct", &Faults::telemetry_loss_pct, "%", closed(0, 100), "each telemetry lost with this chance"},
    {"duplicate_pct", &Faults::duplicate_pct, "%", closed(0, 100), "a telemetry delivered twice"},
    {"reorder_pct", &Faults::reorder_pct, "%", closed(0, 100), "a telemetry delivered after the next one"},
    {"delay_s", &Faults::delay_s, "s", closed(0, 10), "commands arrive this late ..."},
    {"jitter_s", &Faults::jitter_s, "s", closed(0, 10), "... plus up to this, uniform"},
};

inline constexpr ScenarioField<Faults> kCutFields[] = {
    {"at_s", &Faults::cut_at_s, "s", closed(0, 86400), "nothing passes either way from here (from the run's start) ..."},
    {"duration_s", &Faults::cut_s, "s", closed(0, 86400), "... for this long; 0: no cut"},
};

inline constexpr ScenarioField<Faults> kBatterySagFields[] = {
    {"at_s", &Faults::battery_sag_at_s, "s", closed(0, 86400), "the supply falls from here ..."},
    {"volts_per_s", &Faults::battery_sag_v_per_s, "V/s", closed(0, 100), "... at this rate; 0: no sag ..."},
    {"min_v", &Faults::battery_min_v, "V", closed(0, 50), "... down to this floor"},
};

inline constexpr ScenarioField<WheelFault> kWheelFaultFields[] = {
    {.key = "wheel", .member = &WheelFault::wheel, .unit = "", .bounds = std::nullopt, .doc = "which wheel", .rule = "1, 2 or 3; required (0: no fault)", .checked_by = CheckedBy::kRule},
    {"at_s", &WheelFault::at_s, "s", closed(0, 86400), "from the run's start"},
};

inline constexpr ScenarioField<StepResponseSpec> kStepResponseFields[] = {
    {"wheel", &StepResponseSpec::wheel, "", closed(1, 3), "the wheel whose step response is measured"},
    {"settle_band_pct", &StepResponseSpec::settle_band_pct, "%", above(0, 100), "the settling band, % of the setpoint"},
};

inline constexpr ScenarioField<DriftSpec> kDriftFields[] = {
    {"at_distance_m", &DriftSpec::at_distance_m, "m", above(0, 1e4), "lateral drift when this far along the first moving segment's direction"},
};

inline constexpr ScenarioField<DirectionSpec> kDirectionFields[] = {
    {"at_x_m", &DirectionSpec::at_x_m, "m", closed(-1e4, 1e4), "actual direction of travel from the start to where x reaches this"},
};

inline constexpr ScenarioField<KinematicsCheckSpec> kKinematicsCheckFields[] = {
    {"vx", &KinematicsCheckSpec::vx, "m/s", closed(-100, 100), "world twist, x"},
    {"vy", &KinematicsCheckSpec::vy, "m/s", closed(-100, 100), "world twist, y"},
    {"omega", &KinematicsCheckSpec::omega, "rad/s", closed(-1000, 1000), "world twist, turn rate"},
    {"theta_deg", &KinematicsCheckSpec::theta_deg, "deg", closed(-3600, 3600), "heading"},
};
inline constexpr ScenarioField<MotionSpec> kGotoFields[] = {
    {"x_m", &MotionSpec::x_m, "m", closed(-1e4, 1e4), "goal x, world frame"},
    {"y_m", &MotionSpec::y_m, "m", closed(-1e4, 1e4), "goal y, world frame"},
    {"theta_deg", &MotionSpec::theta_deg, "deg", closed(-3600, 3600), "heading at the goal, world frame (reached the shorter way round)"},
};

inline constexpr ScenarioField<MotionSpec> kPathFields[] = {
    {"speed_mps", &MotionSpec::speed_mps, "m/s", above(0, 10), "cruise speed along the legs"},
    {.key = "corner_speed_mps", .member = &MotionSpec::corner_speed_mps, .unit = "m/s", .bounds = closed(0, 10),
     .doc = "speed through each inner waypoint (less where a leg is too short)", .rule = "at most speed_mps"},
};

inline constexpr ScenarioField<MotionSpec> kCircleFields[] = {
    {"radius_m", &MotionSpec::radius_m, "m", above(0, 100), "counterclockwise from the start, its centre radius_m to the robot's left"},
    {"speed_mps", &MotionSpec::speed_mps, "m/s", above(0, 10), "speed along it"},
    {"laps", &MotionSpec::laps, "", above(0, 1000), "laps, from rest to rest"},
};

inline constexpr ScenarioField<MotionSpec> kFigureEightFields[] = {
    {"size_m", &MotionSpec::size_m, "m", above(0, 100), "its length along the start heading (its width is half)"},
    {"speed_mps", &MotionSpec::speed_mps, "m/s", above(0, 10), "speed along it"},
    {"laps", &MotionSpec::laps, "", above(0, 1000), "laps, from rest to rest"},
};

inline constexpr ScenarioField<TargetSpec> kTargetFields[] = {
    {"x_m", &TargetSpec::x_m, "m", closed(-1e4, 1e4), "where the target is when the segment starts, world frame"},
    {"y_m", &TargetSpec::y_m, "m", closed(-1e4, 1e4), "where the target is when the segment starts, world frame"},
    {"vx_mps", &TargetSpec::vx_mps, "m/s", closed(-10, 10), "its velocity, world frame"},
    {"vy_mps", &TargetSpec::vy_mps, "m/s", closed(-10, 10), "its velocity, world frame"},
};

inline constexpr ScenarioField<TargetSpec> kTargetBoundsFields[] = {
    {"x_min_m", &TargetSpec::x_min_m, "m", closed(-1e4, 1e4), "with `bounds` given, the box it bounces in (it starts inside); without, it goes on in a straight line"},
    {.key = "x_max_m", .member = &TargetSpec::x_max_m, .unit = "m", .bounds = closed(-1e4, 1e4), .doc = "", .rule = "more than x_min_m"},
    {"y_min_m", &TargetSpec::y_min_m, "m", closed(-1e4, 1e4), ""},
    {.key = "y_max_m", .member = &TargetSpec::y_max_m, .unit = "m", .bounds = closed(-1e4, 1e4), .doc = "", .rule = "more than y_min_m"},
};

inline constexpr ScenarioField<CameraSpec> kCameraFields[] = {
    {"rate_hz", &CameraSpec::rate_hz, "Hz", above(0, 1000), "frames a second"},
    {"position_sd_m", &CameraSpec::position_sd_m, "m", closed(0, 1), "noise on x and on y (normal, seeded)"},
    {"heading_sd_deg", &CameraSpec::heading_sd_deg, "deg", closed(0, 90), "noise on the heading"},
    {"latency_s", &CameraSpec::latency_s, "s", closed(0, 1), "from a frame's capture to the bench"},
    {"drop_pct", &CameraSpec::drop_pct, "%", closed(0, 100), "frames lost"},
    {"gain", &CameraSpec::gain, "", above(0, 1), "the share of a frame's disagreement with the estimate the filter takes"},
};

inline constexpr ScenarioField<TeamPose> kTeamPoseFields[] = {
    {"x_m", &TeamPose::x_m, "m", closed(-1e4, 1e4), "where the robot starts, world frame"},
    {"y_m", &TeamPose::y_m, "m", closed(-1e4, 1e4), ""},
    {"theta_deg", &TeamPose::theta_deg, "deg", closed(-360, 360), "its heading"},
};

inline constexpr ScenarioField<BallSpec> kBallFields[] = {
    {"x_m", &BallSpec::x_m, "m", closed(-1e4, 1e4), "where the ball starts, at rest"},
    {"y_m", &BallSpec::y_m, "m", closed(-1e4, 1e4), ""},
    {"mass_kg", &BallSpec::mass_kg, "kg", above(0, 10), "the SSL ball's 46 g by default"},
    {"radius_m", &BallSpec::radius_m, "m", above(0, 1), "43 mm across by default"},
    {"rolling_resistance", &BallSpec::rolling_resistance, "", closed(0, 1), "it slows by this times g while it rolls"},
    {"restitution", &BallSpec::restitution, "", closed(0, 1), "of its bounces (down to 0.1 m/s)"},
    {"friction", &BallSpec::friction, "", closed(0, 2), "against robots and walls"},
};

inline constexpr ScenarioField<Tolerance> kToleranceFields[] = {
    {"position_m", &Tolerance::position_m, "m", above(0, 10), "a motion segment has reached its goal within this distance ..."},
    {"heading_deg", &Tolerance::heading_deg, "deg", above(0, 180), "... and this heading error (an intercept: within position_m of the target)"},
};
// clang-format on

/// A table as the span the readers and checkers take.
template <typename S, std::size_t N>
constexpr std::span<const ScenarioField<S>> table(const ScenarioField<S> (&fields)[N]) {
  return fields;
}

}  // namespace omni::bench
