// Runs the omni-bench executable as a user would and checks its output and exit codes.

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

using ::testing::HasSubstr;

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

CliRun run_exe(const std::string& exe, const std::string& args);

CliRun run_cli(const std::string& args) { return run_exe(OMNI_BENCH_EXE, args); }

// Another app of the build, beside omni-bench.
CliRun run_app(const std::string& app, const std::string& args) {
  const std::string bench = OMNI_BENCH_EXE;
  return run_exe(bench.substr(0, bench.rfind('/') + 1) + app, args);
}

CliRun run_exe(const std::string& exe, const std::string& args) {
  // One pair of files per test: ctest runs the tests of this file in parallel.
  const std::string stem = ::testing::TempDir() + "omni_bench_cli_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string out_path = stem + ".out";
  const std::string err_path = stem + ".err";
  const std::string command = exe + " " + args + " >" + out_path + " 2>" +
                              err_path + " </dev/null";
  const int status = std::system(command.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  return r;
}

TEST(OmniBenchCliTest, CheckKinematicsPrintsThePapersNumbers) {
  const CliRun r = run_cli("check-kinematics");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("phi1 =    0.00   phi2 =   -8.49   phi3 =    8.49 rad/s"));
  EXPECT_THAT(r.out, HasSubstr("vx =  0.5000 m/s   vy =  0.0000 m/s   omega =  0.0000 rad/s"));
}

TEST(OmniBenchCliTest, CheckKinematicsJsonHasTheDocumentedFields) {
  const CliRun r = run_cli("check-kinematics --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("wheel_speeds_rad_s").size(), 3u);
  EXPECT_NEAR(j["wheel_speeds_rad_s"][0].get<double>(), 0.0, 1e-12);
  // phi2 = -sin(120 deg) 0.5 / 0.051 = -0.4330127 / 0.051 = -8.490445 rad/s.
  EXPECT_NEAR(j["wheel_speeds_rad_s"][1].get<double>(), -8.490445, 1e-6);
  EXPECT_NEAR(j["wheel_speeds_rad_s"][2].get<double>(), 8.490445, 1e-6);
  ASSERT_EQ(j.at("twist_recovered").size(), 3u);
  EXPECT_NEAR(j["twist_recovered"][0].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["twist_recovered"][1].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(j["twist_recovered"][2].get<double>(), 0.0, 1e-12);
}

TEST(OmniBenchCliTest, CheckKinematicsTakesTwistAndHeading) {
  // World twist (0.5, 0, 0) at heading 90 deg is body (0, -0.5, 0): phi1 = -0.5 / 0.051 = -9.80.
  const CliRun r = run_cli("check-kinematics --vx 0.5 --theta 90 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["wheel_speeds_rad_s"][0].get<double>(), -0.5 / 0.051, 1e-9);
  EXPECT_NEAR(j["twist_recovered"][0].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["paper_printed"]["wheel_speeds_rad_s"][0].get<double>(), 0.0, 1e-12);
}

TEST(OmniBenchCliTest, HelpExplainsEveryOption) {
  const CliRun r = run_cli("check-kinematics --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option : {"--vx", "--vy", "--omega", "--theta", "--json"}) {
    EXPECT_THAT(r.out, HasSubstr(option));
  }
}

TEST(OmniBenchCliTest, BadValuesExitTwoNamingTheOption) {
  for (const char* bad : {"--vx abc", "--vy nan", "--omega inf", "--theta 1e9", "--vx"}) {
    SCOPED_TRACE(bad);
    const CliRun r = run_cli(std::string("check-kinematics ") + bad);
    EXPECT_EQ(r.exit_code, 2);
    const std::string option = std::string(bad).substr(0, std::string(bad).find(' '));
    EXPECT_THAT(r.err, HasSubstr(option));
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(OmniBenchCliTest, EveryOptionRefusesABadValueWithExitTwoNamingIt) {
  // {command line, what the one error line must name}: every option that takes a value, of every
  // subcommand, with a value it must refuse.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run fig9-forward --seed -1", "--seed"},
      {"run fig9-forward --seed 1.5", "--seed"},
      {"run fig9-forward --seed 99999999999999999999", "--seed"},
      {"run fig9-forward --robot-config /nonexistent.yaml", "--robot-config"},
      {"run fig9-forward --link radio", "--link"},
      {"run fig9-forward --link-timeout nan", "--link-timeout"},
      {"run fig9-forward --link-timeout 0", "--link-timeout"},
      {"run fig9-forward --link lcm --lcm-url bogus://x", "--lcm-url"},
      {"run no-such-scenario", "no-such-scenario"},
      {"sweep fig9-forward --runs 0", "--runs"},
      {"sweep fig9-forward --runs many", "--runs"},
      {"sweep fig9-forward --jobs 0", "--jobs"},
      {"sweep fig9-forward --jobs 1000", "--jobs"},
      {"sweep fig9-forward --seed -3", "--seed"},
      {"sweep fig9-forward --robot-config /nonexistent.yaml", "--robot-config"},
      {"sweep fig9-forward --link-timeout inf", "--link-timeout"},
      {"analyze /nonexistent.lcmlog --scenario fig9-forward", "log"},
      {"analyze /dev/null --scenario fig9-forward --seed x", "--seed"},
      {"plot /nonexistent/folder", "dir"},
      {"budget no-such-scenario", "no-such-scenario"},
      {"budget fig9-forward --seed -1", "--seed"},
      {"budget fig9-forward --robot-config /nonexistent.yaml", "--robot-config"},
      {"budget sec42-kinematics", "kinematics_check"},
      {"budget /", "scenario.yaml"},
      {"calibrate no-such-scenario", "no-such-scenario"},
      {"calibrate fig9-forward", "fig9-forward.yaml: case default, forward: a calibration's runs are goto"},
      {"calibrate --measured /nonexistent.yaml", "--measured"},
      {"calibrate --seed x", "--seed"},
      {"paper --measured /nonexistent.yaml", "--measured"},
      {"paper --link-timeout -1", "--link-timeout"},
      {"check-kinematics --vx 1e9", "--vx"},
      {"check-kinematics --vy nan", "--vy"},
      {"check-kinematics --omega inf", "--omega"},
      {"check-kinematics --theta abc", "--theta"},
  };
  for (const auto& [args, name] : cases) {
    SCOPED_TRACE(args);
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err.substr(0, r.err.find('\n')), HasSubstr(name));
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(OmniBenchCliTest, TheOtherAppsRefuseBadValuesToo) {
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"omni-sim", "--seed -1", "--seed"},
      {"omni-sim", "--duration nan", "--duration"},
      {"omni-sim", "--lcm-url nowhere", "--lcm-url"},
      {"omni-sim", "--robot-config /nonexistent.yaml", "--robot-config"},
      {"omni-sim", "--lockstep --realtime", "--lockstep"},
      {"omni-sim", "--lockstep --rt-priority 10", "--rt-priority"},
      {"omni-bridge", "--port /dev/null --baud 1234", "--baud"},
      {"omni-bridge", "--port /dev/null --lcm-url nowhere", "--lcm-url"},
      {"omni-bridge", "", "--port"},
      {"omni-fake-firmware", "--link /tmp/x --duration -1", "--duration"},
      {"omni-fake-firmware", "", "--link"},
  };
  for (const auto& [app, args, name] : cases) {
    SCOPED_TRACE(app + " " + args);
    const CliRun r = run_app(app, args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err.substr(0, r.err.find('\n')), HasSubstr(name));
  }
}

TEST(OmniBenchCliTest, UnknownSubcommandOrOptionExitsTwo) {
  EXPECT_EQ(run_cli("fly").exit_code, 2);
  EXPECT_EQ(run_cli("check-kinematics --warp 9").exit_code, 2);
  EXPECT_EQ(run_cli("").exit_code, 2);
}

TEST(OmniBenchCliTest, ListNamesTheSixPaperScenarios) {
  const CliRun r = run_cli("list");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"sec42-kinematics", "table1-pi-tuning", "table2-repeatability",
                           "table3-limits", "fig9-forward", "fig10-manoeuvre"}) {
    EXPECT_THAT(r.out, HasSubstr(name));
  }
}

std::string fresh_dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "omni_bench_cli_" + name;
  std::system(("rm -rf '" + dir + "'").c_str());
  return dir;
}

