#include "console.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <iostream>
#include <numbers>

#include <nlohmann/json.hpp>

namespace omni::apps {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
// Per-cycle series longer than this print as count, mean and max (metrics.json keeps them whole).
constexpr std::size_t kSeriesShownWhole = 12;

// Zero for values that would print as "-0.00".
double tidy(double x, double resolution) { return std::abs(x) < resolution / 2 ? 0.0 : x; }

std::string wheels_text(const WheelVector& w) {
  char line[128];
  std::snprintf(line, sizeof line, "phi1 = %7.2f   phi2 = %7.2f   phi3 = %7.2f rad/s",
                tidy(w(0), 0.01), tidy(w(1), 0.01), tidy(w(2), 0.01));
  return line;
}

std::string twist_text(const Twist2& t) {
  char line[128];
  std::snprintf(line, sizeof line, "vx = %7.4f m/s   vy = %7.4f m/s   omega = %7.4f rad/s",
                tidy(t.vx, 1e-4), tidy(t.vy, 1e-4), tidy(t.omega, 1e-4));
  return line;
}

// -0.0 + 0.0 is +0.0: keeps "-0.0" out of the JSON.
nlohmann::json json_of(const WheelVector& w) {
  return nlohmann::json::array({w(0) + 0.0, w(1) + 0.0, w(2) + 0.0});
}
nlohmann::json json_of(const Twist2& t) {
  return nlohmann::json::array({t.vx + 0.0, t.vy + 0.0, t.omega + 0.0});
}

}  // namespace

void print_kinematics(const bench::KinematicsCheck& check, const OmniGeometry& g, bool json) {
  if (json) {
    nlohmann::json out;
    out["geometry"] = {{"wheel_radius_m", g.wheel_radius_m},
                       {"base_radius_m", g.base_radius_m},
                       {"wheel_angles_deg",
                        {g.wheel_angles_rad[0] * kDegPerRad, g.wheel_angles_rad[1] * kDegPerRad,
                         g.wheel_angles_rad[2] * kDegPerRad}}};
    out["twist"] = json_of(check.twist_W);
    out["theta_deg"] = check.theta_rad * kDegPerRad;
    out["wheel_speeds_rad_s"] = json_of(check.wheel_speeds_rad_s);
    out["twist_recovered"] = json_of(check.twist_recovered_W);
    out["round_trip_error"] = check.round_trip_error;
    out["paper_printed"] = {{"wheel_speeds_rad_s", json_of(check.printed_wheel_speeds_rad_s)},
                            {"twist_recovered", json_of(check.printed_twist_recovered)}};
    std::cout << out.dump(2) << '\n';
    return;
  }
  std::printf("Kinematics check (paper section 4.2)\n");
  std::printf("geometry: r = %g m, R = %g m, wheels at %g, %g, %g deg\n", g.wheel_radius_m,
              g.base_radius_m, g.wheel_angles_rad[0] * kDegPerRad,
              g.wheel_angles_rad[1] * kDegPerRad, g.wheel_angles_rad[2] * kDegPerRad);
  std::printf("twist asked (world frame, heading %g deg): %s\n\n", check.theta_rad * kDegPerRad,
              twist_text(check.twist_W).c_str());
  std::printf("inverse kinematics, eq. 1 with the rotation corrected:\n");
  std::printf("  wheel speeds      %s\n", wheels_text(check.wheel_speeds_rad_s).c_str());
  std::printf("forward kinematics, eqs. 3-5 as the exact inverse:\n");
  std::printf("  twist recovered   %s\n", twist_text(check.twist_recovered_W).c_str());
  std::printf("  round-trip error  %.1e\n\n", check.round_trip_error);
  std::printf("the paper's printed equations (eq. 1 with diag(cos, cos, 1), eq. 5 with its sign):\n");
  std::printf("  wheel speeds      %s\n", wheels_text(check.printed_wheel_speeds_rad_s).c_str());
  std::printf("  twist recovered   %s\n", twist_text(check.printed_twist_recovered).c_str());
}

