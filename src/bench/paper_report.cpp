#include "omni/bench/paper_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

namespace omni::bench {
namespace {

const ScenarioResult* find(const std::vector<ScenarioResult>& results, const std::string& name) {
  for (const ScenarioResult& r : results) {
    if (r.scenario.name == name) {
      return &r;
    }
  }
  return nullptr;
}

ReportRow row(std::string id, std::string quantity, std::string unit, std::optional<double> paper,
              double value, std::optional<std::pair<double, double>> band, std::string note = {}) {
  ReportRow r;
  r.id = std::move(id);
  r.quantity = std::move(quantity);
  r.unit = std::move(unit);
  r.paper = paper;
  r.omnibench = value;
  r.band = band;
  if (band) {
    r.within = std::isfinite(value) && value >= band->first && value <= band->second;
  }
  r.note = std::move(note);
  return r;
}

std::pair<double, double> relative(double value, double fraction) {
  return {value * (1.0 - fraction), value * (1.0 + fraction)};
}

// The true value where the robot is simulated, else the odometry's, and which one it was; where
// neither was measured, NaN and why the true one was not.
std::pair<double, std::string> best(const Metrics& m, const std::string& true_name,
                                    const std::string& odometry_name) {
  const double t = m.get(true_name);
  if (std::isfinite(t)) {
    return {t, "ground truth"};
  }
  const double o = m.get(odometry_name);
  if (std::isfinite(o)) {
    return {o, "odometry (no ground truth)"};
  }
  const std::string why = m.reason(true_name);
  return {NAN, "not measured: " + (why.empty() ? std::string("the run gave no value") : why)};
}

void kinematics_rows(const ScenarioResult& r, std::vector<ReportRow>& rows) {
  if (!r.kinematics) {
    return;
  }
  const double paper[3] = {0.0, -8.49, 8.49};
  for (int i = 0; i < 3; ++i) {
    const double v = r.kinematics->wheel_speeds_rad_s(i);
    rows.push_back(row("sec42.phi" + std::to_string(i + 1),
                       "wheel " + std::to_string(i + 1) + " speed for (0.5, 0, 0) m/s", "rad/s",
                       paper[i], v, std::pair{paper[i] - 0.01, paper[i] + 0.01},
                       i == 0 ? "inverse kinematics, eq. 2; recovered twist error " +
                                    std::to_string(r.kinematics->round_trip_error)
                              : ""));
  }
}

void table1_rows(const ScenarioResult& r, std::vector<ReportRow>& rows) {
  struct Paper {
    const char* ki;
    const char* condition;
    double settling, overshoot, rise;
  };
  // Table 1, Kp = 0.1 throughout; "No overshoot" is 0 %.
  const Paper paper[] = {{"0.1", "lifted", 7.5, 0.0, 4.0}, {"0.3", "lifted", 6.0, 9.0, 0.5},
                         {"0.5", "lifted", 8.0, 10.0, 1.0}, {"0.1", "ground", 8.0, 0.0, 1.5},
                         {"0.3", "ground", 4.0, 3.0, 1.0},  {"0.5", "ground", 3.5, 7.0, 0.6}};
  for (const Paper& p : paper) {
    const std::string name = std::string("0.1-") + p.ki + "." + p.condition;
    const CaseResult* c = r.find(name);
    if (c == nullptr) {
      continue;
    }
    const std::string id = "table1." + name + ".";
    const bool chosen = std::string(p.ki) == "0.3" && std::string(p.condition) == "ground";
    const double true_overshoot = c->metrics.get("step.true.overshoot_pct");
    char overshoot_note[160];
    std::snprintf(overshoot_note, sizeof overshoot_note,
                  "from the measured (encoder) speed, as the paper; the true wheel speed overshoots "
                  "%.2f %%",
                  true_overshoot);
    rows.push_back(row(id + "rise_time_s", "rise time 10-90 %, Kp 0.1 Ki " + std::string(p.ki) +
                                               ", " + p.condition,
                       "s", p.rise, c->metrics.get("step.measured.rise_time_s"),
                       chosen ? std::optional<std::pair<double, double>>{{0.5, 1.5}} : std::nullopt));
    rows.push_back(row(id + "overshoot_pct", "overshoot, Kp 0.1 Ki " + std::string(p.ki) + ", " +
                                                 p.condition,
                       "%", p.overshoot, c->metrics.get("step.measured.overshoot_pct"),
                       chosen ? std::optional<std::pair<double, double>>{{1.0, 10.0}} : std::nullopt,
                       overshoot_note));
    rows.push_back(row(id + "settling_time_s",
                       "settling time (5 % band), Kp 0.1 Ki " + std::string(p.ki) + ", " +
                           p.condition,
                       "s", p.settling, c->metrics.get("step.measured.settling_time_s"),
                       std::nullopt,
                       "the paper's band is not stated; one count is 5 % of 15 rad/s here"));
  }
  // The paper's ordering on the floor: rise time falls and overshoot grows with Ki.
  const CaseResult* a = r.find("0.1-0.1.ground");
  const CaseResult* b = r.find("0.1-0.3.ground");
  const CaseResult* c = r.find("0.1-0.5.ground");
  if (a && b && c) {
    const auto get = [](const CaseResult* x, const char* m) { return x->metrics.get(m); };
    const bool rise_falls = get(a, "step.measured.rise_time_s") > get(b, "step.measured.rise_time_s") &&
                            get(b, "step.measured.rise_time_s") > get(c, "step.measured.rise_time_s");
    const bool overshoot_grows =
        get(a, "step.true.overshoot_pct") <= get(b, "step.true.overshoot_pct") &&
        get(b, "step.true.overshoot_pct") < get(c, "step.true.overshoot_pct");
    rows.push_back(row("table1.ordering.rise_time_falls_with_ki", "rise time falls as Ki grows (floor)",
                       "", 1.0, rise_falls ? 1.0 : 0.0, std::pair{1.0, 1.0}, "1 = holds"));
    rows.push_back(row("table1.ordering.overshoot_grows_with_ki",
                       "overshoot grows with Ki (floor, true speed)", "", 1.0,
                       overshoot_grows ? 1.0 : 0.0, std::pair{1.0, 1.0}, "1 = holds"));
  }
}

void table2_rows(const ScenarioResult& r, bool paper_robot, std::vector<ReportRow>& rows) {
  if (r.cases.empty()) {
    return;
  }
  const Metrics& m = r.cases.front().metrics;
  const auto [mean_cm, source] = best(m, "cycle_error.true.mean_cm", "cycle_error.odometry.mean_cm");
  const auto [max_cm, source2] = best(m, "cycle_error.true.max_cm", "cycle_error.odometry.max_cm");
  (void)source2;
  // Table 2: 3.75 3.5 3.25 4.5 4 3.75 3.9 3 3.25 4.25 -> mean 3.715, max 4.5.
  rows.push_back(row("table2.mean_error_cm", "mean end-point error over the cycles", "cm", 3.715,
                     mean_cm, std::pair{3.0, 4.5},
                     "from " + source +
                         "; the paper used a tape on the floor" +
                         (paper_robot ? "; the wheel deviations of robots/paper.yaml (the default robot) were "
                                        "fitted to this row and Fig. 9 together"
                                      : "")));
  rows.push_back(row("table2.max_error_cm", "largest end-point error", "cm", 4.5, max_cm,
                     std::pair{0.0, 6.0}, "band: every cycle under 6 cm"));
}

// The largest wheel speed the first segment of a case asked for (NaN when the case did not run).
double asked_wheel_speed(const ScenarioResult& r, const std::string& case_name) {
  const CaseResult* c = r.find(case_name);
  if (c == nullptr || c->run.sequence.empty()) {
    return NAN;
  }
  double most = 0.0;
  for (const double v : c->run.sequence.front().values) {
    most = std::max(most, std::abs(v));
  }
  return most;
}

void table3_rows(const ScenarioResult& r, std::vector<ReportRow>& rows) {
  const auto value = [&r](const char* c, const char* name) -> double {
    const CaseResult* x = r.find(c);
    if (x == nullptr) {
      return NAN;
    }
    return best(x->metrics, std::string("limits.true.") + name, std::string("limits.odometry.") + name)
        .first;
  };
  char linear_note[256];
  std::snprintf(linear_note, sizeof linear_note,
                "the PI asked for %.1f rad/s at the wheels, a run-up set by its integrator; full PWM "
                "from rest gives %.3g m/s^2 by this definition",
                asked_wheel_speed(r, "linear-pi"), value("linear-open-loop", "linear_accel_mps2"));
  char spin_note[256];
  std::snprintf(spin_note, sizeof spin_note,
                "the PI asked for %.1f rad/s, as the linear row; full PWM from rest gives %.3g rad/s^2",
                asked_wheel_speed(r, "spin-pi"), value("spin-open-loop", "angular_accel_rad_s2"));
  rows.push_back(row("table3.max_linear_velocity", "top linear speed, wheels 2 and 3 at full PWM",
                     "m/s", 1.13, value("linear-open-loop", "linear_speed_mps"),
                     relative(1.13, 0.05)));
  rows.push_back(row("table3.max_linear_acceleration", "linear acceleration, 0.9 v / t_90 under the PI",
                     "m/s^2", 0.869, value("linear-pi", "linear_accel_mps2"), relative(0.869, 0.15),
                     linear_note));
  rows.push_back(row("table3.max_angular_velocity", "top spin rate, all wheels at full PWM", "rad/s",
                     7.5, value("spin-open-loop", "angular_speed_rad_s"), relative(7.5, 0.05)));
  rows.push_back(row("table3.max_angular_acceleration", "angular acceleration, 0.9 w / t_90 under the PI",
                     "rad/s^2", 6.63, value("spin-pi", "angular_accel_rad_s2"), relative(6.63, 0.15),
                     spin_note));
}

void fig9_rows(const ScenarioResult& r, bool paper_robot, std::vector<ReportRow>& rows) {
  if (r.cases.empty()) {
    return;
  }
  const Metrics& m = r.cases.front().metrics;
  const auto [drift, source] = best(m, "drift.true.lateral_m", "drift.odometry.lateral_m");
  std::string note = "|lateral drift| at 2.5 m along, from " + source;
  if (std::isfinite(drift)) {
    char seen[64];
    std::snprintf(seen, sizeof seen, "; the robot's odometry sees %.3f m", std::abs(m.get("drift.odometry.lateral_m")));
    note += seen;
  }
  if (paper_robot) {
    note += "; the wheel deviations of robots/paper.yaml were fitted to this row and Table 2";
  }
  rows.push_back(row("fig9.drift_y_m", "drift across the direction of travel after 2.5 m", "m",
                     0.15, std::abs(drift), std::pair{0.10, 0.20}, note));
}

void fig10_rows(const ScenarioResult& r, std::vector<ReportRow>& rows) {
  if (r.cases.empty()) {
    return;
  }
  const Metrics& m = r.cases.front().metrics;
  const auto [direction, source] =
      best(m, "direction.true.direction_deg", "direction.odometry.direction_deg");
  const auto [error, source2] =
      best(m, "direction.true.angle_error_deg", "direction.odometry.angle_error_deg");
  (void)source2;
  std::string note = source;
  if (std::isfinite(direction)) {
    char where[160];
    std::snprintf(where, sizeof where, "from %s at x = 4 m; y there %.2f m (paper 9 m); the robot's odometry says %.1f deg",
                  source.c_str(), best(m, "direction.true.y_m", "direction.odometry.y_m").first,
                  m.get("direction.odometry.direction_deg"));
    note = where;
  }
  rows.push_back(row("fig10.direction_deg", "actual direction of travel, commanded 65 deg", "deg",
                     66.0, direction, std::pair{63.0, 69.0}, note));
  rows.push_back(row("fig10.angle_error_deg", "direction error", "deg", 1.0, error, std::nullopt,
                     "actual minus commanded"));
}

std::string fmt(double v) {
  if (!std::isfinite(v)) {
    return "-";
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

// A table cell's text: a '|' in it would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') {
      out += '\\';
    }
    out += c;
  }
  return out;
}

}  // namespace

