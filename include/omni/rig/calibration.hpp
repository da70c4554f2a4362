#pragma once
// Odometry calibration on a robot file (bench/odometry_calibration.hpp, docs/kinematics.md): the
// return errors of a simulated run, and the robot file that carries the correction.

#include "omni/bench/experiment.hpp"
#include "omni/bench/odometry_calibration.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::rig {

/// Whose account of a run's ends: the floor's (ground truth) or the robot's own odometry.
enum class ReturnSource { kTruth, kOdometry };

/// Each case's runs as the scenario's return_error metric has them (each cycle's end minus its
/// start, continuous), from source, turned into the start pose's frame; with kTruth also the
/// odometry's own (ReturnRecord::odometry), where the run has it.
/// @throws std::invalid_argument naming a case without them (a scenario without metrics.return_error,
/// a case that did not run to its end, kTruth on a robot without ground truth).
[[nodiscard]] bench::ReturnRecord recorded_returns(const bench::ScenarioResult& result, const Pose2& start,
                                                   ReturnSource source);

/// Gives each case the wheel angle increments of every tick of its run, cycle by cycle, from the
/// run's kept ticks (their encoder counts; counts_per_rev the robot's), so that the model drives
/// what the robot really drove. A cycle starts at the tick before its first segment, as the
/// return_error metric's does. @throws std::invalid_argument for a case whose run kept no ticks.
void attach_recorded(std::vector<bench::CalibrationCase>& cases, const bench::ScenarioResult& result,
                     double counts_per_rev);

/// The robot with the correction in its firmware's geometry: per-wheel radii believed x c_i and the
/// base radius believed x b (what the firmware's kinematics and odometry take), and its tolerances
/// divided by the same factors, so that the robot as built stays the one it was; its name says
/// "(odometry calibrated)".
/// @throws omni::ConfigError naming the field a factor takes out of its range.
[[nodiscard]] plant::RobotConfig with_odometry_correction(const plant::RobotConfig& robot,
                                                          const bench::OdometryFactors& factors);

}  // namespace omni::rig