void print_metrics(const bench::ScenarioResult& result) {
  std::printf("%s (seed %llu)%s\n", result.scenario.name.c_str(),
              static_cast<unsigned long long>(result.seed),
              result.complete() ? "" : "  INCOMPLETE");
  if (result.kinematics) {
    std::printf("  wheel speeds %s\n", wheels_text(result.kinematics->wheel_speeds_rad_s).c_str());
    std::printf("  recovered    %s\n", twist_text(result.kinematics->twist_recovered_W).c_str());
  }
  for (const bench::CaseResult& c : result.cases) {
    std::printf("  case %s\n", c.run.case_name.c_str());
    for (const std::string& late : bench::timed_out_segments(c.run)) {
      std::printf("    timed out: %s\n", late.c_str());
    }
    for (const auto& [name, value] : c.metrics.values) {
      const std::string why = std::isnan(value) ? c.metrics.reason(name) : std::string();
      std::printf("    %-42s %12.5g%s%s\n", name.c_str(), value, why.empty() ? "" : "  ",
                  why.c_str());
    }
    for (const auto& [name, values] : c.metrics.series) {
      std::printf("    %-42s", name.c_str());
      if (values.size() > kSeriesShownWhole) {
        double sum = 0.0;
        double top = -INFINITY;
        for (double v : values) {
          sum += v;
          top = std::max(top, v);
        }
        std::printf(" %zu values, mean %.3g, max %.3g (all in metrics.json)\n", values.size(),
                    sum / static_cast<double>(values.size()), top);
        continue;
      }
      for (double v : values) {
        std::printf(" %.3g", v);
      }
      std::printf("\n");
    }
  }
}

std::string shell_word(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./:=+-") ==
                           std::string::npos) {
    return word;
  }
  std::string out = "'";
  for (const char c : word) {
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return out + "'";
}

void print_sweep(const bench::SweepPlan& plan, const bench::RunStats& r, const bench::SweepFolderCounts& counts,
                 const std::string& folder) {
  const bool resumable = !folder.empty();
  std::printf("%-52s %6s %11s %11s %11s %11s %11s %11s %11s %7s %7s\n", "metric", "count", "mean", "sd",
              "min", "p5", "p50", "p95", "max", "min run", "max run");
  std::map<int, std::uint64_t> extremes;  // run -> seed
  for (const bench::Summary& s : r.summaries) {
    std::printf("%-52s %6d %11.5g %11.5g %11.5g %11.5g %11.5g %11.5g %11.5g %7d %7d\n", s.name.c_str(),
                s.count, s.mean, s.sd, s.min, s.p5, s.p50, s.p95, s.max, s.min_run, s.max_run);
    extremes[s.min_run] = s.min_seed;
    extremes[s.max_run] = s.max_seed;
  }
  for (const bench::Unmeasured& u : r.unmeasured) {
    std::printf("%-52s no run measured it%s%s\n", u.name.c_str(), u.reason.empty() ? "" : ": ",
                u.reason.c_str());
  }
  if (!extremes.empty()) {
    std::string runs;
    for (const auto& [run, seed] : extremes) {
      runs += (runs.empty() ? "" : ", ") + std::to_string(run) + " (seed " + std::to_string(seed) + ")";
    }
    std::printf("the runs at a min or max: %s\nrerun one: %s --seed SEED\n", runs.c_str(), plan.rerun.c_str());
    if (!folder.empty()) {
      // The command above reads the files as they are now; the folder's copies are what ran.
      const std::size_t link = plan.rerun.find(" --link ");
      std::printf("  or as it ran, from the folder's copies: omni-bench run %s%s --seed SEED\n",
                  shell_word((std::filesystem::path(folder) / "scenario.yaml").string()).c_str(),
                  link == std::string::npos ? "" : plan.rerun.substr(link).c_str());
    }
  }
  if (!plan.finished) {
    std::printf("not finished: %d of the %d runs%s recorded%s\n", r.rows, plan.shard.size(plan.runs),
                plan.shard.count > 1 ? " of the shard" : "",
                resumable ? "; the same command with --resume runs the rest" : "");
  } else if (plan.shard.count > 1) {
    std::printf("shard %d/%d: %d of the sweep's %d runs; `omni-bench merge` joins the shards\n", plan.shard.index,
                plan.shard.count, r.rows, plan.runs);
  }
  if (r.incomplete_runs > 0) {
    std::printf("%d run%s incomplete\n", r.incomplete_runs, r.incomplete_runs == 1 ? "" : "s");
  }
  if (counts.runs_interrupted > 0) {
    std::printf("%d run%s cut short (interrupted; not recorded)\n", counts.runs_interrupted,
                counts.runs_interrupted == 1 ? "" : "s");
  }
  if (counts.runs_not_started > 0) {
    std::printf("%d run%s not started (interrupted)\n", counts.runs_not_started,
                counts.runs_not_started == 1 ? "" : "s");
  }
}

