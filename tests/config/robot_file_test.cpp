#include "omni/config/robot_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/constants.hpp"
#include "../support/refusal.hpp"

#include "omni/plant/controllers.hpp"
#include "value_lines.hpp"

namespace omni::config {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

using omni::testing::kExactTol;

std::string robot_refusal(const std::string& yaml) {
  return omni::testing::refusal_of(
      [](const std::string& text) { (void)parse_robot_config(text, "bad.yaml"); }, yaml);
}

// Found by fuzz_robot_file: a name holding a carriage return was written raw, and read back as a
// line break (the written file was refused). Such a name is written in double quotes.
TEST(RobotFileTest, ANameWithAControlCharacterReadsBackAsItself) {
  // "me:\r" is written raw by yaml-cpp and does not parse back at all (also fuzz_robot_file).
  for (const std::string name : {"\r", "a\rb", "tab\there", "plain", "me:\r", "a: b", "- x"}) {
    plant::RobotConfig c;
    c.name = name;
    const std::string text = to_yaml(c);
    const plant::RobotConfig back = parse_robot_config(text, "back.yaml");
    EXPECT_EQ(back.name, name) << text.substr(0, 40);
    EXPECT_EQ(to_yaml(back), text);
  }
  EXPECT_NE(to_yaml(parse_robot_config("name: plain\n", "p.yaml")).find("name: plain\n"), std::string::npos);
}

TEST(RobotFileTest, EmptyFileGivesTheDefaults) {
  const plant::RobotConfig c = parse_robot_config("", "empty.yaml");
  EXPECT_EQ(c.geometry.wheel_radius_m, 0.051);
  EXPECT_EQ(c.firmware.period_s, 0.015);
  EXPECT_EQ(c.counts_per_rev(), 550.0);  // 11 pulses x 50
}

TEST(RobotFileTest, TheBuiltInDefaultsAreNotARobotNamedPaper) {
  EXPECT_EQ(plant::RobotConfig{}.name, "built-in defaults");
  EXPECT_EQ(parse_robot_config("", "robots/mine.yaml").name, "mine");  // named after its file
  EXPECT_EQ(parse_robot_config("name: bot 2\n", "robots/mine.yaml").name, "bot 2");
}

TEST(RobotFileTest, RecordsWhichKeysCameFromTheDefaults) {
  // A 6 V robot that forgot nothing but the motor and sim.physics_dt_s... and everything else.
  const RobotFile dut = parse_robot_file(
      "sim: {battery_v: 6, lifted: true, seed: 3, start_pose: {x_m: 1}}\n"
      "arena: {boxes: [{x_m: 2}]}\n",
      "mine.yaml");
  const auto& keys = dut.defaulted_keys;
  const auto has = [&keys](const char* k) {
    return std::find(keys.begin(), keys.end(), k) != keys.end();
  };
  EXPECT_TRUE(has("motor.resistance_ohm"));
  EXPECT_TRUE(has("sim.physics_dt_s"));
  EXPECT_TRUE(has("sim.start_pose.theta_deg"));
  EXPECT_TRUE(has("arena.circles"));
  EXPECT_TRUE(has("arena.boxes[0].half_width_m"));
  EXPECT_FALSE(has("sim.battery_v"));
  EXPECT_FALSE(has("sim.start_pose.x_m"));
  EXPECT_FALSE(has("arena.boxes"));
  EXPECT_EQ(dut.config.sim.battery_v, 6.0);
  EXPECT_EQ(defaults_line(dut),
            "robot mine.yaml: defaults used for geometry (all keys), chassis (all keys), motor (all "
            "keys), traction (all keys), encoder (all keys), firmware (all keys), tolerances (all "
            "keys), motion (all keys), sim.physics_dt_s, sim.start_pose.y_m, sim.start_pose.theta_deg, "
            "arena.boxes[0].y_m, arena.boxes[0].half_width_m, arena.boxes[0].half_height_m, "
            "arena.boxes[0].angle_deg, arena.circles");
}

TEST(RobotFileTest, TheShippedPaperRobotGivesEveryKey) {
  const RobotFile dut = load_robot_file(OMNI_SOURCE_DIR "/robots/paper.yaml");
  EXPECT_THAT(dut.defaulted_keys, ::testing::IsEmpty());
  EXPECT_EQ(defaults_line(dut), "");
  EXPECT_EQ(to_yaml(dut).find("# default"), std::string::npos);
}

TEST(RobotFileTest, NoFileMeansEveryKeyIsADefault) {
  const RobotFile dut = load_robot_file_or_default("");
  EXPECT_EQ(dut.config.name, "built-in defaults");
  EXPECT_EQ(defaults_line(dut), "robot: built-in defaults (no robot file)");
  EXPECT_THAT(defaults_used(dut), ::testing::Contains("sim (all keys)"));
}

TEST(RobotFileTest, TheWrittenFileMarksEveryDefaultAndReadsBackTheSame) {
  RobotFile dut = parse_robot_file(
      "sim: {battery_v: 6, start_pose: {x_m: 1}}\narena: {boxes: [{x_m: 2}]}\n", "mine.yaml");
  dut.config.sim.seed = 7;  // set after reading (a run's seed): no longer the default's
  const std::string text = to_yaml(dut);
  EXPECT_THAT(text, HasSubstr("\n  battery_v: 6\n"));
  EXPECT_THAT(text, HasSubstr("\n  physics_dt_s: 0.001  # default\n"));
  EXPECT_THAT(text, HasSubstr("\n  seed: 7\n"));
  EXPECT_THAT(text, HasSubstr("\n  resistance_ohm: 8  # default\n"));
  EXPECT_THAT(text, HasSubstr("start_pose: {x_m: 1, y_m: 0, theta_deg: 0}  # default: y_m, theta_deg\n"));
  EXPECT_THAT(text, HasSubstr("    - {x_m: 2, y_m: 0, half_width_m: 0.5, half_height_m: 0.05, "
                              "angle_deg: 0}  # default: y_m, half_width_m, half_height_m, angle_deg\n"));
  EXPECT_THAT(text, HasSubstr("  circles: []  # default\n"));
  EXPECT_EQ(to_yaml(parse_robot_config(text, "again.yaml")), to_yaml(dut.config));
}

TEST(RobotFileTest, CountsPerRevCanBeGivenAsTheDatasheetStatesThem) {
  const RobotFile dut = parse_robot_file("encoder: {counts_per_rev: 1440}\n", "mine.yaml");
  EXPECT_EQ(dut.config.counts_per_rev(), 1440.0);  // not 11 x 50
  const std::string text = to_yaml(dut);
  EXPECT_THAT(text, HasSubstr("\n  counts_per_rev: 1440\n"));
  EXPECT_EQ(text.find("pulses_per_motor_rev"), std::string::npos);  // it replaces them
  EXPECT_EQ(text.find("quadrature"), std::string::npos);
  const plant::RobotConfig back = parse_robot_config(text, "robot.yaml");
  EXPECT_EQ(back.counts_per_rev(), 1440.0);
  EXPECT_EQ(to_yaml(back), to_yaml(dut.config));
  EXPECT_THAT(defaults_line(dut), Not(HasSubstr("pulses_per_motor_rev")));
}

TEST(RobotFileTest, RefusesCountsPerRevBesidePulsesOrQuadrature) {
  EXPECT_THAT(robot_refusal("encoder:\n  counts_per_rev: 1440\n  pulses_per_motor_rev: 12\n"),
              AllOf(StartsWith("bad.yaml:3:3: encoder.pulses_per_motor_rev: give "
                               "encoder.counts_per_rev or pulses_per_motor_rev, not both"),
                    HasSubstr("keep counts_per_rev")));
  EXPECT_THAT(robot_refusal("encoder: {quadrature: true, counts_per_rev: 1440}\n"),
              StartsWith("bad.yaml:1:11: encoder.quadrature: give encoder.counts_per_rev or "
                         "quadrature, not both"));
  EXPECT_THAT(robot_refusal("encoder: {counts_per_rev: 0.5}\n"),
              StartsWith("bad.yaml:1:27: encoder.counts_per_rev: encoder.counts_per_rev = 0.5: "
                         "must be in [1, 1e+07] counts"));
}

constexpr const char* kDatasheetMotor =
    "motor:\n"
    "  rated_voltage_v: 12\n"
    "  no_load_speed_rad_s: 20.4\n"
    "  stall_current_a: 1.5\n";

TEST(RobotFileTest, AMotorCanBeGivenByItsDatasheet) {
  const RobotFile dut = parse_robot_file(kDatasheetMotor, "mine.yaml");
  EXPECT_DOUBLE_EQ(dut.config.motor.torque_constant_nm_per_a, 12.0 / 20.4);
  EXPECT_DOUBLE_EQ(dut.config.motor.resistance_ohm, 8.0);
  ASSERT_TRUE(dut.motor_datasheet.has_value());
  const std::string text = to_yaml(dut);
  EXPECT_THAT(text, HasSubstr("torque_constant_nm_per_a: 0.5882352941176471  # from the datasheet: "
                              "12 V / 20.4 rad/s no-load\n"));
  EXPECT_THAT(text, HasSubstr("resistance_ohm: 8  # from the datasheet: 12 V / 1.5 A stall\n"));
  EXPECT_EQ(text.find("rated_voltage_v"), std::string::npos);  // K and R as resolved
  EXPECT_EQ(to_yaml(parse_robot_config(text, "robot.yaml")), to_yaml(dut.config));
  EXPECT_THAT(defaults_line(dut), Not(HasSubstr("torque_constant")));
  EXPECT_THAT(defaults_line(dut), HasSubstr("motor.gear_ratio"));
}

TEST(RobotFileTest, RefusesADatasheetMixedWithKAndROrIncomplete) {
  EXPECT_THAT(robot_refusal(std::string(kDatasheetMotor) + "  resistance_ohm: 8\n"),
              StartsWith("bad.yaml:5:3: motor.resistance_ohm: give resistance_ohm or the datasheet "
                         "numbers (here motor.rated_voltage_v), not both"));
  EXPECT_THAT(robot_refusal("motor:\n  rated_voltage_v: 12\n  stall_torque_nm: 0.5\n"),
              StartsWith("bad.yaml:2:3: motor: the datasheet numbers need rated_voltage_v, "
                         "no_load_speed_rad_s and one of stall_current_a or stall_torque_nm; "
                         "missing: no_load_speed_rad_s"));
  EXPECT_THAT(robot_refusal(std::string(kDatasheetMotor) + "  stall_torque_nm: 0.5\n"),
              StartsWith("bad.yaml:5:20: motor.stall_torque_nm: give stall_current_a or "
                         "stall_torque_nm, not both"));
  EXPECT_THAT(robot_refusal("motor: {rated_voltage_v: 12, no_load_speed_rad_s: 0.1, stall_current_a: 1}\n"),
              StartsWith("bad.yaml:1:51: motor.no_load_speed_rad_s: motor.torque_constant_nm_per_a = "
                         "120: must be in (0, 100] N m/A (derived from the datasheet numbers)"));
  EXPECT_THAT(robot_refusal("motor: {rated_voltage_v: -12, no_load_speed_rad_s: 20, stall_current_a: 1}\n"),
              StartsWith("bad.yaml:1:26: motor.rated_voltage_v: motor.rated_voltage_v = -12: must be "
                         "in (0, 50] V"));
}

TEST(RobotFileTest, ShippedPaperRobotLoads) {
  const plant::RobotConfig c = load_robot_config(OMNI_SOURCE_DIR "/robots/paper.yaml");
  EXPECT_EQ(c.name, "paper");
  EXPECT_EQ(c.motor.resistance_ohm, 8.0);
  EXPECT_EQ(c.tolerances.wheel_radius_scale[1], 1.013);
  EXPECT_EQ(c.tolerances.motor_constant_scale[2], 0.986);
  EXPECT_EQ(c.geometry.wheel_angles_rad[1], plant::RobotConfig{}.geometry.wheel_angles_rad[1]);
  EXPECT_FALSE(c.sim.lifted);
}

TEST(RobotFileTest, ReadsNestedValuesWithUnitsConverted) {
  const plant::RobotConfig c = parse_robot_config(R"(
geometry: {wheel_angles_deg: [90, 210, 330]}
tolerances: {mount_offset_deg: [0, 1, 0]}
sim: {seed: 18446744073709551615, start_pose: {x_m: 1, y_m: 2, theta_deg: 90}, lifted: yes}
arena:
  boxes: [{x_m: 3, y_m: 0, half_width_m: 0.05, half_height_m: 2, angle_deg: 0}]
  circles: [{x_m: -1, y_m: 1, radius_m: 0.2}]
)",
                                                  "ok.yaml");
  EXPECT_NEAR(c.geometry.wheel_angles_rad[0], std::numbers::pi / 2.0, kExactTol);
  EXPECT_NEAR(c.tolerances.mount_offset_rad[1], std::numbers::pi / 180.0, kExactTol);
  EXPECT_EQ(c.sim.seed, 18446744073709551615ULL);
  EXPECT_NEAR(c.sim.start_pose.theta, std::numbers::pi / 2.0, kExactTol);
  EXPECT_TRUE(c.sim.lifted);
  ASSERT_EQ(c.arena.boxes.size(), 1u);
  EXPECT_EQ(c.arena.boxes[0].half_height_m, 2.0);
  ASSERT_EQ(c.arena.circles.size(), 1u);
  EXPECT_EQ(c.arena.circles[0].radius_m, 0.2);
}

