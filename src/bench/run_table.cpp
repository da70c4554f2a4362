#include "omni/bench/run_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

namespace omni::bench {
namespace {

constexpr const char* kLead[] = {"run", "seed", "completed"};
constexpr std::size_t kLeadCount = 3;
constexpr const char* kReasons = "reasons";

// A field as CSV writes it: quoted (quotes doubled) when it holds a comma, a quote or a newline.
void put_field(std::string& out, const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) {
    out += text;
    return;
  }
  out += '"';
  for (const char c : text) {
    out += c;
    if (c == '"') {
      out += '"';
    }
  }
  out += '"';
}

// Splits a line (without its newline) into fields; false for an unterminated quote.
bool split(const std::string& line, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  bool quoted = false;
  bool was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
    } else if (c == '"' && field.empty() && !was_quoted) {
      quoted = true;
      was_quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
      was_quoted = false;
    } else {
      field += c;
    }
  }
  if (quoted) {
    return false;
  }
  fields.push_back(std::move(field));
  return true;
}

[[noreturn]] void bad_row(const std::filesystem::path& path, long line, const std::string& what) {
  throw std::invalid_argument(path.string() + ":" + std::to_string(line) + ": " + what);
}

template <typename T>
bool parse_integer(const std::string& text, T& out) {
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && p == end && !text.empty();
}

bool parse_value(const std::string& text, double& out) {
  if (text.empty()) {
    out = NAN;
    return true;
  }
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && p == end && std::isfinite(out);
}

}  // namespace

std::string run_table_header(const std::vector<std::string>& columns) {
  std::string out;
  for (const char* lead : kLead) {
    out += lead;
    out += ',';
  }
  for (const std::string& c : columns) {
    put_field(out, c);
    out += ',';
  }
  out += kReasons;
  out += '\n';
  return out;
}

std::string run_table_line(const RunRow& row) {
  std::string out = std::to_string(row.run) + "," + std::to_string(row.seed) + "," +
                    (row.completed ? "1" : "0") + ",";
  char buffer[64];
  for (const double v : row.values) {
    if (std::isfinite(v)) {
      const auto [p, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
      out.append(buffer, ec == std::errc() ? p : buffer);
    }
    out += ',';
  }
  if (!row.reasons.empty()) {
    nlohmann::json why = nlohmann::json::object();
    for (const auto& [column, reason] : row.reasons) {
      why[column] = reason;
    }
    put_field(out, why.dump());
  }
  out += '\n';
  return out;
}

RunTableReader::RunTableReader(const std::filesystem::path& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) {
    throw std::invalid_argument(path.string() + ": cannot read: " + std::strerror(errno));
  }
  std::string header;
  int c = 0;
  while ((c = std::fgetc(file_)) != EOF && c != '\n') {
    header += static_cast<char>(c);
  }
  std::vector<std::string> fields;
  bool ok = c == '\n' && split(header, fields) && fields.size() >= kLeadCount + 1 &&
            fields.back() == kReasons;
  for (std::size_t i = 0; ok && i < kLeadCount; ++i) {
    ok = fields[i] == kLead[i];
  }
  if (!ok) {
    const std::string got = header.substr(0, 60);
    std::fclose(file_);
    file_ = nullptr;
    throw std::invalid_argument(path.string() + ":1: not a runs.csv header (run,seed,completed,...,reasons)" +
                             (got.empty() ? std::string(": the file is empty") : ": it starts \"" + got + "\""));
  }
  columns_.assign(fields.begin() + kLeadCount, fields.end() - 1);
  offset_ = header.size() + 1;
}

RunTableReader::~RunTableReader() {
  if (file_ != nullptr) {
    std::fclose(file_);
  }
  std::free(buffer_);
}

