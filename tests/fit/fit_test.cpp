// The fit on synthetic records: runs of a robot with hidden values (as built), taken by the bench's
// runner, fitted from the default robot. It recovers what the records show, names what they do not,
// and refuses records of another robot.
#include "omni/fit/fit.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "omni/bench/experiment.hpp"
#include "omni/link/sim_link.hpp"

namespace omni::fit {
namespace {

using ::testing::HasSubstr;

// Wheel-speed steps one wheel at a time, both ways, then twists that drive and turn the chassis:
// what tells each wheel's motor and the chassis's inertia apart. 10 s.
bench::Scenario excitation() {
  bench::Scenario s;
  s.name = "excitation";
  const auto segment = [](bench::CommandKind kind, std::array<double, 3> values, double seconds) {
    bench::Segment seg;
    seg.command = kind;
    seg.values = values;
    seg.until.value = seconds;
    return seg;
  };
  using bench::CommandKind;
  s.sequence = {segment(CommandKind::kWheelSpeeds, {12, 0, 0}, 1.2),  segment(CommandKind::kWheelSpeeds, {0, -12, 0}, 1.2),
                segment(CommandKind::kWheelSpeeds, {0, 0, 12}, 1.2),  segment(CommandKind::kStop, {0, 0, 0}, 0.5),
                segment(CommandKind::kBodyTwist, {0.4, 0, 0}, 1.5),   segment(CommandKind::kBodyTwist, {0, 0, 3}, 1.5),
                segment(CommandKind::kBodyTwist, {-0.2, 0.3, -2}, 1.5), segment(CommandKind::kStop, {0, 0, 0}, 1.0)};
  return s;
}

// The record of the scenario run on robot (one case: c).
Record recorded(const plant::RobotConfig& robot, const bench::Scenario& s, const bench::Case& c = {"default", {}, {}}) {
  link::SimLink sim(link::configured(robot, link::RobotSetup{1, c.overrides.lifted, {}, {}, {}}));
  const bench::CaseRun run = bench::run_case(sim, s, c, 1);
  return record_of(run, c, robot, "synthetic");
}

plant::RobotConfig hidden() {
  plant::RobotConfig robot;
  robot.tolerances.motor_constant_scale = {1.07, 0.95, 1.0};
  robot.motor.coulomb_friction_nm *= 1.5;
  robot.chassis.yaw_inertia_kg_m2 = 0.035;
  return robot;
}

const ParameterFit& named(const FitResult& r, const std::string& key) {
  for (const ParameterFit& p : r.parameters) {
    if (p.key == key) {
      return p;
    }
  }
  throw std::out_of_range(key);
}

TEST(FitTest, TheReplayOfARecordOnItsOwnRobotIsTheRecord) {
  const Record r = recorded(hidden(), excitation());
  for (const double v : residuals(r, hidden())) {
    ASSERT_EQ(v, 0.0);
  }
  // And on another robot it is not.
  double sum = 0.0;
  for (const double v : residuals(r, plant::RobotConfig{})) {
    sum += v * v;
  }
  EXPECT_GT(sum, 100.0);
}

TEST(FitTest, NoiseFreeRecordsGiveTheHiddenValuesWithin2Percent) {
  const plant::RobotConfig truth = hidden();
  const std::vector<Record> records{recorded(truth, excitation())};
  const std::vector<std::string> keys{"tolerances.motor_constant_scale", "motor.coulomb_friction_nm",
                                      "chassis.yaw_inertia_kg_m2"};
  const FitResult r = fit(records, plant::RobotConfig{}, plant::free_parameters(keys));
  EXPECT_NEAR(named(r, "tolerances.motor_constant_scale[1]").value, 1.07, 0.02 * 1.07);
  EXPECT_NEAR(named(r, "tolerances.motor_constant_scale[2]").value, 0.95, 0.02 * 0.95);
  EXPECT_NEAR(named(r, "tolerances.motor_constant_scale[3]").value, 1.0, 0.02);
  EXPECT_NEAR(named(r, "motor.coulomb_friction_nm").value, truth.motor.coulomb_friction_nm,
              0.02 * truth.motor.coulomb_friction_nm);
  EXPECT_NEAR(named(r, "chassis.yaw_inertia_kg_m2").value, 0.035, 0.02 * 0.035);
  for (const ParameterFit& p : r.parameters) {
    EXPECT_TRUE(p.identified) << p.key << ": " << p.why_not;
  }
  EXPECT_LT(r.cost_after, 0.01 * r.cost_before);
  EXPECT_LT(r.records[0].rms_after, r.records[0].rms_before);
}

TEST(FitTest, ARecordOnAStandTellsTheWheelsButNotTheChassis) {
  plant::RobotConfig truth;
  truth.tolerances.motor_constant_scale = {1.07, 1.0, 1.0};
  truth.chassis.yaw_inertia_kg_m2 = 0.035;
  bench::Case lifted{"lifted", {}, {}};
  lifted.overrides.lifted = true;
  const std::vector<Record> records{recorded(truth, excitation(), lifted)};
  const std::vector<std::string> keys{"tolerances.motor_constant_scale[1]", "chassis.yaw_inertia_kg_m2"};
  const FitResult r = fit(records, plant::RobotConfig{}, plant::free_parameters(keys));
  EXPECT_TRUE(named(r, "tolerances.motor_constant_scale[1]").identified);
  EXPECT_NEAR(named(r, "tolerances.motor_constant_scale[1]").value, 1.07, 0.02 * 1.07);
  const ParameterFit& yaw = named(r, "chassis.yaw_inertia_kg_m2");
  EXPECT_FALSE(yaw.identified);
  EXPECT_THAT(yaw.why_not, HasSubstr("moves nothing the records show"));
  EXPECT_EQ(yaw.value, plant::RobotConfig{}.chassis.yaw_inertia_kg_m2);  // left at its start
  EXPECT_TRUE(std::isnan(yaw.standard_error));
  EXPECT_EQ(r.passes, 2);
}

TEST(FitTest, RecordsOfAnotherRobotOrNoneAreRefused) {
  const std::vector<Record> records{recorded(plant::RobotConfig{}, excitation())};
  plant::RobotConfig faster;
  faster.firmware.period_s = 0.01;
  const std::vector<std::string> keys{"chassis.mass_kg"};
  try {
    (void)fit(records, faster, plant::free_parameters(keys));
    FAIL() << "a record of a 15 ms robot was fitted to a 10 ms one";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("synthetic: its robot has firmware.period_s 0.015, the fit's robot 0.01"));
  }
  EXPECT_THROW((void)fit({}, plant::RobotConfig{}, plant::free_parameters(keys)), std::invalid_argument);
  EXPECT_THROW((void)fit(records, plant::RobotConfig{}, {}), std::invalid_argument);
  bench::CaseRun empty;
  EXPECT_THROW((void)record_of(empty, {"default", {}, {}}, plant::RobotConfig{}, "empty"), std::invalid_argument);
}

}  // namespace
}  // namespace omni::fit
