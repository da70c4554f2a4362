// What a sweep's per-run table costs (docs/sweeps.md), measured in one run beside what it is a
// share of:
// - BM_Table2Run: one run of table2-repeatability in process, the shipped robot;
// - BM_RunTableRow: one such run's row of runs.csv formatted and written (flushed to the kernel);
// - BM_SummarizeFile/N: the statistics of an N-run table2 runs.csv read back from the file, per run;
// - BM_Merge100Shards: `merge` of 100 shard folders holding 100 000 table2-shaped runs, with the
//   process's peak resident memory (peak_rss_mb) beside it.
//
//   build/release/benchmarks/sweep_benchmark

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "omni/bench/run_output.hpp"
#include "omni/bench/run_table.hpp"
#include "omni/bench/sweep_folder.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/rig/rig.hpp"

namespace {

namespace fs = std::filesystem;

struct Table2 {
  omni::bench::Scenario scenario;
  std::unique_ptr<omni::rig::Rig> rig;
  std::vector<std::string> columns;
  omni::bench::RunRow row;  ///< a real run's row
};

Table2& table2() {
  static Table2 t = [] {
    Table2 out;
    const std::string path = omni::config::resolve_scenario_path("table2-repeatability");
    out.scenario = omni::config::load_scenario(path);
    omni::config::RobotFile robot =
        omni::config::load_robot_file(omni::config::resolve_robot_path(out.scenario.robot, path));
    out.rig = std::make_unique<omni::rig::Rig>(omni::rig::LinkSpec{}, robot);
    omni::bench::ScenarioOptions options;
    options.keep_ticks = false;
    omni::bench::ScenarioResult r = omni::bench::run_scenario(out.scenario, out.rig->factory(), 1, options);
    omni::bench::SweepRun run;
    run.run = 0;
    run.seed = 1;
    run.complete = r.complete();
    for (omni::bench::CaseResult& c : r.cases) {
      run.cases.push_back(std::move(c.metrics));
    }
    omni::bench::SweepRows rows({"default"});
    out.row = rows.row(run);
    out.columns = rows.columns();
    return out;
  }();
  return t;
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("omni-sweep-bench-" + std::to_string(::getpid())) / name;
  fs::create_directories(p.parent_path());
  return p;
}

void BM_Table2Run(benchmark::State& state) {
  Table2& t = table2();
  omni::bench::ScenarioOptions options;
  options.keep_ticks = false;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(omni::bench::run_scenario(t.scenario, t.rig->factory(), ++seed, options));
  }
}
BENCHMARK(BM_Table2Run)->Unit(benchmark::kMillisecond);

void BM_RunTableRow(benchmark::State& state) {
  Table2& t = table2();
  const fs::path p = scratch("rows.csv");
  fs::remove(p);
  omni::bench::RunTableWriter writer(p, t.columns, 0);
  omni::bench::RunRow row = t.row;
  for (auto _ : state) {
    ++row.run;
    writer.write(row);
  }
  writer.close();
  fs::remove(p);
}
BENCHMARK(BM_RunTableRow);

// runs rows like table2's, each value moved a little, into path.
void write_rows(const fs::path& path, int first, int step, int count, std::mt19937_64& random) {
  Table2& t = table2();
  std::normal_distribution<double> jitter(1.0, 0.05);
  omni::bench::RunTableWriter writer(path, t.columns, 0);
  omni::bench::RunRow row = t.row;
  for (int k = 0; k < count; ++k) {
    row.run = first + k * step;
    row.seed = omni::bench::sweep_seed(1, row.run);
    for (std::size_t c = 0; c < row.values.size(); ++c) {
      row.values[c] = t.row.values[c] * jitter(random);
    }
    writer.write(row);
  }
  writer.close();
}

void BM_SummarizeFile(benchmark::State& state) {
  const fs::path p = scratch("summarize.csv");
  fs::remove(p);
  std::mt19937_64 random(1);
  write_rows(p, 0, 1, static_cast<int>(state.range(0)), random);
  for (auto _ : state) {
    benchmark::DoNotOptimize(omni::bench::summarize_file(p));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  fs::remove(p);
}
BENCHMARK(BM_SummarizeFile)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_Merge100Shards(benchmark::State& state) {
  constexpr int kShards = 100;
  constexpr int kRuns = 100000;
  const fs::path root = scratch("merge");
  fs::remove_all(root);
  std::mt19937_64 random(2);
  std::vector<fs::path> shards;
  omni::bench::SweepPlan plan;
  plan.scenario = "table2-repeatability";
  plan.runs = kRuns;
  plan.scenario_hash = "0";
  plan.robot_hash = "0";
  plan.case_names = {"default"};
  plan.rerun = "omni-bench run table2-repeatability";
  plan.finished = true;
  for (int i = 0; i < kShards; ++i) {
    shards.push_back(root / std::to_string(i));
    fs::create_directories(shards.back());
    plan.shard = omni::bench::SweepShard{i, kShards};
    write_rows(omni::bench::runs_file(shards.back(), true), i, kShards, plan.shard.size(kRuns), random);
    omni::bench::write_file_atomic(shards.back() / "sweep.json", omni::bench::sweep_json(plan, {}, {}));
    omni::bench::write_file_atomic(shards.back() / "scenario.yaml", "name: x\n");
    omni::bench::write_file_atomic(shards.back() / "robot.yaml", "name: x\n");
  }
  for (auto _ : state) {
    fs::remove_all(root / "merged");
    benchmark::DoNotOptimize(omni::bench::merge_sweeps(shards, root / "merged"));
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
  state.counters["csv_mb"] = static_cast<double>(fs::file_size(root / "merged" / "runs.csv")) / 1e6;
  fs::remove_all(root);
}
BENCHMARK(BM_Merge100Shards)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
