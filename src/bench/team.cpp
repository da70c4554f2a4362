#include "omni/bench/team.hpp"

#include <algorithm>

#include "async_runs.hpp"
#include "omni/core/random.hpp"

namespace omni::bench {

std::uint64_t team_seed(std::uint64_t seed, std::size_t member) {
  return member == 0 ? seed : derive_seed(seed, RandomStream::kTeam, static_cast<std::uint64_t>(member));
}

std::vector<std::uint64_t> team_seeds(const Scenario& scenario, std::uint64_t seed) {
  std::vector<std::uint64_t> out;
  for (std::size_t i = 0; i < scenario.team.size(); ++i) {
    out.push_back(scenario.team[i].seed.value_or(team_seed(seed, i)));
  }
  return out;
}

ScenarioResult run_team(const Scenario& scenario, const std::vector<Case>& members, TeamWorld& world,
                        std::uint64_t seed, const ScenarioOptions& options) {
  std::vector<std::uint64_t> seeds;
  for (std::size_t i = 0; i < members.size(); ++i) {
    seeds.push_back(team_seed(seed, i));
  }
  return run_team(scenario, members, seeds, world, seed, options);
}

ScenarioResult run_team(const Scenario& scenario, const std::vector<Case>& members,
                        const std::vector<std::uint64_t>& seeds, TeamWorld& world, std::uint64_t seed,
                        const ScenarioOptions& options) {
  ScenarioResult result;
  result.scenario = scenario;
  result.seed = seed;
  std::vector<Task<CaseResult>> tasks;  // kept to the end: each holds its robot in the world
  tasks.reserve(members.size());
  for (std::size_t i = 0; i < members.size(); ++i) {
    const std::uint64_t s = seeds.at(i);
    tasks.push_back(run_case_measured_async(world.make_link(i, members[i], s), scenario, members[i], s, options));
    tasks.back().start();
  }
  while (!std::all_of(tasks.begin(), tasks.end(), [](const Task<CaseResult>& t) { return t.done(); })) {
    world.step();
  }
  for (Task<CaseResult>& t : tasks) {
    result.cases.push_back(t.take());
  }
  CaseResult team;
  team.run.case_name = "team";
  team.run.complete = true;
  // The team's figures cover the whole run only when every member's run was whole.
  for (const CaseResult& c : result.cases) {
    if (!c.run.complete && team.run.complete) {
      team.run.complete = false;
      team.run.incomplete_cause = c.run.incomplete_cause;
      team.run.incomplete_reason = "member " + c.run.case_name + "'s run ended early: " + c.run.incomplete_reason;
    }
  }
  team.metrics = world.metrics();
  result.cases.push_back(std::move(team));
  return result;
}

}  // namespace omni::bench