TEST(RobotFileTest, WrittenFileReadsBackTheSameValues) {
  plant::RobotConfig c = load_robot_config(OMNI_SOURCE_DIR "/robots/paper.yaml");
  c.tolerances.mount_offset_rad = {0.0, 0.0123, -0.004};
  c.sim.start_pose = {1.5, -2.25, 0.75};
  c.arena.boxes.push_back({2.0, 0.0, 0.05, 1.0, 0.3});
  c.arena.circles.push_back({-1.0, 0.5, 0.1});
  c.encoder.quadrature = true;
  const plant::RobotConfig back = parse_robot_config(to_yaml(c), "written.yaml");
  EXPECT_EQ(to_yaml(back), to_yaml(c));
  EXPECT_EQ(back.motor.viscous_friction_nm_s, c.motor.viscous_friction_nm_s);
  EXPECT_EQ(back.geometry.wheel_angles_rad, c.geometry.wheel_angles_rad);  // 120 deg is 120 deg
  EXPECT_NEAR(back.tolerances.mount_offset_rad[1], 0.0123, 1e-15);
  EXPECT_NEAR(back.sim.start_pose.theta, 0.75, 1e-15);
  EXPECT_TRUE(back.encoder.quadrature);
  EXPECT_EQ(back.arena.boxes.size(), 1u);
}

