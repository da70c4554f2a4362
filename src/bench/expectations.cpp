#include "omni/bench/expectations.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "omni/bench/metrics.hpp"

namespace omni::bench {
namespace {

std::string number_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters other than tab and newline are not allowed in XML 1.0.
        out += (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') ? '?' : c;
    }
  }
  return out;
}

BandCheck judged(const std::string& case_name, const Expectation& band, double value, std::string reason) {
  BandCheck c{case_name, band, value, std::move(reason), false};
  c.passed = std::isfinite(value) && band.lo <= value && value <= band.hi;
  return c;
}

double statistic_of(const Summary& s, const std::string& statistic) {
  if (statistic == "count") {
    return static_cast<double>(s.count);
  }
  if (statistic == "mean") {
    return s.mean;
  }
  if (statistic == "sd") {
    return s.sd;
  }
  if (statistic == "min") {
    return s.min;
  }
  if (statistic == "p5") {
    return s.p5;
  }
  if (statistic == "p50") {
    return s.p50;
  }
  if (statistic == "p95") {
    return s.p95;
  }
  return s.max;
}

}  // namespace

std::vector<std::string> metric_names(const Scenario& scenario, const Case& c) {
  link::RobotInfo info;
  info.simulated = true;
  MetricsAccumulator metrics(scenario, info, sequence_of(scenario, c));
  CaseRun empty;
  empty.complete = false;
  empty.incomplete_reason = "listing the metrics";
  const Metrics listed = metrics.finish(empty);
  std::vector<std::string> names;
  for (const auto& [name, value] : listed.values) {
    names.push_back(name);
  }
  if (scenario.faults.any()) {
    for (const char* name : {"faults.commands_lost", "faults.commands_delayed", "faults.telemetry_lost",
                             "faults.telemetry_duplicated", "faults.telemetry_reordered"}) {
      names.emplace_back(name);
    }
  }
  return names;
}

std::vector<std::string> team_metric_names(const Scenario& scenario) {
  if (scenario.team.empty()) {
    return {};
  }
  std::vector<std::string> names = {"least_separation_m", "robot_contacts.count", "robot_contacts.time_s",
                                    "robot_contacts.max_impulse_n_s"};
  if (scenario.ball) {
    names.insert(names.end(), {"ball.distance_m", "ball.touches", "ball.kicks", "ball.end.x_m", "ball.end.y_m"});
    for (const TeamMember& m : scenario.team) {
      names.push_back("ball.touches." + m.name);
    }
  }
  return names;
}

namespace {

// The bands a case of the result is judged by: the scenario's and its own; a team's own case
// ("team") by the scenario's team_expect alone.
std::vector<Expectation> bands_of(const Scenario& scenario, const std::string& case_name) {
  if (!scenario.team.empty() && case_name == "team") {
    return scenario.team_expect;
  }
  std::vector<Expectation> bands = scenario.expect;
  for (const Case& spec : cases_of(scenario)) {
    if (spec.name == case_name) {
      bands.insert(bands.end(), spec.expect.begin(), spec.expect.end());
    }
  }
  return bands;
}

}  // namespace

std::vector<BandCheck> check_run(const ScenarioResult& result) {
  std::vector<BandCheck> out;
  for (const CaseResult& c : result.cases) {
    const std::vector<Expectation> bands = bands_of(result.scenario, c.run.case_name);
    for (const Expectation& band : bands) {
      if (!band.statistic.empty()) {
        continue;
      }
      const double value = c.metrics.get(band.metric);
      std::string reason = c.metrics.reason(band.metric);
      if (std::isnan(value) && reason.empty()) {
        reason = c.run.complete ? "the run gave no such metric" : "the run ended early: " + c.run.incomplete_reason;
      }
      out.push_back(judged(c.run.case_name, band, value, reason));
    }
  }
  return out;
}

std::vector<BandCheck> check_sweep(const Scenario& scenario, const SweepResult& sweep) {
  std::vector<BandCheck> out;
  for (const std::string& case_name : sweep.case_names) {
    const std::vector<Expectation> bands = bands_of(scenario, case_name);
    for (const Expectation& band : bands) {
      if (band.statistic.empty()) {
        continue;
      }
      const std::string name = case_name + "/" + band.metric;
      const Summary* found = nullptr;
      for (const Summary& s : sweep.summaries) {
        found = s.name == name ? &s : found;
      }
      if (found == nullptr) {
        std::string reason = "no complete run measured it";
        for (const Unmeasured& u : sweep.unmeasured) {
          if (u.name == name && !u.reason.empty()) {
            reason += ": " + u.reason;
          }
        }
        out.push_back(judged(case_name, band, NAN, reason));
        continue;
      }
      out.push_back(judged(case_name, band, statistic_of(*found, band.statistic), ""));
    }
  }
  return out;
}

bool all_passed(const std::vector<BandCheck>& checks) {
  for (const BandCheck& c : checks) {
    if (!c.passed) {
      return false;
    }
  }
  return true;
}

std::string describe(const BandCheck& c) {
  std::string text = "case " + c.case_name + ": " + (c.band.statistic.empty() ? "" : c.band.statistic + " of ") +
                     c.band.metric;
  const std::string band = "[" + number_text(c.band.lo) + ", " + number_text(c.band.hi) + "]";
  if (!std::isfinite(c.value)) {
    return text + ": no number (" + (c.reason.empty() ? std::string("not measured") : c.reason) + "), band " + band;
  }
  return text + " = " + number_text(c.value) + (c.passed ? ", within " : ", outside ") + band;
}

std::string junit_xml(const std::string& suite, const std::vector<BandCheck>& checks, double time_s) {
  int failures = 0;
  for (const BandCheck& c : checks) {
    failures += c.passed ? 0 : 1;
  }
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<testsuites name=\"omni-bench\" tests=\"" << checks.size() << "\" failures=\"" << failures << "\" errors=\"0\""
    << " time=\"" << number_text(time_s) << "\">\n"
    << "  <testsuite name=\"" << xml_escaped(suite) << "\" tests=\"" << checks.size() << "\" failures=\"" << failures
    << "\" errors=\"0\" skipped=\"0\" time=\"" << number_text(time_s) << "\">\n";
  for (const BandCheck& c : checks) {
    const std::string name = (c.band.statistic.empty() ? "" : c.band.statistic + " of ") + c.band.metric + " in [" +
                             number_text(c.band.lo) + ", " + number_text(c.band.hi) + "]";
    x << "    <testcase classname=\"" << xml_escaped(suite + "." + c.case_name) << "\" name=\"" << xml_escaped(name)
      << "\" time=\"0\"";
    if (c.passed) {
      x << ">\n      <system-out>" << xml_escaped(describe(c)) << "</system-out>\n    </testcase>\n";
    } else {
      x << ">\n      <failure message=\"" << xml_escaped(describe(c)) << "\" type=\"band\">"
        << xml_escaped(describe(c)) << "</failure>\n    </testcase>\n";
    }
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

}  // namespace omni::bench
