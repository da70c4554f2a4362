#include "omni/rig/rig.hpp"

#ifdef OMNI_HAVE_AVR
#include "omni/avr/avr_link.hpp"
#endif

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

#include "omni/bench/csv_replay.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/core/checks.hpp"
#include "omni/link/lcm_link.hpp"
#include "omni/link/log_replay.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/plant/sim_world.hpp"

namespace omni::rig {
namespace {

// Values a robot reports as doubles over LCM arrive bit for bit; this only forgives the last digit
// of a value typed in another form in two files.
constexpr double kSameValueTol = 1e-9;

bool same(double a, double b) {
  return std::abs(a - b) <= kSameValueTol * std::max({1.0, std::abs(a), std::abs(b)});
}

// "section.key" -> value, for the lines of a robot file as omni::config::to_yaml writes it (a key per
// line under its section; list items gathered under the section's last key).
std::map<std::string, std::string> keyed_lines(const std::string& yaml) {
  std::map<std::string, std::string> out;
  std::istringstream in(yaml);
  std::string line;
  std::string section;
  std::string last_key;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    const std::size_t indent = line.find_first_not_of(' ');
    const std::size_t colon = line.find(':');
    if (indent == std::string::npos) {
      continue;
    }
    if (line.compare(indent, 2, "- ") == 0 || colon == std::string::npos) {
      out[last_key] += line.substr(indent) + ";";
      continue;
    }
    const std::string key = line.substr(indent, colon - indent);
    const std::string value = line.substr(colon + 1);
    if (indent == 0) {
      section = key;
      last_key = key;
      out[key] = value;
    } else {
      last_key = section + "." + key;
      out[last_key] = value;
    }
  }
  return out;
}

std::string differing_keys(const std::string& a, const std::string& b) {
  const auto ka = keyed_lines(a);
  const auto kb = keyed_lines(b);
  std::vector<std::string> keys;
  for (const auto& [key, value] : ka) {
    const auto it = kb.find(key);
    if (it == kb.end() || it->second != value) {
      keys.push_back(key);
    }
  }
  for (const auto& [key, value] : kb) {
    if (ka.find(key) == ka.end()) {
      keys.push_back(key);
    }
  }
  std::string text;
  for (std::size_t i = 0; i < keys.size() && i < 8; ++i) {
    text += (i ? ", " : "") + keys[i];
  }
  if (keys.size() > 8) {
    text += " and " + std::to_string(keys.size() - 8) + " more";
  }
  return text.empty() ? "(no key differs: the texts differ in form)" : text;
}

std::string describe(const link::RobotInfo& info) {
  return "'" + info.name + "'" + (info.source.empty() ? std::string() : ", " + info.source);
}

std::string yaml_for(const plant::RobotConfig& c) { return config::to_yaml(c); }

}  // namespace

link::RobotSetup setup_for_case(const bench::Case& c, std::uint64_t seed,
                                const plant::RobotConfig& base) {
  link::RobotSetup setup;
  setup.seed = seed;
  setup.lifted = c.overrides.lifted;
  setup.period_s = c.overrides.period_s;
  if (c.overrides.kp || c.overrides.ki) {
    setup.kp = c.overrides.kp.value_or(base.firmware.kp);
    setup.ki = c.overrides.ki.value_or(base.firmware.ki);
  }
  return setup;
}

bench::MotionSetup motion_setup(const plant::RobotConfig& robot) {
  return {robot.motion, robot.firmware.pwm_limit};
}

void refuse_another_robot(const link::RobotInfo& expected, const link::RobotInfo& actual,
                          const std::string& robot_file) {
  const IdentityCheck check = compare_robots(expected, actual, robot_file);
  if (check.refusals.empty()) {
    return;
  }
  std::string text = "the robot on the bus (" + describe(actual) + ") has ";
  for (std::size_t i = 0; i < check.refusals.size(); ++i) {
    text += (i ? ", " : "") + check.refusals[i];
  }
  const std::string server = actual.source.empty() ? std::string("omni-sim") : actual.source;
  throw std::invalid_argument(text + ": it is not the scenario's robot (" + robot_file +
                              ") and its telemetry would be read as another's. Start the robot with that robot "
                              "file (" + server + " --robot-config), or give the bench the robot's own "
                              "(--robot-config)");
}