// A calibration's per-wheel radii: what the firmware believes, wheel by wheel; the true instance is
// them times the tolerances. Read, written back, refused out of range or short.
TEST(RobotFileTest, PerWheelRadiiAreReadWrittenBackAndTheInstanceScalesThem) {
  const plant::RobotConfig c = parse_robot_config(
      "geometry: {wheel_radii_m: [0.051, 0.0517, 0.0503]}\ntolerances: {wheel_radius_scale: [1, 1.01, 1]}\n",
      "cal.yaml");
  ASSERT_TRUE(c.geometry.wheel_radii_m.has_value());
  EXPECT_EQ(c.geometry.radius_of(1), 0.0517);
  EXPECT_EQ(c.geometry.radius_of(2), 0.0503);
  const plant::RobotConfig back = parse_robot_config(to_yaml(c), "written.yaml");
  EXPECT_EQ(back.geometry.wheel_radii_m, c.geometry.wheel_radii_m);
  EXPECT_EQ(to_yaml(back), to_yaml(c));
  const plant::RobotInstance instance = plant::resolve_instance(c);
  EXPECT_DOUBLE_EQ(instance.geometry.radius_of(1), 0.0517 * 1.01);
  EXPECT_DOUBLE_EQ(instance.geometry.radius_of(2), 0.0503);
  // Without the key the nominal radius stands for every wheel, and nothing is written.
  const plant::RobotConfig plain = parse_robot_config("geometry: {wheel_radius_m: 0.05}\n", "plain.yaml");
  EXPECT_FALSE(plain.geometry.wheel_radii_m.has_value());
  EXPECT_EQ(to_yaml(plain).find("wheel_radii_m"), std::string::npos);
  EXPECT_THAT(robot_refusal("geometry: {wheel_radii_m: [0.05, 0.05]}\n"),
              HasSubstr("geometry.wheel_radii_m: expected a list of 3 numbers"));
  EXPECT_THAT(robot_refusal("geometry: {wheel_radii_m: [0.05, 0.05, 1.5]}\n"),
              AllOf(HasSubstr("geometry.wheel_radii_m[2]"), HasSubstr("must be in (0, 1]")));
}

