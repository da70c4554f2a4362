#pragma once
// Many seeded variations of one scenario, on several threads, and the spread of every metric
// (the paper's "robustness", section 3.4).

#include <atomic>
#include <cstdint>
#include <functional>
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

struct SweepResult {
  std::vector<std::uint64_t> seeds;            ///< seeds[k] ran as run k
  std::vector<std::vector<Metrics>> metrics;   ///< [run][case]
  std::vector<std::string> case_names;
  std::vector<Summary> summaries;              ///< every metric of every case, in first-run order
  int incomplete_runs = 0;
};

/// The seed of run k of a sweep from master seed `master` (RandomStream::kSweep).
[[nodiscard]] std::uint64_t sweep_seed(std::uint64_t master, int run);

/// Called after each finished run with (runs done, runs in all); from worker threads, serialised.
using SweepProgress = std::function<void(int, int)>;

/// Runs the scenario `runs` times with seeds sweep_seed(master, k) on `jobs` threads. The factory
/// must be callable from several threads at once. Results do not depend on jobs. Only complete runs
/// enter the summaries; once *interrupted is set no run starts and the run in progress ends
/// incomplete (the runs that never started count as incomplete too).
[[nodiscard]] SweepResult sweep(const Scenario& scenario, const LinkFactory& make_link,
                                std::uint64_t master, int runs, int jobs,
                                const SweepProgress& progress = {},
                                const std::atomic<bool>* interrupted = nullptr);

/// Percentile p in [0, 100] of sorted values, linear between order statistics.
[[nodiscard]] double percentile(const std::vector<double>& sorted, double p);

}  // namespace omni::bench
