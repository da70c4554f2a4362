#include "omni/bench/sweep_folder.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

#include "json_number.hpp"
#include "omni/bench/run_output.hpp"

namespace omni::bench {
namespace fs = std::filesystem;
namespace {

nlohmann::json extreme(int run, std::uint64_t seed, const std::string& rerun) {
  return {{"run", run}, {"seed", seed}, {"command", rerun + " --seed " + std::to_string(seed)}};
}

std::string describe(const SweepShard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

// The link a plan's runs ran on, as its rerun command ends: "" (the built-in simulator) or
// "--link lcm --name ...".
std::string link_of(const std::string& rerun) {
  const std::size_t at = rerun.find(" --link ");
  return at == std::string::npos ? std::string() : rerun.substr(at + 1);
}

}  // namespace

fs::path runs_file(const fs::path& dir, bool finished) {
  return dir / (finished ? "runs.csv" : "runs.csv.partial");
}

std::string sweep_json(const SweepPlan& plan, const RunStats& stats, const SweepFolderCounts& counts) {
  nlohmann::json out;
  out["scenario"] = plan.scenario;
  out["master_seed"] = plan.master_seed;
  out["runs"] = plan.runs;
  out["shard"] = {{"index", plan.shard.index}, {"count", plan.shard.count}};
  out["scenario_hash"] = plan.scenario_hash;
  out["robot_hash"] = plan.robot_hash;
  out["cases"] = plan.case_names;
  out["rerun"] = plan.rerun;
  out["finished"] = plan.finished;
  out["runs_recorded"] = stats.rows;
  out["incomplete_runs"] = stats.incomplete_runs;
  out["runs_interrupted"] = counts.runs_interrupted;
  out["runs_not_started"] = counts.runs_not_started;
  out["summaries"] = nlohmann::json::array();
  for (const Summary& s : stats.summaries) {
    out["summaries"].push_back({{"name", s.name}, {"count", s.count}, {"mean", json_number(s.mean)},
                                {"sd", json_number(s.sd)}, {"min", json_number(s.min)}, {"p5", json_number(s.p5)},
                                {"p50", json_number(s.p50)}, {"p95", json_number(s.p95)},
                                {"max", json_number(s.max)},
                                {"min_run", extreme(s.min_run, s.min_seed, plan.rerun)},
                                {"max_run", extreme(s.max_run, s.max_seed, plan.rerun)}});
  }
  out["unmeasured"] = nlohmann::json::array();
  for (const Unmeasured& u : stats.unmeasured) {
    out["unmeasured"].push_back({{"name", u.name}, {"reason", u.reason}});
  }
  return out.dump(2) + "\n";
}

SweepPlan read_sweep_plan(const fs::path& dir) {
  const fs::path file = dir / "sweep.json";
  std::ifstream in(file);
  if (!in) {
    throw std::invalid_argument(file.string() + ": cannot read it: " +
                             (fs::exists(file) ? "unreadable" : "no such file (not a sweep's folder)"));
  }
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object()) {
    throw std::invalid_argument(file.string() + ": not JSON");
  }
  const auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) {
      throw std::invalid_argument(file.string() + ": " + key +
                               ": missing (a sweep folder written before omnibench kept shards?)");
    }
    return j.at(key);
  };
  SweepPlan p;
  try {
    p.scenario = need("scenario").get<std::string>();
    p.master_seed = need("master_seed").get<std::uint64_t>();
    p.runs = need("runs").get<int>();
    p.shard.index = need("shard").at("index").get<int>();
    p.shard.count = need("shard").at("count").get<int>();
    p.scenario_hash = need("scenario_hash").get<std::string>();
    p.robot_hash = need("robot_hash").get<std::string>();
    p.case_names = need("cases").get<std::vector<std::string>>();
    p.rerun = need("rerun").get<std::string>();
    p.finished = need("finished").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(file.string() + ": " + e.what());
  }
  if (p.runs < 1 || p.shard.count < 1 || p.shard.index < 0 || p.shard.index >= p.shard.count) {
    throw std::invalid_argument(file.string() + ": runs " + std::to_string(p.runs) + ", shard " + describe(p.shard) +
                             ": not a sweep's plan (runs 1 or more, shard I/K with 0 <= I < K)");
  }
  return p;
}