TEST(RobotFileTest, RefusesUnknownKeysNamingWhereAndWhatIsAllowed) {
  EXPECT_THAT(robot_refusal("motor:\n  resistanse_ohm: 8\n"),
              AllOf(StartsWith("bad.yaml:2:3: motor.resistanse_ohm: unknown key"),
                    HasSubstr("resistance_ohm")));
  EXPECT_THAT(robot_refusal("wheels: 3\n"), StartsWith("bad.yaml:1:1: wheels: unknown key"));
}

TEST(RobotFileTest, RefusesWrongTypes) {
  EXPECT_THAT(robot_refusal("motor:\n  resistance_ohm: eight\n"),
              StartsWith("bad.yaml:2:19: motor.resistance_ohm: expected a number, got 'eight'"));
  EXPECT_THAT(robot_refusal("encoder: {pulses_per_motor_rev: 11.5}\n"),
              HasSubstr("encoder.pulses_per_motor_rev: expected a whole number"));
  EXPECT_THAT(robot_refusal("sim: {lifted: maybe}\n"), HasSubstr("sim.lifted: expected true or false"));
  EXPECT_THAT(robot_refusal("sim: {seed: -3}\n"), HasSubstr("sim.seed: expected a whole number"));
  EXPECT_THAT(robot_refusal("geometry: {wheel_angles_deg: [0, 120]}\n"),
              HasSubstr("geometry.wheel_angles_deg: expected a list of 3 numbers"));
  EXPECT_THAT(robot_refusal("motor: 3\n"), HasSubstr("motor: expected a map of keys"));
  EXPECT_THAT(robot_refusal("motor: {zero_pwm: float}\n"),
              StartsWith("bad.yaml:1:19: motor.zero_pwm: 'float': allowed brake, coast"));
  EXPECT_EQ(parse_robot_config("motor: {zero_pwm: coast}\n", "ok.yaml").motor.zero_pwm,
            plant::ZeroPwm::kCoast);
}

