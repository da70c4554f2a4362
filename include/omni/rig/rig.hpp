#pragma once
// How a bench reaches the robot its scenario names, and what it records of the robot that ran: a
// LinkSpec (in process, or over LCM in real time or lockstep) and the factory that makes each case's
// link from it, checking the robot that answers against the scenario's robot before the first
// command. What the apps (omni-bench, omni-view) wire; tested over memq://.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omni/bench/experiment.hpp"
#include "omni/bench/run_output.hpp"
#include "omni/bench/sweep.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/link/robot_link.hpp"
#include "omni/plant/robot_config.hpp"

namespace lcm {
class LCM;
}

namespace omni::rig {

/// How the bench reaches its robot.
struct LinkSpec {
  /// kSim: the built-in simulator; kLcm: a robot on the bus; kAvr: the sketch's own ELF on an
  /// emulated Mega 2560 joined to the simulator (omni::avr), in process.
  enum class Kind { kSim, kLcm, kAvr };
  Kind kind = Kind::kSim;
  std::string elf;                                   ///< with kAvr: the sketch's ELF (empty: the build's)
  std::string name;                                  ///< over LCM: the robot's channel prefix
  std::string url = "udpm://239.255.76.67:7667?ttl=0";  ///< over LCM: the provider
  bool lockstep = false;                             ///< over LCM: step the robot tick by tick
  double timeout_s = 0.5;                            ///< over LCM: the link timeout
};

/// A case's settings as the robot gets them: the case's seed, condition, period and gains. A case
/// that gives one gain takes the other from base, so that over LCM (which carries both or neither)
/// the robot runs what it would run in process.
[[nodiscard]] link::RobotSetup setup_for_case(const bench::Case& c, std::uint64_t seed,
                                              const plant::RobotConfig& base);

/// The robot a case runs: base with the case's setup (setup_for_case) applied.
[[nodiscard]] plant::RobotConfig case_robot(const plant::RobotConfig& base, const bench::Case& c,
                                            std::uint64_t seed);

/// Each case's link as a replay of telemetry_csv, described as base runs that case (a run folder's
/// record, for analyze and fit). end_flag, when given, is set once the last row has been given
/// (CsvReplayLink::signal_end).
[[nodiscard]] bench::LinkFactory csv_replay_factory(const std::string& telemetry_csv,
                                                    const plant::RobotConfig& base,
                                                    std::atomic<bool>* end_flag = nullptr);

/// Each case's link as a replay of the robot called name in an lcm-logger log (analyze and fit).
[[nodiscard]] bench::LinkFactory log_replay_factory(const std::string& log, const std::string& name);

/// What the bench's tracker takes from the robot file: its motion section and its PWM limit.
[[nodiscard]] bench::MotionSetup motion_setup(const plant::RobotConfig& robot);

/// How the robot that answered differs from the one the scenario names.
struct IdentityCheck {
  /// Differences that make the telemetry mean something else (period, nominal geometry, encoder
  /// counts): the run is refused. Each names the field and both values.
  std::vector<std::string> refusals;
  /// Differences that do not (another configuration hash: the keys that differ), or what cannot be
  /// known (a robot that does not say its configuration).
  std::vector<std::string> warnings;
};

/// Compares the robot that answered (actual, from its status) with the expected one (the scenario's
/// robot with the case's setup applied; its config_yaml the text the robot would send). Where both
/// texts are given and differ, the warning names the keys whose values differ.
[[nodiscard]] IdentityCheck compare_robots(const link::RobotInfo& expected,
                                           const link::RobotInfo& actual,
                                           const std::string& robot_file);

/// Refuses the robot that answered where compare_robots has refusals.
/// @throws std::invalid_argument naming them, the robot and the scenario's robot file, and what to do.
void refuse_another_robot(const link::RobotInfo& expected, const link::RobotInfo& actual,
                          const std::string& robot_file);

/// What a run folder records of the robot: the robot file that reruns the run (robot.yaml), where it
/// comes from (its opening comment), and, where the cases ran on different configurations over LCM,
/// each case's own.
struct RobotRecord {
  std::string yaml;
  std::string source;
  std::vector<std::pair<std::string, std::string>> case_yaml;  ///< (case name, robot file)
};

/// A run folder's telemetry.csv with what runs it again: the scenario cut to the one case the file
/// holds, the robot that ran and the seed (what `analyze` and `fit` read).
struct CsvRecord {
  std::string csv;               ///< the telemetry.csv
  bench::Scenario scenario;      ///< its case alone
  std::string scenario_path;
  plant::RobotConfig robot;      ///< the robot that ran (before the case's settings)
  std::string robot_file;
  std::uint64_t seed = 1;
  bench::RunFolderRecord folder;
};

/// Reads what a telemetry.csv needs to run again: its scenario (scenario_file, else the
/// scenario.yaml beside it or one folder up), its case (a case folder's name when the scenario has
/// several), the robot (robot_file, else the folder's robot.yaml) and the seed (seed, else the
/// folder's metrics.json, else the scenario's).
/// @throws std::invalid_argument naming the file and what to give when one is missing.
[[nodiscard]] CsvRecord open_csv_record(const std::string& csv, const std::string& scenario_file = {},
                                        const std::string& robot_file = {},
                                        std::optional<std::uint64_t> seed = std::nullopt);

/// The wiring of a bench to its robot for one scenario.
class Rig {
 public:
  /// base: the robot the scenario names (or --robot-config), read from robot_file. Over LCM the rig
  /// opens spec.url, or uses bus when given (memq:// in tests: one in-process bus for both sides).
  /// @throws std::invalid_argument when the LCM provider cannot be opened.
  Rig(LinkSpec spec, plant::RobotConfig base, std::string robot_file,
      std::shared_ptr<lcm::LCM> bus = nullptr);
  /// The same from a robot file as read: the run folder's robot.yaml then marks the values that
  /// came from the built-in defaults, as config::to_yaml(RobotFile) does.
  Rig(LinkSpec spec, config::RobotFile file, std::shared_ptr<lcm::LCM> bus = nullptr);
  ~Rig();
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;

