#include "commands.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "../app_main.hpp"
#include "console.hpp"
#include "omni/bench/expectations.hpp"
#include "omni/bench/paper_report.hpp"
#include "omni/bench/run_output.hpp"
#include "omni/bench/sweep.hpp"
#include "omni/bench/sweep_folder.hpp"
#include "omni/bench/team.hpp"
#include "omni/config/measurements_file.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/config/scenario_warnings.hpp"
#include "omni/config/robot_file_warnings.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/plant/plant_world.hpp"
#include "omni/rig/budget.hpp"
#include "omni/rig/team.hpp"

namespace omni::apps {
namespace fs = std::filesystem;
using rig::TeamSetup;
using rig::team_setup;

void say_what_was_assumed(const Loaded& l) {
  for (const std::string& line : rig::assumptions(l)) {
    std::fprintf(stderr, "omni-bench: %s\n", line.c_str());
  }
}

namespace {

// Refuses a link's option that the link takes no part of (std::invalid_argument): the LCM ones
// without --link lcm, --elf without --link avr. A value given as its default is not told apart.
void check_link(const LinkArgs& link) {
  const rig::LinkSpec defaults;
  if (link.kind != "lcm") {
    const char* given = link.spec.lockstep                        ? "--lockstep"
                        : !link.spec.name.empty()                 ? "--name"
                        : link.spec.url != defaults.url           ? "--lcm-url"
                        : link.spec.timeout_s != defaults.timeout_s ? "--link-timeout"
                                                                  : nullptr;
    if (given != nullptr) {
      throw std::invalid_argument(std::string(given) + ": only with --link lcm (this is --link " + link.kind + ")");
    }
  }
  if (link.kind != "avr" && !link.spec.elf.empty()) {
    throw std::invalid_argument("--elf " + link.spec.elf + ": only with --link avr");
  }
}

std::unique_ptr<rig::Rig> make_rig(const Loaded& l, const LinkArgs& link) {
  rig::LinkSpec spec = link.spec;
  spec.kind = link.kind == "lcm"   ? rig::LinkSpec::Kind::kLcm
              : link.kind == "avr" ? rig::LinkSpec::Kind::kAvr
                                   : rig::LinkSpec::Kind::kSim;
  return std::make_unique<rig::Rig>(spec, l.robot_file);  // its options checked (check_link)
}

// What ran the firmware, in words: for the report's head.
std::string firmware_of(const rig::Rig& rig, const bench::ScenarioResult* result) {
  switch (rig.spec().kind) {
    case rig::LinkSpec::Kind::kAvr:
      return "the sketch's own ELF " + rig.elf_path() + " on an emulated ATmega2560 (simavr)";
    case rig::LinkSpec::Kind::kLcm: {
      std::string text = "the robot on the bus";
      if (!rig.spec().name.empty()) {
        text += " named " + rig.spec().name;
      }
      if (result != nullptr && !result->cases.empty() && !result->cases.front().run.info.source.empty()) {
        text += ", served by " + result->cases.front().run.info.source;
      }
      return text;
    }
    case rig::LinkSpec::Kind::kSim:
      break;
  }
  return "the host build of the firmware core, in process";
}

}  // namespace

void refuse_team_for(const std::string& path, const bench::Scenario& scenario, const char* command) {
  if (!scenario.team.empty()) {
    throw std::invalid_argument(path + ": a team's scenario (team:); omni-bench " + command +
                                " takes a robot's scenario, not a team's (a team runs with omni-bench run and sweep)");
  }
}

std::string scenario_as_run(const Loaded& l, std::uint64_t seed) {
  bench::Scenario s = l.scenario;
  s.robot = "robot.yaml";
  s.seed = seed;
  return config::to_yaml(s);
}

namespace {

// A run's options: its metrics taken as it goes (no tick kept), each case's telemetry streamed as
// it comes into its folder of out_dir (when given) by a writer kept in writers, which must outlive
// the run.
bench::ScenarioOptions streaming_options(const Loaded& l, const std::string& out_dir,
                                         const std::atomic<bool>& interrupted,
                                         std::vector<std::unique_ptr<bench::TelemetryCsvWriter>>& writers) {
  bench::ScenarioOptions options;
  options.cancel = &interrupted;
  options.keep_ticks = false;
  options.motion = rig::motion_setup(l.robot);
  if (!out_dir.empty()) {
    options.tick_callback_for = [&l, out_dir, &writers](const bench::Case& c) {
      const fs::path folder = bench::case_folder(out_dir, l.scenario, c.name);
      fs::create_directories(folder);
      writers.push_back(std::make_unique<bench::TelemetryCsvWriter>(folder / "telemetry.csv"));
      return writers.back()->callback();
    };
  }
  return options;
}

// Runs a loaded scenario on its rig, its telemetry streamed into out_dir's run folder (when given)
// as it comes, then the folder's other files; prints the rig's warnings. With budgets, on the
// built-in simulator, each case's odometry budget too (rig::run_with_budget: the same run).
bench::ScenarioResult execute(const Loaded& l, const rig::Rig& rig, std::uint64_t seed,
                              const std::string& out_dir, const std::atomic<bool>& interrupted,
                              std::vector<rig::CaseBudget>* budgets = nullptr) {
  std::vector<std::unique_ptr<bench::TelemetryCsvWriter>> writers;
  RunProgress progress(l.scenario.name, l.robot.firmware.period_s);
  bench::ScenarioOptions options = streaming_options(l, out_dir, interrupted, writers);
  options.progress = progress.callback();
  bench::ScenarioResult result;
  if (budgets != nullptr && rig.spec().kind == rig::LinkSpec::Kind::kSim && !l.scenario.kinematics_check) {
    rig::BudgetedRun run = rig::run_with_budget(l.scenario, l.robot, seed, options);
    result = std::move(run.result);
    *budgets = std::move(run.cases);
  } else {
    result = bench::run_scenario(l.scenario, rig.factory(), seed, options);
  }
  result.warnings = rig.warnings(result);
  result.firmware = firmware_of(rig, &result);
  for (const std::string& w : result.warnings) {
    std::fprintf(stderr, "omni-bench: warning: %s\n", w.c_str());
  }
  if (!out_dir.empty()) {
    for (const auto& w : writers) {
      w->finish();
    }
    const rig::RobotRecord robot = rig.record(result);
    const bool board = rig.spec().kind == rig::LinkSpec::Kind::kAvr;
    bench::write_run_folder(out_dir, result,
                            {robot.yaml, robot.source, robot.case_yaml, scenario_as_run(l, seed),
                             board ? fs::path(rig.elf_path()) : fs::path()});
  }
  return result;
}

}  // namespace

namespace {

// --junit FILE, before anything else: an earlier report there is removed (a run refused for bad
// input must not leave a stale passing report for a CI to show), and its folder made and writable.
// @throws std::invalid_argument naming --junit when it cannot be.
void clear_junit(const std::string& junit) {
  if (junit.empty()) {
    return;
  }
  const fs::path path(junit);
  std::error_code ec;
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  fs::create_directories(folder, ec);
  if (ec || access(folder.c_str(), W_OK) != 0) {
    throw std::invalid_argument("--junit " + junit + ": cannot write in " + folder.string() +
                                (ec ? ": " + ec.message() : std::string()));
  }
  if (fs::is_directory(path, ec)) {
    throw std::invalid_argument("--junit " + junit + ": is a folder; give the report's file name");
  }
  fs::remove(path, ec);
  if (ec) {
    throw std::invalid_argument("--junit " + junit + ": cannot replace the report there: " + ec.message());
  }
}

// The bands a check of the scenario judges: a run's (no statistic), or a sweep's (with one).
// @throws std::invalid_argument, before anything runs, when --check or --junit finds none.
void expect_bands(const Loaded& l, bool sweep, bool asked) {
  if (!asked) {
    return;
  }
  bool any = false;
  bool other = false;  // bands of the other kind: a sweep's on a run, a run's on a sweep
  const auto count = [&any, &other, sweep](const std::vector<bench::Expectation>& bands) {
    for (const bench::Expectation& e : bands) {
      any = any || (e.statistic.empty() != sweep);
      other = other || (e.statistic.empty() == sweep);
    }
  };
  count(l.scenario.expect);
  count(l.scenario.team_expect);
  for (const bench::Case& c : bench::cases_of(l.scenario)) {
    count(c.expect);
  }
  if (!any) {
    const std::string hint = !other ? std::string()
                             : sweep ? "; its bands are a run's: judge them with run --check"
                                     : "; its bands are a sweep's statistics: judge them with sweep --check";
    throw std::invalid_argument(l.path + ": --check, --junit: the scenario gives no expect: bands" +
                                std::string(sweep ? " of a statistic (expect: {p95: {METRIC: [lo, hi]}})"
                                                  : " (expect: {METRIC: [lo, hi]})") +
                                " to judge (docs/scenarios.md, \"Expectations\")" + hint);
  }
}

// Prints the bands (on stderr when stdout is JSON), writes the JUnit report when asked; returns
// whether every band passed.
bool report_checks(const std::vector<bench::BandCheck>& checks, const std::string& suite, const std::string& junit,
                   bool json, std::chrono::steady_clock::time_point started) {
  print_checks(checks, json ? stderr : stdout);
  if (!junit.empty()) {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    bench::write_file_atomic(junit, bench::junit_xml(suite, checks, seconds));
  }
  return bench::all_passed(checks);
}

}  // namespace

void report_incomplete(const bench::ScenarioResult& result) {
  for (const bench::CaseResult& c : result.cases) {
    if (!c.run.complete) {
      std::fprintf(stderr, "omni-bench: case %s incomplete: %s\n", c.run.case_name.c_str(),
                   c.run.incomplete_reason.c_str());
    }
  }
}

int list_command() {
  const std::vector<std::string> names = config::shipped_scenarios();
  if (names.empty()) {
    const char* env = std::getenv("OMNI_DATA_DIR");
    throw std::invalid_argument(config::data_dir() + "/scenarios: no scenario files there" +
                                (env != nullptr && *env != '\0' ? std::string(" (from OMNI_DATA_DIR)") : std::string()));
  }
  for (const std::string& name : names) {
    const bench::Scenario s = config::load_scenario(config::resolve_scenario_path(name));
    std::string summary = s.description;
    if (summary.size() > 96) {
      summary = summary.substr(0, 93) + "...";
    }
    std::printf("%-22s %s\n", name.c_str(), summary.c_str());
  }
  return 0;
}

namespace {

// The robot on record for a folder of a team's run or sweep: a member of its own robot file keeps
// that file, as read, in its folder (DIR/MEMBER/robot-file.yaml, written by keep_member_robots),
// and the scenario as it ran (the folder's scenario.yaml) names it there, so that the folder reruns
// to the same numbers.
Loaded with_member_robots_kept(const Loaded& l) {
  Loaded as_run = l;
  for (bench::TeamMember& m : as_run.scenario.team) {
    if (!m.robot.empty()) {
      m.robot = (bench::case_folder(fs::path(), l.scenario, m.name) / "robot-file.yaml").string();
    }
  }
  return as_run;
}

void keep_member_robots(const Loaded& l, const TeamSetup& t, const fs::path& dir) {
  for (std::size_t i = 0; i < l.scenario.team.size(); ++i) {
    if (!l.scenario.team[i].robot.empty()) {
      const fs::path folder = bench::case_folder(dir, l.scenario, l.scenario.team[i].name);
      fs::create_directories(folder);
      bench::write_file_atomic(folder / "robot-file.yaml", config::to_yaml(t.files[i]));
    }
  }
}

// A team scenario's run: every member's robot in one team world, in process, each member's
// telemetry streamed into out_dir's run folder (when given), then the folder's other files.
bench::ScenarioResult run_team_scenario(const Loaded& l, const TeamSetup& team, std::uint64_t seed,
                                        const std::string& out_dir, const std::atomic<bool>& interrupted,
                                        const LinkArgs& link) {
  std::vector<std::unique_ptr<bench::TelemetryCsvWriter>> writers;
  const bench::ScenarioOptions options = streaming_options(l, out_dir, interrupted, writers);
  std::unique_ptr<lcm::LCM> bus;
  std::unique_ptr<bench::TeamWorld> world;  // over LCM: the team's world that omni-sim --world serves
  if (link.kind == "lcm") {
    bus = std::make_unique<lcm::LCM>(link.spec.url);
    if (!bus->good()) {
      throw std::invalid_argument("--lcm-url " + link.spec.url + ": cannot open this LCM provider");
    }
    world = rig::make_lcm_team_world(
        *bus, rig::lcm_team_spec(l, team, link.spec.name, link.spec.lockstep, link.spec.timeout_s));
  }
  bench::ScenarioResult result = rig::run_team_scenario(l, team, seed, options, world.get());
  for (const std::string& w : result.warnings) {
    std::fprintf(stderr, "omni-bench: warning: %s\n", w.c_str());
  }
  const std::vector<bench::Case> members = bench::cases_of(l.scenario);
  const std::vector<std::uint64_t> seeds = bench::team_seeds(l.scenario, seed);
  if (!out_dir.empty()) {
    for (const auto& w : writers) {
      w->finish();
    }
    // Each member's robot that ran in its folder (robot.yaml): over LCM as the robot described
    // itself, else as built; its own file beside it.
    std::vector<std::pair<std::string, std::string>> case_yaml;
    for (std::size_t i = 0; i < members.size(); ++i) {
      const std::string& told = i < result.cases.size() ? result.cases[i].run.info.config_yaml : std::string();
      case_yaml.emplace_back(members[i].name, !told.empty() ? told
                                                : config::to_yaml(rig::case_robot(team.robots[i], members[i], seeds[i])));
    }
    keep_member_robots(l, team, out_dir);
    bench::write_run_folder(out_dir, result, {config::to_yaml(l.robot_file), l.robot_path, case_yaml,
                                              scenario_as_run(with_member_robots_kept(l), seed), {}});
  }
  return result;
}

}  // namespace

int run_command(const RunArgs& args, const LinkArgs& link, const std::atomic<bool>& interrupted) {
  check_link(link);
  clear_junit(args.junit);
  const Loaded loaded = load(args.scenario, args.robot_config);
  say_what_was_assumed(loaded);
  const bool team = !loaded.scenario.team.empty();
  if (team && link.kind == "avr") {
    throw std::invalid_argument("--link avr: " + loaded.path +
                                " is a team's; a team runs in process or on the bus (omni-sim --world), not on "
                                "emulated boards");
  }
  const std::optional<TeamSetup> team_robots = team ? std::optional(team_setup(loaded)) : std::nullopt;
  // A run folder of a run on the emulated board keeps its firmware: rerun on anything else, it
  // would give other numbers without a word.
  const fs::path kept_elf = fs::path(loaded.path).parent_path() / "firmware.elf";
  if (fs::exists(kept_elf) && link.kind != "avr") {
    std::fprintf(stderr,
                 "omni-bench: warning: %s: this run folder's run was on the emulated board; "
                 "`--link avr --elf %s` reruns it, this run is on %s\n",
                 loaded.path.c_str(), kept_elf.c_str(),
                 link.kind == "lcm" ? "the robot on the bus" : "the built-in simulator");
  }
  expect_bands(loaded, false, args.check || !args.junit.empty());
  // A run that never began (no robot answered, another robot on the bus) leaves no folder.
  std::optional<bench::OutFolder> out;
  if (!args.out_dir.empty()) {
    out.emplace(args.out_dir, args.force, "--out");
  }
  const auto started = std::chrono::steady_clock::now();
  const std::uint64_t seed = args.seed.value_or(loaded.scenario.seed);
  const bench::ScenarioResult result =
      team ? run_team_scenario(loaded, *team_robots, seed, args.out_dir, interrupted, link)
           : execute(loaded, *make_rig(loaded, link), seed, args.out_dir, interrupted);
  if (out) {
    out->keep();
  }
  report_incomplete(result);
  if (args.json) {
    std::cout << bench::metrics_json(result);
  } else {
    print_metrics(result);
  }
  bool within = true;
  if (args.check || !args.junit.empty()) {
    within = report_checks(bench::check_run(result), loaded.scenario.name, args.junit, args.json, started);
  }
  return result.complete() && (within || !args.check) ? 0 : kExitFailed;
}

namespace {

// The shard this sweep runs: --shard, else the engine's environment, else the whole sweep.
bench::SweepShard sweep_shard(const SweepArgs& args) {
  if (!args.shard.empty()) {
    if (args.shards) {
      throw std::invalid_argument("--shards " + std::to_string(*args.shards) + ": give --shard I/K or --shards K, not both");
    }
    return bench::parse_shard(args.shard);
  }
  std::string from;
  const auto env = bench::shard_from_environment([](const char* name) { return std::getenv(name); }, args.shards,
                                                 &from);
  if (!env) {
    return {};
  }
  std::fprintf(stderr, "omni-bench: shard %d/%d from %s (--shard 0/1 runs the whole sweep)\n", env->index,
               env->count, from.c_str());
  return *env;
}

// A folder of its own for a sweep without --out (runs.csv streams there), removed at the end.
struct TempFolder {
  fs::path path;
  TempFolder() {
    std::string pattern = (fs::temp_directory_path() / "omni-sweep-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error(pattern + ": cannot make a folder for the sweep's rows: " + std::strerror(errno));
    }
    path = pattern;
  }
  ~TempFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
};

// The sweep's statistics as check_sweep judges them.
bench::SweepResult judged_sweep(const bench::SweepPlan& plan, const bench::RunStats& stats) {
  bench::SweepResult r;
  r.case_names = plan.case_names;
  r.summaries = stats.summaries;
  r.unmeasured = stats.unmeasured;
  r.incomplete_runs = stats.incomplete_runs;
  return r;
}

}  // namespace

int sweep_command(const SweepArgs& args, const LinkArgs& link, const std::atomic<bool>& interrupted) {
  check_link(link);
  clear_junit(args.junit);
  const Loaded loaded = load(args.scenario, args.robot_config);
  const bool team = !loaded.scenario.team.empty();
  if (team && link.kind != "sim") {
    throw std::invalid_argument("--link " + link.kind + ": " + loaded.path +
                                " is a team's; a team's sweep runs in process only (a team runs over LCM with "
                                "omni-bench run)");
  }
  say_what_was_assumed(loaded);
  expect_bands(loaded, true, args.check || !args.junit.empty());
  const auto started = std::chrono::steady_clock::now();
  const bench::SweepShard shard = sweep_shard(args);
  if (shard.count > args.runs) {
    throw std::invalid_argument("--shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) +
                                ": " + std::to_string(shard.count) + " shards of " + std::to_string(args.runs) +
                                " runs would leave shards empty; use at most --runs shards");
  }
  if (args.out_dir.empty() && (args.resume || shard.count > 1)) {
    throw std::invalid_argument(std::string(args.resume ? "--resume" : "--shard") +
                                ": give --out DIR, the folder the " +
                                (args.resume ? "sweep goes on in" : "shard's runs go to, for `omni-bench merge`"));
  }
  if (args.resume && args.force) {
    throw std::invalid_argument("--resume, --force: one goes on in the folder, the other starts it over; give one");
  }
  const bool over_lcm = link.kind == "lcm";
  if (over_lcm && args.jobs_given && args.jobs > 1) {
    throw std::invalid_argument("--jobs " + std::to_string(args.jobs) +
                                ": with --link lcm one robot runs one run at a time; use --jobs 1");
  }
  // What the folder says ran: the scenario (its robot: robot.yaml beside it) and the resolved robot.
  const std::optional<TeamSetup> team_robots = team ? std::optional(team_setup(loaded)) : std::nullopt;
  const std::string scenario_yaml = scenario_as_run(team ? with_member_robots_kept(loaded) : loaded, args.seed);
  const std::string robot_yaml = config::to_yaml(loaded.robot_file);
  std::string robots_yaml = robot_yaml;  // what the robot hash covers: a team's own robot files too
  for (std::size_t i = 0; team && i < loaded.scenario.team.size(); ++i) {
    robots_yaml += loaded.scenario.team[i].robot.empty() ? std::string() : config::to_yaml(team_robots->files[i]);
  }
  bench::SweepPlan plan;
  plan.scenario = loaded.scenario.name;
  plan.master_seed = args.seed;
  plan.runs = args.runs;
  plan.shard = shard;
  plan.scenario_hash = link::config_hash(scenario_yaml);
  plan.robot_hash = link::config_hash(robots_yaml);
  plan.case_names = bench::result_case_names(loaded.scenario);
  plan.rerun = "omni-bench run " + shell_word(args.scenario);
  if (!args.robot_config.empty()) {
    plan.rerun += " --robot-config " + shell_word(args.robot_config);
  }
  if (link.kind != "sim") {  // the robot that ran: another link reruns it somewhere else
    const rig::LinkSpec defaults;
    plan.rerun += " --link " + link.kind;
    if (!link.spec.elf.empty()) {
      plan.rerun += " --elf " + shell_word(link.spec.elf);
    }
    if (link.kind == "lcm") {
      plan.rerun += link.spec.name.empty() ? std::string() : " --name " + shell_word(link.spec.name);
      plan.rerun += link.spec.url == defaults.url ? std::string() : " --lcm-url " + shell_word(link.spec.url);
      plan.rerun += link.spec.lockstep ? " --lockstep" : "";
    }
  }

  std::optional<TempFolder> temp;
  std::optional<bench::OutFolder> out;
  fs::path dir;
  bench::ResumePoint resume;
  if (args.out_dir.empty()) {
    temp.emplace();
    dir = temp->path;
  } else {
    dir = args.out_dir;
    if (args.resume && fs::exists(dir / "sweep.json")) {
      resume = bench::resume_point(dir, plan);
      if (resume.torn_row) {
        std::fprintf(stderr, "omni-bench: %s: its last row was half-written (the sweep was killed while it "
                             "wrote it): dropped, and that run runs again\n",
                     bench::runs_file(dir, false).c_str());
      }
    } else {
      const auto unfinished = [&dir]() {
        try {
          return fs::exists(dir / "sweep.json") && !bench::read_sweep_plan(dir).finished;
        } catch (const std::exception&) {
          return false;  // not a sweep's plan: prepare_run_folder says what it holds
        }
      };
      if (!args.force && (fs::exists(bench::runs_file(dir, false)) || unfinished())) {
        throw std::invalid_argument("--out " + dir.string() + ": holds a sweep that did not finish; --resume goes on with it, "
                                    "--force starts over");
      }
      // A sweep that fails before its first run is recorded (no robot answered, a library
      // missing) leaves no unfinished sweep behind for the next one to be refused by.
      out.emplace(dir, args.force, "--out");
    }
  }
  const fs::path partial = bench::runs_file(dir, false);
  if (resume.recorded > 0 && !fs::exists(partial)) {  // a finished sweep resumed: nothing to run
    fs::rename(bench::runs_file(dir, true), partial);
  }
  std::error_code ignored;
  fs::remove(bench::runs_file(dir, true), ignored);  // an earlier sweep's (--force)
  if (resume.columns.empty()) {
    fs::remove(partial, ignored);  // rows of an earlier sweep's, or none: this one starts afresh
  }
  bench::write_file_atomic(dir / "scenario.yaml", scenario_yaml);
  bench::write_file_atomic(dir / "robot.yaml", "# " + loaded.robot_path + "\n" + robot_yaml);
  if (team) {
    keep_member_robots(loaded, *team_robots, dir);
  }
  bench::write_file_atomic(dir / "sweep.json", bench::sweep_json(plan, {}, {}));

  const int todo = shard.size(args.runs) - resume.recorded;
  if (resume.recorded > 0) {
    std::fprintf(stderr, "omni-bench: resuming: %d of the shard's %d runs are recorded in %s; %d to run\n",
                 resume.recorded, shard.size(args.runs), dir.c_str(), todo);
  }
  const bool tty = isatty(fileno(stderr)) != 0;
  const auto progress = [tty](int done, int total) {
    if (tty) {
      std::fprintf(stderr, "\rsweep: %d / %d runs", done, total);
      if (done == total) {
        std::fprintf(stderr, "\r\033[K");
      }
    } else if (done == total || (total >= 10 && done % (total / 10) == 0)) {
      std::fprintf(stderr, "sweep: %d / %d runs\n", done, total);
    }
  };
  const auto rig = make_rig(loaded, link);
  bench::SweepOptions options;
  options.runs = args.runs;
  options.shard = shard;
  options.skip = resume.recorded;
  options.jobs = over_lcm ? 1 : args.jobs;
  options.progress = progress;
  options.interrupted = &interrupted;
  options.motion = rig::motion_setup(loaded.robot);
  options.batch = rig->batch(args.batch);
  if (team) {
    options.make_team = [&team_robots]() { return team_robots->make_world(); };
  }
  bench::SweepRows rows(plan.case_names, resume.columns);
  std::unique_ptr<bench::RunTableWriter> writer;  // opened with the first row (it names the columns)
  if (!resume.columns.empty()) {
    writer = std::make_unique<bench::RunTableWriter>(partial, resume.columns, resume.keep_bytes);
  }
  const bench::SweepCounts counts =
      bench::run_sweep(loaded.scenario, rig->factory(), args.seed, options, [&](bench::SweepRun&& run) {
        const bench::RunRow row = rows.row(run);
        if (!writer) {
          writer = std::make_unique<bench::RunTableWriter>(partial, rows.columns(), 0);
          if (out) {
            out->keep();  // a recorded run: resumable from here on
          }
        }
        writer->write(row);
      });
  if (out) {
    out->keep();  // interrupted or finished: sweep.json says which
  }
  if (writer) {
    writer->close();
  }
  plan.finished = resume.recorded + counts.recorded == shard.size(args.runs);
  const fs::path table = bench::runs_file(dir, plan.finished);
  if (plan.finished) {
    fs::rename(partial, table);
  }
  const bench::RunStats stats = fs::exists(table) ? bench::summarize_file(table) : bench::RunStats{};
  const bench::SweepFolderCounts left{counts.runs_interrupted, counts.runs_not_started};
  const std::string json = bench::sweep_json(plan, stats, left);
  bench::write_file_atomic(dir / "sweep.json", json);
  if (!plan.finished) {
    std::fprintf(stderr, "omni-bench: sweep interrupted; the summaries hold the %d runs recorded%s\n", stats.rows,
                 args.out_dir.empty() ? ""
                                      : (" in " + table.string() + "; the same command with --resume runs the rest")
                                            .c_str());
  }
  if (args.json) {
    std::cout << json;
  } else {
    print_sweep(plan, stats, left, args.out_dir);
  }
  bool within = true;
  if (args.check || !args.junit.empty()) {
    within = report_checks(bench::check_sweep(loaded.scenario, judged_sweep(plan, stats)), loaded.scenario.name,
                           args.junit, args.json, started);
  }
  return plan.finished && stats.incomplete_runs == 0 && (within || !args.check) ? 0 : kExitFailed;
}

int merge_command(const MergeArgs& args) {
  std::vector<fs::path> shards(args.shards.begin(), args.shards.end());
  for (const fs::path& s : shards) {
    if (fs::exists(args.out_dir) && fs::equivalent(s, args.out_dir)) {
      throw std::invalid_argument("--out " + args.out_dir + ": is one of the shard folders; give another folder");
    }
  }
  bench::check_run_folder(args.out_dir, args.force, "--out");  // merge_sweeps makes it once the shards pass
  const bench::MergedSweep merged = bench::merge_sweeps(shards, args.out_dir);
  const bench::RunStats& stats = merged.stats;
  if (args.json) {
    std::ifstream in(fs::path(args.out_dir) / "sweep.json");
    std::cout << in.rdbuf();
  } else {
    print_sweep(merged.plan, stats, {}, args.out_dir);
    std::printf("merged %zu shards: %d runs into %s\n", shards.size(), stats.rows, args.out_dir.c_str());
  }
  return stats.incomplete_runs == 0 ? 0 : kExitFailed;
}

int paper_command(const PaperArgs& args, const LinkArgs& link, const std::atomic<bool>& interrupted) {
  check_link(link);
  clear_junit(args.junit);
  std::optional<bench::Measurements> measured;
  if (!args.measured_file.empty()) {
    measured = config::load_measurements(args.measured_file);  // refused before any run
  }
  std::optional<bench::OutFolder> out;  // gone again if the report is not made
  if (!args.out_dir.empty()) {
    out.emplace(args.out_dir, args.force, "--out");
  }
  std::vector<bench::ScenarioResult> results;
  std::vector<Loaded> loaded;
  const auto started = std::chrono::steady_clock::now();
  std::map<std::string, bench::OdometryBudget> budgets;  // Fig. 9's and Fig. 10's, in process
  std::vector<std::string> names = bench::paper_scenarios();
  names.insert(names.end(), bench::motion_scenarios().begin(), bench::motion_scenarios().end());
  std::set<std::string> said;  // the robot's lines once, each scenario's warnings against it
  for (const std::string& name : names) {
    loaded.push_back(load(name, args.robot_config));
    for (const std::string& line : rig::assumptions(loaded.back())) {
      if (said.insert(line).second) {
        std::fprintf(stderr, "omni-bench: %s\n", line.c_str());
      }
    }
    const auto rig = make_rig(loaded.back(), link);
    const std::string dir = args.out_dir.empty() ? std::string() : (fs::path(args.out_dir) / name).string();
    std::vector<rig::CaseBudget> case_budgets;
    const bool budgeted = name == "fig9-forward" || name == "fig10-manoeuvre";
    results.push_back(execute(loaded.back(), *rig, loaded.back().scenario.seed, dir, interrupted,
                              budgeted ? &case_budgets : nullptr));
    if (!case_budgets.empty() && results.back().complete()) {
      budgets[name] = case_budgets.front().budget;
    }
    if (interrupted) {
      std::fprintf(stderr, "omni-bench: interrupted during %s\n", name.c_str());
    }
  }
  // The shipped robot, as read: the notes that speak of its fitted wheels hold for it alone.
  const bool paper_robot =
      !loaded.empty() && config::to_yaml(loaded.front().robot) ==
                             config::to_yaml(config::load_robot_config(config::resolve_robot_path("paper", "")));
  auto rows = bench::paper_rows(results, paper_robot);
  bench::note_odometry_budgets(rows, budgets);
  if (measured) {
    bench::apply_measurements(rows, *measured);
  }
  for (bench::ReportRow& row : bench::motion_rows(results)) {
    rows.push_back(std::move(row));
  }
  const bench::ReportRobot robot{loaded.front().robot.name, loaded.front().robot_path, args.measured_file,
                                 results.empty() ? std::string() : results.front().firmware, paper_robot};
  std::printf("robot: %s (%s)%s\n", robot.name.c_str(), robot.file.c_str(),
              args.robot_config.empty() ? "" : "; the bands are the paper's, for the paper's robot");
  std::printf("firmware: %s\n", robot.firmware.c_str());
  if (measured) {
    std::printf("measured: %s, compared against this robot\n", args.measured_file.c_str());
  }
  print_report(rows);
  if (!args.junit.empty()) {
    bench::write_file_atomic(args.junit, bench::junit_xml("paper", bench::band_checks(rows),
                                                          std::chrono::duration<double>(
                                                              std::chrono::steady_clock::now() - started)
                                                              .count()));
  }
  if (!args.out_dir.empty()) {
    bench::write_file_atomic(fs::path(args.out_dir) / "report.json", bench::report_json(rows, robot));
    bench::write_file_atomic(fs::path(args.out_dir) / "report.md",
                             bench::report_markdown(rows, results, robot));
    if (!args.no_plots && plot_command(args.out_dir) != 0) {
      std::fprintf(stderr, "omni-bench: the figures were not drawn (python3 with matplotlib: "
                           "bash scripts/setup.sh installs it)\n");
    }
    out->keep();
  }
  if (interrupted) {
    return kExitFailed;
  }
  const bool ok = bench::all_within(rows);
  std::printf("\n%s\n", ok ? "every judged result is within its band"
              : args.out_dir.empty() ? "some results are outside their bands (the notes: --out DIR writes them to report.md)"
                                     : "some results are outside their bands (see the notes in report.md)");
  return args.check && !ok ? kExitFailed : 0;
}

int analyze_command(const AnalyzeArgs& args) {
  const std::string& log = args.record;
  const bool csv = is_csv_record(log);
  bench::Scenario scenario;
  bench::LinkFactory replay;
  // The tracker of motion segments ran on the robot file's motion settings: the folder's robot.yaml
  // (or --robot-config) for a CSV, the scenario's robot for an LCM log (the bench's side of the run).
  std::optional<bench::MotionSetup> motion;
  std::uint64_t seed = 0;
  std::string firmware;
  // A record of a run that was interrupted ends as one where its rows end, not as a robot lost.
  std::atomic<bool> interrupted_at_end{false};
  bool interrupted_record = false;
  if (csv) {
    if (!args.robot_config.empty()) {  // a robot of one's own in place of the folder's: said as every command does
      (void)load_robot_saying("omni-bench", args.robot_config);
    }
    const rig::CsvRecord record = rig::open_csv_record(log, args.scenario, args.robot_config, args.seed);
    scenario = record.scenario;
    seed = record.seed;
    firmware = record.folder.firmware;
    motion = rig::motion_setup(record.robot);
    interrupted_record = record.folder.interrupted;
    replay = rig::csv_replay_factory(log, record.robot, interrupted_record ? &interrupted_at_end : nullptr);
  } else {
    if (args.scenario.empty()) {
      throw std::invalid_argument(log + ": an LCM log names no scenario; give --scenario");
    }
    const std::string scenario_path = config::resolve_scenario_path(args.scenario);
    scenario = config::load_scenario(scenario_path);
    refuse_team_for(scenario_path, scenario, "analyze");
    if (bench::cases_of(scenario).size() != 1) {
      throw std::invalid_argument(scenario_path + ": " + std::to_string(bench::cases_of(scenario).size()) +
                                  " cases; analyze takes one: give the telemetry.csv of a case "
                                  "folder (DIR/CASE/telemetry.csv)");
    }
    const std::string name = args.name;
    motion = rig::motion_setup(
        config::load_robot_config(config::resolve_robot_path(scenario.robot, scenario_path)));
    replay = rig::log_replay_factory(log, name);
    seed = args.seed.value_or(scenario.seed);
  }
  bench::ScenarioOptions options;
  options.keep_ticks = false;  // a record of hours is measured in the memory of a minute
  options.motion = motion;
  if (interrupted_record) {
    options.cancel = &interrupted_at_end;
  }
  bench::ScenarioResult result = bench::run_scenario(scenario, replay, seed, options);
  result.firmware = firmware;  // the record's, as its run folder says
  if (args.json) {
    std::cout << bench::metrics_json(result);
  } else {
    print_metrics(result);
  }
  report_incomplete(result);  // why, on stderr: a table of NaN does not say
  return result.complete() ? 0 : kExitFailed;
}

// Runs tools/plot_run.py on dir with Debian's python3 (matplotlib): $OMNI_PYTHON, else
// /usr/bin/python3, else python3 on the PATH. Exit 2 for a folder without runs, as the script says.
int plot_command(const std::string& dir) {
  std::string python = "python3";
  if (const char* env = std::getenv("OMNI_PYTHON"); env != nullptr && *env != '\0') {
    python = env;
  } else if (access("/usr/bin/python3", X_OK) == 0) {
    python = "/usr/bin/python3";
  }
  const bool fit = fs::exists(fs::path(dir) / "fit.json");
  const bool budget = fs::exists(fs::path(dir) / "budget.json");
  const std::string script = config::data_dir() + (fit      ? "/tools/plot_fit.py"
                                                   : budget ? "/tools/plot_budget.py"
                                                            : "/tools/plot_run.py");
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    return kExitFailed;
  }
  if (pid == 0) {
    const char* argv[] = {python.c_str(), script.c_str(), dir.c_str(), nullptr};
    execvp(argv[0], const_cast<char* const*>(argv));
    std::fprintf(stderr, "omni-bench: cannot start %s\n", python.c_str());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status)) {
    return kExitFailed;
  }
  const int code = WEXITSTATUS(status);
  return code == 0 ? 0 : (code == 2 ? kExitBadInput : kExitFailed);
}