std::vector<std::string> plan_differences(const SweepPlan& a, const SweepPlan& b) {
  std::vector<std::string> out;
  const auto differ = [&out](const char* key, const std::string& x, const std::string& y) {
    if (x != y) {
      out.push_back(std::string(key) + " " + x + " vs " + y);
    }
  };
  // The plain keys first: the scenario's hash covers the master seed too (scenario.yaml keeps it).
  differ("scenario", a.scenario, b.scenario);
  differ("master_seed", std::to_string(a.master_seed), std::to_string(b.master_seed));
  differ("runs", std::to_string(a.runs), std::to_string(b.runs));
  differ("shard count", std::to_string(a.shard.count), std::to_string(b.shard.count));
  differ("scenario_hash", a.scenario_hash, b.scenario_hash);
  differ("robot_hash", a.robot_hash, b.robot_hash);
  return out;
}

ResumePoint resume_point(const fs::path& dir, const SweepPlan& plan) {
  const SweepPlan kept = read_sweep_plan(dir);
  std::vector<std::string> diff = plan_differences(kept, plan);
  if (kept.shard.index != plan.shard.index) {
    diff.push_back("shard " + describe(kept.shard) + " vs " + describe(plan.shard));
  }
  // The rest of the runs on the robot the first ran on: the same link, to the same robot.
  const std::string kept_link = link_of(kept.rerun);
  const std::string link = link_of(plan.rerun);
  if (kept_link != link) {
    diff.push_back("link " + (kept_link.empty() ? std::string("sim") : kept_link) + " vs " +
                   (link.empty() ? std::string("sim") : link));
  }
  if (!diff.empty()) {
    std::string text;
    for (const std::string& d : diff) {
      text += (text.empty() ? "" : "; ") + d;
    }
    throw std::invalid_argument("--resume " + dir.string() + ": its sweep is another one (" + text +
                                ", the folder's first); choose another folder, or --force to start over");
  }
  ResumePoint out;
  fs::path file = runs_file(dir, false);
  if (!fs::exists(file) && fs::exists(runs_file(dir, true))) {
    file = runs_file(dir, true);
  }
  if (!fs::exists(file)) {
    return out;  // interrupted before its first row
  }
  RunTableReader reader(file);
  reader.allow_torn_tail();  // a kill while it wrote a row leaves the row half there
  out.columns = reader.columns();
  out.keep_bytes = reader.offset();
  RunRow row;
  while (reader.next(row, 0, 0, false)) {
    const int want = plan.shard.global(out.recorded);
    if (row.run != want || row.seed != sweep_seed(plan.master_seed, row.run)) {
      throw std::invalid_argument("--resume " + dir.string() + ": " + file.string() + ":" +
                                  std::to_string(reader.line_number()) + ": run " + std::to_string(row.run) +
                                  " seed " + std::to_string(row.seed) + " where run " + std::to_string(want) +
                                  " seed " + std::to_string(sweep_seed(plan.master_seed, want)) +
                                  " is due: not this sweep's rows; --force starts over");
    }
    ++out.recorded;
    out.keep_bytes = reader.offset();
  }
  out.torn_row = reader.torn_tail();
  if (out.recorded > plan.shard.size(plan.runs)) {
    throw std::invalid_argument("--resume " + dir.string() + ": holds " + std::to_string(out.recorded) +
                                " runs, more than the shard's " + std::to_string(plan.shard.size(plan.runs)));
  }
  return out;
}

