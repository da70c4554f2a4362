#pragma once
// Where a simulated run's odometry error comes from (docs/odometry-budget.md). One run, one path:
// beside the firmware's odometry (encoder counts, read at each firmware tick, through the nominal
// geometry) the probe keeps the seven others that differ from it in any of three estimator-side
// causes, each removed on its own and in every combination, on the very same motion:
//   quantisation: whole encoder counts, or the true wheel angle (an encoder of unlimited resolution);
//   timing:       increments taken at each firmware tick, or at each physics step;
//   geometry:     the nominal geometry the firmware uses, or the instance's true radii and mounting.
// The ideal odometry (true angles, every physics step, true geometry) sees where the wheels as they
// turned would take a robot whose wheels grip: what it misses is wheel slip, and the simulator's own
// chassis step. The two are told apart by a ninth integral, of the chassis twist itself taken every
// physics step with the exact SE(2) step: where it parts from the ideal odometry the wheels slipped
// (against the floor, or a wall held the chassis); where it parts from the truth, Box2D's step
// (position along the velocity, heading apart) differs from the exact one, an error of the
// simulation that a robot on a floor does not have (first order in the physics step). Replaying the run with a cause
// removed would answer another question: the firmware steers by its odometry and its kinematics, so
// the path itself moves (Fig. 9's true drift moves from 0.149 to 0.130 m when the firmware is given
// the true radii), and one run's error would be compared with another path's.
// The PI's tracking is not a cause of odometry error but of path error, reported apart: the ideal
// odometry against the commanded path (each tick's wheel setpoints met exactly over its period,
// through the true geometry).

#include <array>
#include <cstdint>
#include <vector>

#include "omni/core/kinematics.hpp"
#include "omni/core/odometry.hpp"
#include "omni/core/se2.hpp"

namespace omni::bench {

/// The estimator-side causes, in the order of OdometryBudget's arrays.
enum class OdometryCause { kQuantisation, kTiming, kGeometry };
inline constexpr int kOdometryCauses = 3;
/// "quantisation", "timing", "geometry".
[[nodiscard]] const char* to_string(OdometryCause cause) noexcept;

/// An estimate minus the truth (or one estimate minus another): world-frame position, m, and the
/// heading, rad, not wrapped (both poses count whole turns: an odometry that believes it turned
/// nine times on a stand errs by nine turns).
struct PoseError {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
  [[nodiscard]] double position_m() const noexcept;
};
[[nodiscard]] PoseError operator-(const PoseError& a, const PoseError& b) noexcept;
/// a's place minus b's.
[[nodiscard]] PoseError pose_error(const Pose2& a, const Pose2& b) noexcept;

/// Part's share of whole: for the position, its projection on whole's direction over whole's length
/// (signed; the parts of an additive split sum to 1), for the heading part/whole. NaN when whole is 0.
[[nodiscard]] double position_share(const PoseError& part, const PoseError& whole) noexcept;
[[nodiscard]] double heading_share(const PoseError& part, const PoseError& whole) noexcept;

/// The split of one run's final odometry error. Both ways of removing a cause are given, since in a
/// non-linear system the shares depend on the order: one_removed[c] is what the total loses when
/// cause c alone is taken away (the firmware's odometry minus the one without c), one_kept[c] what
/// c alone adds to the ideal odometry. total = integration + slip + sum + remainder, exactly,
/// either way.
struct OdometryBudget {
  PoseError total;  ///< the firmware's odometry minus the truth
  PoseError slip;         ///< the ideal odometry minus the rolled one (the chassis twist integrated)
  PoseError integration;  ///< the rolled odometry minus the truth: the simulator's chassis step
  std::array<PoseError, kOdometryCauses> one_removed{};
  std::array<PoseError, kOdometryCauses> one_kept{};
  PoseError remainder_removed;  ///< total - integration - slip - sum(one_removed): the causes'
                                ///< interaction
  PoseError remainder_kept;     ///< total - integration - slip - sum(one_kept)
  PoseError tracking;           ///< apart: the ideal odometry minus the commanded path (the PI's)
  PoseError path_vs_commanded;  ///< apart: the truth minus the commanded path
  double path_m = 0.0;          ///< the true path's length
};

/// The eight odometries and the commanded path of one run, fed every physics step.
class OdometryBudgetProbe {
 public:
  /// What the probe reads of the wheels each physics step.
  struct Wheels {
    std::array<double, kNumWheels> angle_rad{};     ///< true angle turned since the start
    std::array<std::int64_t, kNumWheels> counts{};  ///< the encoder counters
  };

  /// nominal: the firmware's geometry; actual: the instance's; counts_per_rev: the encoders';
  /// physics_dt_s: the step. @throws std::invalid_argument for a geometry or CPR out of range.
  OdometryBudgetProbe(const OmniKinematics& nominal, const OmniKinematics& actual, double counts_per_rev,
                      double physics_dt_s);

  /// The run starts here (at a firmware tick): every odometry and the commanded path at X_WB.
  void start(const Wheels& wheels, const Pose2& X_WB);
  /// After a physics step: the wheels and the chassis twist then (body frame, the velocity the step
  /// moved it with); ticked when it ended on a firmware tick, then setpoint_rad_s is that tick's
  /// (held for the next period).
  void step(const Wheels& wheels, const Twist2& twist_B, bool ticked,
            const std::array<double, kNumWheels>& setpoint_rad_s);
  [[nodiscard]] bool started() const noexcept { return started_; }

  /// The odometry with the given causes present (true) or removed (false).
  [[nodiscard]] const Pose2& pose(bool quantisation, bool timing, bool geometry) const noexcept;
  /// The firmware's: every cause present (equal, bit for bit, to the bench's odometry).
  [[nodiscard]] const Pose2& firmware_pose() const noexcept { return pose(true, true, true); }
  /// Where the setpoints, met exactly, would have taken the robot, up to the last tick.
  [[nodiscard]] const Pose2& commanded_pose() const noexcept { return commanded_.pose(); }

  /// The budget against the true pose now (taken at a firmware tick), path_m the true path.
  [[nodiscard]] OdometryBudget budget(const Pose2& truth, double path_m) const;

 private:
  static int index(bool quantisation, bool timing, bool geometry) noexcept {
    return (quantisation ? 1 : 0) | (timing ? 2 : 0) | (geometry ? 4 : 0);
  }
  // Increments since `from`: counts, or the true angle in (fractional) counts.
  [[nodiscard]] std::array<double, kNumWheels> increments(const Wheels& now, const Wheels& from,
                                                          bool quantised) const noexcept;

  double counts_per_rad_;
  double physics_dt_s_;
  std::vector<Odometry> odometry_;    // 8, at index(quantisation, timing, geometry)
  Odometry commanded_;                // fed setpoint x elapsed time in counts, true geometry
  Pose2 rolled_;                      // the chassis twist, exact SE(2) steps
  Wheels last_step_;
  Wheels last_tick_;
  std::array<double, kNumWheels> setpoint_rad_s_{};
  int steps_since_tick_ = 0;
  bool started_ = false;
};

}  // namespace omni::bench