const std::vector<std::string>& paper_scenarios() {
  static const std::vector<std::string> names = {"sec42-kinematics",     "table1-pi-tuning",
                                                 "table2-repeatability", "table3-limits",
                                                 "fig9-forward",         "fig10-manoeuvre"};
  return names;
}

void note_odometry_budgets(std::vector<ReportRow>& rows, const std::map<std::string, OdometryBudget>& budgets) {
  static const std::map<std::string, std::string> kRowOf = {{"fig9-forward", "fig9.drift_y_m"},
                                                            {"fig10-manoeuvre", "fig10.direction_deg"}};
  for (const auto& entry : budgets) {
    const std::string& scenario = entry.first;
    const OdometryBudget& b = entry.second;  // a plain reference: a lambda below captures it
    const auto it = kRowOf.find(scenario);
    if (it == kRowOf.end()) {
      continue;
    }
    const auto share_of = [&](const PoseError& part) {
      double percent = 100.0 * position_share(part, b.total);
      if (!std::isfinite(percent) || std::abs(percent) < 0.05) {
        percent = 0.0;  // no "-0.0 %"
      }
      char text[24];
      std::snprintf(text, sizeof text, "%.1f %%", percent);
      return std::string(text);
    };
    std::string note = "; the odometry's final error (" + fmt(b.total.position_m()) + " m, " +
                       fmt(rad_to_deg(b.total.theta_rad)) + " deg) is, each cause kept alone, ";
    for (int c = 0; c < kOdometryCauses; ++c) {
      note += std::string(to_string(static_cast<OdometryCause>(c))) + " " +
              share_of(b.one_kept[static_cast<std::size_t>(c)]) + ", ";
    }
    note += "slip " + share_of(b.slip) + " (omni-bench budget " + scenario + ")";
    if (b.total.position_m() < 0.001) {
      note += "; the position error is under a millimetre: its shares are the noise of small numbers";
    }
    for (ReportRow& row : rows) {
      if (row.id == it->second) {
        row.note += note;
      }
    }
  }
}

