// What a run writes: telemetry.csv as the run goes or at its end (the same text), never half a file
// under its name; metrics.json with the reasons of what is not a number.

#include "omni/bench/run_output.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "omni/bench/csv_replay.hpp"
#include "omni/core/checks.hpp"
#include "omni/link/sim_link.hpp"

namespace omni::bench {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// A fresh folder of this test's own.
fs::path fresh_dir() {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) / "run_output_test" / test->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Scenario short_run(const std::string& leg_name = "leg") {
  Scenario s;
  s.name = "t";
  Segment leg;
  leg.name = leg_name;
  leg.command = CommandKind::kBodyTwist;
  leg.values = {0.4, 0.1, 0.0};
  leg.until.value = 0.45;
  Segment pause;
  pause.name = "pause";
  pause.until.value = 0.15;
  s.sequence = {leg, pause};
  return s;
}

LinkFactory sim() {
  return [](const Case&, std::uint64_t seed) {
    plant::RobotConfig c;
    c.sim.seed = seed;
    return std::unique_ptr<link::RobotLink>(new link::SimLink(c));
  };
}

// Runs the scenario with its ticks kept and streamed into path.
ScenarioResult run_streaming(const Scenario& s, TelemetryCsvWriter& writer,
                             const std::atomic<bool>* cancel = nullptr) {
  ScenarioOptions options;
  options.cancel = cancel;
  options.tick_callback_for = [&writer](const Case&) { return writer.callback(); };
  return run_scenario(s, sim(), 1, options);
}

TEST(TelemetryCsvWriterTest, TheStreamedFileIsTelemetryCsvOfTheKeptRun) {
  const fs::path path = fresh_dir() / "telemetry.csv";
  TelemetryCsvWriter dut(path);
  const ScenarioResult r = run_streaming(short_run(), dut);
  dut.finish();
  EXPECT_EQ(dut.rows(), 41u);  // 30 + 10 ticks, and the one before them
  EXPECT_EQ(slurp(path), telemetry_csv(r.cases[0].run));
}

TEST(TelemetryCsvWriterTest, NothingIsUnderTheFinalNameUntilFinish) {
  const fs::path path = fresh_dir() / "telemetry.csv";
  TelemetryCsvWriter dut(path);
  int ticks = 0;
  int seen_final = 0;
  ScenarioOptions options;
  options.tick_callback_for = [&](const Case&) {
    return [&](const CaseRun& run, const TickRecord& tick) {
      dut.write(run, tick);
      ++ticks;
      seen_final += fs::exists(path) ? 1 : 0;
    };
  };
  (void)run_scenario(short_run(), sim(), 1, options);
  EXPECT_EQ(ticks, 41);
  EXPECT_EQ(seen_final, 0);
  EXPECT_TRUE(fs::exists(path.string() + ".tmp"));
  dut.finish();
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
}

TEST(TelemetryCsvWriterTest, AWriterNeverFinishedLeavesNoFile) {
  const fs::path path = fresh_dir() / "telemetry.csv";
  {
    TelemetryCsvWriter dut(path);
    (void)run_streaming(short_run(), dut);
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
}

TEST(TelemetryCsvWriterTest, AnInterruptedRunsFileHoldsTheTicksThatRanAndReplays) {
  const fs::path path = fresh_dir() / "telemetry.csv";
  TelemetryCsvWriter dut(path);
  std::atomic<bool> cancel{false};
  ScenarioOptions options;
  options.cancel = &cancel;
  options.tick_callback_for = [&](const Case&) {
    return [&](const CaseRun& run, const TickRecord& tick) {
      dut.write(run, tick);
      cancel = tick.tick >= 12;
    };
  };
  const ScenarioResult r = run_scenario(short_run(), sim(), 1, options);
  dut.finish();
  ASSERT_FALSE(r.complete());
  const CsvReplayLink replay(slurp(path), "telemetry.csv", link::robot_info(plant::RobotConfig{}));
  EXPECT_EQ(replay.size(), 13u);  // ticks 0..12
  EXPECT_EQ(slurp(path), telemetry_csv(r.cases[0].run));
}

TEST(TelemetryCsvWriterTest, ARunWithNoTicksGivesTheHeaderAlone) {
  const fs::path path = fresh_dir() / "telemetry.csv";
  TelemetryCsvWriter dut(path);
  dut.finish();
  const std::string csv = slurp(path);
  EXPECT_EQ(csv, telemetry_csv(CaseRun{}));
  EXPECT_THAT(csv, StartsWith("time_s,cycle,segment,"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1);
}

TEST(TelemetryCsvWriterTest, AFolderThatCannotBeWrittenIsNamed) {
  const fs::path path = fresh_dir() / "no-such-folder" / "telemetry.csv";
  try {
    TelemetryCsvWriter dut(path);
    ADD_FAILURE() << "opened " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), StartsWith(path.string() + ": cannot open"));
  }
}

// A command's --out folder that it made goes again, with what it wrote, unless kept; one that was
// there before stays, whatever the command wrote.
TEST(OutFolderTest, AFolderTheCommandMadeGoesAgainUnlessKept) {
  const fs::path base = fresh_dir();
  {
    OutFolder out(base / "failed", false, "--out");
    ASSERT_TRUE(fs::is_directory(base / "failed"));
    write_file_atomic(base / "failed" / "sweep.json", "{}\n");
  }
  EXPECT_FALSE(fs::exists(base / "failed"));
  {
    OutFolder out(base / "kept", false, "--out");
    write_file_atomic(base / "kept" / "sweep.json", "{}\n");
    out.keep();
  }
  EXPECT_TRUE(fs::exists(base / "kept" / "sweep.json"));
  fs::create_directories(base / "there");
  {
    OutFolder out(base / "there", false, "--out");
    write_file_atomic(base / "there" / "sweep.json", "{}\n");
  }
  EXPECT_TRUE(fs::exists(base / "there" / "sweep.json"));
  // Refused (an earlier run's folder without force): nothing made, nothing taken away.
  write_file_atomic(base / "kept" / "metrics.json", "{}\n");
  EXPECT_THROW(OutFolder(base / "kept", false, "--out"), std::invalid_argument);
  EXPECT_TRUE(fs::exists(base / "kept" / "metrics.json"));
}

TEST(TelemetryCsvTest, TheAddedColumnsComeAfterTheOldOnesInTheirOrder) {
  const std::string old_header =
      "time_s,cycle,segment,counts_1,counts_2,counts_3,measured_1_rad_s,measured_2_rad_s,"
      "measured_3_rad_s,setpoint_1_rad_s,setpoint_2_rad_s,setpoint_3_rad_s,pwm_1,pwm_2,pwm_3,"
      "battery_v,watchdog,odom_x_m,odom_y_m,odom_theta_rad,true_x_m,true_y_m,true_theta_rad,"
      "true_vx_mps,true_vy_mps,true_omega_rad_s,true_wheel_1_rad_s,true_wheel_2_rad_s,"
      "true_wheel_3_rad_s,energy_j";
  const ScenarioResult r = run_scenario(short_run(), sim(), 1);
  const std::string csv = telemetry_csv(r.cases[0].run);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            old_header +
                ",segment_name,commands_clamped,commands_rejected,true_slip_1_m_s,true_slip_2_m_s,"
                "true_slip_3_m_s,true_current_1_a,true_current_2_a,true_current_3_a,"
                "true_voltage_1_v,true_voltage_2_v,true_voltage_3_v,true_contact,"
                "true_contact_impulse_n_s,ref_x_m,ref_y_m,ref_theta_rad,est_x_m,est_y_m,est_theta_rad,"
                "target_x_m,target_y_m");
  EXPECT_EQ(telemetry_csv_columns(true).size(), 52u);   // the 30 + 22 names above
  EXPECT_EQ(telemetry_csv_columns(false).size(), 31u);  // less the 20 true_* and energy_j
  // The leg's 30th tick: a moving wheel draws current from a voltage.
  const TickRecord& t = r.cases[0].run.ticks[30];
  EXPECT_NE(t.truth->current_a[1], 0.0);
  EXPECT_THAT(csv, HasSubstr("," + format_value(t.truth->current_a[1]) + ","));
  EXPECT_THAT(csv, HasSubstr(",leg,0,0,"));
}

