#include "omni/bench/run_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

#include "json_number.hpp"
#include "omni/core/checks.hpp"

namespace omni::bench {
namespace {

// The shortest text that reads back as the same double: analyze on the file recomputes the run's
// metrics exactly.
void put(std::string& out, double v) {
  out += ',';
  out += format_value(v);
}

void put(std::string& out, long long v) {
  out += ',';
  out += std::to_string(v);
}

// A text field as CSV writes it: in double quotes, its quotes doubled, if it holds a comma, a
// quote or a line break; as it is otherwise.
void put_text(std::string& out, const std::string& text) {
  out += ',';
  if (text.find_first_of(",\"\r\n") == std::string::npos) {
    out += text;
    return;
  }
  out += '"';
  for (char c : text) {
    out += c;
    if (c == '"') {
      out += '"';
    }
  }
  out += '"';
}

// Empty fields where a simulated robot's tick came without its ground truth.
void put_empty(std::string& out, int fields) { out.append(static_cast<std::size_t>(fields), ','); }

const char* const kBaseColumns[] = {
    "time_s", "cycle", "segment", "counts_1", "counts_2", "counts_3", "measured_1_rad_s",
    "measured_2_rad_s", "measured_3_rad_s", "setpoint_1_rad_s", "setpoint_2_rad_s",
    "setpoint_3_rad_s", "pwm_1", "pwm_2", "pwm_3", "battery_v", "watchdog", "odom_x_m", "odom_y_m",
    "odom_theta_rad"};
const char* const kTrueColumns[] = {
    "true_x_m", "true_y_m", "true_theta_rad", "true_vx_mps", "true_vy_mps", "true_omega_rad_s",
    "true_wheel_1_rad_s", "true_wheel_2_rad_s", "true_wheel_3_rad_s", "energy_j"};
const char* const kAddedColumns[] = {"segment_name", "commands_clamped", "commands_rejected"};
const char* const kAddedTrueColumns[] = {
    "true_slip_1_m_s", "true_slip_2_m_s", "true_slip_3_m_s", "true_current_1_a", "true_current_2_a",
    "true_current_3_a", "true_voltage_1_v", "true_voltage_2_v", "true_voltage_3_v",
    "true_contact", "true_contact_impulse_n_s"};
constexpr int kAddedTrueFields = static_cast<int>(std::size(kAddedTrueColumns));
// A motion segment's reference, the pose its tracker had, and an intercept's target; empty on the
// other ticks.
const char* const kMotionColumns[] = {"ref_x_m", "ref_y_m", "ref_theta_rad", "est_x_m",
                                      "est_y_m", "est_theta_rad", "target_x_m", "target_y_m"};
constexpr int kMotionFields = static_cast<int>(std::size(kMotionColumns));
constexpr int kTrueFields = static_cast<int>(std::size(kTrueColumns));

std::string header(bool truth) {
  std::string out;
  for (const std::string& c : telemetry_csv_columns(truth)) {
    out += out.empty() ? "" : ",";
    out += c;
  }
  out += '\n';
  return out;
}

// One tick's row (with its line end) in the order of telemetry_csv_columns(truth).
void append_row(std::string& out, const CaseRun& run, const TickRecord& r, bool truth) {
  char head[64];
  std::snprintf(head, sizeof head, "%.6f,%d,%d", r.t_s, r.cycle, r.segment);
  out += head;
  const link::Telemetry& t = r.telemetry;
  for (int i = 0; i < 3; ++i) {
    put(out, static_cast<long long>(t.counts[i]));
  }
  for (int i = 0; i < 3; ++i) {
    put(out, t.measured_rad_s[i]);
  }
  for (int i = 0; i < 3; ++i) {
    put(out, t.setpoint_rad_s[i]);
  }
  for (int i = 0; i < 3; ++i) {
    put(out, static_cast<long long>(t.pwm[i]));
  }
  put(out, t.battery_v);
  out += t.watchdog_tripped ? ",1" : ",0";
  put(out, r.odometry.x);
  put(out, r.odometry.y);
  put(out, r.odometry.theta);
  const link::TruthSample* g = truth && r.truth ? &*r.truth : nullptr;
  if (g != nullptr) {
    put(out, g->X_WB.x);
    put(out, g->X_WB.y);
    put(out, g->X_WB.theta);
    put(out, g->twist_B.vx);
    put(out, g->twist_B.vy);
    put(out, g->twist_B.omega);
    for (double w : g->wheel_speed_rad_s) {
      put(out, w);
    }
    put(out, g->energy_j);
  } else if (truth) {
    put_empty(out, kTrueFields);
  }
  const auto segment = static_cast<std::size_t>(r.segment);
  put_text(out, segment < run.sequence.size() ? run.sequence[segment].name : std::string());
  put(out, static_cast<long long>(t.commands_clamped));
  put(out, static_cast<long long>(t.commands_rejected));
  if (g != nullptr) {
    for (const auto* wheels : {&g->slip_m_s, &g->current_a, &g->voltage_v}) {
      for (double v : *wheels) {
        put(out, v);
      }
    }
    out += g->contact ? ",1" : ",0";
    put(out, g->contact_impulse_n_s);
  } else if (truth) {
    put_empty(out, kAddedTrueFields);
  }
  if (r.motion) {
    const MotionSample& m = *r.motion;
    for (const double v : {m.reference.x, m.reference.y, m.reference.theta, m.estimate.x,
                           m.estimate.y, m.estimate.theta}) {
      put(out, v);
    }
    if (m.target) {
      put(out, (*m.target)[0]);
      put(out, (*m.target)[1]);
    } else {
      put_empty(out, 2);
    }
  } else {
    put_empty(out, kMotionFields);
  }
  out += '\n';
}

}  // namespace

std::vector<std::string> telemetry_csv_columns(bool truth) {
  std::vector<std::string> out(std::begin(kBaseColumns), std::end(kBaseColumns));
  if (truth) {
    out.insert(out.end(), std::begin(kTrueColumns), std::end(kTrueColumns));
  }
  out.insert(out.end(), std::begin(kAddedColumns), std::end(kAddedColumns));
  if (truth) {
    out.insert(out.end(), std::begin(kAddedTrueColumns), std::end(kAddedTrueColumns));
  }
  out.insert(out.end(), std::begin(kMotionColumns), std::end(kMotionColumns));
  return out;
}

std::string telemetry_csv(const CaseRun& run) {
  const bool truth = !run.ticks.empty() && run.ticks.front().truth.has_value();
  std::string out = header(truth);
  for (const TickRecord& r : run.ticks) {
    append_row(out, run, r, truth);
  }
  return out;
}

TelemetryCsvWriter::TelemetryCsvWriter(std::filesystem::path path)
    : path_(std::move(path)), temp_(path_.string() + ".tmp") {
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    throw std::runtime_error(path_.string() + ": cannot open " + temp_.string() + " for writing");
  }
}