const std::vector<std::string>& motion_scenarios() {
  static const std::vector<std::string> names = {"goto-square", "track-circle", "track-figure8",
                                                 "intercept-ball"};
  return names;
}

std::vector<ReportRow> motion_rows(const std::vector<ScenarioResult>& results) {
  struct Quantity {
    const char* metric;
    const char* words;
    const char* unit;
  };
  static const Quantity kQuantities[] = {
      {"rms_displacement_m", "RMS distance from the reference path", "m"},
      {"max_displacement_m", "largest distance from the reference path", "m"},
      {"rms_heading_error_deg", "RMS heading error", "deg"},
      {"final_position_error_m", "worst final position error", "m"},
      {"final_heading_error_deg", "worst final heading error", "deg"},
      {"time_s", "time of the motion segments", "s"},
  };
  std::vector<ReportRow> rows;
  for (const std::string& name : motion_scenarios()) {
    const ScenarioResult* r = find(results, name);
    if (r == nullptr) {
      continue;
    }
    for (const CaseResult& c : r->cases) {
      const bool truth = std::isfinite(c.metrics.get("tracking.rms_displacement_m"));
      const std::string from = truth ? "tracking." : "tracking.estimate.";
      for (const Quantity& q : kQuantities) {
        ReportRow row;
        row.id = "motion." + name + "." + c.run.case_name + "." + q.metric;
        row.quantity = "case " + c.run.case_name + ": " + q.words;
        row.unit = q.unit;
        const bool own = std::string(q.metric) == "time_s";
        row.omnibench = c.metrics.get(own ? "tracking.time_s" : from + q.metric);
        if (own) {
          row.note = "its first plans' time-optimal durations: " + fmt(c.metrics.get("tracking.plan_time_s")) + " s";
          if (std::isfinite(c.metrics.get("tracking.intercept_time_s"))) {
            row.note += " (an intercept's ends when the target is met)";
          }
          const double timed_out = c.metrics.get("segments_timed_out");
          if (timed_out > 0.0) {
            row.note += "; " + fmt(timed_out) + " segment(s) timed out";
          }
        } else if (!truth) {
          row.note = "from the robot's own estimate (no ground truth)";
        }
        if (!std::isfinite(row.omnibench)) {
          const std::string why = c.metrics.reason(own ? "tracking.time_s" : from + q.metric);
          row.note += (row.note.empty() ? "" : "; ") + why;
        }
        if (!c.run.complete) {
          row.note += (row.note.empty() ? "" : "; ") + std::string("incomplete: ") + c.run.incomplete_reason;
        }
        rows.push_back(row);
      }
    }
  }
  return rows;
}

