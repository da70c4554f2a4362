// The fit on synthetic records: runs of a robot with hidden values (as built), taken by the bench's
// runner, fitted from the default robot. It recovers what the records show, names what they do not,
// and refuses records of another robot.
#include "omni/fit/fit.hpp"

#include <cmath>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "../support/excitation.hpp"
#include "../support/fit_record.hpp"
#include "../support/lcm_log.hpp"

#include "omni/bench/experiment.hpp"
#include "omni/config/measurements_file.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/link/lcm_bus.hpp"
#include "omni/link/lcm_link.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/link/sim_node.hpp"

namespace omni::fit {
namespace {

using ::testing::HasSubstr;

using omni::testing::excitation;

// The record of the scenario run on robot (one case: c).
Record recorded(const plant::RobotConfig& robot, const bench::Scenario& s, const bench::Case& c = {"default", {}, {}, {}}) {
  return omni::testing::simulated_record(robot, s, c, 1, "synthetic");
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
  bench::Case lifted{"lifted", {}, {}, {}};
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

// On a stand the linear start (the motor model regressed, SysId style) gives the motor values
// before the simplex: the fit begins there, nearer than the default robot, and ends where the fit
// from the default robot ends, in fewer evaluations (measured: 385 against 416; the cost at the
// linear start 15 252 against 2.58e6 at the default robot, 27 at the end).
TEST(FitTest, OnAStandTheLinearStartIsWhereTheSimplexBegins) {
  plant::RobotConfig truth = hidden();
  bench::Case lifted{"lifted", {}, {}, {}};
  lifted.overrides.lifted = true;
  const std::vector<Record> records{recorded(truth, excitation(), lifted)};
  const std::vector<std::string> keys{"tolerances.motor_constant_scale", "motor.coulomb_friction_nm"};
  const FitResult with = fit(records, plant::RobotConfig{}, plant::free_parameters(keys));
  Options plain;
  plain.linear_start = false;
  const FitResult without = fit(records, plant::RobotConfig{}, plant::free_parameters(keys), plain);
  ASSERT_TRUE(with.linear.tried);
  EXPECT_TRUE(with.linear.used);
  EXPECT_EQ(with.linear.values.size(), 4u);  // three motor constants and the Coulomb friction
  EXPECT_LT(with.linear.cost, 0.1 * with.cost_before);
  EXPECT_FALSE(without.linear.tried);
  for (std::size_t i = 0; i < with.parameters.size(); ++i) {
    EXPECT_EQ(with.parameters[i].start, without.parameters[i].start);  // the start is still the user's
    EXPECT_NEAR(with.parameters[i].value, without.parameters[i].value, 0.005 * std::abs(without.parameters[i].value))
        << with.parameters[i].key;
  }
  EXPECT_NEAR(named(with, "motor.coulomb_friction_nm").value, truth.motor.coulomb_friction_nm,
              0.02 * truth.motor.coulomb_friction_nm);
  EXPECT_LT(with.evaluations, without.evaluations);
}

// An lcm-logger log of a run over the bus is a record: the robot that ran is the configuration its
// status carried, its replay on that robot is the record, and the fit from the default robot gets
// the hidden values back as from a run folder.
TEST(FitTest, AnLcmLogOfARunIsARecordOfTheRobotItsStatusNamed) {
  const std::string scenario = std::string(OMNI_SOURCE_DIR) + "/tests/fit/excitation.yaml";
  const std::string path = ::testing::TempDir() + "omni_fit_record.lcmlog";
  plant::RobotConfig truth;
  truth.tolerances.motor_constant_scale = {1.07, 0.95, 1.0};
  {
    lcm::LogFile log(path, "w");
    omni::testing::Recorder recorder{&log};
    lcm::LCM bus("memq://");
    lcm::Subscription* all = bus.subscribe("robot/.*", &omni::testing::Recorder::on, &recorder);
    all->setQueueCapacity(link::kQueueCapacity);
    link::SimNode node(bus, truth, link::SimNode::Options{"robot", true, "test",
                                                          [](const plant::RobotConfig& c) { return config::to_yaml(c); }, {}});
    const bench::Scenario s = config::load_scenario(scenario);
    const bench::ScenarioResult live = bench::run_scenario(s, [&bus](const bench::Case&, std::uint64_t seed) {
      link::RobotSetup reset;
      reset.seed = seed;
      return std::unique_ptr<link::RobotLink>(new link::LcmLink(bus, link::LcmLink::Options{"robot", true, 0.5, reset, 0}));
    }, s.seed);
    while (bus.handleTimeout(10) > 0) {  // the last messages into the log
    }
    bus.unsubscribe(all);
    ASSERT_TRUE(live.complete());
  }
  const Record r = load_log_record(path, scenario, "robot");
  EXPECT_THAT(r.robot_from, HasSubstr("the configuration the robot's status carried in"));
  EXPECT_EQ(r.robot.tolerances.motor_constant_scale, truth.tolerances.motor_constant_scale);
  for (const double v : residuals(r, r.robot)) {
    ASSERT_EQ(v, 0.0);  // its replay on the robot that ran is the record
  }
  const std::vector<std::string> keys{"tolerances.motor_constant_scale[1]", "tolerances.motor_constant_scale[2]"};
  const FitResult f = fit(std::vector<Record>{r}, plant::RobotConfig{}, plant::free_parameters(keys));
  EXPECT_NEAR(named(f, keys[0]).value, 1.07, 0.02 * 1.07);
  EXPECT_NEAR(named(f, keys[1]).value, 0.95, 0.02 * 0.95);
  // Under another scenario of one case (a new user's fit of this log under a stand test went on).
  const std::string other = ::testing::TempDir() + "omni_fit_other.yaml";
  {
    std::ofstream file(other);
    file << "name: other\nsequence:\n  - {command: raw_pwm, values: [60, 60, 60], until: {duration_s: 6}}\n";
  }
  EXPECT_THAT([&] { (void)load_log_record(path, other, "robot"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("is it a record of this scenario?")));
  EXPECT_THAT([&] { (void)load_log_record(path, "", "robot"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("an LCM log names no scenario; give --scenario")));
  EXPECT_THAT([&] { (void)load_log_record(path, "table1-pi-tuning", "robot"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("cases; a log record is of one")));
}

// Found by a new user: a record made on a stand by the robot file's sim.lifted (no case says so)
// was replayed on the floor when the start robot stood on it, and its friction came out 0.00005
// for 0.03. How a record was made is the record's.
TEST(FitTest, ARecordOnAStandIsReplayedOnAStandWhateverTheStartRobotSays) {
  plant::RobotConfig truth;
  truth.tolerances.motor_constant_scale = {1.07, 0.95, 1.0};
  truth.sim.lifted = true;
  const std::vector<Record> records{recorded(truth, excitation())};
  EXPECT_TRUE(case_robot(records.front(), plant::RobotConfig{}).sim.lifted);
  const std::vector<std::string> keys{"tolerances.motor_constant_scale[1]", "tolerances.motor_constant_scale[2]"};
  const FitResult r = fit(records, plant::RobotConfig{}, plant::free_parameters(keys));
  EXPECT_NEAR(named(r, keys[0]).value, 1.07, 0.02 * 1.07);
  EXPECT_NEAR(named(r, keys[1]).value, 0.95, 0.02 * 0.95);
  EXPECT_TRUE(r.converged);
}

// Seeded noisy records: the robot as a real one runs, its battery and each segment's rolling
// resistance drawn from the seed (the paper's variation: 0.1 V, 4 %), which the replay cannot know.
// Over six records, one fit each, the motor constants' errors are what honest standard errors give:
// at least 15 of the 18 within two of their reported standard errors and every one within three
// (measured: 17 of 18 within two, the largest 2.15, wheel 3's five of six near two: docs/fit.md,
// "Doubtful"). With s^2 (J^T J)^-1 the errors were 25-140 standard errors.
TEST(FitTest, OnSeededNoisyRecordsTheMotorConstantsErrorsAreTheirStandardErrors) {
  plant::RobotConfig truth;
  truth.tolerances.motor_constant_scale = {1.07, 0.95, 1.0};
  bench::Scenario s = excitation();
  s.variation.battery_sd_v = 0.1;
  s.variation.rolling_resistance_sd = 0.04;
  const std::vector<std::string> keys{"tolerances.motor_constant_scale"};
  int within_two = 0;
  int values = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const bench::Case c{"default", {}, {}, {}};
    const std::vector<Record> records{omni::testing::simulated_record(truth, s, c, seed, "noisy")};
    const FitResult r = fit(records, plant::RobotConfig{}, plant::free_parameters(keys));
    for (std::size_t w = 0; w < 3; ++w) {
      const ParameterFit& p = r.parameters[w];
      ASSERT_TRUE(p.identified) << p.key;
      const double z = std::abs(p.value - truth.tolerances.motor_constant_scale[w]) / p.standard_error;
      EXPECT_LT(z, 3.0) << "seed " << seed << " " << p.key << ": " << p.value << " +- " << p.standard_error;
      within_two += z < 2.0 ? 1 : 0;
      ++values;
    }
  }
  EXPECT_GE(within_two, 15) << "of " << values;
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
  EXPECT_THROW((void)fit(Records{}, plant::RobotConfig{}, plant::free_parameters(keys)), std::invalid_argument);
  EXPECT_THROW((void)fit(records, plant::RobotConfig{}, {}), std::invalid_argument);
  bench::CaseRun empty;
  EXPECT_THROW((void)record_of(empty, {"default", {}, {}, {}}, plant::RobotConfig{}, "empty"), std::invalid_argument);
}

// Hand measurements as a record: the values the paper's Table 2 and Fig. 9 scenarios report for a
// robot whose wheel 2 and 3 are off nominal by as much either way (a radius 1.3 %, a motor constant
// 1.4 %), fitted from perfect wheels and motors with the pair freedom, give the hidden values back
// within their standard errors (the resolutions known, s^2 = 1).
TEST(FitTest, MeasuredValuesOfTheTrianglesAndTheDriftGiveTheWheelsBack) {
  const plant::RobotConfig shipped = config::load_robot_config(std::string(OMNI_SOURCE_DIR) + "/robots/paper.yaml");
  plant::RobotConfig perfect = shipped;
  perfect.tolerances.wheel_radius_scale = {1, 1, 1};
  perfect.tolerances.motor_constant_scale = {1, 1, 1};
  plant::RobotConfig as_built = perfect;
  as_built.tolerances.wheel_radius_scale = {1, 1.013, 0.987};
  as_built.tolerances.motor_constant_scale = {1, 1.014, 0.986};
  bench::Measurements m;
  m.file = "synthetic.yaml";
  m.values = {{"table2.mean_error_cm", 0}, {"table2.max_error_cm", 0}, {"fig9.drift_y_m", 0}};
  m.resolution = {{"table2.mean_error_cm", 0.25}, {"table2.max_error_cm", 0.25}, {"fig9.drift_y_m", 0.01}};
  Records records;
  records.measured.push_back(measured_record(m));
  ASSERT_EQ(records.measured.front().scenarios.size(), 2u);  // table2-repeatability, fig9-forward
  const std::vector<double> truth = simulated_values(records.measured.front(), as_built);
  for (std::size_t j = 0; j < truth.size(); ++j) {
    records.measured.front().values[j].measured = truth[j];
  }
  const std::vector<std::string> keys = {"tolerances.wheel_radius_scale[2~3]", "tolerances.motor_constant_scale[2~3]"};
  const FitResult r = fit(records, perfect, plant::free_parameters(keys));
  for (const ParameterFit& p : r.parameters) {
    ASSERT_TRUE(p.identified) << p.key << ": " << p.why_not;
    EXPECT_LT(p.standard_error, 0.003) << p.key;  // measured 0.0009 and 0.0016
  }
  EXPECT_NEAR(named(r, keys[0]).value, 1.013, named(r, keys[0]).standard_error);
  EXPECT_NEAR(named(r, keys[1]).value, 1.014, named(r, keys[1]).standard_error);
  EXPECT_DOUBLE_EQ(r.robot.tolerances.wheel_radius_scale[2], 2.0 - r.robot.tolerances.wheel_radius_scale[1]);
  ASSERT_EQ(r.measured.size(), 3u);
  for (const MeasuredScore& s : r.measured) {
    EXPECT_LT(std::abs(s.after - s.value.measured), 0.5 * s.value.resolution) << s.value.id;
    EXPECT_GT(std::abs(s.before - s.value.measured), 3.0 * s.value.resolution) << s.value.id;  // perfect: far off
  }
}

// The paper's own file (measurements/paper.yaml) is met by the fit within each value's resolution.
TEST(FitTest, ThePapersMeasurementsAreMetWithinTheirResolution) {
  plant::RobotConfig perfect = config::load_robot_config(std::string(OMNI_SOURCE_DIR) + "/robots/paper.yaml");
  perfect.tolerances.wheel_radius_scale = {1, 1, 1};
  perfect.tolerances.motor_constant_scale = {1, 1, 1};
  Records records;
  records.measured.push_back(
      measured_record(config::load_measurements(std::string(OMNI_SOURCE_DIR) + "/measurements/paper.yaml")));
  ASSERT_EQ(records.measured.front().values.size(), 3u);  // Table 2's mean and max, Fig. 9's drift
  const std::vector<std::string> keys = {"tolerances.wheel_radius_scale[2~3]", "tolerances.motor_constant_scale[2~3]"};
  const FitResult r = fit(records, perfect, plant::free_parameters(keys));
  for (const MeasuredScore& s : r.measured) {
    EXPECT_LT(std::abs(s.after - s.value.measured), s.value.resolution) << s.value.id;
  }
  // Wheel 2 larger than wheel 3, its motor stronger: the strip docs/paper-results.md found by hand.
  EXPECT_GT(named(r, keys[0]).value, 1.005);
  EXPECT_GT(named(r, keys[1]).value, 1.005);
  // The shipped robot is this fit, rounded to what the measurements support: within a standard
  // error of each value, wheel 3 its mirror.
  const plant::RobotConfig shipped = config::load_robot_config(std::string(OMNI_SOURCE_DIR) + "/robots/paper.yaml");
  EXPECT_NEAR(shipped.tolerances.wheel_radius_scale[1], named(r, keys[0]).value, named(r, keys[0]).standard_error);
  EXPECT_NEAR(shipped.tolerances.motor_constant_scale[1], named(r, keys[1]).value, named(r, keys[1]).standard_error);
  EXPECT_DOUBLE_EQ(shipped.tolerances.wheel_radius_scale[2], 2.0 - shipped.tolerances.wheel_radius_scale[1]);
  EXPECT_DOUBLE_EQ(shipped.tolerances.motor_constant_scale[2], 2.0 - shipped.tolerances.motor_constant_scale[1]);
}

TEST(FitTest, AMeasurementNoPaperScenarioReportsOrAZeroWithoutResolutionIsRefused) {
  bench::Measurements m;
  m.file = "m.yaml";
  m.values["table1.0.1-0.1.ground.overshoot_pct"] = 0.0;
  EXPECT_THAT([&] { (void)measured_record(m); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr(
                  "m.yaml: table1.0.1-0.1.ground.overshoot_pct is 0: give resolution.table1.0.1-0.1.ground.overshoot_pct")));
  m.resolution["table1.0.1-0.1.ground.overshoot_pct"] = 0.5;
  const MeasuredRecord r = measured_record(m);
  ASSERT_EQ(r.values.size(), 1u);
  EXPECT_TRUE(r.values.front().resolution_given);
  EXPECT_EQ(r.scenarios.size(), 1u);
  EXPECT_EQ(r.scenarios.front().name, "table1-pi-tuning");
  m.values["motion.track-circle.default.rms_m"] = 1.0;
  EXPECT_THAT([&] { (void)measured_record(m); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("motion.track-circle.default.rms_m: no paper scenario reports it")));
}

}  // namespace
}  // namespace omni::fit
