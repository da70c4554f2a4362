// Odometry calibration on simulated robots (rig/calibration.hpp): the UMBmark scenario's return
// errors from ground truth give back the radius errors a robot was built with, and the corrected
// robot file cuts the return errors while the robot as built stays the same.

#include "omni/rig/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/plant/sim_robot.hpp"
#include "omni/rig/rig.hpp"

#include "../support/paper_robot.hpp"

namespace omni::rig {
namespace {

using omni::testing::paper_robot;

bench::Scenario umbmark() {
  return config::load_scenario(std::string(OMNI_SOURCE_DIR) + "/scenarios/umbmark-omni.yaml");
}

bench::ScenarioResult run(const bench::Scenario& s, const plant::RobotConfig& robot) {
  const bench::LinkFactory factory = [&](const bench::Case& c, std::uint64_t seed) {
    return std::unique_ptr<link::RobotLink>(std::make_unique<link::SimLink>(case_robot(robot, c, seed)));
  };
  bench::ScenarioOptions options;
  options.keep_ticks = true;  // the calibration drives its model with the ticks' counts
  options.motion = motion_setup(robot);
  return bench::run_scenario(s, factory, 1, options);
}

// UMBmark's largest figure: the larger centroid of the two squares' return errors, m.
double umbmark_e_max(const std::vector<bench::CalibrationCase>& cases, const bench::ReturnRecord& r) {
  return std::max(bench::summarise(cases[0], r.runs.at("cw")).centroid_m,
                  bench::summarise(cases[1], r.runs.at("ccw")).centroid_m);
}

TEST(OdometryCalibrationRunTest, TheSimulatedUmbmarkGivesBackTheRadiiARobotWasBuiltWith) {
  for (const plant::PerWheel& built : {plant::PerWheel{1.0, 1.02, 0.98}, plant::PerWheel{1.015, 0.99, 1.0}}) {
    plant::RobotConfig robot = paper_robot();
    robot.tolerances.wheel_radius_scale = built;
    const bench::Scenario s = umbmark();
    std::vector<bench::CalibrationCase> cases = bench::calibration_cases(s);
    const bench::ScenarioResult before = run(s, robot);
    ASSERT_TRUE(before.complete());
    attach_recorded(cases, before, robot.counts_per_rev());
    const bench::ReturnRecord measured = recorded_returns(before, robot.sim.start_pose, ReturnSource::kTruth);
    const bench::OdometryCalibration fit = bench::calibrate_odometry(robot.geometry, cases, measured);
    EXPECT_TRUE(fit.scale_observed);
    const double error = std::max({std::abs(built[0] - 1.0), std::abs(built[1] - 1.0), std::abs(built[2] - 1.0)});
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(fit.factors.radius[i], built[i], 0.1 * error) << "wheel " << i + 1;
    }
    EXPECT_NEAR(fit.factors.base, 1.0, 0.1 * error);

    // The corrected file: the firmware believes the fitted radii, the robot as built is the same.
    const plant::RobotConfig fixed = with_odometry_correction(robot, fit.factors);
    const plant::RobotInstance was = plant::resolve_instance(robot);
    const plant::RobotInstance is = plant::resolve_instance(fixed);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(is.geometry.radius_of(i), was.geometry.radius_of(i), 1e-15);
      EXPECT_NEAR(fixed.geometry.radius_of(i), robot.geometry.wheel_radius_m * fit.factors.radius[static_cast<std::size_t>(i)], 1e-15);
    }
    EXPECT_NEAR(is.geometry.base_radius_m, was.geometry.base_radius_m, 1e-15);
    const bench::ReturnRecord after = recorded_returns(run(s, fixed), fixed.sim.start_pose, ReturnSource::kTruth);
    EXPECT_LT(5.0 * umbmark_e_max(cases, after), umbmark_e_max(cases, measured));
  }
}

TEST(OdometryCalibrationRunTest, AScenarioWithoutReturnErrorsIsRefused) {
  bench::Scenario s = umbmark();
  s.metrics.return_error = false;
  s.cases.resize(1);
  s.cases[0].overrides.cycles = 1;
  EXPECT_THROW((void)recorded_returns(run(s, paper_robot()), {}, ReturnSource::kTruth), std::invalid_argument);
}

}  // namespace
}  // namespace omni::rig