std::vector<ReportRow> paper_rows(const std::vector<ScenarioResult>& results, bool paper_robot) {
  std::vector<ReportRow> rows;
  if (const ScenarioResult* r = find(results, "sec42-kinematics")) {
    kinematics_rows(*r, rows);
  }
  if (const ScenarioResult* r = find(results, "table1-pi-tuning")) {
    table1_rows(*r, rows);
  }
  if (const ScenarioResult* r = find(results, "table2-repeatability")) {
    table2_rows(*r, paper_robot, rows);
  }
  if (const ScenarioResult* r = find(results, "table3-limits")) {
    table3_rows(*r, rows);
  }
  if (const ScenarioResult* r = find(results, "fig9-forward")) {
    fig9_rows(*r, paper_robot, rows);
  }
  if (const ScenarioResult* r = find(results, "fig10-manoeuvre")) {
    fig10_rows(*r, rows);
  }
  return rows;
}

const std::vector<std::string>& measurable_ids() {
  static const std::vector<std::string> ids = [] {
    std::vector<std::string> out = {"sec42.phi1", "sec42.phi2", "sec42.phi3"};
    for (const char* gains : {"0.1-0.1", "0.1-0.3", "0.1-0.5"}) {
      for (const char* condition : {"lifted", "ground"}) {
        for (const char* q : {"rise_time_s", "overshoot_pct", "settling_time_s"}) {
          out.push_back(std::string("table1.") + gains + "." + condition + "." + q);
        }
      }
    }
    for (const char* id :
         {"table2.mean_error_cm", "table2.max_error_cm", "table3.max_linear_velocity",
          "table3.max_linear_acceleration", "table3.max_angular_velocity",
          "table3.max_angular_acceleration", "fig9.drift_y_m", "fig10.direction_deg",
          "fig10.angle_error_deg"}) {
      out.emplace_back(id);
    }
    return out;
  }();
  return ids;
}