TelemetryCsvWriter::~TelemetryCsvWriter() {
  if (!finished_) {
    out_.close();
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
  }
}

void TelemetryCsvWriter::write(const CaseRun& run, const TickRecord& tick) noexcept {
  if (finished_ || failed_) {
    return;
  }
  try {
    row_.clear();
    if (rows_ == 0) {
      truth_ = tick.truth.has_value();
      row_ = header(truth_);
    }
    append_row(row_, run, tick, truth_);
    out_ << row_;
    failed_ = !out_;
    ++rows_;
  } catch (...) {  // out of memory: reported by finish()
    failed_ = true;
  }
}

TickCallback TelemetryCsvWriter::callback() {
  return [this](const CaseRun& run, const TickRecord& tick) { write(run, tick); };
}

void TelemetryCsvWriter::finish() {
  if (finished_) {
    return;
  }
  finished_ = true;
  if (rows_ == 0 && !failed_) {
    out_ << header(false);
  }
  out_.flush();
  const bool written = !failed_ && out_.good();
  out_.close();
  std::error_code ec;
  if (!written || out_.fail()) {
    std::filesystem::remove(temp_, ec);
    throw std::runtime_error(path_.string() + ": cannot write");
  }
  std::filesystem::rename(temp_, path_, ec);
  if (ec) {
    std::filesystem::remove(temp_, ec);
    throw std::runtime_error(path_.string() + ": cannot rename the finished file into place");
  }
}