TEST(TelemetryCsvTest, ASegmentNameWithACommaOrAQuoteIsQuoted) {
  const ScenarioResult r = run_scenario(short_run("leg \"a\", fast"), sim(), 1);
  const std::string csv = telemetry_csv(r.cases[0].run);
  EXPECT_THAT(csv, HasSubstr(",\"leg \"\"a\"\", fast\",0,0,"));
  const CsvReplayLink replay(csv, "t.csv", link::robot_info(plant::RobotConfig{}));
  EXPECT_EQ(replay.size(), r.cases[0].run.ticks.size());
}

TEST(TelemetryCsvTest, ATickWithoutItsGroundTruthLeavesItsTrueFieldsEmpty) {
  CaseRun run;
  run.sequence = {Segment{}};
  TickRecord first;
  first.truth = link::TruthSample{};
  TickRecord late = first;
  late.tick = 1;
  late.t_s = 0.015;
  late.truth.reset();
  run.ticks = {first, late};
  const std::string csv = telemetry_csv(run);
  const std::string last_row = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_EQ(last_row,
            "0.015000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,,,,,,,,,,,,0,0,,,,,,,,,,,"
            ",,,,,,,,\n");  // and the eight motion columns, empty: no motion segment
  CsvReplayLink dut(csv, "t.csv", link::robot_info(plant::RobotConfig{}));
  link::TickSample t;
  ASSERT_EQ(dut.next(t), link::LinkStatus::kOk);
  EXPECT_TRUE(t.truth.has_value());
  ASSERT_EQ(dut.next(t), link::LinkStatus::kOk);
  EXPECT_FALSE(t.truth.has_value());
}

