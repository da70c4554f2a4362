#include "omni/bench/sweep.hpp"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "omni/link/sim_link.hpp"

namespace omni::bench {
namespace {

Scenario short_triangle() {
  Scenario s;
  s.name = "t";
  s.cycles = 2;
  s.variation.battery_sd_v = 0.2;
  s.metrics.cycle_error = true;
  Segment leg;
  leg.command = CommandKind::kWorldTwist;
  leg.values = {0.8, 0.0, 0.0};
  leg.until.value = 0.5;
  Segment pause;
  pause.until.value = 0.3;
  s.sequence = {leg, pause};
  return s;
}

LinkFactory factory() {
  plant::RobotConfig base;
  base.tolerances.motor_constant_sd = 0.05;  // every seed is another robot
  return [base](const Case&, std::uint64_t seed) {
    plant::RobotConfig c = base;
    c.sim.seed = seed;
    return std::unique_ptr<link::RobotLink>(new link::SimLink(c));
  };
}

TEST(SweepTest, ResultsDoNotDependOnTheNumberOfThreads) {
  const SweepResult one = sweep(short_triangle(), factory(), 9, 8, 1);
  const SweepResult three = sweep(short_triangle(), factory(), 9, 8, 3);
  ASSERT_EQ(one.summaries.size(), three.summaries.size());
  EXPECT_EQ(one.seeds, three.seeds);
  for (std::size_t k = 0; k < one.metrics.size(); ++k) {
    EXPECT_EQ(one.metrics[k][0].get("cycle_error.true.mean_cm"),
              three.metrics[k][0].get("cycle_error.true.mean_cm"));
  }
  for (std::size_t i = 0; i < one.summaries.size(); ++i) {
    EXPECT_EQ(one.summaries[i].name, three.summaries[i].name);
    EXPECT_EQ(one.summaries[i].mean, three.summaries[i].mean);
  }
}

TEST(SweepTest, SummariesDescribeTheRunsAndSeedsDiffer) {
  const SweepResult r = sweep(short_triangle(), factory(), 9, 6, 2);
  EXPECT_NE(r.seeds[0], r.seeds[1]);
  EXPECT_EQ(r.seeds[0], sweep_seed(9, 0));
  const Summary* s = nullptr;
  for (const Summary& x : r.summaries) {
    if (x.name == "default/cycle_error.true.mean_cm") {
      s = &x;
    }
  }
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->count, 6);
  EXPECT_GT(s->sd, 0.0);  // six different robots
  EXPECT_LE(s->min, s->p5);
  EXPECT_LE(s->p5, s->p50);
  EXPECT_LE(s->p50, s->p95);
  EXPECT_LE(s->p95, s->max);
  double mean = 0.0;
  for (const auto& run : r.metrics) {
    mean += run[0].get("cycle_error.true.mean_cm") / 6.0;
  }
  EXPECT_NEAR(s->mean, mean, 1e-12);
}

TEST(SweepTest, PercentileInterpolatesBetweenOrderStatistics) {
  const std::vector<double> v = {1.0, 2.0, 3.0, 4.0, 5.0};
  EXPECT_EQ(percentile(v, 0.0), 1.0);
  EXPECT_EQ(percentile(v, 50.0), 3.0);
  EXPECT_EQ(percentile(v, 100.0), 5.0);
  EXPECT_NEAR(percentile(v, 5.0), 1.2, 1e-12);  // rank 0.2
  EXPECT_TRUE(std::isnan(percentile({}, 50.0)));
}

}  // namespace
}  // namespace omni::bench