std::string metrics_json(const ScenarioResult& result) {
  nlohmann::json out;
  out["scenario"] = result.scenario.name;
  out["seed"] = result.seed;
  out["complete"] = result.complete();
  if (!result.warnings.empty()) {
    out["warnings"] = result.warnings;
  }
  if (!result.firmware.empty()) {
    out["firmware"] = result.firmware;
  }
  out["cases"] = nlohmann::json::array();
  const std::vector<Case> cases = cases_of(result.scenario);
  for (const CaseResult& c : result.cases) {
    nlohmann::json j;
    j["name"] = c.run.case_name;
    j["complete"] = c.run.complete;
    // Who tracked a case's motion segments, and on what pose (the plots say it).
    for (const Case& spec : cases) {
      const std::vector<Segment>& sequence = sequence_of(result.scenario, spec);
      if (spec.name == c.run.case_name &&
          std::any_of(sequence.begin(), sequence.end(), [](const Segment& s) { return is_motion(s.command); })) {
        j["tracker"] = to_string(spec.overrides.tracker.value_or(result.scenario.tracker));
        j["pose_source"] = to_string(spec.overrides.pose_source.value_or(result.scenario.pose_source));
      }
    }
    if (!c.run.complete) {
      j["incomplete_reason"] = c.run.incomplete_reason;
      j["incomplete_cause"] = to_string(c.run.incomplete_cause);
    }
    if (const std::vector<std::string> late = timed_out_segments(c.run); !late.empty()) {
      j["timed_out"] = late;
    }
    j["metrics"] = nlohmann::json::object();
    for (const auto& [name, value] : c.metrics.values) {
      j["metrics"][name] = json_number(value);
    }
    j["series"] = nlohmann::json::object();
    for (const auto& [name, values] : c.metrics.series) {
      nlohmann::json list = nlohmann::json::array();
      for (double v : values) {
        list.push_back(json_number(v));
      }
      j["series"][name] = list;
    }
    j["reasons"] = nlohmann::json::object();
    for (const auto& [name, why] : c.metrics.reasons) {
      j["reasons"][name] = why;
    }
    out["cases"].push_back(j);
  }
  if (result.kinematics) {
    const KinematicsCheck& k = *result.kinematics;
    out["kinematics_check"] = {
        {"wheel_speeds_rad_s",
         {k.wheel_speeds_rad_s(0) + 0.0, k.wheel_speeds_rad_s(1) + 0.0, k.wheel_speeds_rad_s(2) + 0.0}},
        {"twist_recovered",
         {k.twist_recovered_W.vx + 0.0, k.twist_recovered_W.vy + 0.0, k.twist_recovered_W.omega + 0.0}},
        {"round_trip_error", k.round_trip_error}};
  }
  return out.dump(2) + "\n";
}

void write_file_atomic(const std::filesystem::path& path, const std::string& text) {
  if (const std::filesystem::path parent = path.parent_path(); !parent.empty()) {
    std::error_code made;
    std::filesystem::create_directories(parent, made);
    if (made) {
      throw std::runtime_error(path.string() + ": cannot create its folder " + parent.string() +
                               ": " + made.message());
    }
  }
  const std::filesystem::path temp = path.string() + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temp, ignored);
      throw std::runtime_error(path.string() + ": cannot write");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw std::runtime_error(path.string() + ": cannot rename the finished file into place");
  }
}

std::filesystem::path case_folder(const std::filesystem::path& dir, const Scenario& scenario,
                                  const std::string& case_name) {
  return cases_of(scenario).size() == 1 ? dir : dir / case_folder_name(case_name);
}