TEST(OmniBenchCliTest, ARunFolderGivenForAFileIsNamedAsOne) {
  // Found by a new-user trial: `run DIR` looked for scenarios/DIR.yaml, `analyze DIR` said "File is
  // actually a directory"; budget takes a run folder.
  const std::string dir = fresh_dir("folder_arg");
  ASSERT_EQ(run_cli("run fig9-forward --out " + dir).exit_code, 0);
  const CliRun run = run_cli("run " + dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr(dir + ": a folder, not a scenario file; the scenario as it ran there is " + dir +
                                 "/scenario.yaml"));
  const CliRun analyze = run_cli("analyze " + dir);
  EXPECT_EQ(analyze.exit_code, 2);
  EXPECT_THAT(analyze.err, HasSubstr("is a folder: give the record in it, " + dir + "/telemetry.csv"));
  EXPECT_EQ(run_cli("analyze " + dir + "/telemetry.csv").exit_code, 0);
}

// A command that fails before it has a result takes its --out folder away again: a sweep that no
// robot answers leaves no unfinished sweep that the next sweep into the folder would be refused by
// (memq:// in a process of its own: no robot is there).
TEST(OmniBenchCliTest, ACommandThatNoRobotAnswersLeavesNoOutFolder) {
  for (const std::string command : {"sweep fig9-forward --runs 2", "run fig9-forward", "paper"}) {
    const std::string dir = fresh_dir("no_robot");
    const CliRun r = run_cli(command + " --link lcm --lcm-url memq:// --link-timeout 0.05 --out " + dir);
    EXPECT_EQ(r.exit_code, 1) << command << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("no robot")) << command;
    EXPECT_FALSE(std::filesystem::exists(dir)) << command << ": " << dir << " is left";
  }
}

// An option of the LCM link without --link lcm is refused, not ignored.
TEST(OmniBenchCliTest, AnLcmOptionWithoutLinkLcmIsRefused) {
  for (const std::string option : {"--lockstep", "--name robot", "--link-timeout 3", "--lcm-url memq://"}) {
    const CliRun r = run_cli("run sec42-kinematics " + option);
    EXPECT_EQ(r.exit_code, 2) << option;
    EXPECT_THAT(r.err, HasSubstr(option.substr(0, option.find(' ')) + ": only with --link lcm (this is --link sim)"))
        << option;
  }
  const CliRun avr = run_cli("sweep table2-repeatability --runs 2 --link avr --lockstep");
  EXPECT_EQ(avr.exit_code, 2);
  EXPECT_THAT(avr.err, HasSubstr("--lockstep: only with --link lcm (this is --link avr)"));
}

TEST(OmniBenchCliTest, RunWritesItsFilesAndRefusesToOverwriteThem) {
  const std::string dir = fresh_dir("run_out");
  const CliRun r = run_cli("run fig9-forward --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("drift.true.lateral_m"));
  for (const char* file : {"telemetry.csv", "metrics.json", "robot.yaml", "scenario.yaml"}) {
    std::ifstream in(dir + "/" + file);
    EXPECT_TRUE(in.good()) << file;
  }
  const nlohmann::json metrics = nlohmann::json::parse(slurp(dir + "/metrics.json"));
  EXPECT_EQ(metrics["scenario"], "fig9-forward");
  EXPECT_TRUE(metrics["complete"].get<bool>());
  const std::string csv = slurp(dir + "/telemetry.csv");
  EXPECT_EQ(csv.rfind("time_s,cycle,segment,counts_1", 0), 0u);
  EXPECT_THAT(csv, HasSubstr("true_x_m"));

  const CliRun again = run_cli("run fig9-forward --out " + dir);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_THAT(again.err, HasSubstr("--force"));
  EXPECT_EQ(run_cli("run fig9-forward --force --out " + dir).exit_code, 0);
}

TEST(OmniBenchCliTest, BudgetSplitsARunsOdometryErrorAndReadsItsRunFolder) {
  const std::string dir = fresh_dir("budget");
  const CliRun r = run_cli("budget fig9-forward --no-plots --out " + dir + "/b");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("geometry"));
  for (const char* file : {"budget.json", "metrics.json", "robot.yaml", "scenario.yaml"}) {
    EXPECT_TRUE(std::ifstream(dir + "/b/" + file).good()) << file;
  }
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/b/budget.json"));
  EXPECT_EQ(j["scenario"], "fig9-forward");
  EXPECT_EQ(j["robot"], "paper");
  const nlohmann::json& c = j["cases"].at(0);
  // The shipped robot's odometry errs by its nominal radii (docs/odometry-budget.md).
  EXPECT_GT(c["causes"]["geometry"]["kept_alone"]["position_share"].get<double>(), 0.9);
  EXPECT_GT(c["total"]["position_m"].get<double>(), 0.1);
  // The shares of either way add up to the whole.
  for (const char* way : {"removed_alone", "kept_alone"}) {
    double sum = c["integration"]["position_share"].get<double>() + c["slip"]["position_share"].get<double>() +
                 c["remainder"][way]["position_share"].get<double>();
    for (const char* cause : {"quantisation", "timing", "geometry"}) {
      sum += c["causes"][cause][way]["position_share"].get<double>();
    }
    EXPECT_NEAR(sum, 1.0, 1e-9) << way;
  }
  // A run folder is budgeted as it ran: the same numbers from it as from the scenario.
  ASSERT_EQ(run_cli("run fig9-forward --seed 7 --out " + dir + "/run").exit_code, 0);
  const CliRun from_folder = run_cli("budget " + dir + "/run --json");
  ASSERT_EQ(from_folder.exit_code, 0) << from_folder.err;
  const CliRun from_scenario = run_cli("budget fig9-forward --seed 7 --json");
  const nlohmann::json a = nlohmann::json::parse(from_folder.out);
  const nlohmann::json b = nlohmann::json::parse(from_scenario.out);
  EXPECT_EQ(a["seed"], 7);
  EXPECT_EQ(a["cases"], b["cases"]);
  // An earlier budget is not overwritten without --force.
  const CliRun again = run_cli("budget fig9-forward --no-plots --out " + dir + "/b");
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_THAT(again.err, HasSubstr("--force"));
  // Nor into the run folder it reads, whose robot.yaml is the record of its run.
  const CliRun into = run_cli("budget " + dir + "/run --force --out " + dir + "/run");
  EXPECT_EQ(into.exit_code, 2);
  EXPECT_THAT(into.err, HasSubstr("the run folder the budget reads"));
}

