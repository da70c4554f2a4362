#pragma once
// Many seeded variations of one scenario, on several threads, and the spread of every metric
// (the paper's "robustness", section 3.4).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omni/bench/experiment.hpp"
#include "omni/bench/team.hpp"
#include "omni/bench/run_table.hpp"

namespace omni::bench {

/// What a sweep ran and the spread of every metric over its complete runs.
struct SweepResult {
  std::vector<std::uint64_t> seeds;            ///< seeds[k] ran as run k
  std::vector<std::vector<Metrics>> metrics;   ///< [run][case]; empty for a run not recorded
  std::vector<std::string> case_names;
  RunTable table;                              ///< the runs recorded, as runs.csv holds them
  /// Every metric of every case with a finite value in some complete run, in first-run order.
  std::vector<Summary> summaries;
  std::vector<Unmeasured> unmeasured;          ///< the metrics with none, in first-run order
  int incomplete_runs = 0;    ///< runs that ended early on their own (lost robot, ...)
  int runs_interrupted = 0;   ///< runs cut short by an interruption, or ended after one: not recorded
  int runs_not_started = 0;   ///< runs never started because the sweep was interrupted
};

/// One finished run of a sweep.
struct SweepRun {
  int run = 0;  ///< global index
  std::uint64_t seed = 0;
  bool complete = false;
  std::vector<Metrics> cases;  ///< in the scenario's case order
};

/// Called with each run to record, in the order of the runs; from worker threads, serialised.
using SweepRunSink = std::function<void(SweepRun&&)>;

/// Which runs of a sweep of `runs` this process runs: the global indices i with
/// i mod count == index (shard index/count; 0/1 is the whole sweep). A run's seed depends only on
/// the master seed and i, never on count (docs/sweeps.md, "Shards").
struct SweepShard {
  int index = 0;
  int count = 1;
  /// The shard's runs of a sweep of `runs`.
  [[nodiscard]] int size(int runs) const {
    return runs > index ? (runs - index + count - 1) / count : 0;
  }
  /// The global index of the shard's j-th run.
  [[nodiscard]] int global(int j) const { return index + j * count; }
};

/// Counts of a sweep (of one shard), beside its recorded runs.
struct SweepCounts {
  int recorded = 0;          ///< runs given to the sink
  int incomplete_runs = 0;   ///< of those, runs that ended early on their own
  int runs_interrupted = 0;  ///< started but not recorded (cut short, or after a run that was)
  int runs_not_started = 0;
};

/// The columns of runs.csv ("<case>/<metric>") and the rows, from a sweep's runs: the first run
/// names the columns; every later one must give the same metrics (a scenario's metrics do not
/// depend on its seed).
class SweepRows {
 public:
  explicit SweepRows(std::vector<std::string> case_names, std::vector<std::string> columns = {})
      : case_names_(std::move(case_names)), columns_(std::move(columns)) {}
  /// The run as a row; the first call with no columns yet names them.
  /// @throws std::logic_error when the run's metrics are not the columns.
  [[nodiscard]] RunRow row(const SweepRun& run);
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::vector<std::string> case_names_;
  std::vector<std::string> columns_;
};

/// The seed of run k of a sweep from master seed `master` (RandomStream::kSweep).
[[nodiscard]] std::uint64_t sweep_seed(std::uint64_t master, int run);

/// Called after each finished run with (runs done, runs in all); from worker threads, serialised.
using SweepProgress = std::function<void(int, int)>;

/// Worlds that many simulated robots share, one Box2D step for all of them (the rig builds them
/// on the plant's SimWorld; the bench sees only this): a batched sweep runs many runs at once on
/// each thread, each on a robot in one of them.
class SharedWorlds {
 public:
  virtual ~SharedWorlds() = default;
  /// A case's link, on a robot in one of the worlds (its ticks wait for step()).
  [[nodiscard]] virtual std::unique_ptr<link::RobotLink> make_link(const Case& c, std::uint64_t seed) = 0;
  /// One physics step of every robot in every world; the runs whose robots ticked go on to their
  /// next tick.
  virtual void step() = 0;
};

/// How a sweep batches its runs: each thread makes its own worlds and keeps up to runs_per_world
/// runs in them, starting the next run as soon as one ends. Every run's numbers are those of the
/// run alone, bit for bit (docs/simulator.md, "Many robots in one world").
struct SweepBatch {
  std::function<std::unique_ptr<SharedWorlds>()> make_worlds;  ///< called once per thread
  int runs_per_world = 16;
};

/// How a sweep runs.
struct SweepOptions {
  int runs = 1;             ///< runs of the whole sweep
  SweepShard shard;         ///< which of them run here
  int skip = 0;             ///< the shard's first skip runs are recorded already (--resume)
  int jobs = 1;             ///< threads
  SweepProgress progress;   ///< (runs done, runs to do here)
  const std::atomic<bool>* interrupted = nullptr;
  std::optional<MotionSetup> motion;  ///< see ScenarioOptions::motion
  std::optional<SweepBatch> batch;    ///< many runs per thread in shared worlds (not with faults)
  /// For a team's scenario (team:): a fresh world of its robots for each run (run_team), called
  /// from several threads at once. make_link and batch are not used then.
  std::function<std::unique_ptr<TeamWorld>()> make_team;
};

/// Runs the shard's runs after its first skip, seeds sweep_seed(master, i), on jobs threads, and
/// gives each finished run to sink in the order of the runs, each once every run before it is
/// given (held meanwhile: memory bounded by the runs in flight). The factory must be callable from
/// several threads at once. Nothing depends on jobs or batch. Once *interrupted is set no run
/// starts; the runs in progress end, and are not recorded, nor any run after the first of them
/// (a resumed sweep runs them again, to the same numbers).
SweepCounts run_sweep(const Scenario& scenario, const LinkFactory& make_link, std::uint64_t master,
                      const SweepOptions& options, const SweepRunSink& sink);

/// The whole sweep held in memory: run_sweep of runs runs, recorded into table, summarised.
[[nodiscard]] SweepResult sweep(const Scenario& scenario, const LinkFactory& make_link,
                                std::uint64_t master, int runs, int jobs,
                                const SweepProgress& progress = {},
                                const std::atomic<bool>* interrupted = nullptr,
                                const std::optional<MotionSetup>& motion = std::nullopt,
                                const std::optional<SweepBatch>& batch = std::nullopt);

}  // namespace omni::bench