MergedSweep merge_sweeps(const std::vector<fs::path>& shards, const fs::path& out) {
  if (shards.empty()) {
    throw std::invalid_argument("merge: no shard folders given");
  }
  std::vector<SweepPlan> plans;
  for (const fs::path& dir : shards) {
    SweepPlan p = read_sweep_plan(dir);
    if (!p.finished) {
      const fs::path partial = runs_file(dir, false);
      throw std::invalid_argument(dir.string() + ": shard " + describe(p.shard) + " did not finish" +
                                  (fs::exists(partial) ? " (its rows so far are in " + partial.string() + ")"
                                                       : std::string()) +
                                  ": run its sweep command again with --resume");
    }
    plans.push_back(std::move(p));
  }
  const SweepPlan& first = plans.front();
  std::map<int, std::size_t> by_index;  // shard index -> position in shards
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const std::vector<std::string> diff = plan_differences(first, plans[k]);
    if (!diff.empty()) {
      throw std::invalid_argument(shards[k].string() + ": not a shard of the sweep of " + shards[0].string() +
                                  ": " + diff.front() + " (" + shards[0].string() + "'s first)");
    }
    const auto [at, fresh] = by_index.emplace(plans[k].shard.index, k);
    if (!fresh) {
      throw std::invalid_argument(shards[at->second].string() + " and " + shards[k].string() + " are both shard " +
                                  describe(plans[k].shard) + ": give each shard once");
    }
  }
  const int count = first.shard.count;
  for (int i = 0; i < count; ++i) {
    if (by_index.count(i) == 0) {
      const SweepShard missing{i, count};
      std::string runs;
      for (int j = 0; j < std::min(3, missing.size(first.runs)); ++j) {
        runs += (j > 0 ? ", " : "") + std::to_string(missing.global(j));
      }
      throw std::invalid_argument("merge: shard " + describe(missing) + " is missing (its runs " + runs +
                                  (missing.size(first.runs) > 3 ? ", ..." : "") + " of " +
                                  std::to_string(first.runs) + "): give its folder too");
    }
  }
  // Readers in shard order; run i is the next row of shard i mod count.
  std::vector<std::unique_ptr<RunTableReader>> readers;
  std::vector<fs::path> files;
  for (int i = 0; i < count; ++i) {
    files.push_back(runs_file(shards[by_index[i]], true));
    readers.push_back(std::make_unique<RunTableReader>(files.back()));
    if (readers.back()->columns() != readers.front()->columns()) {
      throw std::invalid_argument(files.back().string() + ": its columns are not " + files.front().string() +
                                  "'s: not rows of one scenario");
    }
  }
  const bool made = !fs::exists(out);
  fs::create_directories(out);
  const fs::path partial = runs_file(out, false);
  // A merge refused half-way leaves no rows behind, nor the folder it made.
  struct RemoveUnlessKept {
    const fs::path& path;
    const fs::path& folder;
    bool made;
    bool keep = false;
    ~RemoveUnlessKept() {
      std::error_code ignored;
      if (!keep) {
        fs::remove(path, ignored);
        if (made) {
          fs::remove(folder, ignored);  // only if empty
        }
      }
    }
  } cleanup{partial, out, made};
  {
    RunTableWriter writer(partial, readers.front()->columns(), 0);
    RunRow row;
    for (int i = 0; i < first.runs; ++i) {
      RunTableReader& r = *readers[static_cast<std::size_t>(i % count)];
      const fs::path& f = files[static_cast<std::size_t>(i % count)];
      if (!r.next(row, 0, 0, false)) {
        throw std::invalid_argument(f.string() + ": ends before run " + std::to_string(i) +
                                    ": the shard's rows are not all there");
      }
      if (row.run != i || row.seed != sweep_seed(first.master_seed, i)) {
        throw std::invalid_argument(f.string() + ":" + std::to_string(r.line_number()) + ": run " +
                                    std::to_string(row.run) + " seed " + std::to_string(row.seed) + " where run " +
                                    std::to_string(i) + " seed " +
                                    std::to_string(sweep_seed(first.master_seed, i)) + " is due");
      }
      writer.write_line(r.line() + "\n");
    }
    for (int i = 0; i < count; ++i) {
      if (readers[static_cast<std::size_t>(i)]->next(row, 0, 0, false)) {
        throw std::invalid_argument(files[static_cast<std::size_t>(i)].string() + ":" +
                                    std::to_string(readers[static_cast<std::size_t>(i)]->line_number()) +
                                    ": run " + std::to_string(row.run) + " is beyond the sweep's " +
                                    std::to_string(first.runs) + " runs");
      }
    }
    writer.close();
  }
  std::error_code ec;
  fs::rename(partial, runs_file(out, true), ec);
  cleanup.keep = !ec;
  if (ec) {
    throw std::runtime_error(runs_file(out, true).string() + ": cannot write: " + ec.message());
  }
  for (const char* name : {"scenario.yaml", "robot.yaml"}) {
    std::ifstream in(shards[by_index[0]] / name, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) {
      throw std::runtime_error((shards[by_index[0]] / name).string() + ": cannot read it");
    }
    write_file_atomic(out / name, text.str());
  }
  SweepPlan merged = first;
  merged.shard = SweepShard{};
  merged.finished = true;
  RunStats stats = summarize_file(runs_file(out, true));
  write_file_atomic(out / "sweep.json", sweep_json(merged, stats, {}));
  return {merged, std::move(stats)};
}