void print_report(const std::vector<bench::ReportRow>& rows) {
  int width = 44;
  for (const bench::ReportRow& r : rows) {
    width = std::max(width, static_cast<int>(r.id.size()));
  }
  std::printf("%-*s %10s %10s %10s %-8s %-18s %s\n", width, "id", "paper", "omnibench", "measured",
              "unit", "band", "within");
  bool motion = false;
  for (const bench::ReportRow& r : rows) {
    if (!motion && r.id.rfind("motion.", 0) == 0) {
      motion = true;
      std::printf("-- beyond the paper: the motion scenarios (its future work; no paper numbers, not judged) --\n");
    }
    char band[40] = "-";
    if (r.band) {
      std::snprintf(band, sizeof band, "[%.4g, %.4g]", r.band->first, r.band->second);
    }
    char paper[16] = "-";
    if (r.paper) {
      std::snprintf(paper, sizeof paper, "%.4g", *r.paper);
    }
    char measured[16] = "-";
    if (r.measured) {
      std::snprintf(measured, sizeof measured, "%.4g", *r.measured);
    }
    std::printf("%-*s %10s %10.4g %10s %-8s %-18s %s\n", width, r.id.c_str(), paper, r.omnibench,
                measured, r.unit.c_str(), band, r.within ? (*r.within ? "yes" : "NO") : "-");
  }
}

RunProgress::RunProgress(std::string name, double period_s)
    : name_(std::move(name)),
      period_s_(period_s),
      tty_(isatty(fileno(stderr)) != 0),
      started_(std::chrono::steady_clock::now()),
      next_line_(started_ + kQuietStart) {}

RunProgress::~RunProgress() {
  if (shown_ && tty_) {
    std::fprintf(stderr, "\r\033[K");
  }
}

bench::Progress RunProgress::callback() {
  return [this](std::size_t done, std::size_t total) { report(done, total); };
}

void RunProgress::report(std::size_t done, std::size_t total) {
  const auto now = std::chrono::steady_clock::now();
  if (now < next_line_) {
    return;
  }
  const double robot_s = static_cast<double>(done) * period_s_;
  const double wall_s = std::chrono::duration<double>(now - started_).count();
  // The total is an estimate (a run over LCM may take more ticks than its segments' sum): once
  // passed, the count is said alone.
  char of_total[32] = "";
  if (done < total) {
    std::snprintf(of_total, sizeof of_total, " / ~%zu", total);
  }
  std::fprintf(stderr, "%s%s: %zu%s ticks, %.0f s of robot time in %.0f s%s", tty_ ? "\r\033[K" : "",
               name_.c_str(), done, of_total, robot_s, wall_s, tty_ ? "" : "\n");
  shown_ = true;
  next_line_ = tty_ ? now : now + kLogLineEvery;
}

void print_checks(const std::vector<bench::BandCheck>& checks, std::FILE* out) {
  int outside = 0;
  for (const bench::BandCheck& c : checks) {
    outside += c.passed ? 0 : 1;
  }
  std::fprintf(out, "\ncheck: %zu band%s, %d outside\n", checks.size(), checks.size() == 1 ? "" : "s", outside);
  for (const bench::BandCheck& c : checks) {
    std::fprintf(out, "  %-6s %s\n", c.passed ? "ok" : "FAILED", bench::describe(c).c_str());
  }
}

}  // namespace omni::apps
