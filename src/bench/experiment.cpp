#include "omni/bench/experiment.hpp"

#include <stdexcept>

#include "async_runs.hpp"
#include "omni/bench/fault_link.hpp"

namespace omni::bench {

bool ScenarioResult::complete() const {
  for (const CaseResult& c : cases) {
    if (!c.run.complete) {
      return false;
    }
  }
  return true;
}

IncompleteCause ScenarioResult::incomplete_cause() const {
  for (const CaseResult& c : cases) {
    if (!c.run.complete) {
      return c.run.incomplete_cause;
    }
  }
  return IncompleteCause::kNone;
}

std::string ScenarioResult::incomplete_reason() const {
  for (const CaseResult& c : cases) {
    if (!c.run.complete) {
      return c.run.incomplete_reason;
    }
  }
  return {};
}

const CaseResult* ScenarioResult::find(const std::string& case_name) const {
  for (const CaseResult& c : cases) {
    if (c.run.case_name == case_name) {
      return &c;
    }
  }
  return nullptr;
}

Task<CaseResult> run_case_measured_async(std::unique_ptr<link::RobotLink> link, const Scenario& scenario, Case c,
                                         std::uint64_t seed, ScenarioOptions options) {
  FaultLink* faults = nullptr;
  if (scenario.faults.any()) {
    auto wrapped = std::make_unique<FaultLink>(std::move(link), scenario.faults, seed);
    faults = wrapped.get();
    link = std::move(wrapped);
  }
  MetricsAccumulator metrics(scenario, link->info(), sequence_of(scenario, c));
  RunOptions run_options;
  run_options.progress = options.progress;
  run_options.cancel = options.cancel;
  run_options.keep_ticks = options.keep_ticks;
  run_options.sink = &metrics;
  run_options.motion = options.motion;
  run_options.plan_ahead_points = options.plan_ahead_points;
  if (options.tick_callback_for) {
    run_options.on_tick = options.tick_callback_for(c);
  }
  CaseResult out;
  out.run = co_await run_case_async(*link, scenario, c, seed, run_options);
  out.metrics = metrics.finish(out.run);
  for (const auto& [name, value] : link->measurements()) {
    out.metrics.set(name, value);
  }
  if (faults != nullptr) {
    const FaultLink::Counts& n = faults->counts();
    out.metrics.set("faults.commands_lost", static_cast<double>(n.commands_lost));
    out.metrics.set("faults.commands_delayed", static_cast<double>(n.commands_delayed));
    out.metrics.set("faults.telemetry_lost", static_cast<double>(n.telemetry_lost));
    out.metrics.set("faults.telemetry_duplicated", static_cast<double>(n.telemetry_duplicated));
    out.metrics.set("faults.telemetry_reordered", static_cast<double>(n.telemetry_reordered));
  }
  co_return out;
}

Task<ScenarioResult> run_scenario_async(const Scenario& scenario, LinkFactory make_link,
                                        std::uint64_t seed, ScenarioOptions options) {
  ScenarioResult result;
  result.scenario = scenario;
  result.seed = seed;
  if (scenario.kinematics_check) {
    const KinematicsCheckSpec& k = *scenario.kinematics_check;
    const std::unique_ptr<link::RobotLink> link = make_link(Case{"default", {}, {}, {}}, seed);
    const OmniKinematics kinematics(link->info().geometry);
    result.kinematics = check_kinematics(kinematics, {k.vx, k.vy, k.omega}, deg_to_rad(k.theta_deg));
    co_return result;
  }
  const std::vector<Case> cases = cases_of(scenario);  // named: a coroutine's frame holds it
  for (const Case& c : cases) {
    std::unique_ptr<link::RobotLink> link = make_link(c, seed);
    result.cases.push_back(co_await run_case_measured_async(std::move(link), scenario, c, seed, options));
    if (!result.cases.back().run.complete) {
      break;
    }
  }
  co_return result;
}

void refuse_team(const Scenario& scenario) {
  if (!scenario.team.empty()) {
    throw std::invalid_argument("scenario " + scenario.name + " is a team's (team:): its robots run at once in one "
                                "world (bench::run_team; omni-bench run and sweep, in process)");
  }
}

ScenarioResult run_scenario(const Scenario& scenario, const LinkFactory& make_link,
                            std::uint64_t seed, const ScenarioOptions& options) {
  refuse_team(scenario);
  return run_scenario_async(scenario, make_link, seed, options).run_sync();
}

ScenarioResult run_scenario(const Scenario& scenario, const LinkFactory& make_link,
                            std::uint64_t seed, const Progress& progress,
                            const std::atomic<bool>* cancel) {
  ScenarioOptions options;
  options.progress = progress;
  options.cancel = cancel;
  return run_scenario(scenario, make_link, seed, options);
}

}  // namespace omni::bench