namespace {

// The shortest float literal that reads back to the same float (6 to 9 significant digits), with a
// point and an f.
std::string float_literal(double value) {
  const float f = static_cast<float>(value);
  char text[40];
  for (int digits = 6; digits <= 9; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, static_cast<double>(f));
    if (std::strtof(text, nullptr) == f) {
      break;
    }
  }
  std::string out = text;
  if (out.find_first_of(".en") == std::string::npos) {
    out += ".0";
  }
  return out + "f";
}

}  // namespace

int sketch_config_command(const SketchConfigArgs& args) {
  const config::RobotFile robot = load_robot_saying("omni-bench", args.robot_config);
  const std::string& path = robot.source;
  const plant::RobotConfig& c = robot.config;
  const OmniKinematics nominal(c.geometry);
  std::string h;
  h += "#pragma once\n";
  h += "// The robot's numbers for the firmware, written by `omni-bench sketch-config` from\n// " +
       fs::path(path).filename().string() + " (robot '" + c.name + "'). The twist map is\n";
  h += "// omni::OmniKinematics::inverse_matrix() of its nominal geometry: row i = (1/r_i)(-sin a_i,\n";
  h += "// cos a_i, R_i); the odometry map its forward_matrix() times 2 pi / counts_per_rev; the motion\n";
  h += "// settings the robot file's motion: section at the period ((1 - margin) x each top value).\n";
  h += "// omni-bench --link avr reads these back from the board and checks them.\n\n";
  h += "#include \"src/omni/firmware/firmware_core.hpp\"\n\nnamespace robot {\n\n";
  h += "inline omni::firmware::FirmwareConfig<float> firmware_config() {\n";
  h += "  omni::firmware::FirmwareConfig<float> c;\n";
  h += "  c.period_s = " + float_literal(c.firmware.period_s) + ";\n";
  h += "  c.kp = " + float_literal(c.firmware.kp) + ";\n";
  h += "  c.ki = " + float_literal(c.firmware.ki) + ";\n";
  h += std::string("  c.cut_at_zero_setpoint = ") + (c.firmware.cut_at_zero_setpoint ? "true" : "false") + ";\n";
  h += "  c.pwm_limit = " + std::to_string(c.firmware.pwm_limit) + ";\n";
  h += "  c.counts_per_rev = " + float_literal(c.counts_per_rev()) + ";\n";
  h += "  c.command_timeout_s = " + float_literal(c.firmware.command_timeout_s) + ";\n";
  h += "  c.max_wheel_speed_rad_s = " + float_literal(c.firmware.max_wheel_speed_rad_s) + ";\n";
  // A 3x3 matrix as a float array literal named `name`, rows aligned under the first.
  const auto matrix = [&h](const char* name, const auto& entry) {
    const std::string start = std::string("  const float ") + name + "[3][3] = {";
    h += start;
    for (int i = 0; i < 3; ++i) {
      h += i == 0 ? "{" : ",\n" + std::string(start.size(), ' ') + "{";
      for (int j = 0; j < 3; ++j) {
        h += (j == 0 ? "" : ", ") + float_literal(entry(i, j));
      }
      h += "}";
    }
    h += "};\n";
  };
  matrix("m", [&nominal](int i, int j) { return nominal.inverse_matrix()(i, j); });
  // As make_firmware_config scales it, so that the firmware's odometry is the bench's.
  const double radians_per_count = 2.0 * std::numbers::pi / c.counts_per_rev();
  matrix("odo", [&nominal, radians_per_count](int i, int j) {
    return nominal.forward_matrix()(i, j) * radians_per_count;
  });
  h += "  for (int i = 0; i < 3; ++i) {\n    for (int j = 0; j < 3; ++j) {\n";
  h += "      c.twist_map.m[i][j] = m[i][j];\n";
  h += "      c.odometry_map.m[i][j] = odo[i][j];\n    }\n  }\n";
  const motion::FollowerConfig<double> f = c.motion.follower<double>(c.firmware.period_s);
  h += "  c.motion.limits.v_max = " + float_literal(f.limits.v_max) + ";  // m/s\n";
  h += "  c.motion.limits.a_max = " + float_literal(f.limits.a_max) + ";  // m/s^2\n";
  h += "  c.motion.limits.omega_max = " + float_literal(f.limits.omega_max) + ";  // rad/s\n";
  h += "  c.motion.limits.alpha_max = " + float_literal(f.limits.alpha_max) + ";  // rad/s^2\n";
  h += "  c.motion.gains.k_position = " + float_literal(f.gains.k_position) + ";  // 1/s\n";
  h += "  c.motion.gains.k_heading = " + float_literal(f.gains.k_heading) + ";  // 1/s\n";
  h += "  c.motion.lead_s = " + float_literal(f.lead_s) + ";\n";
  h += "  c.motion.replan_threshold_m = " + float_literal(f.replan_threshold_m) + ";\n";
  h += "  c.motion.period_s = " + float_literal(f.period_s) + ";\n";
  if (c.kicker) {  // else 0, no kicker: a robot without one writes as before
    h += "  c.kick_recharge_s = " + float_literal(c.kicker->recharge_s) + ";  // the kicker's\n";
  }
  h += "  return c;\n}\n\n}  // namespace robot\n";
  if (args.out.empty()) {
    std::cout << h;
  } else {
    bench::write_file_atomic(args.out, h);
  }
  return 0;
}

int kinematics_command(const KinematicsArgs& args) {
  const OmniGeometry geometry = load_robot_saying("omni-bench", args.robot_config).config.geometry;
  const OmniKinematics kinematics(geometry);
  const auto result = bench::check_kinematics(kinematics, {args.vx, args.vy, args.omega},
                                              deg_to_rad(args.theta_deg));
  print_kinematics(result, geometry, args.json);
  return 0;
}

}  // namespace omni::apps