IdentityCheck compare_robots(const link::RobotInfo& expected, const link::RobotInfo& actual,
                             const std::string& robot_file) {
  IdentityCheck out;
  const std::string who = "the robot on the bus (" + describe(actual) + ")";
  const std::string mine = "the scenario's robot (" + robot_file + ")";
  const auto refuse = [&](const std::string& what, double theirs, double ours, const char* unit) {
    std::ostringstream text;
    text.precision(10);
    text << what << " " << theirs << unit << " (the scenario's robot: " << ours << unit << ")";
    out.refusals.push_back(text.str());
  };
  if (!same(actual.period_s, expected.period_s)) {
    refuse("firmware.period_s", actual.period_s, expected.period_s, " s");
  }
  if (!same(actual.counts_per_rev, expected.counts_per_rev)) {
    refuse("counts per wheel turn", actual.counts_per_rev, expected.counts_per_rev, "");
  }
  if (!same(actual.geometry.wheel_radius_m, expected.geometry.wheel_radius_m)) {
    refuse("geometry.wheel_radius_m", actual.geometry.wheel_radius_m,
           expected.geometry.wheel_radius_m, " m");
  }
  if (!same(actual.geometry.base_radius_m, expected.geometry.base_radius_m)) {
    refuse("geometry.base_radius_m", actual.geometry.base_radius_m,
           expected.geometry.base_radius_m, " m");
  }
  for (std::size_t i = 0; i < kNumWheels; ++i) {
    if (!same(actual.geometry.wheel_angles_rad[i], expected.geometry.wheel_angles_rad[i])) {
      refuse("wheel " + std::to_string(i + 1) + "'s angle", rad_to_deg(actual.geometry.wheel_angles_rad[i]),
             rad_to_deg(expected.geometry.wheel_angles_rad[i]), " deg");
    }
  }
  if (actual.config_yaml.empty()) {
    out.warnings.push_back(who + " does not say its configuration: the run folder's robot.yaml is " +
                           mine + ", which may not be the one that ran");
  } else if (link::config_hash(actual.config_yaml) != link::config_hash(expected.config_yaml)) {
    out.warnings.push_back(who + " runs another configuration than " + mine + " (hash " +
                           link::config_hash(actual.config_yaml) + ", expected " +
                           link::config_hash(expected.config_yaml) + "); it differs in " +
                           differing_keys(expected.config_yaml, actual.config_yaml) +
                           ". The run folder records the robot's own");
  }
  return out;
}

Rig::Rig(LinkSpec spec, plant::RobotConfig base, std::string robot_file,
         std::shared_ptr<lcm::LCM> bus)
    : spec_(std::move(spec)),
      base_(std::move(base)),
      robot_file_(std::move(robot_file)),
      bus_(std::move(bus)) {
  if (spec_.kind == LinkSpec::Kind::kLcm && !bus_) {
    bus_ = std::make_shared<lcm::LCM>(spec_.url);
    if (!bus_->good()) {
      throw std::invalid_argument("--lcm-url " + spec_.url + ": cannot open this LCM provider");
    }
  }
}

Rig::Rig(LinkSpec spec, config::RobotFile file, std::shared_ptr<lcm::LCM> bus)
    : Rig(std::move(spec), file.config, file.source, std::move(bus)) {
  file_ = std::move(file);
}

Rig::~Rig() = default;

link::RobotInfo Rig::expected(const bench::Case& c, std::uint64_t seed) const {
  const plant::RobotConfig config = case_robot(base_, c, seed);
  link::RobotInfo info = link::robot_info(config);
  info.config_yaml = yaml_for(config);
  return info;
}

namespace {

// Each sweep thread's worlds: a robot of each case joins the world of its arena and physics step.
class SimWorlds final : public bench::SharedWorlds {
 public:
  explicit SimWorlds(const plant::RobotConfig& base) : base_(base) {}
  std::unique_ptr<link::RobotLink> make_link(const bench::Case& c, std::uint64_t seed) override {
    const plant::RobotConfig config = case_robot(base_, c, seed);
    return std::make_unique<link::SimLink>(config, pool_.world_for(config));
  }
  void step() override { pool_.step(); }

 private:
  const plant::RobotConfig& base_;
  plant::SimWorldPool pool_;
};

}  // namespace

