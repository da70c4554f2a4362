// Measurements files: a user's own tape-and-stopwatch numbers for `paper --measured`.

#include "omni/config/measurements_file.hpp"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/refusal.hpp"

#include "omni/config/robot_file.hpp"

namespace omni::config {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string measurements_refusal(const std::string& yaml) {
  return omni::testing::refusal_of(
      [](const std::string& text) { (void)parse_measurements(text, "m.yaml"); }, yaml);
}

TEST(MeasurementsFileTest, ReadsValuesAndSeries) {
  const bench::Measurements m = parse_measurements(
      "source: tape on the lab floor\n"
      "values: {fig9.drift_y_m: 0.12, table3.max_linear_velocity: 1.1}\n"
      "series:\n  table2.cycle_error_cm: [3.75, 3.5, 4.5]\n"
      "resolution: {table2.cycle_error_cm: 0.25, fig9.drift_y_m: 0.01}\n",
      "m.yaml");
  EXPECT_EQ(m.file, "m.yaml");
  EXPECT_EQ(m.source, "tape on the lab floor");
  EXPECT_DOUBLE_EQ(m.values.at("fig9.drift_y_m"), 0.12);
  EXPECT_DOUBLE_EQ(m.values.at("table3.max_linear_velocity"), 1.1);
  ASSERT_EQ(m.series.at("table2.cycle_error_cm").size(), 3u);
  EXPECT_DOUBLE_EQ(m.series.at("table2.cycle_error_cm")[2], 4.5);
  EXPECT_DOUBLE_EQ(m.resolution.at("table2.cycle_error_cm"), 0.25);
  EXPECT_DOUBLE_EQ(m.resolution.at("fig9.drift_y_m"), 0.01);
  // The series gives its two ids; a value under values would win.
  const std::map<std::string, double> v = bench::measured_values(m);
  EXPECT_DOUBLE_EQ(v.at("table2.mean_error_cm"), (3.75 + 3.5 + 4.5) / 3.0);
  EXPECT_DOUBLE_EQ(v.at("table2.max_error_cm"), 4.5);
  EXPECT_EQ(v.size(), 4u);
  EXPECT_EQ(bench::scenario_of_report_id("table2.mean_error_cm"), "table2-repeatability");
  EXPECT_EQ(bench::scenario_of_report_id("fig10.direction_deg"), "fig10-manoeuvre");
  EXPECT_EQ(bench::scenario_of_report_id("sec42.phi1"), "sec42-kinematics");
  EXPECT_EQ(bench::scenario_of_report_id("motion.track-circle.x"), "");
}

TEST(MeasurementsFileTest, RefusesBadFilesWithLineAndKey) {
  EXPECT_THAT(measurements_refusal("values: {fig9.drift: 0.1}\n"),
              AllOf(StartsWith("m.yaml:1:10: values.fig9.drift"), HasSubstr("not a report id"),
                    HasSubstr("fig9.drift_y_m")));
  EXPECT_THAT(measurements_refusal("values: {fig9.drift_y_m: wide}\n"),
              AllOf(StartsWith("m.yaml:1:26: values.fig9.drift_y_m"), HasSubstr("expected a number")));
  EXPECT_THAT(measurements_refusal("values: {fig9.drift_y_m: .inf}\n"), HasSubstr("expected a finite number"));
  // Found by a new-user trial: a top speed of -1 m/s and a drift of 15 m (cm typed as m) were taken.
  EXPECT_THAT(measurements_refusal("values: {table3.max_linear_velocity: -1}\n"),
              AllOf(StartsWith("m.yaml:1:"), HasSubstr("values.table3.max_linear_velocity: -1 m/s is out of (0, 20] m/s")));
  EXPECT_THAT(measurements_refusal("values: {fig9.drift_y_m: 15}\n"),
              HasSubstr("values.fig9.drift_y_m: 15 m is out of [-2.5, 2.5] m (in m: a unit slip?)"));
  EXPECT_THAT(measurements_refusal("values: {table1.0.1-0.3.ground.rise_time_s: 0}\n"), HasSubstr("is out of (0, 3600] s"));
  EXPECT_THAT(measurements_refusal("series: {table2.cycle_error_cm: [3, -1]}\n"),
              AllOf(HasSubstr("series.table2.cycle_error_cm[1]"), HasSubstr(">= 0 cm")));
  EXPECT_THAT(measurements_refusal("series: {table2.cycle_error_cm: []}\n"), HasSubstr("1 to 10000 numbers"));
  EXPECT_THAT(measurements_refusal("series: {table2.errors: [3]}\n"), HasSubstr("not a series"));
  EXPECT_THAT(measurements_refusal("source: x\n"), HasSubstr("no measurements"));
  EXPECT_THAT(measurements_refusal("values: {fig9.drift_y_m: 0.1}\nresolution: {fig9.drift_y_m: 0}\n"),
              AllOf(HasSubstr("resolution.fig9.drift_y_m"), HasSubstr("expected a finite number > 0")));
  EXPECT_THAT(measurements_refusal("values: {fig9.drift_y_m: 0.1}\nresolution: {fig9.drift: 0.01}\n"),
              AllOf(HasSubstr("resolution.fig9.drift"), HasSubstr("not a report id or series")));
  EXPECT_THAT(measurements_refusal("valuez: {}\n"), HasSubstr("valuez: unknown key"));
  EXPECT_THAT(measurements_refusal("values: [1, 2\n"), HasSubstr("(syntax)"));
  EXPECT_THAT(measurements_refusal("- 1\n"), HasSubstr("expected a map"));
}

TEST(MeasurementsFileTest, RefusesADuplicateId) {
  EXPECT_THAT(measurements_refusal("values:\n  fig9.drift_y_m: 0.1\n  fig9.drift_y_m: 0.2\n"),
              StartsWith("m.yaml:3:3: values.fig9.drift_y_m: duplicate key (first at line 2)"));
}

TEST(MeasurementsFileTest, MeasuredValuesAreJudgedByTheBand) {
  std::vector<bench::ReportRow> rows(3);
  rows[0].id = "table2.mean_error_cm";
  rows[0].omnibench = 10.0;
  rows[0].band = std::pair{3.0, 4.5};
  rows[0].within = false;
  rows[1].id = "table2.max_error_cm";
  rows[1].omnibench = 12.0;
  rows[1].band = std::pair{0.0, 6.0};
  rows[1].within = false;
  rows[2].id = "fig9.drift_y_m";
  rows[2].omnibench = 0.15;
  rows[2].band = std::pair{0.10, 0.20};
  rows[2].within = true;
  const bench::Measurements m = parse_measurements(
      "values: {fig9.drift_y_m: 0.25}\nseries: {table2.cycle_error_cm: [3.0, 4.0, 6.5]}\n", "m.yaml");
  bench::apply_measurements(rows, m);
  ASSERT_TRUE(rows[0].measured);
  EXPECT_DOUBLE_EQ(*rows[0].measured, 4.5);  // mean of the three
  EXPECT_TRUE(*rows[0].within);
  EXPECT_DOUBLE_EQ(*rows[1].measured, 6.5);  // the largest: over 6 cm
  EXPECT_FALSE(*rows[1].within);
  EXPECT_FALSE(*rows[2].within);             // 0.25 m is outside [0.10, 0.20]
  EXPECT_EQ(rows[2].omnibench, 0.15);        // omnibench's own number stays beside it
  EXPECT_THAT(rows[0].note, HasSubstr("3 cycles measured by hand (m.yaml)"));
}

}  // namespace
}  // namespace omni::config