bool RunTableReader::next(RunRow& row, std::size_t first, std::size_t last, bool want_reasons) {
  line_.clear();
  const ssize_t got = ::getline(&buffer_, &capacity_, file_);
  if (got > 0) {
    line_.assign(buffer_, static_cast<std::size_t>(got));
  }
  const bool ended = line_.empty() || line_.back() != '\n';
  if (!ended) {
    line_.pop_back();
  }
  if (ended) {
    if (line_.empty()) {
      return false;
    }
    if (allow_torn_) {
      torn_ = true;
      line_.clear();
      return false;
    }
    bad_row(path_, line_number_ + 1, "the last row has no newline: the file was cut short");
  }
  ++line_number_;
  thread_local std::vector<std::string> fields;
  if (!split(line_, fields)) {
    bad_row(path_, line_number_, "an unterminated quote");
  }
  const std::size_t want = kLeadCount + columns_.size() + 1;
  if (fields.size() != want) {
    bad_row(path_, line_number_, std::to_string(fields.size()) + " fields; the header has " + std::to_string(want));
  }
  if (!parse_integer(fields[0], row.run) || row.run < 0) {
    bad_row(path_, line_number_, "run: \"" + fields[0] + "\" is not a run index (0 or more)");
  }
  if (!parse_integer(fields[1], row.seed)) {
    bad_row(path_, line_number_, "seed: \"" + fields[1] + "\" is not a seed (0 to 2^64-1)");
  }
  if (fields[2] != "0" && fields[2] != "1") {
    bad_row(path_, line_number_, "completed: \"" + fields[2] + "\" is neither 0 nor 1");
  }
  row.completed = fields[2] == "1";
  row.values.assign(columns_.size(), NAN);
  last = std::min(last, columns_.size());
  for (std::size_t k = first; k < last; ++k) {
    if (!parse_value(fields[kLeadCount + k], row.values[k])) {
      bad_row(path_, line_number_, columns_[k] + ": \"" + fields[kLeadCount + k] + "\" is not a finite number");
    }
  }
  row.reasons.clear();
  if (want_reasons && !fields.back().empty()) {
    const nlohmann::json why = nlohmann::json::parse(fields.back(), nullptr, false);
    if (!why.is_object()) {
      bad_row(path_, line_number_, "reasons: not a JSON object of the NaN columns' reasons");
    }
    for (const auto& [column, reason] : why.items()) {
      row.reasons.emplace_back(column, reason.is_string() ? reason.get<std::string>() : reason.dump());
    }
  }
  offset_ += line_.size() + 1;
  return true;
}

RunTableWriter::RunTableWriter(const std::filesystem::path& path, const std::vector<std::string>& columns,
                               std::uint64_t keep_bytes)
    : path_(path) {
  std::error_code ec;
  if (keep_bytes != UINT64_MAX && std::filesystem::exists(path, ec)) {
    std::filesystem::resize_file(path, keep_bytes, ec);
    if (ec) {
      throw std::runtime_error(path.string() + ": cannot cut to its whole rows: " + ec.message());
    }
  }
  file_ = std::fopen(path.c_str(), "ab");
  if (file_ == nullptr) {
    throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(errno));
  }
  if (std::ftell(file_) == 0) {
    write_line(run_table_header(columns));
  }
}

RunTableWriter::~RunTableWriter() {
  if (file_ != nullptr) {
    std::fclose(file_);
  }
}

void RunTableWriter::write(const RunRow& row) { write_line(run_table_line(row)); }

void RunTableWriter::write_line(const std::string& line) {
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0) {
    throw std::runtime_error(path_.string() + ": cannot write: " + std::strerror(errno));
  }
}

