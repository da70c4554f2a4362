// Odometry calibration from return errors (bench/odometry_calibration.hpp): the model closes every
// closed path for a robot that is as believed, and the fit finds the factors of the model's own
// runs, the common scale only where an open path measures it.

#include "omni/bench/odometry_calibration.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "omni/config/scenario_file.hpp"

namespace omni::bench {
namespace {

Scenario umbmark() {
  return config::load_scenario(std::string(OMNI_SOURCE_DIR) + "/scenarios/umbmark-omni.yaml");
}

TEST(OdometryCalibrationTest, TheShippedScenarioIsSquaresBothWaysTurnsAndALine) {
  const std::vector<CalibrationCase> cases = calibration_cases(umbmark());
  ASSERT_EQ(cases.size(), 5u);
  EXPECT_EQ(cases[0].name, "cw");
  ASSERT_EQ(cases[0].legs.size(), 4u);
  EXPECT_DOUBLE_EQ(cases[0].legs[1].vy, -2.0);  // clockwise: the second leg to the right
  EXPECT_EQ(cases[1].legs[1].vy, 2.0);
  EXPECT_NEAR(cases[2].commanded.theta, -2.0 * std::numbers::pi, 1e-12);  // a full turn clockwise
  EXPECT_EQ(cases[4].cycles, 1);
  EXPECT_DOUBLE_EQ(cases[4].commanded.x, 2.0);
}

TEST(OdometryCalibrationTest, ARobotAsBelievedEndsWhereItWasSent) {
  const OmniGeometry g;
  const std::vector<CalibrationCase> cases = calibration_cases(umbmark());
  const auto runs = predict_runs(g, {}, cases, true);
  for (const CalibrationCase& c : cases) {
    for (const Displacement& d : runs.at(c.name)) {
      EXPECT_NEAR(d.x_m, c.commanded.x, 1e-12) << c.name;
      EXPECT_NEAR(d.y_m, c.commanded.y, 1e-12) << c.name;
      EXPECT_NEAR(d.theta_rad, c.commanded.theta, 1e-12) << c.name;
    }
  }
}

TEST(OdometryCalibrationTest, UnequalRadiiGiveUmbmarksMirroredReturnErrors) {
  const std::vector<CalibrationCase> cases = calibration_cases(umbmark());
  const auto runs = predict_runs(OmniGeometry{}, {{1.0, 1.013, 0.987}, 1.0}, cases, false);
  const ReturnSummary cw = summarise(cases[0], runs.at("cw"));
  const ReturnSummary ccw = summarise(cases[1], runs.at("ccw"));
  EXPECT_GT(cw.centroid_m, 0.1);
  // Clockwise and counter-clockwise miss on opposite sides (Borenstein's type A error).
  EXPECT_LT(cw.centroid_x_m * ccw.centroid_x_m, 0.0);
}

TEST(OdometryCalibrationTest, TheFitFindsTheFactorsOfItsOwnRuns) {
  const OmniGeometry g;
  const std::vector<CalibrationCase> cases = calibration_cases(umbmark());
  const OdometryFactors truth{{0.99, 1.015, 0.985}, 1.02};
  ReturnRecord record;
  record.continuous = true;
  record.runs = predict_runs(g, truth, cases, true);
  const OdometryCalibration fit = calibrate_odometry(g, cases, record);
  EXPECT_TRUE(fit.scale_observed);  // the line measures it
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(fit.factors.radius[static_cast<std::size_t>(i)], truth.radius[static_cast<std::size_t>(i)], 1e-6) << i;
  }
  EXPECT_NEAR(fit.factors.base, truth.base, 1e-6);
  EXPECT_LT(fit.rms_after, 1e-6);
  EXPECT_GT(fit.rms_before, 1.0);
}

TEST(OdometryCalibrationTest, WithoutAnOpenPathTheCommonScaleIsHeldAndSaidSo) {
  const OmniGeometry g;
  const std::vector<CalibrationCase> cases = calibration_cases(umbmark());
  const OdometryFactors truth{{1.0, 1.013, 0.987}, 1.0};
  ReturnRecord record;
  record.continuous = false;
  record.runs = predict_runs(g, truth, cases, false);
  record.runs.erase("line");
  const OdometryCalibration fit = calibrate_odometry(g, cases, record);
  EXPECT_FALSE(fit.scale_observed);
  EXPECT_NEAR(fit.factors.radius[1], 1.013, 1e-6);
  EXPECT_NEAR(fit.factors.radius[2], 0.987, 1e-6);
  EXPECT_NEAR(fit.factors.base, 1.0, 1e-6);
}

TEST(OdometryCalibrationTest, RunsThatCannotDetermineItAreRefused) {
  const OmniGeometry g;
  const std::vector<CalibrationCase> cases = calibration_cases(umbmark());
  ReturnRecord record;
  record.runs = predict_runs(g, {{1.0, 1.01, 0.99}, 1.0}, cases, true);
  ReturnRecord spins_only;
  spins_only.runs = {{"spin-cw", record.runs.at("spin-cw")}};
  EXPECT_THROW((void)calibrate_odometry(g, cases, spins_only), std::invalid_argument);
  ReturnRecord unknown;
  unknown.runs = {{"zigzag", record.runs.at("cw")}};
  EXPECT_THROW((void)calibrate_odometry(g, cases, unknown), std::invalid_argument);
  ReturnRecord too_many = record;
  too_many.runs["line"].push_back(too_many.runs["line"].front());
  EXPECT_THROW((void)calibrate_odometry(g, cases, too_many), std::invalid_argument);
}

TEST(OdometryCalibrationTest, LegsThatMoveAndTurnAtOnceAreRefused) {
  Scenario s = umbmark();
  s.cases[0].sequence[0].motion.theta_deg = 30.0;
  EXPECT_THROW((void)calibration_cases(s), std::invalid_argument);
  Scenario open = umbmark();
  open.cases[4].overrides.cycles = 3;
  EXPECT_THROW((void)calibration_cases(open), std::invalid_argument);
}

}  // namespace
}  // namespace omni::bench
