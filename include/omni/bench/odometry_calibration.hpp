#pragma once
// Odometry calibration from return errors, UMBmark's way for a three-wheel omni robot
// (docs/kinematics.md, "Calibrating the odometry"): the robot drives closed paths by its own
// odometry (squares both ways, turns on the spot; a straight line for the scale), and where it
// really stops says how its true kinematics differ from the ones the firmware believes. The
// correction is the per-wheel effective radius factors c_i and the effective base radius factor b
// (true = c_i x believed, b x believed) whose kinematics, driven by the believed odometry, best give
// the return errors measured: a least-squares fit of the omni kinematics to the systematic errors.

#include <array>
#include <map>
#include <string>
#include <vector>

#include "omni/bench/scenario.hpp"
#include "omni/core/kinematics.hpp"
#include "omni/core/se2.hpp"

namespace omni::bench {

/// One case of a calibration scenario as its odometry drives it: each leg's body displacement from
/// one goto target to the next (a translation at a held heading or a turn in place), from the start
/// pose, for `cycles` cycles; `commanded` is where a cycle is sent (its last target), relative to
/// the start.
struct CalibrationCase {
  std::string name;
  int cycles = 1;
  std::vector<Twist2> legs;  ///< (dx m, dy m, dtheta rad) in the body frame at the leg's start
  Pose2 commanded;           ///< the last target less the start: a closed path's is (0, 0, whole turns)
  /// Where the run was recorded (its telemetry's counts): per cycle, each tick's wheel angle
  /// increments, rad. Given, the model drives the true kinematics with these in place of the legs:
  /// exact whatever path the odometry took (a goto's heading wanders by several degrees while it
  /// accelerates, which the legs do not know).
  std::vector<std::vector<std::array<double, 3>>> recorded;
};

/// The cases of a scenario whose sequences are goto segments (stops and other segments that do not
/// move the odometry's goal between them are skipped).
/// @throws std::invalid_argument naming the case and segment for a motion segment that is not a
/// goto, or a leg that both translates and turns (its wheel turns depend on the path between).
[[nodiscard]] std::vector<CalibrationCase> calibration_cases(const Scenario& scenario, const Pose2& start = {});

/// A run's end minus its start, world frame = the start's frame (heading unwrapped), m and rad.
struct Displacement {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
  friend bool operator==(const Displacement&, const Displacement&) = default;
};

/// What was measured: each case's runs, by case name, in the order they ran.
struct ReturnRecord {
  /// True: each run started where the one before ended (a scenario's cycles); false: each was put
  /// back on the start mark (UMBmark by hand).
  bool continuous = true;
  std::map<std::string, std::vector<Displacement>> runs;
  /// Where the robot's own odometry says each run ended (a case may have none): a goto stops within
  /// its tolerance of the target, short of it on a straight line, and that shortfall is not an
  /// odometry error. Given, each run's last leg ends there instead of on the target.
  std::map<std::string, std::vector<Displacement>> odometry;
  /// The residuals' scales: how far a run may end from its goal by itself (the goto's tolerance).
  double position_sd_m = 0.01;
  double heading_sd_rad = deg_to_rad(1.0);
};

/// The correction: true = factor x believed.
struct OdometryFactors {
  std::array<double, 3> radius{1.0, 1.0, 1.0};
  double base = 1.0;
};

/// The believed geometry with the factors applied (per-wheel radii, base radius).
[[nodiscard]] OmniGeometry corrected(const OmniGeometry& believed, const OdometryFactors& f);

/// Where each run of each case ends, predicted for a robot whose true kinematics are believed x
/// factors, driven by the believed odometry: each leg's wheel turns are what the believed
/// kinematics give for it, the true motion what the true ones make of them (one exact SE(2) step a
/// leg). With odometry (ReturnRecord::odometry), a run's last leg ends where its odometry did. A case
/// with recorded increments is driven by them instead, a tick at a time.
[[nodiscard]] std::map<std::string, std::vector<Displacement>> predict_runs(
    const OmniGeometry& believed, const OdometryFactors& factors, const std::vector<CalibrationCase>& cases,
    bool continuous, const std::map<std::string, std::vector<Displacement>>& odometry = {});

/// UMBmark's figures of a case's runs: the centroid of their return errors (end minus commanded
/// end) and the largest single one, m.
struct ReturnSummary {
  double centroid_x_m = 0.0;
  double centroid_y_m = 0.0;
  double centroid_m = 0.0;
  double largest_m = 0.0;
  double mean_heading_error_rad = 0.0;
};
[[nodiscard]] ReturnSummary summarise(const CalibrationCase& c, const std::vector<Displacement>& runs);

struct OdometryCalibration {
  OdometryFactors factors;
  std::array<double, 4> standard_error{};  ///< c1, c2, c3, b
  /// False: no open path among the runs, so a scale common to the radii and the base radius leaves
  /// every return error as it is; the mean radius factor is then held at 1.
  bool scale_observed = false;
  double rms_before = 0.0;  ///< weighted residual RMS at factors 1 (the believed kinematics)
  double rms_after = 0.0;   ///< at the solution
  int residuals = 0;        ///< measured components used
  int iterations = 0;
  bool converged = false;   ///< the last Gauss-Newton step was under 1e-10 (30 steps at most)
};

/// Fits the factors to the measured runs (Gauss-Newton on the weighted residuals of position and
/// heading, numerical derivatives).
/// @throws std::invalid_argument naming a case of the record that the scenario does not have, a
/// case with no runs, or runs that do not determine the correction (what they lack).
[[nodiscard]] OdometryCalibration calibrate_odometry(const OmniGeometry& believed,
                                                     const std::vector<CalibrationCase>& cases,
                                                     const ReturnRecord& record);

}  // namespace omni::bench