const std::vector<std::string>& measurable_series() {
  static const std::vector<std::string> names = {"table2.cycle_error_cm"};
  return names;
}

namespace {

// Each measured id's value and how it was had.
std::map<std::string, std::pair<double, std::string>> measured_by_id(const Measurements& m) {
  std::map<std::string, std::pair<double, std::string>> by_id;
  for (const auto& [id, v] : m.values) {
    by_id[id] = {v, "measured by hand"};
  }
  if (const auto it = m.series.find("table2.cycle_error_cm"); it != m.series.end() && !it->second.empty()) {
    double sum = 0.0;
    double max = it->second.front();
    for (double v : it->second) {
      sum += v;
      max = std::max(max, v);
    }
    const std::string how = "from " + std::to_string(it->second.size()) + " cycles measured by hand";
    by_id.try_emplace("table2.mean_error_cm", sum / static_cast<double>(it->second.size()), how);
    by_id.try_emplace("table2.max_error_cm", max, how);
  }
  return by_id;
}

}  // namespace

std::string scenario_of_report_id(const std::string& id) {
  const std::string head = id.substr(0, id.find('.'));
  for (const std::string& name : paper_scenarios()) {
    if (name.substr(0, name.find('-')) == head) {
      return name;
    }
  }
  return {};
}

std::map<std::string, double> measured_values(const Measurements& m) {
  std::map<std::string, double> out;
  for (const auto& [id, value] : measured_by_id(m)) {
    out[id] = value.first;
  }
  return out;
}

void apply_measurements(std::vector<ReportRow>& rows, const Measurements& m) {
  const std::map<std::string, std::pair<double, std::string>> by_id = measured_by_id(m);
  for (ReportRow& r : rows) {
    const auto it = by_id.find(r.id);
    if (it == by_id.end()) {
      continue;
    }
    r.measured = it->second.first;
    if (r.band) {
      r.within = r.measured >= r.band->first && r.measured <= r.band->second;
    }
    std::string note = it->second.second + " (" + m.file + (m.source.empty() ? "" : ": " + m.source) +
                       "); the band judges it";
    r.note = r.note.empty() ? note : note + "; " + r.note;
  }
}

bool all_within(const std::vector<ReportRow>& rows) {
  for (const ReportRow& r : rows) {
    if (r.within && !*r.within) {
      return false;
    }
  }
  return true;
}

std::vector<BandCheck> band_checks(const std::vector<ReportRow>& rows) {
  std::vector<BandCheck> out;
  for (const ReportRow& r : rows) {
    if (!r.band || !r.within) {
      continue;
    }
    BandCheck c;
    c.case_name = r.id.substr(0, r.id.find('.'));
    c.band = {r.id, r.band->first, r.band->second, ""};
    c.value = r.measured.value_or(r.omnibench);
    c.passed = *r.within;
    if (!std::isfinite(c.value)) {
      c.reason = r.note;
    }
    out.push_back(c);
  }
  return out;
}

