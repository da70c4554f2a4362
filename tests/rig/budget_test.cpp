// The odometry budget (rig/budget.hpp): its firmware odometry is the bench's, bit for bit, and on
// robots built with one cause of odometry error only, the budget gives that cause nearly all of it.

#include "omni/rig/budget.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"

#include "../support/paper_robot.hpp"

namespace omni::rig {
namespace {

using omni::testing::paper_robot;

// Straight legs and a turn on the spot, so that every cause has a way in (an error in heading
// carries into position) and the simulator's own chassis step (exact for a pure translation or a
// pure turn) very little.
bench::Scenario legs() {
  return config::parse_scenario(R"(
name: budget-legs
sequence:
  - {command: body_twist, values: [0.4, 0.0, 0.0], until: {duration_s: 2.0}}
  - {command: body_twist, values: [0.0, 0.0, 1.5], until: {duration_s: 1.0}}
  - {command: body_twist, values: [0.3, 0.2, 0.0], until: {duration_s: 2.0}}
  - {command: stop, until: {duration_s: 0.5}}
)",
                                "budget-legs");
}

// The paper's robot with one cause of odometry error only: true radii and mounting the nominal
// ones, no instance spread, encoders that never miss and of the file's finest resolution (no
// quantisation), the firmware sampling every physics step (no timing), a floor that grips (no
// slip). Each test puts its one cause back.
plant::RobotConfig one_cause_robot() {
  plant::RobotConfig r = paper_robot();
  r.tolerances = {};
  r.encoder.missed_edge_probability = 0.0;
  r.encoder.spurious_edge_probability = 0.0;
  r.encoder.counts_per_rev = 1e7;
  r.firmware.period_s = r.sim.physics_dt_s;
  r.traction.mu = 2.0;
  return r;
}

bench::OdometryBudget budget_of(const plant::RobotConfig& robot) {
  const BudgetedRun run = run_with_budget(legs(), robot, 1, {});
  EXPECT_TRUE(run.result.complete());
  return run.cases.at(0).budget;
}

// The cause's share of the position and of the heading error, both ways, is at least 95 %.
void expect_nearly_all(const bench::OdometryBudget& b, bench::OdometryCause cause) {
  const auto c = static_cast<std::size_t>(cause);
  SCOPED_TRACE(bench::to_string(cause));
  EXPECT_GE(bench::position_share(b.one_removed[c], b.total), 0.95);
  EXPECT_GE(bench::position_share(b.one_kept[c], b.total), 0.95);
  EXPECT_GE(bench::heading_share(b.one_removed[c], b.total), 0.95);
  EXPECT_GE(bench::heading_share(b.one_kept[c], b.total), 0.95);
}

TEST(OdometryBudgetTest, ItsFirmwareOdometryIsTheBenchsBitForBit) {
  const bench::Scenario s = config::load_scenario(std::string(OMNI_SOURCE_DIR) + "/scenarios/fig9-forward.yaml");
  const BudgetedRun run = run_with_budget(s, paper_robot(), 1, {});
  ASSERT_TRUE(run.result.complete());
  const bench::TickRecord& last = run.result.cases.at(0).run.ticks.back();
  ASSERT_TRUE(last.truth);
  const bench::PoseError bench_error = bench::pose_error(last.odometry, last.truth->X_WB);
  const bench::OdometryBudget& b = run.cases.at(0).budget;
  EXPECT_EQ(b.total.x_m, bench_error.x_m);
  EXPECT_EQ(b.total.y_m, bench_error.y_m);
  EXPECT_EQ(b.total.theta_rad, bench_error.theta_rad);
  EXPECT_GT(b.path_m, 2.5);  // the true path, along which the drift is taken
}

TEST(OdometryBudgetTest, OnlyQuantisationIsAssignedToQuantisation) {
  plant::RobotConfig r = one_cause_robot();
  r.encoder.counts_per_rev = 24.0;  // a coarse encoder
  const bench::OdometryBudget b = budget_of(r);
  EXPECT_GT(b.total.position_m(), 0.005);  // the cause is there to be found
  expect_nearly_all(b, bench::OdometryCause::kQuantisation);
}

TEST(OdometryBudgetTest, OnlyGeometryIsAssignedToGeometry) {
  plant::RobotConfig r = one_cause_robot();
  r.tolerances.wheel_radius_scale = {1.0, 1.02, 0.98};
  r.tolerances.mount_offset_rad = {0.0, 0.01, -0.01};
  const bench::OdometryBudget b = budget_of(r);
  EXPECT_GT(b.total.position_m(), 0.02);
  expect_nearly_all(b, bench::OdometryCause::kGeometry);
}

TEST(OdometryBudgetTest, OnlySlipIsAssignedToSlip) {
  plant::RobotConfig r = one_cause_robot();
  r.traction.mu = 0.08;  // a floor the wheels spin on
  const bench::OdometryBudget b = budget_of(r);
  EXPECT_GT(b.total.position_m(), 0.02);
  EXPECT_GE(bench::position_share(b.slip, b.total), 0.95);
  EXPECT_GE(bench::heading_share(b.slip, b.total), 0.95);
}

TEST(OdometryBudgetTest, TimingIsWhatSamplingAtTheTickAddsToTheCounts) {
  // The same coarse encoder sampled at the paper's period: counts that arrive within a period are
  // taken at its end, so with quantisation present the timing matters (one removed), and without
  // it hardly at all (one kept): the order dependence the budget reports both ways.
  plant::RobotConfig r = one_cause_robot();
  r.encoder.counts_per_rev = 60.0;
  r.firmware.period_s = 0.015;
  const bench::OdometryBudget b = budget_of(r);
  const auto t = static_cast<std::size_t>(bench::OdometryCause::kTiming);
  EXPECT_GT(b.one_removed[t].position_m(), 10.0 * b.one_kept[t].position_m());
}

TEST(OdometryBudgetTest, AKinematicsCheckIsRefused) {
  const bench::Scenario s = config::load_scenario(std::string(OMNI_SOURCE_DIR) + "/scenarios/sec42-kinematics.yaml");
  EXPECT_THROW((void)run_with_budget(s, paper_robot(), 1, {}), std::invalid_argument);
}

}  // namespace
}  // namespace omni::rig