void check_run_folder(const std::filesystem::path& dir, bool force, const std::string& option) {
  if ((std::filesystem::exists(dir / "metrics.json") || std::filesystem::exists(dir / "report.json") ||
       std::filesystem::exists(dir / "sweep.json") || std::filesystem::exists(dir / "fit.json") ||
       std::filesystem::exists(dir / "budget.json") ||
       std::filesystem::exists(dir / "calibration.json")) &&
      !force) {
    throw std::invalid_argument(option + " " + dir.string() +
                                ": holds an earlier run; choose another folder or pass --force");
  }
}

void prepare_run_folder(const std::filesystem::path& dir, bool force, const std::string& option) {
  check_run_folder(dir, force, option);
  std::filesystem::create_directories(dir);
  std::error_code ignored;
  std::filesystem::remove(dir / "INCOMPLETE", ignored);  // a mark of the run it held, not this one's
}

OutFolder::OutFolder(const std::filesystem::path& dir, bool force, const std::string& option)
    : dir_(dir), made_(!std::filesystem::exists(dir)) {
  prepare_run_folder(dir, force, option);
}

OutFolder::~OutFolder() {
  if (made_) {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
}

void write_run_folder(const std::filesystem::path& dir, const ScenarioResult& result,
                      const RunFolderFiles& files) {
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "robot.yaml", "# " + files.robot_source + "\n" + files.robot_yaml);
  for (const auto& [case_name, yaml] : files.case_robot_yaml) {
    const std::filesystem::path folder = case_folder(dir, result.scenario, case_name);
    std::filesystem::create_directories(folder);
    write_file_atomic(folder / "robot.yaml", "# case " + case_name + " as the robot ran it\n" + yaml);
  }
  write_file_atomic(dir / "scenario.yaml", files.scenario_yaml);
  if (!files.firmware_elf.empty()) {
    std::ifstream in(files.firmware_elf, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) {
      throw std::runtime_error(files.firmware_elf.string() + ": cannot read the firmware to keep it");
    }
    write_file_atomic(dir / "firmware.elf", bytes);
  }
  write_file_atomic(dir / "metrics.json", metrics_json(result));
  if (!result.complete()) {
    std::string why;
    for (const CaseResult& c : result.cases) {
      if (!c.run.complete) {
        why += "case " + c.run.case_name + ": " + c.run.incomplete_reason + "\n";
      }
    }
    write_file_atomic(dir / "INCOMPLETE", why + "the files hold what ran\n");
  }
}

RunFolderRecord find_run_folder(const std::filesystem::path& telemetry_csv) {
  RunFolderRecord r;
  const std::filesystem::path here = telemetry_csv.parent_path();
  const std::filesystem::path up = here.parent_path();
  const bool in_case_folder =
      !std::filesystem::exists(here / "scenario.yaml") && std::filesystem::exists(up / "scenario.yaml");
  const std::filesystem::path top = in_case_folder ? up : here;
  if (std::filesystem::exists(top / "scenario.yaml")) {
    r.scenario = top / "scenario.yaml";
  }
  if (std::filesystem::exists(here / "robot.yaml")) {
    r.robot = here / "robot.yaml";
  } else if (std::filesystem::exists(top / "robot.yaml")) {
    r.robot = top / "robot.yaml";
  }
  if (in_case_folder) {
    r.case_name = here.filename().string();
  }
  if (std::ifstream in(top / "metrics.json"); in) {
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j.contains("seed") && j["seed"].is_number_unsigned()) {
      r.seed = j["seed"].get<std::uint64_t>();
    }
    if (j.is_object() && j.contains("firmware") && j["firmware"].is_string()) {
      r.firmware = j["firmware"].get<std::string>();
    }
    // This record's case: the folder's one, or the one whose folder this is.
    if (j.is_object() && j.contains("cases") && j["cases"].is_array()) {
      for (const nlohmann::json& c : j["cases"]) {
        const bool ours = j["cases"].size() == 1 ||
                          (c.contains("name") && c["name"].is_string() &&
                           case_folder_name(c["name"].get<std::string>()) == r.case_name);
        if (ours && c.contains("incomplete_cause") && c["incomplete_cause"] == "interrupted") {
          r.interrupted = true;
        }
      }
    }
  }
  return r;
}

}  // namespace omni::bench
