// omni-bench fit: the simulator fitted to recorded runs (docs/fit.md). Writes DIR/robot.yaml (the
// start robot with the fitted values, each commented with its estimate and standard error) and
// DIR/fit.json, each to a temporary name first.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "omni/bench/run_output.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/core/checks.hpp"
#include "omni/fit/fit.hpp"

namespace omni::apps {
namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string short_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

// What a comment says of one fitted value (the file's value itself is exact).
std::string said(const fit::ParameterFit& p) {
  if (!p.identified) {
    return "not fitted, left at " + short_number(p.value) + ": " + p.why_not;
  }
  return "fitted " + short_number(p.value) + " +- " + short_number(p.standard_error) + " (start " +
         short_number(p.start) + ")";
}

// The robot file's text with a comment after each line a fitted value is on: "section.key" on the
// line "  key: ..." under "section:", a per-wheel key's wheels together.
std::string commented(const std::string& yaml, const std::vector<fit::ParameterFit>& fitted) {
  std::map<std::string, std::string> notes;  // "section.key" -> comment
  for (const fit::ParameterFit& p : fitted) {
    const std::size_t open = p.key.find('[');
    const std::string key = p.key.substr(0, open);
    std::string& note = notes[key];
    note += (note.empty() ? "" : "; ") + (open == std::string::npos ? "" : p.key.substr(open) + " ") + said(p);
  }
  std::istringstream in(yaml);
  std::ostringstream out;
  std::string line;
  std::string section;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ' && line.back() == ':') {
      section = line.substr(0, line.size() - 1);
    }
    out << line;
    if (line.rfind("  ", 0) == 0 && line.size() > 2 && line[2] != ' ') {
      const std::string key = section + "." + line.substr(2, line.find(':') - 2);
      if (const auto it = notes.find(key); it != notes.end()) {
        out << "  # " << it->second;
      }
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace

int fit_command(const FitArgs& args) {
  if (args.records.empty()) {
    throw std::invalid_argument("--record: give at least one record (a run folder's telemetry.csv)");
  }
  const std::vector<plant::FreeParameter> free = plant::free_parameters(args.free);
  std::vector<fit::Record> records;
  for (const std::string& path : args.records) {
    records.push_back(fit::load_record(path));
  }
  std::vector<fit::Record> held_out;
  for (const std::string& path : args.validate) {
    held_out.push_back(fit::load_record(path));
  }
  // The start: --robot-config, else the robot the first record names.
  const plant::RobotConfig start =
      args.robot_config.empty() ? records.front().robot : config::load_robot_config(args.robot_config);
  const std::string start_name = args.robot_config.empty() ? records.front().source + "'s robot.yaml" : args.robot_config;
  for (const fit::Record& r : held_out) {
    fit::check_same_robot(r, start);
  }
  if (!args.out_dir.empty()) {
    bench::prepare_run_folder(args.out_dir, args.force, "--out");
  }
  fit::Options options;
  options.threads = args.jobs;
  options.max_evaluations = args.max_evaluations;
  const auto began = std::chrono::steady_clock::now();
  options.progress = [&began](int evaluations, double cost, double best) {
    if (evaluations % 10 == 0) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
      std::fprintf(stderr, "fit: evaluation %d, cost %.6g, best %.6g (%.1f s)\n", evaluations, cost, best, s);
    }
  };
  const fit::FitResult result = fit::fit(records, start, free, options);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();

  nlohmann::json j;
  j["start_robot"] = start_name;
  j["method"] = "NLopt's Nelder-Mead simplex, restarted from its best, on the records' encoder counts and PWM "
                "tick by tick (docs/fit.md)";
  j["records"] = nlohmann::json::array();
  for (const fit::RecordScore& s : result.records) {
    j["records"].push_back({{"source", s.source}, {"samples", s.samples}, {"rms_before", number(s.rms_before)},
                            {"rms_after", number(s.rms_after)}});
  }
  j["parameters"] = nlohmann::json::array();
  for (const fit::ParameterFit& p : result.parameters) {
    nlohmann::json row{{"key", p.key}, {"unit", p.unit}, {"start", number(p.start)}, {"value", number(p.value)},
                       {"standard_error", number(p.standard_error)}, {"identified", p.identified}};
    if (!p.identified) {
      row["why_not"] = p.why_not;
    }
    j["parameters"].push_back(row);
  }
  nlohmann::json corr = nlohmann::json::array();
  for (const auto& row : result.correlation) {
    nlohmann::json r = nlohmann::json::array();
    for (const double v : row) {
      r.push_back(number(v));
    }
    corr.push_back(r);
  }
  j["correlation"] = corr;
  j["cost_before"] = number(result.cost_before);
  j["cost_after"] = number(result.cost_after);
  j["evaluations"] = result.evaluations;
  j["passes"] = result.passes;
  j["stop_reason"] = result.stop_reason;
  j["wall_s"] = wall_s;
  if (!held_out.empty()) {
    j["validation"] = nlohmann::json::array();
    for (const fit::Record& r : held_out) {
      const fit::RecordScore before = fit::score(r, start);
      const fit::RecordScore after = fit::score(r, result.robot);
      j["validation"].push_back({{"source", r.source}, {"samples", after.samples},
                                 {"rms_before", number(before.rms_after)}, {"rms_after", number(after.rms_after)}});
    }
  }

  for (const fit::ParameterFit& p : result.parameters) {
    std::printf("%-40s %s\n", p.key.c_str(), said(p).c_str());
  }
  for (const fit::RecordScore& s : result.records) {
    std::printf("record %s: RMS residual %.4g -> %.4g (counts and PWM counts)\n", s.source.c_str(), s.rms_before,
                s.rms_after);
  }
  if (j.contains("validation")) {
    for (const auto& v : j["validation"]) {
      std::printf("held out %s: RMS residual %.4g -> %.4g\n", v["source"].get<std::string>().c_str(),
                  v["rms_before"].get<double>(), v["rms_after"].get<double>());
    }
  }
  std::printf("%d evaluations, %d pass(es), %s, %.1f s\n", result.evaluations, result.passes,
              result.stop_reason.c_str(), wall_s);
  if (!args.out_dir.empty()) {
    const std::filesystem::path dir(args.out_dir);
    bench::write_file_atomic(dir / "fit.json", j.dump(2) + "\n");
    bench::write_file_atomic(dir / "robot.yaml", "# fitted by omni-bench fit from " + start_name +
                                                      " (fit.json beside it says how well)\n" +
                                                      commented(config::to_yaml(result.robot), result.parameters));
  }
  return 0;
}

}  // namespace omni::apps
