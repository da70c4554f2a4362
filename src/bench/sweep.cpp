#include "omni/bench/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "async_runs.hpp"
#include "omni/core/random.hpp"

namespace omni::bench {

std::uint64_t sweep_seed(std::uint64_t master, int run) {
  return derive_seed(master, RandomStream::kSweep, static_cast<std::uint64_t>(run));
}

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) {
    return NAN;
  }
  const double rank = p / 100.0 * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double f = rank - static_cast<double>(lo);
  return sorted[lo] + f * (sorted[hi] - sorted[lo]);
}

SweepResult sweep(const Scenario& scenario, const LinkFactory& make_link, std::uint64_t master,
                  int runs, int jobs, const SweepProgress& progress,
                  const std::atomic<bool>* interrupted, const std::optional<MotionSetup>& motion,
                  const std::optional<SweepBatch>& batch) {
  SweepResult out;
  out.seeds.resize(static_cast<std::size_t>(runs));
  out.metrics.resize(static_cast<std::size_t>(runs));
  std::vector<char> complete(static_cast<std::size_t>(runs), 0);
  std::vector<char> started(static_cast<std::size_t>(runs), 0);
  for (int k = 0; k < runs; ++k) {
    out.seeds[static_cast<std::size_t>(k)] = sweep_seed(master, k);
  }
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex report;
  ScenarioOptions options;
  options.cancel = interrupted;
  options.keep_ticks = false;  // only the metrics stay
  options.motion = motion;
  // The next run to start, or -1 when there is none (all started, or interrupted).
  const auto take_run = [&]() -> int {
    if (interrupted != nullptr && interrupted->load()) {
      return -1;
    }
    const int k = next++;
    if (k >= runs) {
      return -1;
    }
    started[static_cast<std::size_t>(k)] = 1;
    return k;
  };
  const auto store = [&](int k, ScenarioResult r) {
    const auto i = static_cast<std::size_t>(k);
    for (CaseResult& c : r.cases) {
      out.metrics[i].push_back(std::move(c.metrics));
    }
    complete[i] = r.complete() ? 1 : 0;
    const int finished = ++done;
    if (progress) {
      const std::lock_guard<std::mutex> lock(report);
      progress(finished, runs);
    }
  };
  const auto worker = [&]() {
    for (int k = take_run(); k >= 0; k = take_run()) {
      store(k, run_scenario(scenario, make_link, out.seeds[static_cast<std::size_t>(k)], options));
    }
  };
  // Batched: up to runs_per_world runs at once on this thread, each a task that waits for its
  // robot's ticks, all robots stepped together; a finished run's place goes to the next run.
  const auto batched_worker = [&]() {
    const std::unique_ptr<SharedWorlds> worlds = batch->make_worlds();
    const LinkFactory in_worlds = [&worlds](const Case& c, std::uint64_t seed) {
      return worlds->make_link(c, seed);
    };
    struct Slot {
      int run;
      Task<ScenarioResult> task;
    };
    std::vector<Slot> slots;  // declared after worlds: the runs and their robots go first
    bool more = true;
    for (;;) {
      while (more && slots.size() < static_cast<std::size_t>(std::max(1, batch->runs_per_world))) {
        const int k = take_run();
        if (k < 0) {
          more = false;
          break;
        }
        slots.push_back({k, run_scenario_async(scenario, in_worlds, out.seeds[static_cast<std::size_t>(k)],
                                               options)});
        slots.back().task.start();
      }
      for (std::size_t s = 0; s < slots.size();) {
        if (slots[s].task.done()) {
          store(slots[s].run, slots[s].task.take());
          slots.erase(slots.begin() + static_cast<std::ptrdiff_t>(s));
        } else {
          ++s;
        }
      }
      if (slots.empty() && !more) {
        return;
      }
      if (!slots.empty()) {
        worlds->step();
      }
    }
  };
  const bool batched = batch && batch->make_worlds && !scenario.faults.any();
  std::vector<std::thread> threads;
  const int workers = std::max(1, std::min(jobs, runs));
  for (int t = 1; t < workers; ++t) {
    if (batched) {
      threads.emplace_back(batched_worker);
    } else {
      threads.emplace_back(worker);
    }
  }
  if (batched) {
    batched_worker();
  } else {
    worker();
  }
  for (std::thread& t : threads) {
    t.join();
  }

  for (const Case& c : cases_of(scenario)) {
    out.case_names.push_back(c.name);
  }
  for (std::size_t k = 0; k < complete.size(); ++k) {
    out.runs_not_started += started[k] != 0 ? 0 : 1;
    out.incomplete_runs += started[k] != 0 && complete[k] == 0 ? 1 : 0;
  }
  // A run that ended early has partial metrics: it would shift the statistics silently.
  const auto first = std::find(complete.begin(), complete.end(), 1);
  if (first == complete.end()) {
    return out;
  }
  const std::vector<Metrics>& model = out.metrics[static_cast<std::size_t>(first - complete.begin())];
  for (std::size_t c = 0; c < model.size(); ++c) {
    for (const auto& [name, first_value] : model[c].values) {
      (void)first_value;
      std::vector<double> values;
      for (std::size_t k = 0; k < out.metrics.size(); ++k) {
        const std::vector<Metrics>& run = out.metrics[k];
        if (complete[k] != 0 && c < run.size()) {
          const double v = run[c].get(name);
          if (std::isfinite(v)) {
            values.push_back(v);
          }
        }
      }
      Summary s;
      s.name = (c < out.case_names.size() ? out.case_names[c] : std::to_string(c)) + "/" + name;
      s.count = static_cast<int>(values.size());
      if (values.empty()) {  // a row of NaN says less than its reason
        out.unmeasured.push_back({s.name, model[c].reason(name)});
        continue;
      }
      std::sort(values.begin(), values.end());
      double sum = 0.0;
      for (double v : values) {
        sum += v;
      }
      s.mean = sum / static_cast<double>(values.size());
      if (values.size() > 1) {
        double ss = 0.0;
        for (double v : values) {
          ss += (v - s.mean) * (v - s.mean);
        }
        s.sd = std::sqrt(ss / static_cast<double>(values.size() - 1));
      }
      s.min = values.front();
      s.max = values.back();
      s.p5 = percentile(values, 5.0);
      s.p50 = percentile(values, 50.0);
      s.p95 = percentile(values, 95.0);
      out.summaries.push_back(s);
    }
  }
  return out;
}

}  // namespace omni::bench