std::optional<bench::SweepBatch> Rig::batch(int runs_per_world) const {
  if (spec_.kind != LinkSpec::Kind::kSim) {
    return std::nullopt;
  }
  bench::SweepBatch b;
  b.make_worlds = [this]() -> std::unique_ptr<bench::SharedWorlds> { return std::make_unique<SimWorlds>(base_); };
  b.runs_per_world = runs_per_world;
  return b;
}

bench::LinkFactory Rig::factory() const {
  if (spec_.kind == LinkSpec::Kind::kAvr) {
#ifdef OMNI_HAVE_AVR
    return [this](const bench::Case& c, std::uint64_t seed) -> std::unique_ptr<link::RobotLink> {
      return std::make_unique<avr::AvrLink>(case_robot(base_, c, seed),
                                            elf_path());
    };
#else
    throw std::invalid_argument(
        "--link avr: this build has no firmware-in-the-loop part (it needs simavr: bash "
        "scripts/setup.sh installs libsimavr-dev and libelf-dev; then configure again)");
#endif
  }
  if (spec_.kind == LinkSpec::Kind::kSim) {
    return [this](const bench::Case& c, std::uint64_t seed) -> std::unique_ptr<link::RobotLink> {
      return std::make_unique<link::SimLink>(case_robot(base_, c, seed));
    };
  }
  return [this](const bench::Case& c, std::uint64_t seed) -> std::unique_ptr<link::RobotLink> {
    // Every case starts the robot afresh, as in process: a simulated robot redraws itself from the
    // case's seed (so lockstep gives the in-process numbers); hardware takes only the gains.
    auto lcm_link = std::make_unique<link::LcmLink>(
        *bus_, link::LcmLink::Options{spec_.name, spec_.lockstep, spec_.timeout_s,
                                      setup_for_case(c, seed, base_), 0});
    link::RobotInfo want = expected(c, seed);
    if (!lcm_link->info().simulated) {
      want.config_yaml = yaml_for(base_);  // a bridge sends its robot file as it is
    }
    refuse_another_robot(want, lcm_link->info(), robot_file_);
    return lcm_link;
  };
}

std::string Rig::elf_path() const {
#ifdef OMNI_HAVE_AVR
  const std::string path = spec_.elf.empty() ? avr::built_sketch_elf() : spec_.elf;
  if (path.empty()) {
    throw std::invalid_argument("--link avr: this build made no sketch ELF (no avr-g++): give one "
                                "with --elf PATH");
  }
  return path;
#else
  return spec_.elf;
#endif
}

std::vector<std::string> Rig::warnings(const bench::ScenarioResult& result) const {
  std::vector<std::string> out;
  if (spec_.kind != LinkSpec::Kind::kLcm) {
    return out;
  }
  const std::vector<bench::Case> cases = bench::cases_of(result.scenario);
  for (const bench::CaseResult& c : result.cases) {
    for (const bench::Case& k : cases) {
      if (k.name != c.run.case_name) {
        continue;
      }
      link::RobotInfo want = expected(k, c.run.seed);
      if (!c.run.info.simulated) {
        want.config_yaml = yaml_for(base_);
      }
      for (const std::string& w : compare_robots(want, c.run.info, robot_file_).warnings) {
        const std::string text = (result.cases.size() > 1 ? "case " + c.run.case_name + ": " : "") + w;
        if (std::find(out.begin(), out.end(), text) == out.end()) {
          out.push_back(text);
        }
      }
    }
  }
  return out;
}