TEST(RobotFileTest, RefusesOutOfRangeAndNanWithLineAndRange) {
  EXPECT_THAT(robot_refusal("\nmotor:\n  resistance_ohm: -8\n"),
              StartsWith("bad.yaml:3:19: motor.resistance_ohm: motor.resistance_ohm = -8: must be "
                         "in (0, 1000] ohm"));
  EXPECT_THAT(robot_refusal("traction: {mu: .nan}\n"),
              AllOf(HasSubstr("bad.yaml:1:16: traction.mu"), HasSubstr("= nan: must be in (0, 2]")));
  EXPECT_THAT(robot_refusal("tolerances: {wheel_radius_scale: [1, 1, 2]}\n"),
              AllOf(HasSubstr("bad.yaml:1:41: tolerances.wheel_radius_scale[2]"),
                    HasSubstr("must be in [0.8, 1.2]")));
  EXPECT_THAT(robot_refusal("geometry: {wheel_angles_deg: [0, 120, 120]}\n"),
              AllOf(HasSubstr("bad.yaml:1:39: geometry.wheel_angles_deg[2]: geometry.wheel_angles_deg[2] = 120 deg"),
                    HasSubstr("at least 1 deg")));
}

TEST(RobotFileTest, RefusesAPeriodThatIsNotAWholeNumberOfSteps) {
  EXPECT_THAT(robot_refusal("firmware: {period_s: 0.015}\nsim: {physics_dt_s: 0.002}\n"),
              AllOf(StartsWith("bad.yaml:1:22: firmware.period_s"),
                    HasSubstr("whole multiple of sim.physics_dt_s = 0.002 s (it is 7.5 steps)")));
}

TEST(RobotFileTest, RefusesABadFirmwareGainInTheFirmwaresWords) {
  EXPECT_THAT(robot_refusal("firmware: {ki: 2000}\n"),
              AllOf(StartsWith("bad.yaml:1:16: firmware.ki"),
                    HasSubstr("firmware.ki = 2000: must be finite and in [0, 1000]")));
}

