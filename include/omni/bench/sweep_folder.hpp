#pragma once
// A sweep's folder: sweep.json (what was swept, and the statistics), runs.csv (a row per run),
// scenario.yaml and robot.yaml (what ran). A shard's folder is the same; `merge` makes the
// folder of the whole sweep from its shards' (docs/sweeps.md).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omni/bench/run_table.hpp"
#include "omni/bench/sweep.hpp"

namespace omni::bench {

/// What a sweep folder holds the runs of: sweep.json's head.
struct SweepPlan {
  std::string scenario;  ///< the scenario's name
  std::uint64_t master_seed = 1;
  int runs = 0;          ///< runs of the whole sweep
  SweepShard shard;
  std::string scenario_hash;  ///< link::config_hash of scenario.yaml
  std::string robot_hash;     ///< the same of the resolved robot file (robot.yaml without its head)
  std::vector<std::string> case_names;
  std::string rerun;     ///< the command that runs one run, but for its --seed
  bool finished = false; ///< every run of the shard is in runs.csv
};

/// The counts of the process that wrote the folder, beside what runs.csv holds.
struct SweepFolderCounts {
  int runs_interrupted = 0;
  int runs_not_started = 0;
};

/// sweep.json of a folder: the plan, the statistics of its rows, and the counts.
[[nodiscard]] std::string sweep_json(const SweepPlan& plan, const RunStats& stats,
                                     const SweepFolderCounts& counts);

/// Reads a folder's sweep.json plan. @throws std::invalid_argument naming the file and key.
[[nodiscard]] SweepPlan read_sweep_plan(const std::filesystem::path& dir);

/// The folder's runs.csv, or runs.csv.partial while its shard is not finished.
[[nodiscard]] std::filesystem::path runs_file(const std::filesystem::path& dir, bool finished);

/// Where a resumed sweep goes on: the rows the folder holds whole, checked to be the shard's
/// first runs with their seeds.
struct ResumePoint {
  int recorded = 0;                 ///< the shard's first runs done
  std::vector<std::string> columns; ///< runs.csv's (empty: no row yet)
  std::uint64_t keep_bytes = 0;     ///< the file's length up to its last whole row
  bool torn_row = false;            ///< a half-written last row follows (cut away on resume)
};

/// Reads the rows of a folder whose plan matches `plan` (else refused, naming the key that differs
/// and both values). @throws std::invalid_argument naming the folder, file and line.
[[nodiscard]] ResumePoint resume_point(const std::filesystem::path& dir, const SweepPlan& plan);

/// Which keys of two plans differ, as "key: a vs b" (empty when they are of one sweep).
[[nodiscard]] std::vector<std::string> plan_differences(const SweepPlan& a, const SweepPlan& b);

/// Merges shard folders into out (which must not hold a sweep unless force): runs.csv in run
/// order, copied line for line, sweep.json from the merged rows, scenario.yaml and robot.yaml of
/// the first shard. Refuses, naming the folders: a folder that is not a finished shard, shards of
/// another scenario, robot, master seed, run count or shard count, a shard given twice, a shard
/// missing, a row out of its place.
/// @throws std::invalid_argument for what is refused, std::runtime_error for what cannot be read.
struct MergedSweep {
  SweepPlan plan;  ///< the whole sweep's
  RunStats stats;  ///< of its rows, as its sweep.json has them
};
MergedSweep merge_sweeps(const std::vector<std::filesystem::path>& shards, const std::filesystem::path& out);

/// A shard from "I/K" (--shard). @throws std::invalid_argument naming the option.
[[nodiscard]] SweepShard parse_shard(const std::string& text, const std::string& option = "--shard");

/// The shard an engine's environment gives, or nullopt when it gives none:
/// SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_COUNT, _MIN and _MAX (an array of ids 0..COUNT-1:
/// anything else is refused, naming the variables), or Kubernetes' JOB_COMPLETION_INDEX with
/// shards (the Job's completions; the environment does not hold it). `from` says where it came from.
/// Both engines' variables at once, or shards beside Slurm's, are refused.
/// @throws std::invalid_argument naming the variables.
[[nodiscard]] std::optional<SweepShard> shard_from_environment(
    const std::function<const char*(const char*)>& getenv, std::optional<int> shards, std::string* from);

}  // namespace omni::bench
