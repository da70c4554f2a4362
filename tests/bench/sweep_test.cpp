#include "omni/bench/sweep.hpp"

#include <atomic>
#include <cmath>
#include <memory>
#include <string>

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

// The simulator, interrupting the sweep (as Ctrl-C does) at its robot's 30th tick.
class InterruptingLink final : public link::RobotLink {
 public:
  InterruptingLink(const plant::RobotConfig& config, std::atomic<bool>& interrupted)
      : sim_(config), interrupted_(interrupted) {}
  [[nodiscard]] const link::RobotInfo& info() const override { return sim_.info(); }
  link::LinkStatus send(const link::Command& c) override { return sim_.send(c); }
  link::LinkStatus next(link::TickSample& t) override {
    if (++ticks_ == 30) {
      interrupted_ = true;
    }
    return sim_.next(t);
  }
  bool set_gains(double kp, double ki) override { return sim_.set_gains(kp, ki); }
  bool set_period(double period_s) override { return sim_.set_period(period_s); }
  bool set_conditions(const link::Conditions& c) override { return sim_.set_conditions(c); }

 private:
  link::SimLink sim_;
  std::atomic<bool>& interrupted_;
  int ticks_ = 0;
};

TEST(SweepTest, ARunCutShortByAnInterruptIsNotRecordedAndTheRestNeverStart) {
  std::atomic<bool> interrupted{false};
  const LinkFactory make = [&interrupted](const Case&, std::uint64_t seed) {
    plant::RobotConfig c;
    c.sim.seed = seed;
    return std::unique_ptr<link::RobotLink>(new InterruptingLink(c, interrupted));
  };
  int progress_calls = 0;
  const SweepResult dut = sweep(short_triangle(), make, 9, 4, 1, [&](int, int) { ++progress_calls; }, &interrupted);
  EXPECT_EQ(progress_calls, 0);         // a run cut short is not a run done
  EXPECT_EQ(dut.runs_interrupted, 1);   // run 0, cut at its 30th tick: not the robot's result
  EXPECT_EQ(dut.incomplete_runs, 0);
  EXPECT_EQ(dut.runs_not_started, 3);   // runs 1..3
  EXPECT_TRUE(dut.table.rows.empty());  // a resumed sweep runs it again
  EXPECT_TRUE(dut.summaries.empty());
  EXPECT_TRUE(dut.metrics[0].empty());
}

// The runs of a shard are the whole sweep's runs i with i mod K == I, with the same numbers; a
// resumed shard (skip) runs only its later ones; the sink sees them in order.
TEST(SweepTest, AShardRunsItsRunsOfTheWholeSweepWithTheirNumbers) {
  const SweepResult whole = sweep(short_triangle(), factory(), 9, 7, 2);
  ASSERT_EQ(whole.table.rows.size(), 7u);
  for (const int skip : {0, 1}) {
    SweepOptions o;
    o.runs = 7;
    o.shard = SweepShard{1, 3};  // runs 1 and 4 (and 7, beyond the sweep)
    o.skip = skip;
    o.jobs = 2;
    SweepRows rows(whole.case_names);
    std::vector<RunRow> got;
    const SweepCounts counts = run_sweep(short_triangle(), factory(), 9, o, [&](SweepRun&& r) {
      got.push_back(rows.row(r));
    });
    EXPECT_EQ(counts.recorded, 2 - skip);
    ASSERT_EQ(got.size(), static_cast<std::size_t>(2 - skip));
    for (std::size_t j = 0; j < got.size(); ++j) {
      const RunRow& want = whole.table.rows[static_cast<std::size_t>(1 + 3 * (j + static_cast<std::size_t>(skip)))];
      EXPECT_EQ(got[j].run, want.run);
      EXPECT_EQ(got[j].seed, want.seed);
      EXPECT_EQ(run_table_line(got[j]), run_table_line(want));
    }
  }
  EXPECT_EQ((SweepShard{1, 3}.size(7)), 2);
  EXPECT_EQ((SweepShard{0, 3}.size(7)), 3);
  EXPECT_EQ((SweepShard{6, 7}.size(7)), 1);
  EXPECT_EQ((SweepShard{3, 4}.size(3)), 0);
}

// A run whose metrics are not the sweep's columns is a bug, said, not a shifted row.
TEST(SweepTest, RowsOfOtherMetricsThanTheColumnsAreRefused) {
  SweepRows rows({"a"});
  SweepRun run;
  run.cases.resize(1);
  run.cases[0].set("x", 1.0);
  run.cases[0].set("y", 2.0);
  EXPECT_EQ(rows.row(run).values.size(), 2u);
  EXPECT_EQ(rows.columns(), (std::vector<std::string>{"a/x", "a/y"}));
  run.cases[0].values.pop_back();
  EXPECT_THROW((void)rows.row(run), std::logic_error);
}

TEST(SweepTest, AMetricNoCompleteRunMeasuredHasNoRowButIsListedWithItsReason) {
  Scenario s = short_triangle();
  s.metrics.drift = DriftSpec{100.0};  // the legs go 0.4 m
  const SweepResult dut = sweep(s, factory(), 9, 3, 1);
  EXPECT_EQ(dut.incomplete_runs + dut.runs_not_started, 0);
  for (const Summary& row : dut.summaries) {
    EXPECT_GT(row.count, 0) << row.name;
  }
  const auto listed = [&dut](const std::string& name) {
    for (const Unmeasured& u : dut.unmeasured) {
      if (u.name == name) {
        return u.reason;
      }
    }
    return std::string("(not listed)");
  };
  EXPECT_EQ(listed("default/drift.true.lateral_m"),
            "the robot never went 100 m along the direction of travel");
  EXPECT_EQ(listed("default/drift.odometry.time_s"),
            "the robot never went 100 m along the direction of travel");
  EXPECT_EQ(listed("default/cycle_error.true.mean_cm"), "(not listed)");  // measured: a row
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