TEST(RobotFileTest, RefusesADuplicateKeyAtAnyDepthNamingBothLines) {
  // yaml-cpp keeps the first of two equal keys without a word: a second motor block or a second
  // kp would be dropped silently.
  EXPECT_THAT(robot_refusal("motor:\n  gear_ratio: 50\nsim: {seed: 2}\nmotor:\n  gear_ratio: 30\n"),
              StartsWith("bad.yaml:4:1: motor: duplicate key (first at line 1)"));
  EXPECT_THAT(robot_refusal("name: a\nfirmware: {kp: 0.1, kp: 5}\n"),
              StartsWith("bad.yaml:2:21: firmware.kp: duplicate key (first at line 2, column 12)"));
  EXPECT_THAT(robot_refusal("arena:\n  boxes:\n    - {x_m: 1, y_m: 2, x_m: 3}\n"),
              StartsWith("bad.yaml:3:24: arena.boxes[0].x_m: duplicate key (first at line 3, column 8)"));
}

// A guard for the duplicate-key walk, which visits every node: an alias that contains itself must
// end in a refusal, not an endless walk (it passed before the walk existed too).
TEST(RobotFileTest, AnAliasCycleIsRefusedNotWalkedForever) {
  EXPECT_THAT(robot_refusal("arena: &a {boxes: [*a]}\n"), StartsWith("bad.yaml:"));
}

TEST(RobotFileTest, RefusesSyntaxErrorsWithTheirLine) {
  EXPECT_THAT(robot_refusal("motor:\n  resistance_ohm: [8\n"), StartsWith("bad.yaml:"));
}

// The key table of docs/robot-config.md is the one the field tables give: keys, units, defaults,
// ranges and doc lines. When they differ the test prints the table to paste between the markers.
TEST(RobotFileTest, TheDocsKeyTableIsTheFieldTable) {
  std::ifstream in(std::string(OMNI_SOURCE_DIR) + "/docs/robot-config.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::size_t open = doc.find("<!-- keys:");
  const std::size_t close = doc.find("<!-- end keys -->");
  ASSERT_NE(open, std::string::npos);
  ASSERT_NE(close, std::string::npos);
  const std::size_t from = doc.find("-->", open) + 4;
  EXPECT_EQ(doc.substr(from, close - from), robot_keys_markdown())
      << "paste the second table (robot_keys_markdown()) between the markers of "
         "docs/robot-config.md";
}

// The kicker is a part: a file without a `kicker:` section has none and writes none back (every
// robot written before the kicker writes as it did); one with it reads, writes back and refuses a
// bad value as every section does.
TEST(RobotFileTest, AKickerSectionIsReadWrittenBackAndAbsentMeansNone) {
  const RobotFile paper = load_robot_file(OMNI_SOURCE_DIR "/robots/paper.yaml");
  EXPECT_FALSE(paper.config.kicker.has_value());
  EXPECT_EQ(to_yaml(paper).find("kicker"), std::string::npos);
  EXPECT_EQ(to_yaml(load_robot_file_or_default("")).find("kicker"), std::string::npos);

  const RobotFile dut = parse_robot_file("kicker: {impulse_n_s: 0.2, reach_m: 0.01}\n", "k.yaml");
  ASSERT_TRUE(dut.config.kicker.has_value());
  EXPECT_EQ(dut.config.kicker->impulse_n_s, 0.2);
  EXPECT_EQ(dut.config.kicker->reach_m, 0.01);
  EXPECT_EQ(dut.config.kicker->recharge_s, plant::KickerConfig{}.recharge_s);
  const std::string text = to_yaml(dut);
  EXPECT_THAT(text, HasSubstr("kicker:\n  impulse_n_s: 0.2\n  recharge_s: 1  # default\n"
                              "  reach_m: 0.01\n  width_m: 0.08  # default\n"));
  const plant::RobotConfig back = parse_robot_config(text, "again.yaml");
  ASSERT_TRUE(back.kicker.has_value());
  EXPECT_EQ(back.kicker->impulse_n_s, 0.2);
  EXPECT_EQ(to_yaml(back), to_yaml(dut.config));

  const RobotFile shipped = load_robot_file(OMNI_SOURCE_DIR "/robots/paper-kicker.yaml");
  ASSERT_TRUE(shipped.config.kicker.has_value());
  EXPECT_THAT(shipped.defaulted_keys, ::testing::IsEmpty());
  // The shipped kicker robot is the paper robot, number for number, with a kicker.
  plant::RobotConfig without = shipped.config;
  without.kicker.reset();
  without.name = paper.config.name;
  EXPECT_EQ(to_yaml(without), to_yaml(paper.config));

  EXPECT_THAT(robot_refusal("kicker:\n  recharge_s: 0\n"),
              StartsWith("bad.yaml:2:15: kicker.recharge_s: kicker.recharge_s = 0: must be in (0, 60] s"));
  EXPECT_THAT(robot_refusal("kicker: {impulse_n_s: 11}\n"),
              HasSubstr("kicker.impulse_n_s = 11: must be in (0, 10] N s"));
  EXPECT_THAT(robot_refusal("kicker: {width_m: -1}\n"), HasSubstr("kicker.width_m = -1: must be in (0, 2] m"));
  EXPECT_THAT(robot_refusal("kicker: {reach: 1}\n"), HasSubstr("kicker.reach"));
}

TEST(RobotFileTest, UnreadableFileIsAFileError) {
  EXPECT_THROW((void)load_robot_config("/nonexistent/robot.yaml"), FileError);
}

TEST(RobotFileTest, EveryNumberInTheShippedRobotIsCheckedWhereItStands) {
  // Each value of robots/paper.yaml in turn replaced by nan, -1e9 and 1e9 (the first element of a
  // list): every one is refused, naming the file, its line and the key as the file spells it.
  std::ifstream in(std::string(OMNI_SOURCE_DIR) + "/robots/paper.yaml");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
  }
  ASSERT_GT(lines.size(), 40u);  // the file was read: observed 71 lines (2026-12-16)
  // The seed is any whole number: tested on its own.
  const int fields = testing::expect_every_value_refused(
      lines, "bad.yaml", [](const std::string& t) { return robot_refusal(t); },
      [](const std::string& key) { return key == "seed"; });
  EXPECT_GE(fields, 35);  // regression guard: observed 39 values (2026-12-16), a floor
}

}  // namespace
}  // namespace omni::config

