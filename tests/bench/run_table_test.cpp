#include "omni/bench/run_table.hpp"

#include <unistd.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

#include "omni/bench/sweep_folder.hpp"

namespace omni::bench {
namespace {

namespace fs = std::filesystem;

// This process's scratch folder, removed when its tests end (each ctest entry is a process).
fs::path scratch_dir() { return fs::temp_directory_path() / ("omni-run-table-" + std::to_string(::getpid())); }

class ScratchCleanup final : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(scratch_dir(), ec);
  }
};
const ::testing::Environment* const kScratchCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

fs::path temp_file(const std::string& name) {
  const fs::path dir = scratch_dir();
  fs::create_directories(dir);
  return dir / name;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Every double comes back as the same bits; NaN as an empty cell; reasons with commas and quotes.
TEST(RunTableTest, ARowReadsBackToTheSameNumbersAndReasons) {
  const std::vector<std::string> columns = {"a/x", "b, \"odd\" case/y", "a/z", "a/w"};
  RunRow row;
  row.run = 12;
  row.seed = std::numeric_limits<std::uint64_t>::max();
  row.completed = true;
  row.values = {0.1 + 0.2, -std::numeric_limits<double>::denorm_min(), NAN, 1.7976931348623157e308};
  row.reasons = {{"a/z", "no \"drift\", the run has no ticks"}};
  const fs::path p = temp_file("roundtrip.csv");
  {
    RunTableWriter w(p, columns, 0);
    w.write(row);
    w.close();
  }
  RunTableReader r(p);
  EXPECT_EQ(r.columns(), columns);
  RunRow back;
  ASSERT_TRUE(r.next(back));
  EXPECT_EQ(back.run, 12);
  EXPECT_EQ(back.seed, row.seed);
  EXPECT_TRUE(back.completed);
  ASSERT_EQ(back.values.size(), 4u);
  for (std::size_t k : {0u, 1u, 3u}) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back.values[k]), std::bit_cast<std::uint64_t>(row.values[k])) << k;
  }
  EXPECT_TRUE(std::isnan(back.values[2]));
  EXPECT_EQ(back.reasons, row.reasons);
  EXPECT_EQ(r.line() + "\n", run_table_line(row));
  EXPECT_FALSE(r.next(back));
}