  /// Makes each case's link: in process a SimLink on link::configured(base, setup) (an AvrLink on
  /// it for kAvr: a fresh board a case, booted from reset); over LCM an
  /// LcmLink whose first parameter update resets the robot to the case's setup.
  /// The factory throws std::invalid_argument (naming both values) when the robot on the bus has
  /// another period, geometry or encoder than the scenario's robot, and LinkSetupError (an
  /// invalid_argument) for a lockstep/real-time mismatch: bad input, exit 2.
  [[nodiscard]] bench::LinkFactory factory() const;
  /// In process (kSim): a sweep's batching, each thread's runs on robots in shared worlds
  /// (plant::SimWorld), the same robots factory() builds; empty for every other link.
  [[nodiscard]] std::optional<bench::SweepBatch> batch(int runs_per_world) const;
  /// Warnings about the robot that ran a case (run.info, from its status).
  [[nodiscard]] std::vector<std::string> warnings(const bench::ScenarioResult& result) const;
  /// The robot file that records the robot that ran (see RobotRecord).
  [[nodiscard]] RobotRecord record(const bench::ScenarioResult& result) const;

  [[nodiscard]] const LinkSpec& spec() const noexcept { return spec_; }
  [[nodiscard]] const plant::RobotConfig& base() const noexcept { return base_; }
  [[nodiscard]] const std::string& robot_file() const noexcept { return robot_file_; }
  /// What the scenario's robot is expected to be for a case: its RobotInfo with config_yaml.
  [[nodiscard]] link::RobotInfo expected(const bench::Case& c, std::uint64_t seed) const;
  /// With kAvr: the ELF the cases run (spec().elf, or the build's own sketch).
  /// @throws std::invalid_argument when there is none.
  [[nodiscard]] std::string elf_path() const;

 private:
  LinkSpec spec_;
  plant::RobotConfig base_;
  std::string robot_file_;
  std::optional<config::RobotFile> file_;  // as read, when the rig was given one
  std::shared_ptr<lcm::LCM> bus_;  // over LCM: opened once, shared by every case's link
};

}  // namespace omni::rig
