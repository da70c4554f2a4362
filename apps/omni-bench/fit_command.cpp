// omni-bench fit: the simulator fitted to recorded runs and hand measurements (docs/fit.md). Writes
// DIR/robot.yaml (the start robot with the fitted values, each commented with its estimate and
// standard error), DIR/fit.json, each replay beside its record (DIR/replay-K.csv, validate-K.csv)
// and their figures, each file to a temporary name first.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "json_number.hpp"
#include "omni/bench/run_output.hpp"
#include "omni/config/measurements_file.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/core/checks.hpp"
#include "omni/fit/fit.hpp"

namespace omni::apps {
namespace {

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

// A record beside its replays at the start and at the fitted values (tools/plot_fit.py's columns).
std::string compared_csv(const std::vector<fit::ComparedTick>& ticks) {
  std::ostringstream out;
  out << "time_s,segment";
  for (const char* which : {"recorded", "before", "after"}) {
    for (int w = 1; w <= 3; ++w) {
      out << ",w" << w << "_" << which << "_rad_s";
    }
  }
  for (const char* which : {"recorded", "before", "after"}) {
    out << ",x_" << which << "_m,y_" << which << "_m";
  }
  out << '\n';
  char text[64];
  const auto put = [&](double v) {
    std::snprintf(text, sizeof text, ",%.9g", v);
    out << text;
  };
  for (const fit::ComparedTick& t : ticks) {
    std::snprintf(text, sizeof text, "%.6f", t.t_s);
    out << text << ',' << t.segment;
    for (const auto* speeds : {&t.recorded, &t.before, &t.after}) {
      for (const double v : *speeds) {
        put(v);
      }
    }
    for (const Pose2* pose : {&t.path_recorded, &t.path_before, &t.path_after}) {
      put(pose->x);
      put(pose->y);
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace

int fit_command(const FitArgs& args) {
  if (args.records.empty() && args.measured.empty()) {
    throw std::invalid_argument("--record, --measured: give at least one record (a run folder's telemetry.csv) "
                                "or measurements file");
  }
  const std::vector<plant::FreeParameter> free = plant::free_parameters(args.free);
  // A telemetry.csv with its run folder, else an lcm-logger log of --scenario by --name.
  const auto load = [&args](const std::string& path) {
    const bool csv = is_csv_record(path);
    fit::Record r = csv ? fit::load_record(path, args.scenario, {}, args.seed)
                        : fit::load_log_record(path, args.scenario, args.name, {}, args.seed);
    if (!csv) {
      std::fprintf(stderr, "omni-bench: %s: the robot that ran: %s\n", path.c_str(), r.robot_from.c_str());
    }
    return r;
  };
  fit::Records records;
  for (const std::string& path : args.records) {
    records.replays.push_back(load(path));
  }
  for (const std::string& path : args.measured) {
    records.measured.push_back(fit::measured_record(config::load_measurements(path)));
    for (const fit::MeasuredValue& v : records.measured.back().values) {
      if (!v.resolution_given) {
        std::fprintf(stderr, "omni-bench: %s: %s has no resolution; weighed by 1 %% of its value (%.4g)\n",
                     path.c_str(), v.id.c_str(), v.resolution);
      }
    }
  }
  std::vector<fit::Record> held_out;
  for (const std::string& path : args.validate) {
    held_out.push_back(load(path));
  }
  // The start: --robot-config, else the robot the first record names (the paper scenarios' with
  // measurements alone).
  std::string start_name = args.robot_config;
  plant::RobotConfig start;
  if (!args.robot_config.empty()) {
    start = config::load_robot_config(args.robot_config);
  } else if (!records.replays.empty()) {
    start = records.replays.front().robot;
    start_name = records.replays.front().source + "'s robot.yaml";
  } else {
    const std::string scenario = config::resolve_scenario_path(records.measured.front().scenarios.front().name);
    start_name = config::resolve_robot_path(records.measured.front().scenarios.front().robot, scenario);
    start = config::load_robot_config(start_name);
    std::fprintf(stderr, "omni-bench: starting from %s, the paper scenarios' robot (--robot-config to choose)\n",
                 start_name.c_str());
  }
  for (const fit::Record& r : held_out) {
    fit::check_same_robot(r, start);
  }
  std::optional<bench::OutFolder> out_folder;
  if (!args.out_dir.empty()) {
    // A record's own folder (or a case folder under it) is not a place for the fit: its robot.yaml
    // is the record's robot, which analyze and later fits read.
    const std::filesystem::path out = std::filesystem::weakly_canonical(args.out_dir);
    for (const std::string& path : args.records) {
      const std::filesystem::path folder = std::filesystem::weakly_canonical(path).parent_path();
      for (const std::filesystem::path& at : {folder, folder.parent_path()}) {
        if (at == out && std::filesystem::exists(at / "robot.yaml")) {
          throw std::invalid_argument("--out " + args.out_dir + ": holds the record " + path +
                                      " (its robot.yaml is the robot that ran): write the fit elsewhere");
        }
      }
    }
    out_folder.emplace(args.out_dir, args.force, "--out");  // gone again if the fit fails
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
  fit::FitResult result = fit::fit(records, start, free, options);
  result.robot.name = start.name + " (fitted)";  // the file says it is not the start robot
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();

  nlohmann::json j;
  j["start_robot"] = start_name;
  j["method"] = "NLopt's Nelder-Mead simplex, restarted from its best, on the records' encoder counts and PWM "
                "tick by tick and the measured values in their resolutions (docs/fit.md)";
  j["records"] = nlohmann::json::array();
  for (const fit::RecordScore& s : result.records) {
    j["records"].push_back({{"source", s.source}, {"samples", s.samples}, {"rms_before", json_number(s.rms_before)},
                            {"rms_after", json_number(s.rms_after)}});
  }
  j["measured"] = nlohmann::json::array();
  for (const fit::MeasuredScore& m : result.measured) {
    j["measured"].push_back({{"source", m.source}, {"id", m.value.id}, {"measured", json_number(m.value.measured)},
                             {"resolution", json_number(m.value.resolution)},
                             {"resolution_given", m.value.resolution_given}, {"before", json_number(m.before)},
                             {"after", json_number(m.after)}});
  }
  {
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [key, value] : result.linear.values) {
      values[key] = json_number(value);
    }
    j["linear_start"] = {{"tried", result.linear.tried}, {"used", result.linear.used},
                         {"cost", json_number(result.linear.cost)}, {"values", values}, {"notes", result.linear.notes}};
  }
  j["parameters"] = nlohmann::json::array();
  for (const fit::ParameterFit& p : result.parameters) {
    nlohmann::json row{{"key", p.key}, {"unit", p.unit}, {"start", json_number(p.start)}, {"value", json_number(p.value)},
                       {"standard_error", json_number(p.standard_error)}, {"identified", p.identified}};
    if (!p.identified) {
      row["why_not"] = p.why_not;
    }
    j["parameters"].push_back(row);
  }
  nlohmann::json corr = nlohmann::json::array();
  for (const auto& row : result.correlation) {
    nlohmann::json r = nlohmann::json::array();
    for (const double v : row) {
      r.push_back(json_number(v));
    }
    corr.push_back(r);
  }
  j["correlation"] = corr;
  j["cost_before"] = json_number(result.cost_before);
  j["cost_after"] = json_number(result.cost_after);
  j["evaluations"] = result.evaluations;
  j["passes"] = result.passes;
  j["stop_reason"] = result.stop_reason;
  j["converged"] = result.converged;
  j["wall_s"] = wall_s;
  if (!held_out.empty()) {
    j["validation"] = nlohmann::json::array();
    for (const fit::Record& r : held_out) {
      const fit::RecordScore before = fit::score(r, start);
      const fit::RecordScore after = fit::score(r, result.robot);
      j["validation"].push_back({{"source", r.source}, {"samples", after.samples},
                                 {"rms_before", json_number(before.rms_after)}, {"rms_after", json_number(after.rms_after)}});
    }
  }

  if (result.linear.tried) {
    std::printf("linear start (the motor model on records on a stand): %s\n",
                result.linear.values.empty() ? "gave no values (fit.json's linear_start says why)"
                : result.linear.used         ? "used, its cost below the start's"
                                             : "not used, its cost above the start's");
  }
  for (const fit::ParameterFit& p : result.parameters) {
    std::printf("%-40s %s\n", p.key.c_str(), said(p).c_str());
  }
  for (std::size_t k = 0; k < result.records.size(); ++k) {
    const fit::RecordScore& s = result.records[k];
    std::printf("record %s: RMS residual %.4g -> %.4g (%s)\n", s.source.c_str(), s.rms_before, s.rms_after,
                k < records.replays.size() ? "counts and PWM counts" : "resolutions");
  }
  for (const fit::MeasuredScore& m : result.measured) {
    std::printf("  %-34s measured %.4g, simulated %.4g -> %.4g\n", m.value.id.c_str(), m.value.measured, m.before,
                m.after);
  }
  if (j.contains("validation")) {
    for (const auto& v : j["validation"]) {
      std::printf("held out %s: RMS residual %.4g -> %.4g\n", v["source"].get<std::string>().c_str(),
                  v["rms_before"].get<double>(), v["rms_after"].get<double>());
    }
  }
  std::printf("%d evaluations, %d pass(es), %s, %.1f s\n", result.evaluations, result.passes,
              result.stop_reason.c_str(), wall_s);
  if (!result.converged) {
    std::printf("not converged: the evaluation budget ran out before the values stopped moving; the values "
                "above may be far from the best (--max-evaluations)\n");
    std::fprintf(stderr, "omni-bench: fit: not converged (the budget of %s evaluations a pass ran out)\n",
                 options.max_evaluations > 0 ? std::to_string(options.max_evaluations).c_str() : "150 per free value,");
  }
  if (!args.out_dir.empty()) {
    const std::filesystem::path dir(args.out_dir);
    // An earlier fit's replays (--force) would be drawn under this fit's titles.
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if ((name.rfind("replay-", 0) == 0 || name.rfind("validate-", 0) == 0 || name.rfind("fit-", 0) == 0) &&
          (entry.path().extension() == ".csv" || entry.path().extension() == ".png")) {
        std::filesystem::remove(entry.path());
      }
    }
    for (std::size_t k = 0; k < records.replays.size(); ++k) {
      bench::write_file_atomic(dir / ("replay-" + std::to_string(k + 1) + ".csv"),
                               compared_csv(fit::compare(records.replays[k], start, result.robot)));
    }
    for (std::size_t k = 0; k < held_out.size(); ++k) {
      bench::write_file_atomic(dir / ("validate-" + std::to_string(k + 1) + ".csv"),
                               compared_csv(fit::compare(held_out[k], start, result.robot)));
    }
    bench::write_file_atomic(dir / "fit.json", j.dump(2) + "\n");
    bench::write_file_atomic(dir / "robot.yaml", "# fitted by omni-bench fit from " + start_name +
                                                      " (fit.json beside it says how well)\n" +
                                                      commented(config::to_yaml(result.robot), result.parameters));
    if (!args.no_plots && !(records.replays.empty() && held_out.empty()) && plot_command(args.out_dir) != 0) {
      std::fprintf(stderr, "omni-bench: the figures were not drawn (python3 with matplotlib: "
                           "bash scripts/setup.sh installs it)\n");
    }
    out_folder->keep();
  }
  return 0;
}

}  // namespace omni::apps