std::string report_markdown(const std::vector<ReportRow>& rows,
                            const std::vector<ScenarioResult>& results, const ReportRobot& robot) {
  std::ostringstream md;
  md << "# omnibench beside the paper\n\n"
     << "Ismael & Hedley, \"Analysis, Design, and Implementation of an Omnidirectional Mobile Robot "
        "Platform\": each of its numbers, the simulator's, and the band in which the simulator's "
        "counts as reproducing it.\n\n"
     << "Robot: " << cell(robot.name) << " (" << cell(robot.file)
     << "). The bands are the paper's, for the paper's robot.\n\n";
  if (!robot.firmware.empty()) {
    md << "Firmware: " << cell(robot.firmware) << ".\n\n";
  }
  if (!robot.measured_file.empty()) {
    md << "Measured: " << cell(robot.measured_file) << ", compared against this robot.\n\n";
  }
  md << ""
     << "| id | quantity | paper | omnibench | measured | unit | band | within | note |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  int judged = 0;
  int within = 0;
  const auto is_motion_row = [](const ReportRow& r) { return r.id.rfind("motion.", 0) == 0; };
  bool motion_heading = false;
  for (const ReportRow& r : rows) {
    if (is_motion_row(r) && !motion_heading) {
      motion_heading = true;
      md << "\n## Beyond the paper: motion\n\n"
         << "The paper's future work, to \"follow complex trajectories\": the shipped motion "
            "scenarios (docs/motion.md) on this robot, planned and tracked by the bench (the `onboard` "
            "cases: by the robot's firmware, on its own odometry), scored from ground truth. The paper has no numbers for them, so nothing here is judged.\n\n"
         << "| id | quantity | paper | omnibench | measured | unit | band | within | note |\n"
         << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    }
    md << "| " << r.id << " | " << cell(r.quantity) << " | " << (r.paper ? fmt(*r.paper) : "-") << " | "
       << fmt(r.omnibench) << " | " << (r.measured ? fmt(*r.measured) : "-") << " | " << r.unit
       << " | "
       << (r.band ? "[" + fmt(r.band->first) + ", " + fmt(r.band->second) + "]" : "-") << " | "
       << (r.within ? (*r.within ? "yes" : "**no**") : "-") << " | " << cell(r.note) << " |\n";
    judged += r.within ? 1 : 0;
    within += (r.within && *r.within) ? 1 : 0;
  }
  md << "\n" << within << " of " << judged << " judged results within their bands.\n\n";
  md << "## What each scenario chose\n\n";
  if (!robot.paper_robot) {
    md << "The scenarios' own notes, written for the paper's robot (robots/paper.yaml); this report's robot is "
       << cell(robot.name) << ".\n\n";
  }
  for (const ScenarioResult& r : results) {
    md << "### " << r.scenario.name << " (seed " << r.seed << ")\n\n" << r.scenario.description
       << "\n";
    if (!r.scenario.notes.empty()) {
      md << "\n" << r.scenario.notes << "\n";
    }
    md << "\n";
  }
  return md.str();
}

std::string report_json(const std::vector<ReportRow>& rows, const ReportRobot& robot) {
  nlohmann::json out;
  out["robot"] = {{"name", robot.name}, {"file", robot.file},
                  {"measured_file", robot.measured_file.empty() ? nlohmann::json()
                                                                : nlohmann::json(robot.measured_file)},
                  {"firmware", robot.firmware.empty() ? nlohmann::json() : nlohmann::json(robot.firmware)}};
  out["experiments"] = nlohmann::json::array();
  const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  for (const ReportRow& r : rows) {
    nlohmann::json j;
    j["id"] = r.id;
    j["quantity"] = r.quantity;
    j["unit"] = r.unit;
    j["paper"] = r.paper ? number(*r.paper) : nlohmann::json();
    j["omnibench"] = number(r.omnibench);
    j["band"] = r.band ? nlohmann::json::array({r.band->first, r.band->second}) : nlohmann::json();
    j["within"] = r.within ? nlohmann::json(*r.within) : nlohmann::json();
    j["note"] = r.note;
    j["measured"] = r.measured ? number(*r.measured) : nlohmann::json();
    out["experiments"].push_back(j);
  }
  return out.dump(2) + "\n";
}

}  // namespace omni::bench