SweepShard parse_shard(const std::string& text, const std::string& option) {
  const auto slash = text.find('/');
  SweepShard s;
  const auto whole = [](const std::string& t, int& v) {
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return ec == std::errc() && p == t.data() + t.size() && !t.empty();
  };
  if (slash == std::string::npos || !whole(text.substr(0, slash), s.index) ||
      !whole(text.substr(slash + 1), s.count) || s.count < 1 || s.index < 0 || s.index >= s.count) {
    throw std::invalid_argument(option + " " + text + ": give I/K, shard I of K, 0 <= I < K (e.g. 0/4)");
  }
  return s;
}

std::optional<SweepShard> shard_from_environment(const std::function<const char*(const char*)>& getenv,
                                                 std::optional<int> shards, std::string* from) {
  const auto value = [&getenv](const char* name) -> std::optional<std::string> {
    const char* v = getenv(name);
    return v != nullptr && *v != '\0' ? std::optional<std::string>(v) : std::nullopt;
  };
  const auto integer = [](const std::string& name, const std::string& text) {
    int v = 0;
    const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || p != text.data() + text.size() || v < 0) {
      throw std::invalid_argument(name + "=" + text + ": not a whole number 0 or more");
    }
    return v;
  };
  const auto slurm_id = value("SLURM_ARRAY_TASK_ID");
  const auto k8s_index = value("JOB_COMPLETION_INDEX");
  if (slurm_id && k8s_index) {
    throw std::invalid_argument("SLURM_ARRAY_TASK_ID=" + *slurm_id + " and JOB_COMPLETION_INDEX=" + *k8s_index +
                                ": both engines' shards are in the environment; give --shard I/K");
  }
  if (slurm_id && shards) {
    throw std::invalid_argument("--shards " + std::to_string(*shards) + " with SLURM_ARRAY_TASK_ID=" + *slurm_id +
                                ": a Slurm array gives its own count (SLURM_ARRAY_TASK_COUNT); --shards is for "
                                "JOB_COMPLETION_INDEX; give --shard I/K to choose the shard yourself");
  }
  if (const auto& id = slurm_id) {
    std::string names = "SLURM_ARRAY_TASK_ID=" + *id;
    const auto count = value("SLURM_ARRAY_TASK_COUNT");
    const auto min = value("SLURM_ARRAY_TASK_MIN");
    const auto max = value("SLURM_ARRAY_TASK_MAX");
    if (!count || !min || !max) {
      throw std::invalid_argument(names + " without SLURM_ARRAY_TASK_COUNT, _MIN and _MAX: not a Slurm job "
                                  "array's task; give --shard I/K");
    }
    names += ", SLURM_ARRAY_TASK_COUNT=" + *count + ", SLURM_ARRAY_TASK_MIN=" + *min +
             ", SLURM_ARRAY_TASK_MAX=" + *max;
    const int i = integer("SLURM_ARRAY_TASK_ID", *id);
    const int k = integer("SLURM_ARRAY_TASK_COUNT", *count);
    const int lo = integer("SLURM_ARRAY_TASK_MIN", *min);
    const int hi = integer("SLURM_ARRAY_TASK_MAX", *max);
    if (k < 1 || lo != 0 || hi != k - 1 || i > hi) {
      throw std::invalid_argument(names + ": the array's ids are not 0.." + std::to_string(k > 0 ? k - 1 : 0) +
                                  " (submit it with --array=0-" + std::to_string(k > 0 ? k - 1 : 0) +
                                  "), so they are not shards I of K; give --shard I/K");
    }
    if (from != nullptr) {
      *from = names;
    }
    return SweepShard{i, k};
  }
  if (const auto& index = k8s_index) {
    const std::string name = "JOB_COMPLETION_INDEX=" + *index;
    if (!shards) {
      throw std::invalid_argument(name + ": the shard count is not in the environment: give --shards K "
                                  "(the Job's completions)");
    }
    const int i = integer("JOB_COMPLETION_INDEX", *index);
    if (*shards < 1 || i >= *shards) {
      throw std::invalid_argument(name + " with --shards " + std::to_string(*shards) +
                                  ": the index must be below the shard count");
    }
    if (from != nullptr) {
      *from = name + ", --shards " + std::to_string(*shards);
    }
    return SweepShard{i, *shards};
  }
  if (shards) {
    throw std::invalid_argument("--shards " + std::to_string(*shards) +
                                ": only with JOB_COMPLETION_INDEX in the environment (a Kubernetes Indexed "
                                "Job); elsewhere give --shard I/K");
  }
  return std::nullopt;
}

}  // namespace omni::bench