namespace omni::config {
namespace {

// A controller of one's own named in a robot file: refused where the program does not know it,
// with the file, line and key; read and written back with its parameters once registered.
TEST(RobotFileControllersTest, AnUnknownControllerOrParameterIsRefusedAtItsLine) {
  EXPECT_THAT(robot_refusal("firmware:\n  wheel_controller: pi-nope\n"),
              AllOf(StartsWith("bad.yaml:2:21: firmware.wheel_controller"),
                    HasSubstr("'pi-nope' is not a controller this program knows (it knows pi")));
  EXPECT_THAT(robot_refusal("firmware: {controller_params: {kff: 1}}\n"),
              StartsWith("bad.yaml:1:37: firmware.controller_params.kff: is not a parameter"));
  EXPECT_THAT(robot_refusal("firmware: {controller_params: [1, 2]}\n"),
              HasSubstr("firmware.controller_params: expected a map of numbers by name"));
  EXPECT_THAT(robot_refusal("firmware: {controller_params: {kff: fast}}\n"),
              StartsWith("bad.yaml:1:37: firmware.controller_params.kff"));
}

TEST(RobotFileControllersTest, ARegisteredControllerAndItsParametersReadBackAsThemselves) {
  plant::register_wheel_controller(
      {"file-ff", "feedforward", {{"kff", 0.5, 0.0, 10.0, "PWM counts per rad/s", ""}},
       [](const plant::ControllerParams&, const plant::RobotConfig&) {
         return std::shared_ptr<firmware::WheelController<double>>();
       }});
  const plant::RobotConfig c = parse_robot_config(
      "firmware: {wheel_controller: file-ff, controller_params: {kff: 2.5}}\n", "mine.yaml");
  EXPECT_EQ(c.firmware.wheel_controller, "file-ff");
  EXPECT_EQ(c.firmware.controller_params.at("kff"), 2.5);
  const std::string text = to_yaml(c);
  EXPECT_THAT(text, HasSubstr("wheel_controller: \"file-ff\""));
  EXPECT_THAT(text, HasSubstr("controller_params: {kff: 2.5}"));
  EXPECT_EQ(to_yaml(parse_robot_config(text, "again.yaml")), text);
  EXPECT_THAT(robot_refusal("firmware: {wheel_controller: file-ff, controller_params: {kff: 11}}\n"),
              HasSubstr("firmware.controller_params.kff = 11: must be"));
}

}  // namespace
}  // namespace omni::config
