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

namespace omni::bench {

/// Summary statistics of one metric over the runs that produced a finite value.
struct Summary {
  std::string name;  ///< "<case>/<metric>"
  int count = 0;     ///< runs with a finite value
  double mean = NAN;
  double sd = NAN;   ///< sample standard deviation
  double min = NAN;
  double p5 = NAN;
  double p50 = NAN;
  double p95 = NAN;
  double max = NAN;
};

/// A metric that no complete run gave a number for: left out of the summaries.
struct Unmeasured {
  std::string name;    ///< "<case>/<metric>"
  std::string reason;  ///< why, as the first complete run gave it (may be empty)
};

/// What a sweep ran and the spread of every metric over its complete runs.
struct SweepResult {
  std::vector<std::uint64_t> seeds;            ///< seeds[k] ran as run k
  std::vector<std::vector<Metrics>> metrics;   ///< [run][case]; empty for a run that never started
  std::vector<std::string> case_names;
  /// Every metric of every case with a finite value in some complete run, in first-run order.
  std::vector<Summary> summaries;
  std::vector<Unmeasured> unmeasured;          ///< the metrics with none, in first-run order
  int incomplete_runs = 0;    ///< runs that started and ended early (lost robot, Ctrl-C)
  int runs_not_started = 0;   ///< runs never started because the sweep was interrupted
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

/// Runs the scenario `runs` times with seeds sweep_seed(master, k) on `jobs` threads. The factory
/// must be callable from several threads at once. Results do not depend on jobs, nor on batch.
/// Only complete runs enter the summaries; once *interrupted is set no run starts (counted in
/// runs_not_started) and the runs in progress end incomplete (incomplete_runs). motion: see
/// ScenarioOptions::motion. batch: runs many runs per thread in shared worlds (not for a scenario
/// with faults, whose links run one run at a time: make_link then runs it).
[[nodiscard]] SweepResult sweep(const Scenario& scenario, const LinkFactory& make_link,
                                std::uint64_t master, int runs, int jobs,
                                const SweepProgress& progress = {},
                                const std::atomic<bool>* interrupted = nullptr,
                                const std::optional<MotionSetup>& motion = std::nullopt,
                                const std::optional<SweepBatch>& batch = std::nullopt);

/// Percentile p in [0, 100] of sorted values, linear between order statistics.
[[nodiscard]] double percentile(const std::vector<double>& sorted, double p);

}  // namespace omni::bench
