// A scenario's expectations (bench/expectations.hpp): each band judged on each case's metric or a
// sweep's statistic, a metric the run did not measure failing with its reason, and the JUnit report.

#include "omni/bench/expectations.hpp"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "omni/config/scenario_file.hpp"

namespace omni::bench {
namespace {

using ::testing::HasSubstr;

ScenarioResult result_with(double mean_cm, double max_cm) {
  ScenarioResult r;
  r.scenario.name = "tri";
  r.scenario.expect = {{"cycle_error.true.mean_cm", 0.0, 4.5, ""}, {"cycle_error.true.max_cm", 0.0, 6.0, ""},
                       {"cycle_error.true.mean_cm", 0.0, 5.0, "p95"}};
  CaseResult c;
  c.run.case_name = "default";
  c.metrics.set("cycle_error.true.mean_cm", mean_cm);
  c.metrics.set("cycle_error.true.max_cm", max_cm, "no cycle ran to its end");
  r.cases.push_back(c);
  return r;
}

TEST(ExpectationsTest, EachBandIsJudgedOnItsCaseAndASweepsBandsAreLeftToTheSweep) {
  const std::vector<BandCheck> inside = check_run(result_with(3.6, 4.4));
  ASSERT_EQ(inside.size(), 2u);  // the p95 band is a sweep's
  EXPECT_TRUE(all_passed(inside));
  const std::vector<BandCheck> outside = check_run(result_with(4.8, 4.4));
  EXPECT_FALSE(outside[0].passed);
  EXPECT_TRUE(outside[1].passed);
  EXPECT_FALSE(all_passed(outside));
  EXPECT_EQ(describe(outside[0]), "case default: cycle_error.true.mean_cm = 4.8, outside [0, 4.5]");
  // Exactly on the band's edge is inside it.
  EXPECT_TRUE(check_run(result_with(4.5, 6.0))[0].passed);
}

TEST(ExpectationsTest, AMetricWithNoNumberFailsWithItsReason) {
  const std::vector<BandCheck> c = check_run(result_with(3.6, NAN));
  EXPECT_FALSE(c[1].passed);
  EXPECT_THAT(describe(c[1]), HasSubstr("no number (no cycle ran to its end)"));
}

TEST(ExpectationsTest, ASweepJudgesTheStatisticItNames) {
  const ScenarioResult r = result_with(0, 0);
  SweepResult sweep;
  sweep.case_names = {"default"};
  Summary s;
  s.name = "default/cycle_error.true.mean_cm";
  s.count = 10;
  s.mean = 3.5;
  s.p95 = 5.2;
  sweep.summaries = {s};
  std::vector<BandCheck> c = check_sweep(r.scenario, sweep);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FALSE(c[0].passed);
  EXPECT_DOUBLE_EQ(c[0].value, 5.2);
  EXPECT_EQ(describe(c[0]), "case default: p95 of cycle_error.true.mean_cm = 5.2, outside [0, 5]");
  sweep.summaries[0].p95 = 4.9;
  EXPECT_TRUE(check_sweep(r.scenario, sweep)[0].passed);
  sweep.summaries.clear();
  sweep.unmeasured = {{"default/cycle_error.true.mean_cm", "no cycle ran to its end"}};
  c = check_sweep(r.scenario, sweep);
  EXPECT_FALSE(c[0].passed);
  EXPECT_THAT(c[0].reason, HasSubstr("no cycle ran to its end"));
}

TEST(ExpectationsTest, TheJunitReportHasATestcasePerBandAndAFailureForEachOutside) {
  const std::string xml = junit_xml("tri <&>", check_run(result_with(4.8, 4.4)), 1.5);
  EXPECT_THAT(xml, HasSubstr("<testsuite name=\"tri &lt;&amp;&gt;\" tests=\"2\" failures=\"1\""));
  EXPECT_THAT(xml, HasSubstr("<testcase classname=\"tri &lt;&amp;&gt;.default\" name=\"cycle_error.true.mean_cm in [0, 4.5]\""));
  EXPECT_THAT(xml, HasSubstr("<failure message=\"case default: cycle_error.true.mean_cm = 4.8, outside [0, 4.5]\""));
}

TEST(ExpectationsTest, TheMetricNamesAreWhatARunGives) {
  const Scenario s = config::load_scenario(std::string(OMNI_SOURCE_DIR) + "/scenarios/table2-repeatability.yaml");
  const std::vector<std::string> names = metric_names(s, cases_of(s)[0]);
  EXPECT_THAT(names, ::testing::Contains("cycle_error.true.mean_cm"));
  EXPECT_THAT(names, ::testing::Contains("duration_s"));
  EXPECT_THAT(names, ::testing::Not(::testing::Contains("drift.true.lateral_m")));  // not asked for
}

}  // namespace
}  // namespace omni::bench