void RunTableWriter::close() {
  if (file_ == nullptr) {
    return;
  }
  const int status = std::fclose(file_);
  file_ = nullptr;
  if (status != 0) {
    throw std::runtime_error(path_.string() + ": cannot write: " + std::strerror(errno));
  }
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

namespace {

// Rows by column: what the statistics read (13 bytes a run, and 8 a value).
struct Columns {
  std::vector<std::string> names;
  std::vector<int> run;
  std::vector<std::uint64_t> seed;
  std::vector<char> completed;
  std::vector<std::vector<double>> values;  // [column][row]
  std::vector<std::pair<std::string, std::string>> model_reasons;  // the first complete row's
  bool any_complete = false;

  void add(const RunRow& row, std::size_t first) {
    run.push_back(row.run);
    seed.push_back(row.seed);
    completed.push_back(row.completed ? 1 : 0);
    for (std::size_t c = 0; c < values.size(); ++c) {
      values[c].push_back(first + c < row.values.size() ? row.values[first + c] : NAN);
    }
    if (row.completed && !any_complete) {
      model_reasons = row.reasons;
      any_complete = true;
    }
  }
};

std::string reason_in(const Columns& t, const std::string& column) {
  for (const auto& [name, why] : t.model_reasons) {
    if (name == column) {
      return why;
    }
  }
  return {};
}

// Every column into out.
void summarize_columns(const Columns& t, RunStats& out) {
  if (!t.any_complete) {
    return;
  }
  std::vector<double> values;
  for (std::size_t c = 0; c < t.names.size(); ++c) {
    Summary s;
    s.name = t.names[c];
    values.clear();
    for (std::size_t k = 0; k < t.run.size(); ++k) {
      const double v = t.completed[k] != 0 ? t.values[c][k] : NAN;
      if (!std::isfinite(v)) {
        continue;
      }
      if (values.empty() || v < s.min) {
        s.min = v;
        s.min_run = t.run[k];
        s.min_seed = t.seed[k];
      }
      if (values.empty() || v > s.max) {
        s.max = v;
        s.max_run = t.run[k];
        s.max_seed = t.seed[k];
      }
      values.push_back(v);
    }
    s.count = static_cast<int>(values.size());
    if (values.empty()) {  // a row of NaN says less than its reason
      out.unmeasured.push_back({s.name, reason_in(t, s.name)});
      continue;
    }
    std::sort(values.begin(), values.end());
    double sum = 0.0;
    for (const double v : values) {
      sum += v;
    }
    s.mean = sum / static_cast<double>(values.size());
    if (values.size() > 1) {
      double ss = 0.0;
      for (const double v : values) {
        ss += (v - s.mean) * (v - s.mean);
      }
      s.sd = std::sqrt(ss / static_cast<double>(values.size() - 1));
    }
    s.p5 = percentile(values, 5.0);
    s.p50 = percentile(values, 50.0);
    s.p95 = percentile(values, 95.0);
    out.summaries.push_back(std::move(s));
  }
}

}  // namespace

RunStats summarize(const RunTable& table) {
  RunStats out;
  out.rows = static_cast<int>(table.rows.size());
  Columns t;
  t.names = table.columns;
  t.values.resize(table.columns.size());
  for (const RunRow& r : table.rows) {
    out.incomplete_runs += r.completed ? 0 : 1;
    t.add(r, 0);
  }
  summarize_columns(t, out);
  return out;
}

RunStats summarize_file(const std::filesystem::path& runs_csv, std::size_t value_budget) {
  std::size_t rows = 0;
  std::vector<std::string> columns;
  {
    RunTableReader counter(runs_csv);
    columns = counter.columns();
    RunRow row;
    while (counter.next(row, 0, 0, false)) {
      ++rows;
    }
  }
  const std::size_t group = std::max<std::size_t>(1, value_budget / std::max<std::size_t>(1, rows));
  RunStats out;
  out.rows = static_cast<int>(rows);
  // Read once per group of columns that fits the budget; the counts come with the first.
  for (std::size_t first = 0; first == 0 || first < columns.size(); first += group) {
    const std::size_t last = std::min(columns.size(), first + group);
    Columns t;
    t.names.assign(columns.begin() + static_cast<std::ptrdiff_t>(first),
                   columns.begin() + static_cast<std::ptrdiff_t>(last));
    t.values.resize(last - first);
    for (std::vector<double>& v : t.values) {
      v.reserve(rows);
    }
    t.run.reserve(rows);
    t.seed.reserve(rows);
    t.completed.reserve(rows);
    RunTableReader reader(runs_csv);
    RunRow row;
    while (reader.next(row, first, last, !t.any_complete)) {
      if (first == 0) {
        out.incomplete_runs += row.completed ? 0 : 1;
      }
      t.add(row, first);
    }
    summarize_columns(t, out);
    if (last == columns.size()) {
      break;
    }
  }
  return out;
}

}  // namespace omni::bench