TEST(MetricsJsonTest, AnIncompleteRunSaysWhyAndWhyEachMissingNumberIsMissing) {
  std::atomic<bool> cancel{true};
  const ScenarioResult r = run_scenario(short_run(), sim(), 1, {}, &cancel);
  const nlohmann::json j = nlohmann::json::parse(metrics_json(r));
  const nlohmann::json& c = j["cases"][0];
  EXPECT_EQ(c["complete"], false);
  EXPECT_EQ(c["incomplete_cause"], "interrupted");
  EXPECT_EQ(c["incomplete_reason"], "interrupted (Ctrl-C)");
  EXPECT_TRUE(c["metrics"]["energy_j"].is_null());
  EXPECT_EQ(c["reasons"]["energy_j"],
            "the run has no tick after its first");
  const nlohmann::json complete = nlohmann::json::parse(metrics_json(run_scenario(short_run(), sim(), 1)));
  EXPECT_TRUE(complete["cases"][0]["reasons"].empty());
  EXPECT_FALSE(complete["cases"][0].contains("incomplete_cause"));
}

TEST(MetricsJsonTest, ACaseWithMotionSegmentsNamesWhoTrackedThemAndOnWhatPose) {
  ScenarioResult r;
  r.scenario.name = "m";
  r.scenario.pose_source = PoseSource::kCamera;
  Segment go;
  go.command = CommandKind::kGoto;
  r.scenario.sequence = {go};
  r.scenario.cases = {Case{"eyes", {}, {}, {}}, Case{"onboard", {}, {}, {}}};
  r.scenario.cases[1].overrides.tracker = Tracker::kRobot;
  r.scenario.cases[1].overrides.pose_source = PoseSource::kOdometry;
  r.cases.resize(2);
  r.cases[0].run.case_name = "eyes";
  r.cases[1].run.case_name = "onboard";
  const nlohmann::json j = nlohmann::json::parse(metrics_json(r));
  EXPECT_EQ(j["cases"][0]["tracker"], "bench");
  EXPECT_EQ(j["cases"][0]["pose_source"], "camera");
  EXPECT_EQ(j["cases"][1]["tracker"], "robot");
  EXPECT_EQ(j["cases"][1]["pose_source"], "odometry");
  // No motion segment: nothing tracked, nothing said.
  const nlohmann::json plain = nlohmann::json::parse(metrics_json(run_scenario(short_run(), sim(), 1)));
  EXPECT_FALSE(plain["cases"][0].contains("tracker"));
}

}  // namespace
}  // namespace omni::bench
