#include "omni/bench/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "async_runs.hpp"
#include "omni/core/random.hpp"

namespace omni::bench {

std::uint64_t sweep_seed(std::uint64_t master, int run) {
  return derive_seed(master, RandomStream::kSweep, static_cast<std::uint64_t>(run));
}

RunRow SweepRows::row(const SweepRun& run) {
  RunRow out;
  out.run = run.run;
  out.seed = run.seed;
  out.completed = run.complete;
  std::vector<std::string> names;
  for (std::size_t c = 0; c < run.cases.size(); ++c) {
    const std::string prefix = (c < case_names_.size() ? case_names_[c] : std::to_string(c)) + "/";
    for (const auto& [name, value] : run.cases[c].values) {
      names.push_back(prefix + name);
      out.values.push_back(std::isfinite(value) ? value : NAN);
      if (!std::isfinite(value)) {
        if (std::string why = run.cases[c].reason(name); !why.empty()) {
          out.reasons.emplace_back(names.back(), std::move(why));
        }
      }
    }
  }
  if (columns_.empty()) {
    columns_ = names;
  } else if (names != columns_) {
    std::string first_difference;
    for (std::size_t k = 0; k < std::max(names.size(), columns_.size()); ++k) {
      const std::string a = k < columns_.size() ? columns_[k] : "(none)";
      const std::string b = k < names.size() ? names[k] : "(none)";
      if (a != b) {
        first_difference = "column " + std::to_string(k + 1) + " is " + a + ", the run gave " + b;
        break;
      }
    }
    throw std::logic_error("sweep: run " + std::to_string(run.run) +
                           " gave other metrics than the sweep's columns (" + first_difference + ")");
  }
  return out;
}

SweepCounts run_sweep(const Scenario& scenario, const LinkFactory& make_link, std::uint64_t master,
                      const SweepOptions& o, const SweepRunSink& sink) {
  if (!scenario.team.empty() && !o.make_team) {
    throw std::invalid_argument("scenario " + scenario.name + " is a team's (team:): its sweep needs a world of "
                                "its robots for each run (SweepOptions::make_team)");
  }
  const int todo = std::max(0, o.shard.size(o.runs) - o.skip);
  const std::atomic<bool>* interrupted = o.interrupted;
  std::atomic<int> next{0};  // the next of the todo runs to start
  std::atomic<int> done{0};
  std::mutex report;         // the sink, the progress and what follows
  SweepCounts counts;
  // Runs finished out of order wait here for the runs before them (position -> run; an empty
  // optional for a run cut short by the interruption, which ends the record).
  std::map<int, std::optional<SweepRun>> waiting;
  int next_to_record = 0;
  bool record_ended = false;
  ScenarioOptions options;
  options.cancel = interrupted;
  options.keep_ticks = false;  // only the metrics stay
  options.motion = o.motion;
  const auto seed_of = [&](int j) { return sweep_seed(master, o.shard.global(o.skip + j)); };
  // The next run to start (a position in the todo runs), or -1 when there is none.
  std::atomic<bool> failed{false};  // a run threw: no run starts; the first exception is rethrown
  std::exception_ptr failure;        // under report
  const auto take_run = [&]() -> int {
    if ((interrupted != nullptr && interrupted->load()) || failed.load()) {
      return -1;
    }
    const int j = next++;
    return j < todo ? j : -1;
  };
  const auto store = [&](int j, ScenarioResult r) {
    const std::lock_guard<std::mutex> lock(report);
    // A run cut short by the interruption is not the robot's result: it is not recorded.
    const bool cut_short = !r.complete() && interrupted != nullptr && interrupted->load();
    if (cut_short) {
      waiting.emplace(j, std::nullopt);
    } else {
      SweepRun run;
      run.run = o.shard.global(o.skip + j);
      run.seed = seed_of(j);
      run.complete = r.complete();
      for (CaseResult& c : r.cases) {
        run.cases.push_back(std::move(c.metrics));
      }
      waiting.emplace(j, std::move(run));
    }
    while (!record_ended && !waiting.empty() && waiting.begin()->first == next_to_record) {
      std::optional<SweepRun> run = std::move(waiting.begin()->second);
      waiting.erase(waiting.begin());
      if (!run) {
        record_ended = true;
        break;
      }
      counts.incomplete_runs += run->complete ? 0 : 1;
      ++counts.recorded;
      ++next_to_record;
      sink(std::move(*run));
    }
    if (cut_short) {
      return;  // not a run done: the progress counts the runs recorded or to be
    }
    const int finished = ++done;
    if (o.progress) {
      o.progress(finished, todo);
    }
  };
  const std::vector<Case> members = cases_of(scenario);
  const auto worker = [&]() {
    for (int j = take_run(); j >= 0; j = take_run()) {
      if (scenario.team.empty()) {
        store(j, run_scenario(scenario, make_link, seed_of(j), options));
      } else {  // the whole team in a world of its own
        const std::unique_ptr<TeamWorld> world = o.make_team();
        store(j, run_team(scenario, members, team_seeds(scenario, seed_of(j)), *world, seed_of(j), options));
      }
    }
  };
  // Batched: up to runs_per_world runs at once on this thread, each a task that waits for its
  // robot's ticks, all robots stepped together; a finished run's place goes to the next run.
  const auto batched_worker = [&]() {
    const std::unique_ptr<SharedWorlds> worlds = o.batch->make_worlds();
    const LinkFactory in_worlds = [&worlds](const Case& c, std::uint64_t seed) {
      return worlds->make_link(c, seed);
    };
    struct Slot {
      int position;
      Task<ScenarioResult> task;
    };
    std::vector<Slot> slots;  // declared after worlds: the runs and their robots go first
    bool more = true;
    for (;;) {
      while (more && slots.size() < static_cast<std::size_t>(std::max(1, o.batch->runs_per_world))) {
        const int j = take_run();
        if (j < 0) {
          more = false;
          break;
        }
        slots.push_back({j, run_scenario_async(scenario, in_worlds, seed_of(j), options)});
        slots.back().task.start();
      }
      for (std::size_t s = 0; s < slots.size();) {
        if (slots[s].task.done()) {
          store(slots[s].position, slots[s].task.take());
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
  const bool batched = o.batch && o.batch->make_worlds && !scenario.faults.any() && scenario.team.empty();
  // A thread's exception (a world that cannot be made, a robot refused) ends the sweep: it must
  // not escape the thread (std::terminate) nor leave the others running.
  const auto guarded = [&]() {
    try {
      if (batched) {
        batched_worker();
      } else {
        worker();
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(report);
      if (!failure) {
        failure = std::current_exception();
      }
      failed = true;
    }
  };
  std::vector<std::thread> threads;
  const int workers = std::max(1, std::min(o.jobs, todo));
  for (int t = 1; t < workers; ++t) {
    threads.emplace_back(guarded);
  }
  guarded();
  for (std::thread& t : threads) {
    t.join();
  }
  if (failure) {
    std::rethrow_exception(failure);
  }
  const int started = std::min(next.load(), todo);
  counts.runs_not_started = todo - started;
  counts.runs_interrupted = started - counts.recorded;
  return counts;
}

SweepResult sweep(const Scenario& scenario, const LinkFactory& make_link, std::uint64_t master,
                  int runs, int jobs, const SweepProgress& progress,
                  const std::atomic<bool>* interrupted, const std::optional<MotionSetup>& motion,
                  const std::optional<SweepBatch>& batch) {
  SweepResult out;
  out.case_names = result_case_names(scenario);
  out.seeds.resize(static_cast<std::size_t>(runs));
  out.metrics.resize(static_cast<std::size_t>(runs));
  for (int k = 0; k < runs; ++k) {
    out.seeds[static_cast<std::size_t>(k)] = sweep_seed(master, k);
  }
  SweepOptions options;
  options.runs = runs;
  options.jobs = jobs;
  options.progress = progress;
  options.interrupted = interrupted;
  options.motion = motion;
  options.batch = batch;
  SweepRows rows(out.case_names);
  const SweepCounts counts = run_sweep(scenario, make_link, master, options, [&](SweepRun&& run) {
    out.table.rows.push_back(rows.row(run));
    out.metrics[static_cast<std::size_t>(run.run)] = std::move(run.cases);
  });
  out.table.columns = rows.columns();
  RunStats stats = summarize(out.table);
  out.summaries = std::move(stats.summaries);
  out.unmeasured = std::move(stats.unmeasured);
  out.incomplete_runs = counts.incomplete_runs;
  out.runs_interrupted = counts.runs_interrupted;
  out.runs_not_started = counts.runs_not_started;
  return out;
}

}  // namespace omni::bench