double fig9_disagreement_m(const std::string& robot) {
  const CliRun r = run_cli("run fig9-forward --json" + (robot.empty() ? std::string() : " --robot-config " + robot));
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& m = j["cases"].at(0)["metrics"];
  return std::abs(m["drift.odometry.lateral_m"].get<double>() - m["drift.true.lateral_m"].get<double>());
}

TEST(OmniBenchCliTest, CalibrateFindsTheShippedRobotsRadiiAndItsFileCorrectsTheOdometry) {
  const std::string dir = fresh_dir("calibrate");
  const CliRun r = run_cli("calibrate --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("UMBmark E_max,syst"));
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/calibration.json"));
  // robots/paper.yaml is built with wheel 2 1.3 % over and wheel 3 1.3 % under nominal.
  EXPECT_NEAR(j["factors"]["radius"][0].get<double>(), 1.0, 0.001);
  EXPECT_NEAR(j["factors"]["radius"][1].get<double>(), 1.013, 0.001);
  EXPECT_NEAR(j["factors"]["radius"][2].get<double>(), 0.987, 0.001);
  EXPECT_NEAR(j["factors"]["base"].get<double>(), 1.0, 0.001);
  // The targets: UMBmark's largest return error 5x smaller, Fig. 9's odometry against the
  // floor 3x closer.
  EXPECT_LT(5.0 * j["umbmark"]["corrected"]["largest_cm"].get<double>(), j["umbmark"]["largest_cm"].get<double>());
  EXPECT_LT(3.0 * fig9_disagreement_m(dir + "/robot.yaml"), fig9_disagreement_m(""));
  EXPECT_THAT(slurp(dir + "/robot.yaml"), HasSubstr("wheel_radii_m:"));
  EXPECT_EQ(run_cli("calibrate --out " + dir).exit_code, 2);  // not over an earlier one
}

TEST(OmniBenchCliTest, CalibrateFromARecordGivesTheSimulatedRunsFactorsAndTakesTapeWithIt) {
  const std::string dir = fresh_dir("calibrate_record");
  ASSERT_EQ(run_cli("run umbmark-omni --out " + dir + "/rec").exit_code, 0);
  const CliRun direct = run_cli("calibrate --json");
  const CliRun recorded = run_cli("calibrate --record " + dir + "/rec --json");
  ASSERT_EQ(recorded.exit_code, 0) << recorded.err;
  // The record's counts and truth, read back from telemetry.csv, are the run's own, bit for bit.
  EXPECT_EQ(nlohmann::json::parse(recorded.out)["factors"], nlohmann::json::parse(direct.out)["factors"]);
  // Tape values with the record's wheel turns: the floor's errors of the same runs, to 0.5 cm.
  const nlohmann::json m = nlohmann::json::parse(slurp(dir + "/rec/metrics.json"));
  std::ostringstream tape;
  tape << "return_errors:\n  placed_back: false\n  runs:\n";
  for (const nlohmann::json& c : m["cases"]) {
    const std::string name = c["name"];
    const nlohmann::json& series = c["series"];
    const double turn = name == "spin-cw" ? -360.0 : name == "spin-ccw" ? 360.0 : 0.0;
    double x = name == "line" ? -200.0 : 0.0;
    double y = 0.0;
    double theta = 0.0;
    tape << "    " << name << ": [";
    for (std::size_t k = 0; k < series["return_error.true.per_cycle_dx_cm"].size(); ++k) {
      x += series["return_error.true.per_cycle_dx_cm"][k].get<double>();
      y += series["return_error.true.per_cycle_dy_cm"][k].get<double>();
      theta += series["return_error.true.per_cycle_dtheta_deg"][k].get<double>() - turn;
      tape << (k == 0 ? "" : ", ") << "[" << std::round(2 * x) / 2 << ", " << std::round(2 * y) / 2 << ", "
           << std::round(2 * theta) / 2 << "]";
    }
    tape << "]\n";
  }
  std::ofstream(dir + "/tape.yaml") << tape.str();
  const CliRun with_tape = run_cli("calibrate --record " + dir + "/rec --measured " + dir + "/tape.yaml --json");
  ASSERT_EQ(with_tape.exit_code, 0) << with_tape.err;
  const nlohmann::json f = nlohmann::json::parse(with_tape.out)["factors"];
  EXPECT_NEAR(f["radius"][1].get<double>(), 1.013, 0.001);
  EXPECT_NEAR(f["radius"][2].get<double>(), 0.987, 0.001);
  // Refused: a folder that is no run folder, a scenario beside a record, --side on another scenario.
  EXPECT_EQ(run_cli("calibrate --record " + dir).exit_code, 2);
  EXPECT_EQ(run_cli("calibrate umbmark-omni --record " + dir + "/rec").exit_code, 2);
  const CliRun side = run_cli("calibrate goto-square --side 4");
  EXPECT_EQ(side.exit_code, 2);
  EXPECT_THAT(side.err, HasSubstr("--side"));
}

TEST(OmniBenchCliTest, CalibrateSaysWhenTheRobotDidNotReachItsTargets) {
  const std::string dir = fresh_dir("calibrate_slow");
  std::system(("mkdir -p '" + dir + "'").c_str());
  // A robot whose planner keeps to 4 cm/s: a 2 m leg takes longer than the goto's 30 s timeout.
  std::string robot = slurp(std::string(OMNI_SOURCE_DIR) + "/robots/paper.yaml");
  robot.replace(robot.find("top_speed_mps: 1.13"), std::string("top_speed_mps: 1.13").size(), "top_speed_mps: 0.06");
  std::ofstream(dir + "/slow.yaml") << robot;
  const CliRun r = run_cli("calibrate --robot-config " + dir + "/slow.yaml --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("ran into their timeout"));
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["segments_timed_out"]["calibration_run"].get<double>(), 0.0);
}

TEST(OmniBenchCliTest, CalibrateTakesTapeValuesAndRefusesWhatItCannotUse) {
  const std::string dir = fresh_dir("calibrate_tape");
  std::system(("mkdir -p '" + dir + "'").c_str());
  // Five runs each way of a robot whose wheel 2 is large and wheel 3 small, put back on the mark.
  std::ofstream(dir + "/tape.yaml") << "source: a tape on the lab floor\n"
                                       "return_errors:\n"
                                       "  placed_back: true\n"
                                       "  runs:\n"
                                       "    cw: [[-20.5, 3.0, -0.8], [-20.1, 2.5, -0.5], [-20.9, 3.4, -1.0], [-20.4, 2.8, -0.6], [-20.6, 3.1, -0.7]]\n"
                                       "    ccw: [[21.4, 0.1, -0.3], [21.0, -0.4, -0.2], [21.8, 0.5, -0.4], [21.2, 0.0, -0.3], [21.5, 0.2, -0.3]]\n"
                                       "    spin-cw: [[0, 0, 0.1], [0, 0, 0.0], [0, 0, 0.1]]\n"
                                       "    spin-ccw: [[0, 0, -0.1], [0, 0, 0.0], [0, 0, -0.1]]\n";
  const CliRun r = run_cli("calibrate --measured " + dir + "/tape.yaml --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["scale_observed"].get<bool>());  // no line: the common scale is held
  EXPECT_GT(j["factors"]["radius"][1].get<double>(), 1.005);
  EXPECT_LT(j["factors"]["radius"][2].get<double>(), 0.995);
  EXPECT_FALSE(j["continuous"].get<bool>());

  std::ofstream(dir + "/none.yaml") << "values: {fig9.drift_y_m: 0.15}\n";
  const CliRun none = run_cli("calibrate --measured " + dir + "/none.yaml");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("return_errors"));
  std::ofstream(dir + "/unknown.yaml") << "return_errors: {placed_back: true, runs: {zigzag: [[1, 2, 3]]}}\n";
  const CliRun unknown = run_cli("calibrate --measured " + dir + "/unknown.yaml");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown.yaml: return_errors.runs.zigzag: scenario umbmark-omni has no such case"));
  std::ofstream(dir + "/unsaid.yaml") << "return_errors: {runs: {cw: [[1, 2, 3]]}}\n";
  const CliRun unsaid = run_cli("calibrate --measured " + dir + "/unsaid.yaml --out " + dir + "/nothing");
  EXPECT_EQ(unsaid.exit_code, 2);
  EXPECT_THAT(unsaid.err, HasSubstr("return_errors.placed_back: missing"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/nothing"));  // a refused input leaves no folder
  std::ofstream(dir + "/many.yaml") << "return_errors: {placed_back: false, runs: {line: [[1, 2, 3], [1, 2, 3]]}}\n";
  const CliRun many = run_cli("calibrate --measured " + dir + "/many.yaml");
  EXPECT_EQ(many.exit_code, 2);
  EXPECT_THAT(many.err, HasSubstr("many.yaml: return_errors.runs.line: 2 runs"));
  // A scenario named in the file is found beside it.
  std::system(("mkdir -p '" + dir + "/sub' && cp '" + std::string(OMNI_SOURCE_DIR) + "/scenarios/umbmark-omni.yaml' '" +
               dir + "/sub/mine.yaml'").c_str());
  std::ofstream(dir + "/sub/tape.yaml") << "return_errors: {scenario: mine.yaml, placed_back: true, runs: "
                                           "{cw: [[-20, 3, -0.8]], ccw: [[21, 0, -0.3]], spin-cw: [[0, 0, 0.1]]}}\n";
  EXPECT_EQ(run_cli("calibrate --measured " + dir + "/sub/tape.yaml").exit_code, 0);
  std::ofstream(dir + "/short.yaml") << "return_errors: {placed_back: true, runs: {cw: [[1, 2]]}}\n";
  const CliRun short_run = run_cli("calibrate --measured " + dir + "/short.yaml");
  EXPECT_EQ(short_run.exit_code, 2);
  EXPECT_THAT(short_run.err, HasSubstr("return_errors.runs.cw[0]"));
  const CliRun spins = run_cli("calibrate --measured " + dir + "/tape.yaml goto-square");
  EXPECT_EQ(spins.exit_code, 2);  // goto-square's last segment is no goto
}

TEST(OmniBenchCliTest, RunWithTheSameSeedPrintsTheSameNumbers) {
  const CliRun a = run_cli("run table2-repeatability --seed 3 --json");
  const CliRun b = run_cli("run table2-repeatability --seed 3 --json");
  const CliRun c = run_cli("run table2-repeatability --seed 4 --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  EXPECT_EQ(nlohmann::json::parse(a.out)["seed"], 3);
}

// --robot-config takes a robot file as a scenario's robot: takes one: a path, or a shipped robot's
// name (the run on that robot's file, its numbers the same as by its path).
TEST(OmniBenchCliTest, RobotConfigTakesAShippedRobotsNameOrAPath) {
  const CliRun by_name = run_cli("run fig9-forward --json --robot-config paper");
  const CliRun by_path = run_cli("run fig9-forward --json --robot-config " + std::string(OMNI_SOURCE_DIR) + "/robots/paper.yaml");
  ASSERT_EQ(by_name.exit_code, 0) << by_name.err;
  ASSERT_EQ(by_path.exit_code, 0) << by_path.err;
  EXPECT_EQ(nlohmann::json::parse(by_name.out)["cases"], nlohmann::json::parse(by_path.out)["cases"]);
  const CliRun no_name = run_cli("run fig9-forward --robot-config nosuch");
  EXPECT_EQ(no_name.exit_code, 2);
  EXPECT_THAT(no_name.err, HasSubstr("--robot-config: 'nosuch': no such robot file, nor a shipped robot of that name"));
  const CliRun no_file = run_cli("run fig9-forward --robot-config ./nosuch.yaml");
  EXPECT_EQ(no_file.exit_code, 2);
  EXPECT_THAT(no_file.err, HasSubstr("--robot-config: './nosuch.yaml': no such robot file (looked for ./nosuch.yaml)"));
}

TEST(OmniBenchCliTest, RunRefusesAnUnknownScenarioOrABadFile) {
  const CliRun unknown = run_cli("run table9");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("no such scenario"));
  const std::string dir = fresh_dir("bad_scenario");
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/bad.yaml") << "name: bad\nsequence:\n  - {command: stop, until: {duration_s: -1}}\n";
  const CliRun bad = run_cli("run " + dir + "/bad.yaml");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("bad.yaml:3:"));
  EXPECT_THAT(bad.err, HasSubstr("sequence[0].until.duration_s"));
}

TEST(OmniBenchCliTest, PaperWritesTheReportAndCheckFollowsTheBands) {
  const std::string dir = fresh_dir("paper");
  const CliRun r = run_cli("paper --check --out " + dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;  // the default robot is within every band (the gate below)
  const nlohmann::json report = nlohmann::json::parse(slurp(dir + "/report.json"));
  EXPECT_GE(report["experiments"].size(), 30u);  // regression guard: observed 32 rows (2026-12-16)
  EXPECT_EQ(report["robot"]["name"], "paper");
  EXPECT_THAT(slurp(dir + "/report.md"), HasSubstr("| table2.mean_error_cm |"));
  // Fig. 9's and Fig. 10's notes carry their odometry budgets: all but a little of it geometry.
  for (const nlohmann::json& row : report["experiments"]) {
    const std::string id = row["id"];
    if (id == "fig9.drift_y_m" || id == "fig10.direction_deg") {
      EXPECT_THAT(row["note"].get<std::string>(), testing::ContainsRegex("geometry (99|100)\\.[0-9] %")) << id;
      EXPECT_THAT(row["note"].get<std::string>(), HasSubstr("omni-bench budget")) << id;
    }
  }
  std::ifstream telemetry(dir + "/table1-pi-tuning/0.1-0.3.ground/telemetry.csv");
  EXPECT_TRUE(telemetry.good());
  // The figures beside each run.
  std::ifstream png(dir + "/fig9-forward/trajectory.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

TEST(OmniBenchCliTest, PaperOnTheUsersRobotSaysSoAndCheckFailsWhereItMissesTheBands) {
  const std::string dir = fresh_dir("paper_mine");
  std::system(("mkdir -p '" + dir + "'").c_str());
  {
    // Wheels of 3 cm at 9 cm: the section 4.2 check gives phi2 = -sin(120 deg) 0.5 / 0.03 =
    // -14.43 rad/s, outside the paper's [-8.5, -8.48].
    std::ofstream f(dir + "/mine.yaml");
    f << "name: mine\ngeometry: {wheel_radius_m: 0.03, base_radius_m: 0.09}\n";
  }
  const CliRun r = run_cli("paper --check --no-plots --robot-config " + dir + "/mine.yaml --out " +
                           dir + "/out");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.out, HasSubstr("robot: mine (" + dir + "/mine.yaml)"));
  const nlohmann::json report = nlohmann::json::parse(slurp(dir + "/out/report.json"));
  EXPECT_EQ(report["robot"]["name"], "mine");
  for (const auto& row : report["experiments"]) {
    if (row["id"] == "sec42.phi2") {
      EXPECT_NEAR(row["omnibench"].get<double>(), -14.4338, 1e-3);
      EXPECT_FALSE(row["within"].get<bool>());
    }
  }
  EXPECT_THAT(slurp(dir + "/out/report.md"), HasSubstr("Robot: mine"));
  // Without --check the suite exits 0 whatever the bands say.
  EXPECT_EQ(run_cli("paper --no-plots --robot-config " + dir + "/mine.yaml").exit_code, 0);
  // check-kinematics on the same robot: phi2 = -14.43 rad/s.
  const CliRun k = run_cli("check-kinematics --json --robot-config " + dir + "/mine.yaml");
  ASSERT_EQ(k.exit_code, 0) << k.err;
  EXPECT_NEAR(nlohmann::json::parse(k.out)["wheel_speeds_rad_s"][1].get<double>(), -14.4338, 1e-3);
}

// The calibration gate for the default robot and seed (the "paper --check passes"): every
// banded row within its band, and --check says so with exit 0. A row that leaves its band fails
// here, and so does a row that loses its band (the count).
TEST(OmniBenchCliTest, PaperCheckPassesForTheDefaultRobot) {
  const std::string dir = fresh_dir("paper_gate");
  const CliRun r = run_cli("paper --check --no-plots --out " + dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(dir + "/report.json"));
  std::size_t banded = 0;
  for (const auto& row : report["experiments"]) {
    if (row["within"].is_null()) {
      continue;
    }
    ++banded;
    EXPECT_TRUE(row["within"].get<bool>())
        << row["id"] << ": " << row["omnibench"] << " against " << row["band"];
  }
  EXPECT_EQ(banded, 15u);  // sec42 x3, table1 x4, table2 x2, table3 x4, fig9, fig10
}

TEST(OmniBenchCliTest, PaperPutsTheUsersMeasurementsBesideItsOwn) {
  const std::string dir = fresh_dir("paper_measured");
  std::system(("mkdir -p '" + dir + "'").c_str());
  {
    std::ofstream f(dir + "/tape.yaml");
    f << "source: tape, lab floor\nseries:\n  table2.cycle_error_cm: [3.75, 3.5, 3.25, 4.5]\n";
  }
  const CliRun r = run_cli("paper --no-plots --measured " + dir + "/tape.yaml --out " + dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(slurp(dir + "/out/report.json"));
  bool seen = false;
  for (const auto& row : report["experiments"]) {
    if (row["id"] == "table2.mean_error_cm") {
      seen = true;
      EXPECT_DOUBLE_EQ(row["measured"].get<double>(), 3.75);  // (3.75 + 3.5 + 3.25 + 4.5) / 4
      EXPECT_TRUE(row["within"].get<bool>());                 // judged on the measurement
      EXPECT_GT(row["omnibench"].get<double>(), 0.0);
    } else if (row["id"] == "fig9.drift_y_m") {
      EXPECT_TRUE(row["measured"].is_null());
    }
  }
  EXPECT_TRUE(seen);
  EXPECT_THAT(slurp(dir + "/out/report.md"), HasSubstr("measured by hand"));
  EXPECT_THAT(r.out, HasSubstr("tape.yaml, compared against this robot"));
  EXPECT_THAT(slurp(dir + "/out/report.md"), HasSubstr("tape.yaml, compared against this robot"));
  // A bad file is refused before anything runs, naming file, line and key.
  {
    std::ofstream f(dir + "/bad.yaml");
    f << "values:\n  table9.speed: 1\n";
  }
  const CliRun bad = run_cli("paper --measured " + dir + "/bad.yaml --out " + dir + "/bad-out");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("bad.yaml:2:3: values.table9.speed: not a report id"));
  EXPECT_EQ(run_cli("paper --measured /nonexistent.yaml").exit_code, 2);
}

TEST(OmniBenchCliTest, AnalyzeOfARunFoldersTelemetryGivesItsMetrics) {
  const std::string dir = fresh_dir("analyze_csv");
  const CliRun live = run_cli("run fig9-forward --json --out " + dir);
  ASSERT_EQ(live.exit_code, 0) << live.err;
  const CliRun again = run_cli("analyze " + dir + "/telemetry.csv --scenario fig9-forward --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(live.out, again.out);  // bit for bit: the file holds every double exactly
  std::system(("rm -f '" + dir + "/robot.yaml'").c_str());
  const CliRun lost = run_cli("analyze " + dir + "/telemetry.csv --scenario fig9-forward");
  EXPECT_EQ(lost.exit_code, 2);
  EXPECT_THAT(lost.err, HasSubstr("no robot.yaml beside it"));
}

TEST(OmniBenchCliTest, AnalyzeFindsTheRunFoldersScenarioRobotAndSeed) {
  // A case of a scenario of several, run with another seed: its folder says all analyze needs.
  const std::string dir = fresh_dir("analyze_folder");
  const CliRun live = run_cli("run table1-pi-tuning --seed 5 --json --out " + dir);
  ASSERT_EQ(live.exit_code, 0) << live.err;
  const CliRun again = run_cli("analyze " + dir + "/0.1-0.3.ground/telemetry.csv --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const nlohmann::json a = nlohmann::json::parse(live.out);
  const nlohmann::json b = nlohmann::json::parse(again.out);
  EXPECT_EQ(b["seed"], 5);
  ASSERT_EQ(b["cases"].size(), 1u);
  for (const auto& c : a["cases"]) {
    if (c["name"] == "0.1-0.3.ground") {
      EXPECT_EQ(c["metrics"], b["cases"][0]["metrics"]);  // bit for bit
    }
  }
  // The scenario's several cases and no case folder: refused, saying what to give.
  std::system(("cp '" + dir + "/0.1-0.3.ground/telemetry.csv' '" + dir + "/telemetry.csv'").c_str());
  const CliRun top = run_cli("analyze " + dir + "/telemetry.csv");
  EXPECT_EQ(top.exit_code, 2);
  EXPECT_THAT(top.err, HasSubstr("give the telemetry.csv of a case folder"));
}

TEST(OmniBenchCliTest, ACaseNamedWithASlashHasAFolderOfItsOwnThatAnalyzeReads) {
  // Found by a new user: track-circle's case "0.3 m/s" wrote DIR/0.3 m/s/telemetry.csv, a folder
  // inside "0.3 m", which analyze could not read. Its folder is "0.3 m_s".
  const std::string dir = fresh_dir("slash_case");
  const CliRun live = run_cli("run track-circle --json --out " + dir);
  ASSERT_EQ(live.exit_code, 0) << live.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/0.3 m"));
  ASSERT_TRUE(std::filesystem::exists(dir + "/0.3 m_s camera/telemetry.csv"));
  const CliRun again = run_cli("analyze '" + dir + "/0.3 m_s camera/telemetry.csv' --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const nlohmann::json a = nlohmann::json::parse(live.out);
  const nlohmann::json b = nlohmann::json::parse(again.out);
  ASSERT_EQ(b["cases"].size(), 1u);
  EXPECT_EQ(b["cases"][0]["name"], "0.3 m/s camera");
  for (const auto& c : a["cases"]) {
    if (c["name"] == "0.3 m/s camera") {
      EXPECT_EQ(c["metrics"], b["cases"][0]["metrics"]);  // bit for bit
    }
  }
}

TEST(OmniBenchCliTest, AnalyzeOfARecordItCannotReplaySaysWhy) {
  // Found by a new user: the table showed INCOMPLETE and NaN; the reason was only in --json.
  const std::string dir = fresh_dir("analyze_onboard");
  ASSERT_EQ(run_cli("run goto-square --out " + dir).exit_code, 0);
  const CliRun r = run_cli("analyze " + dir + "/onboard/telemetry.csv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("case onboard incomplete: "));
  EXPECT_THAT(r.err, HasSubstr("a CSV recording cannot replay an onboard run"));
}

TEST(OmniBenchCliTest, FitRecoversARobotsHiddenValuesFromItsRunFolderAndWritesItsRobotFile) {
  const std::string dir = fresh_dir("fit");
  std::system(("mkdir -p '" + dir + "'").c_str());
  {
    std::ofstream f(dir + "/hidden.yaml");
    f << "name: hidden\nchassis: {yaw_inertia_kg_m2: 0.035}\nmotor: {coulomb_friction_nm: 0.03}\n"
         "tolerances: {motor_constant_scale: [1.07, 0.95, 1.0]}\n";
  }
  const std::string excitation = std::string(OMNI_SOURCE_DIR) + "/tests/fit/excitation.yaml";
  ASSERT_EQ(run_cli("run " + excitation + " --robot-config " + dir + "/hidden.yaml --out " + dir + "/rec").exit_code, 0);
  const std::string free = " --free tolerances.motor_constant_scale motor.coulomb_friction_nm chassis.yaw_inertia_kg_m2";
  const CliRun r = run_cli("fit --record " + dir + "/rec/telemetry.csv" + free + " --robot-config " +
                           std::string(OMNI_SOURCE_DIR) + "/robots/paper.yaml --out " + dir + "/fit");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("fit: evaluation 10, cost"));  // progress on stderr
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/fit/fit.json"));
  const std::map<std::string, double> want{{"tolerances.motor_constant_scale[1]", 1.07},
                                           {"tolerances.motor_constant_scale[2]", 0.95},
                                           {"motor.coulomb_friction_nm", 0.03},
                                           {"chassis.yaw_inertia_kg_m2", 0.035}};
  for (const auto& p : j["parameters"]) {
    const auto it = want.find(p["key"].get<std::string>());
    if (it != want.end()) {
      EXPECT_NEAR(p["value"].get<double>(), it->second, 0.02 * it->second) << it->first;
    }
    EXPECT_TRUE(p["identified"].get<bool>()) << p["key"];
  }
  EXPECT_LT(j["records"][0]["rms_after"].get<double>(), 0.2 * j["records"][0]["rms_before"].get<double>());
  // The fitted robot file reads back, its values the fit's, each commented.
  const std::string yaml = slurp(dir + "/fit/robot.yaml");
  EXPECT_THAT(yaml, HasSubstr("yaw_inertia_kg_m2: "));
  EXPECT_THAT(yaml, HasSubstr("# fitted 0.03"));
  const CliRun check = run_cli("run sec42-kinematics --robot-config " + dir + "/fit/robot.yaml");
  EXPECT_EQ(check.exit_code, 0) << check.err;
  // The record beside its replays for the figures: a row a tick (and the header), the replay at the
  // fitted values nearer the record than at the start.
  const std::string csv = slurp(dir + "/fit/replay-1.csv");
  EXPECT_EQ(csv.rfind("time_s,segment,w1_recorded_rad_s,w2_recorded_rad_s,w3_recorded_rad_s,w1_before_rad_s,", 0), 0u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            j["records"][0]["samples"].get<std::size_t>() / 6 + 2);
  // A fit cut short says so (a new user took its values for a finished fit).
  const CliRun short_fit = run_cli("fit --record " + dir + "/rec/telemetry.csv --free chassis.yaw_inertia_kg_m2 "
                                   "--max-evaluations 3");
  EXPECT_EQ(short_fit.exit_code, 0) << short_fit.err;
  EXPECT_THAT(short_fit.out, HasSubstr("not converged: the evaluation budget ran out"));
  // Bad input: exit 2, named. The record's own folder is no place for the fit (its robot.yaml is the
  // robot that ran; a new user overwrote it with --force).
  const CliRun into = run_cli("fit --record " + dir + "/rec/telemetry.csv --free chassis.mass_kg --out " + dir +
                              "/rec --force");
  EXPECT_EQ(into.exit_code, 2);
  EXPECT_THAT(into.err, HasSubstr("/rec: holds the record"));
  EXPECT_THAT(slurp(dir + "/rec/robot.yaml"), HasSubstr("name: hidden"));
  const CliRun neither = run_cli("fit --free chassis.mass_kg");
  EXPECT_EQ(neither.exit_code, 2);
  EXPECT_THAT(neither.err, HasSubstr("--record, --measured: give at least one record"));
  {
    std::ofstream f(dir + "/zero.yaml");
    f << "values: {table1.0.1-0.1.ground.overshoot_pct: 0}\n";
  }
  const CliRun zero = run_cli("fit --measured " + dir + "/zero.yaml --free chassis.mass_kg");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_THAT(zero.err, HasSubstr("zero.yaml: table1.0.1-0.1.ground.overshoot_pct is 0: give resolution."));
  const CliRun unknown = run_cli("fit --record " + dir + "/rec/telemetry.csv --free motor.flux");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("--free: 'motor.flux': no such robot-file key"));
  const CliRun wheel = run_cli("fit --record " + dir + "/rec/telemetry.csv --free chassis.mass_kg[2]");
  EXPECT_EQ(wheel.exit_code, 2);
  EXPECT_THAT(wheel.err, HasSubstr("has no per-wheel form"));
  {
    std::ofstream f(dir + "/fast.yaml");
    f << "name: fast\nfirmware: {period_s: 0.01}\n";
  }
  const CliRun other = run_cli("fit --record " + dir + "/rec/telemetry.csv --free chassis.mass_kg --robot-config " +
                               dir + "/fast.yaml");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_THAT(other.err, HasSubstr("its robot has firmware.period_s 0.015, the fit's robot 0.01"));
  std::system(("mkdir -p '" + dir + "/empty' && head -1 '" + dir + "/rec/telemetry.csv' > '" + dir +
               "/empty/telemetry.csv' && cp '" + dir + "/rec/scenario.yaml' '" + dir + "/rec/robot.yaml' '" + dir +
               "/empty/'").c_str());
  const CliRun empty = run_cli("fit --record " + dir + "/empty/telemetry.csv --free chassis.mass_kg");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_THAT(empty.err, HasSubstr("empty/telemetry.csv"));
}

TEST(OmniBenchCliTest, ARunFolderStandsAloneAndRerunsToTheSameMetrics) {
  // Found by a user: the folder's scenario.yaml kept the scenario's relative robot path, so
  // `run DIR/scenario.yaml` failed. It names the folder's robot.yaml and the seed that ran.
  const std::string dir = fresh_dir("rerun");
  const CliRun first = run_cli("run table2-repeatability --seed 4 --json --out " + dir);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string moved = dir + "-moved";
  std::system(("rm -rf '" + moved + "' && mv '" + dir + "' '" + moved + "'").c_str());
  const CliRun again = run_cli("run " + moved + "/scenario.yaml --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(first.out, again.out);  // bit for bit, from the moved folder alone
  const CliRun analysed = run_cli("analyze " + moved + "/telemetry.csv --json");
  ASSERT_EQ(analysed.exit_code, 0) << analysed.err;
  EXPECT_EQ(first.out, analysed.out);
}

TEST(OmniBenchCliTest, ARobotFileThatLeavesKeysOutSaysWhichCameFromTheDefaults) {
  // Found by a user: a 6 V robot without sim.battery_v ran at 12 V without a word.
  const std::string dir = fresh_dir("defaults");
  std::system(("mkdir -p '" + dir + "'").c_str());
  {
    std::ofstream f(dir + "/six.yaml");
    f << "name: six\nmotor: {torque_constant_nm_per_a: 0.27, resistance_ohm: 4}\n";
  }
  const CliRun r = run_cli("run fig9-forward --robot-config " + dir + "/six.yaml --out " + dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("defaults used for"));
  EXPECT_THAT(r.err, HasSubstr("sim"));
  EXPECT_THAT(slurp(dir + "/out/robot.yaml"), HasSubstr("battery_v: 12  # default"));
  // Every command that reads a robot says so: those that only read its geometry too.
  for (const std::string& command : std::vector<std::string>{"check-kinematics --vx 0.5", "sketch-config",
                                    "analyze " + dir + "/out/telemetry.csv"}) {
    SCOPED_TRACE(command);
    const CliRun other = run_cli(command + " --robot-config " + dir + "/six.yaml");
    ASSERT_EQ(other.exit_code, 0) << other.err;
    EXPECT_THAT(other.err, HasSubstr("defaults used for"));
  }
}

TEST(OmniBenchCliTest, AnInterruptedRunAnalysesAsInterruptedToTheSameMetrics) {
  // Found by a new-user trial: analyze of a run stopped with Ctrl-C said the robot stopped
  // sending telemetry (incomplete_cause lost), its metrics.json said interrupted.
  const std::string dir = fresh_dir("interrupted");
  std::system(("mkdir -p '" + dir + "'").c_str());
  {
    std::ofstream f(dir + "/long.yaml");
    f << "name: long\nrobot: paper\nsequence:\n  - {command: body_twist, values: [0, 0, 1], until: {duration_s: 36000}}\n";
  }
  const std::string run = std::string(OMNI_BENCH_EXE) + " run '" + dir + "/long.yaml' --out '" + dir + "/out'";
  // Ten hours of robot time: stopped long before its end, however fast the machine.
  const int status = std::system(("sh -c \"" + run + " >/dev/null 2>&1 & pid=\\$!; sleep 0.5; kill -INT \\$pid; "
                                  "wait \\$pid\"").c_str());
  ASSERT_NE(status, -1);
  const nlohmann::json recorded = nlohmann::json::parse(slurp(dir + "/out/metrics.json"));
  ASSERT_EQ(recorded["cases"][0]["incomplete_cause"], "interrupted") << recorded.dump();
  const CliRun analysed = run_cli("analyze " + dir + "/out/telemetry.csv --json");
  EXPECT_EQ(analysed.exit_code, 1) << analysed.err;
  EXPECT_THAT(analysed.err, HasSubstr("interrupted (Ctrl-C)"));
  EXPECT_EQ(nlohmann::json::parse(analysed.out), recorded);
}

TEST(OmniBenchCliTest, LongPerCycleSeriesPrintSummarised) {
  const std::string dir = fresh_dir("series");
  std::system(("mkdir -p '" + dir + "'").c_str());
  {
    std::ofstream f(dir + "/many.yaml");
    f << "name: many\ndescription: many cycles\nrobot: paper\ncycles: 20\nsequence:\n"
         "  - {command: body_twist, values: [0.3, 0, 0], until: {duration_s: 0.1}}\n"
         "metrics: {cycle_error: true}\n";
  }
  const CliRun r = run_cli("run " + dir + "/many.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("cycle_error.true.per_cycle_cm              20 values, mean "));
  const CliRun j = run_cli("run " + dir + "/many.yaml --json");
  EXPECT_EQ(nlohmann::json::parse(j.out)["cases"][0]["series"]["cycle_error.true.per_cycle_cm"].size(), 20u);
}

TEST(OmniBenchCliTest, PlotRefusesAFolderWithoutRuns) {
  const std::string dir = fresh_dir("empty_plot");
  std::system(("mkdir -p '" + dir + "'").c_str());
  const CliRun r = run_cli("plot " + dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("no telemetry.csv"));
  EXPECT_EQ(run_cli("plot /nonexistent/folder").exit_code, 2);
  // A sweep's folder: what to plot instead.
  const std::string sweep = fresh_dir("plot_sweep");
  ASSERT_EQ(run_cli("sweep fig9-forward --runs 2 --out " + sweep).exit_code, 0);
  const CliRun s = run_cli("plot " + sweep);
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_THAT(s.err, HasSubstr("a sweep's folder keeps a row per run, not its ticks: rerun one with --out"));
}

TEST(OmniBenchCliTest, SweepPrintsSummariesAndRefusesBadCounts) {
  const CliRun r = run_cli("sweep fig9-forward --runs 3 --jobs 2 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"], 3);
  EXPECT_EQ(j["runs_recorded"], 3);
  EXPECT_TRUE(j["finished"].get<bool>());
  bool found = false;
  for (const auto& s : j["summaries"]) {
    if (s["name"] == "default/drift.true.lateral_m") {
      found = true;
      EXPECT_EQ(s["count"], 3);
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(run_cli("sweep fig9-forward --runs 0").exit_code, 2);
  EXPECT_EQ(run_cli("sweep fig9-forward --jobs x").exit_code, 2);
}

TEST(OmniBenchCliTest, ASweepSaysHowToRerunARunAsItRanFromItsFolder) {
  // Found by a user: the robot file edited after the sweep, its rerun command gave other numbers.
  const std::string dir = fresh_dir("sweep_rerun");
  std::system(("mkdir -p '" + dir + "'").c_str());
  const auto write_robot = [&dir](const char* kp) {
    std::ofstream f(dir + "/mine.yaml");
    f << "name: mine\nfirmware: {kp: " << kp << "}\n";
  };
  write_robot("0.1");
  const CliRun r = run_cli("sweep fig9-forward --runs 2 --robot-config " + dir + "/mine.yaml --out " + dir + "/sweep");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("or as it ran, from the folder's copies: omni-bench run " + dir +
                               "/sweep/scenario.yaml --seed SEED"));
  const nlohmann::json sweep = nlohmann::json::parse(slurp(dir + "/sweep/sweep.json"));
  double max = 0.0;
  std::uint64_t seed = 0;
  for (const auto& s : sweep["summaries"]) {
    if (s["name"] == "default/drift.true.lateral_m") {
      max = s["max"].get<double>();
      seed = s["max_run"]["seed"].get<std::uint64_t>();
    }
  }
  ASSERT_NE(seed, 0u);
  write_robot("0.2");  // the file as it is now is not the robot that ran
  const auto drift = [](const CliRun& run) {
    return nlohmann::json::parse(run.out)["cases"][0]["metrics"]["drift.true.lateral_m"].get<double>();
  };
  const CliRun as_ran = run_cli("run " + dir + "/sweep/scenario.yaml --seed " + std::to_string(seed) + " --json");
  ASSERT_EQ(as_ran.exit_code, 0) << as_ran.err;
  EXPECT_EQ(drift(as_ran), max);
  const CliRun as_now = run_cli("run fig9-forward --robot-config " + dir + "/mine.yaml --seed " + std::to_string(seed) +
                                " --json");
  ASSERT_EQ(as_now.exit_code, 0) << as_now.err;
  EXPECT_NE(drift(as_now), max);
}

}  // namespace