TEST(RunTableTest, ABadRowIsRefusedWithItsFileAndLine) {
  const fs::path p = temp_file("bad.csv");
  const std::string header = run_table_header({"c/m"});
  const std::map<std::string, std::string> cases = {
      {"0,1,1,2.5\n", "4 fields; the header has 5"},  // a cell short
      {"0,1,2,2.5,\n", "completed: \"2\" is neither 0 nor 1"},
      {"-1,1,1,2.5,\n", "run: \"-1\" is not a run index"},
      {"0,x,1,2.5,\n", "seed: \"x\" is not a seed"},
      {"0,1,1,inf,\n", "c/m: \"inf\" is not a finite number"},
      {"0,1,1,2.5,\"{\n", "an unterminated quote"},
      {"0,1,1,2.5,", "the last row has no newline"},
  };
  for (const auto& [rows, message] : cases) {
    write_text(p, header + rows);
    RunTableReader r(p);
    RunRow row;
    try {
      (void)r.next(row);
      ADD_FAILURE() << "accepted " << rows;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(p.string() + ":2: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  write_text(p, "run,seed\n");
  EXPECT_THROW(RunTableReader{p}, std::invalid_argument);
}

// A row a kill cut in half ends the file for a resume, which cuts the file to its whole rows.
TEST(RunTableTest, ATornLastRowIsTheEndForAResumeAndIsCutAway) {
  const fs::path p = temp_file("torn.csv");
  RunRow row;
  row.values = {1.0};
  write_text(p, run_table_header({"c/m"}) + run_table_line(row) + "1,55,1,");
  RunTableReader r(p);
  r.allow_torn_tail();
  RunRow got;
  ASSERT_TRUE(r.next(got));
  const std::uint64_t whole = r.offset();
  EXPECT_FALSE(r.next(got));
  EXPECT_TRUE(r.torn_tail());
  {
    RunTableWriter w(p, {"c/m"}, whole);
    row.run = 1;
    w.write(row);
    w.close();
  }
  RunTableReader again(p);
  ASSERT_TRUE(again.next(got));
  ASSERT_TRUE(again.next(got));
  EXPECT_EQ(got.run, 1);
  EXPECT_FALSE(again.next(got));
}

// The file read a few columns at a time gives what the table in memory gives; the min and max name
// their runs, the lowest index on a tie; incomplete rows are out of the statistics.
TEST(RunTableTest, TheFileReadInGroupsOfColumnsGivesTheStatisticsOfTheTable) {
  RunTable t;
  t.columns = {"c/a", "c/b", "c/never", "c/tied"};
  std::mt19937_64 random(3);
  std::normal_distribution<double> normal(1.0, 2.0);
  for (int k = 0; k < 50; ++k) {
    RunRow r;
    r.run = k;
    r.seed = 1000 + static_cast<std::uint64_t>(k);
    r.completed = k % 7 != 3;
    r.values = {normal(random), k % 5 == 0 ? NAN : normal(random), NAN, 4.0};
    r.reasons = {{"c/never", "reason of run " + std::to_string(k)}};
    t.rows.push_back(r);
  }
  t.rows[3].values[0] = -100.0;  // incomplete: not the min
  const RunStats memory = summarize(t);
  const fs::path p = temp_file("stats.csv");
  {
    RunTableWriter w(p, t.columns, 0);
    for (const RunRow& r : t.rows) {
      w.write(r);
    }
    w.close();
  }
  for (const std::size_t budget : {std::size_t{1}, std::size_t{60}, std::size_t{1} << 20}) {
    const RunStats file = summarize_file(p, budget);
    EXPECT_EQ(file.rows, 50);
    EXPECT_EQ(file.incomplete_runs, 7);
    ASSERT_EQ(file.summaries.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      const Summary& a = memory.summaries[i];
      const Summary& b = file.summaries[i];
      EXPECT_EQ(a.name, b.name);
      EXPECT_EQ(a.count, b.count);
      EXPECT_EQ(a.mean, b.mean);
      EXPECT_EQ(a.sd, b.sd);
      EXPECT_EQ(a.p5, b.p5);
      EXPECT_EQ(a.p95, b.p95);
      EXPECT_EQ(a.min_run, b.min_run);
      EXPECT_EQ(a.max_run, b.max_run);
    }
    ASSERT_EQ(file.unmeasured.size(), 1u);
    EXPECT_EQ(file.unmeasured[0].reason, "reason of run 0");  // the first complete run's
  }
  const Summary& a = memory.summaries[0];
  EXPECT_NE(a.min_run, 3);
  for (const RunRow& r : t.rows) {
    if (r.completed) {
      EXPECT_GE(r.values[0], a.min);
      EXPECT_LE(r.values[0], a.max);
    }
  }
  EXPECT_EQ(t.rows[static_cast<std::size_t>(a.max_run)].values[0], a.max);
  EXPECT_EQ(a.max_seed, 1000u + static_cast<std::uint64_t>(a.max_run));
  // 43 complete rows; b is NaN in the 8 complete ones of k % 5 == 0 (10 and 45 are incomplete).
  EXPECT_EQ(memory.summaries[1].count, 43 - 8);
  EXPECT_EQ(memory.summaries[2].min_run, 0);  // all 4.0: the lowest index
  EXPECT_EQ(memory.summaries[2].max_run, 0);
}

TEST(ShardTest, IOfKIsParsedAndABadOneNamesTheOption) {
  const SweepShard s = parse_shard("2/7");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 7);
  for (const char* bad : {"7/7", "-1/3", "1/0", "1", "a/b", "1/3x", ""}) {
    try {
      (void)parse_shard(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--shard " + std::string(bad) + ": give I/K"), std::string::npos);
    }
  }
}

std::optional<SweepShard> from(const std::map<std::string, std::string>& env, std::optional<int> shards = {}) {
  std::string where;
  return shard_from_environment(
      [&env](const char* name) -> const char* {
        const auto it = env.find(name);
        return it == env.end() ? nullptr : it->second.c_str();
      },
      shards, &where);
}

std::string refusal(const std::map<std::string, std::string>& env, std::optional<int> shards = {}) {
  try {
    (void)from(env, shards);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ShardTest, SlurmAndKubernetesVariablesGiveTheShardOrAreRefusedByName) {
  EXPECT_FALSE(from({}).has_value());
  const auto slurm = from({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "4"},
                           {"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_MAX", "3"}});
  ASSERT_TRUE(slurm.has_value());
  EXPECT_EQ(slurm->index, 3);
  EXPECT_EQ(slurm->count, 4);
  // --array=1,3,5,7: COUNT 4, MIN 1, MAX 7.
  EXPECT_NE(refusal({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "4"},
                     {"SLURM_ARRAY_TASK_MIN", "1"}, {"SLURM_ARRAY_TASK_MAX", "7"}})
                .find("SLURM_ARRAY_TASK_MIN=1, SLURM_ARRAY_TASK_MAX=7: the array's ids are not 0..3"),
            std::string::npos);
  // --array=0-6:2: COUNT 4, MIN 0, MAX 6.
  EXPECT_NE(refusal({{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "4"},
                     {"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_MAX", "6"}})
                .find("are not 0..3"),
            std::string::npos);
  EXPECT_NE(refusal({{"SLURM_ARRAY_TASK_ID", "1"}}).find("without SLURM_ARRAY_TASK_COUNT"), std::string::npos);
  EXPECT_NE(refusal({{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "4"},
                     {"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_MAX", "3"}})
                .find("SLURM_ARRAY_TASK_ID=x: not a whole number"),
            std::string::npos);
  const auto k8s = from({{"JOB_COMPLETION_INDEX", "5"}}, 8);
  ASSERT_TRUE(k8s.has_value());
  EXPECT_EQ(k8s->index, 5);
  EXPECT_EQ(k8s->count, 8);
  EXPECT_NE(refusal({{"JOB_COMPLETION_INDEX", "5"}}).find("give --shards K"), std::string::npos);
  EXPECT_NE(refusal({{"JOB_COMPLETION_INDEX", "8"}}, 8).find("below the shard count"), std::string::npos);
  EXPECT_NE(refusal({}, 8).find("only with JOB_COMPLETION_INDEX"), std::string::npos);
  // Two sources of one shard are one too many: refused, never one silently chosen.
  EXPECT_NE(refusal({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "3"}, {"SLURM_ARRAY_TASK_MIN", "0"},
                     {"SLURM_ARRAY_TASK_MAX", "2"}},
                    5)
                .find("--shards 5 with SLURM_ARRAY_TASK_ID=1"),
            std::string::npos);
  EXPECT_NE(refusal({{"SLURM_ARRAY_TASK_ID", "1"}, {"JOB_COMPLETION_INDEX", "2"}}).find("both engines"),
            std::string::npos);
}

}  // namespace
}  // namespace omni::bench
