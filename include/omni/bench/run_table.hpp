#pragma once
// runs.csv: one row per run of a sweep (its global index, seed, whether it completed, every metric
// of every case, and why each NaN is one), and the statistics of a sweep taken from those rows.
// The one place a sweep's summaries are computed, in memory and from the file: a sweep, a shard
// and a merge of shards give the same numbers because they go through it. Format: docs/sweeps.md.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace omni::bench {

/// Summary statistics of one metric over the complete runs that gave a finite value.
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
  int min_run = -1;  ///< the run (global index) that gave min: the lowest such index on a tie
  int max_run = -1;  ///< the same for max
  std::uint64_t min_seed = 0;  ///< its seed
  std::uint64_t max_seed = 0;
};

/// A metric that no complete run gave a number for: left out of the summaries.
struct Unmeasured {
  std::string name;    ///< "<case>/<metric>"
  std::string reason;  ///< why, as the first complete run gave it (may be empty)
};

/// One row of runs.csv.
struct RunRow {
  int run = 0;  ///< global index in the sweep
  std::uint64_t seed = 0;
  bool completed = false;
  std::vector<double> values;  ///< in the table's column order; NaN: no number
  std::vector<std::pair<std::string, std::string>> reasons;  ///< (column, why it is NaN)
};

/// Rows in memory, in run order (a sweep held whole; or some columns of a file, see summarize).
struct RunTable {
  std::vector<std::string> columns;  ///< "<case>/<metric>", in the first run's order
  std::vector<RunRow> rows;
};

/// What a sweep's rows say, in the order of the columns.
struct RunStats {
  std::vector<Summary> summaries;
  std::vector<Unmeasured> unmeasured;
  int rows = 0;
  int incomplete_runs = 0;  ///< rows of runs that ended early (lost robot, ...)
};

/// The statistics of the complete rows: for each column with a finite value in some complete row
/// a Summary (values sorted before any sum), else an Unmeasured with the first complete row's
/// reason. Rows must be in run order. With no complete row, no summaries and no unmeasured.
[[nodiscard]] RunStats summarize(const RunTable& table);

/// The same from a runs.csv, reading at most about value_budget values at a time (the file is read
/// once per group of columns that fits): memory bounded by the budget, not by the runs.
/// @throws std::invalid_argument naming the file and line of a row that does not parse.
[[nodiscard]] RunStats summarize_file(const std::filesystem::path& runs_csv,
                                      std::size_t value_budget = std::size_t{8} << 20);

/// Percentile p in [0, 100] of sorted values, linear between order statistics.
[[nodiscard]] double percentile(const std::vector<double>& sorted, double p);

/// The header line of runs.csv for these columns, with its newline.
[[nodiscard]] std::string run_table_header(const std::vector<std::string>& columns);

/// A row as a line of runs.csv, with its newline. Numbers are written shortest-exact (they read
/// back to the same double); NaN is an empty cell.
[[nodiscard]] std::string run_table_line(const RunRow& row);

/// Reads runs.csv a row at a time.
class RunTableReader {
 public:
  /// @throws std::invalid_argument naming the file when it cannot be read or its header is not one.
  explicit RunTableReader(const std::filesystem::path& path);
  ~RunTableReader();
  RunTableReader(const RunTableReader&) = delete;
  RunTableReader& operator=(const RunTableReader&) = delete;

  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
  /// The next row into row (its values only for the columns in [first, last) of columns(), the
  /// others left NaN; the reasons only when want_reasons). Returns false at the end of the file.
  /// A last line without its newline (a write cut short) is the end when allow_torn_tail.
  /// @throws std::invalid_argument "<file>:<line>: ..." for a row that does not parse.
  bool next(RunRow& row, std::size_t first = 0, std::size_t last = SIZE_MAX, bool want_reasons = true);
  /// The current row's line as it is in the file (with its newline), after next() returned true.
  [[nodiscard]] const std::string& line() const { return line_; }
  /// Bytes of the file up to the end of the last row read: the end of its whole lines.
  [[nodiscard]] std::uint64_t offset() const { return offset_; }
  /// The line number of the last row read (the header is 1).
  [[nodiscard]] long line_number() const { return line_number_; }
  /// Whether the file ended in a line without its newline (only with allow_torn_tail).
  [[nodiscard]] bool torn_tail() const { return torn_; }
  void allow_torn_tail() { allow_torn_ = true; }

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::vector<std::string> columns_;
  std::string line_;
  char* buffer_ = nullptr;  // getline's
  std::size_t capacity_ = 0;
  std::uint64_t offset_ = 0;
  long line_number_ = 1;
  bool allow_torn_ = false;
  bool torn_ = false;
};

/// Appends rows to a runs.csv, each line flushed to the kernel when written (a killed sweep keeps
/// every row it wrote whole, which --resume reads).
class RunTableWriter {
 public:
  /// Opens path for appending; writes the header when the file is empty. With keep_bytes, first
  /// cuts the file to that length (the whole rows of an interrupted sweep).
  /// @throws std::runtime_error naming the file when it cannot be written.
  RunTableWriter(const std::filesystem::path& path, const std::vector<std::string>& columns,
                 std::uint64_t keep_bytes = UINT64_MAX);
  ~RunTableWriter();
  RunTableWriter(const RunTableWriter&) = delete;
  RunTableWriter& operator=(const RunTableWriter&) = delete;
  void write(const RunRow& row);
  /// Writes a line as it is (a merge copies its shards' rows).
  void write_line(const std::string& line);
  /// Flushes and closes. @throws std::runtime_error when the file could not be written whole.
  void close();

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
};

}  // namespace omni::bench