RobotRecord Rig::record(const bench::ScenarioResult& result) const {
  plant::RobotConfig as_run = base_;
  as_run.sim.seed = result.seed;
  RobotRecord out;
  if (file_) {
    config::RobotFile marked = *file_;
    marked.config = as_run;
    out.yaml = config::to_yaml(marked);  // the values from the built-in defaults marked
  } else {
    out.yaml = yaml_for(as_run);
  }
  if (spec_.kind == LinkSpec::Kind::kSim) {
    out.source = "the robot that ran, in process: " + robot_file_ + " with the run's seed";
    return out;
  }
  if (spec_.kind == LinkSpec::Kind::kAvr) {
    out.source = "the robot that ran, in process, its firmware the sketch's ELF " + elf_path() +
                 " (kept beside as firmware.elf) on an emulated ATmega2560: " + robot_file_ +
                 " with the run's seed";
    return out;
  }
  const bool matched = warnings(result).empty();
  if (result.cases.empty() || matched) {
    const std::string served =
        result.cases.empty() || result.cases.front().run.info.source.empty()
            ? std::string()
            : " (" + result.cases.front().run.info.source + ")";
    out.source = "the robot that ran on the bus" + served + " matched " + robot_file_ +
                 " case by case (configuration hash); this is that file with the run's seed";
    return out;
  }
  const link::RobotInfo& first = result.cases.front().run.info;
  if (first.config_yaml.empty()) {
    out.source = "the robot on the bus did not say its configuration: this is " + robot_file_ +
                 ", which may not be the one that ran";
    return out;
  }
  out.source = first.config_source.empty() ? "the robot on the bus, as it described itself"
                                           : first.config_source;
  out.yaml = first.config_yaml;
  if (result.cases.size() > 1) {
    out.source += "; case " + result.cases.front().run.case_name +
                  "'s configuration (its settings applied): each case's own is in its folder";
    for (const bench::CaseResult& c : result.cases) {
      out.case_yaml.emplace_back(c.run.case_name, c.run.info.config_yaml);
    }
  }
  return out;
}

plant::RobotConfig case_robot(const plant::RobotConfig& base, const bench::Case& c, std::uint64_t seed) {
  return link::configured(base, setup_for_case(c, seed, base));
}

bench::LinkFactory log_replay_factory(const std::string& log, const std::string& name) {
  return [log, name](const bench::Case&, std::uint64_t) {
    return std::unique_ptr<omni::link::RobotLink>(new omni::link::LogReplayLink(log, name));
  };
}

bench::LinkFactory csv_replay_factory(const std::string& telemetry_csv, const plant::RobotConfig& base,
                                      std::atomic<bool>* end_flag) {
  // CsvReplayLink sets `simulated` from the file: true columns or not. It streams the file.
  return [telemetry_csv, base, end_flag](const bench::Case& c, std::uint64_t seed) {
    auto replay = bench::CsvReplayLink::open(telemetry_csv, link::robot_info(case_robot(base, c, seed)));
    replay->signal_end(end_flag);
    return std::unique_ptr<link::RobotLink>(std::move(replay));
  };
}

CsvRecord open_csv_record(const std::string& csv, const std::string& scenario_file,
                          const std::string& robot_file, std::optional<std::uint64_t> seed) {
  CsvRecord out;
  out.csv = csv;
  out.folder = bench::find_run_folder(csv);
  if (!scenario_file.empty()) {
    out.scenario_path = config::resolve_scenario_path(scenario_file);
  } else if (!out.folder.scenario.empty()) {
    out.scenario_path = out.folder.scenario.string();
  } else {
    throw std::invalid_argument(csv + ": no scenario.yaml beside it or one folder up; give --scenario");
  }
  out.scenario = config::load_scenario(out.scenario_path);
  if (!out.scenario.team.empty()) {
    throw std::invalid_argument(csv + ": a robot's record of a team's run (" + out.scenario_path +
                                ", team:): it ran among the others, and replayed alone it would not be the run "
                                "that was; a record here must be a robot's run of its own");
  }
  const std::vector<bench::Case> cases = bench::cases_of(out.scenario);
  if (cases.size() != 1) {
    // A case folder of a run of several cases: that case alone.
    const std::string case_name = out.folder.case_name.empty()
                                      ? std::filesystem::path(csv).parent_path().filename().string()
                                      : out.folder.case_name;
    const auto it = std::find_if(cases.begin(), cases.end(), [&case_name](const bench::Case& c) {
      return bench::case_folder_name(c.name) == case_name;
    });
    if (it == cases.end()) {
      throw std::invalid_argument(out.scenario_path + ": " + std::to_string(cases.size()) +
                                  " cases; give the telemetry.csv of a case folder (DIR/CASE/telemetry.csv)");
    }
    out.scenario.cases = {*it};
  }
  out.robot_file = !robot_file.empty() ? robot_file : out.folder.robot.string();
  if (out.robot_file.empty()) {
    throw std::invalid_argument(csv + ": no robot.yaml beside it; give --robot-config");
  }
  out.robot = config::load_robot_config(out.robot_file);
  out.seed = seed ? *seed : out.folder.seed.value_or(out.scenario.seed);
  return out;
}

}  // namespace omni::rig
