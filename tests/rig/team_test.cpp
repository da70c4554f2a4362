// A team in one world (omni/bench/team.hpp on omni/rig/team.hpp): a team of one gives the numbers
// the robot gives alone, bit for bit; two robots driven at each other meet, and the team's metrics
// count it; a robot drives a ball (the touches its own); members of another arena or physics step
// are refused.

#include "omni/rig/team.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "omni/bench/expectations.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/rig/rig.hpp"

namespace omni::rig {
namespace {

bench::Scenario forward(double speed, double seconds) {
  bench::Scenario s;
  s.name = "forward";
  s.metrics.cycle_error = true;
  bench::Segment drive;
  drive.command = bench::CommandKind::kBodyTwist;
  drive.values = {speed, 0.0, 0.0};
  drive.until.value = seconds;
  bench::Segment pause;
  pause.until.value = 0.3;
  s.sequence = {drive, pause};
  return s;
}

plant::RobotConfig robot_at(double x, double y, double theta) {
  plant::RobotConfig c;
  c.tolerances.wheel_radius_sd = 0.01;
  c.tolerances.motor_constant_sd = 0.03;
  c.sim.start_pose = {x, y, theta};
  return c;
}

TEST(TeamTest, ATeamOfOneGivesTheNumbersOfTheRobotAlone) {
  const bench::Scenario s = forward(0.5, 1.5);
  const plant::RobotConfig base = robot_at(0.2, -0.1, 0.4);
  const bench::LinkFactory alone = [&base](const bench::Case& c, std::uint64_t seed) {
    return std::unique_ptr<link::RobotLink>(new link::SimLink(case_robot(base, c, seed)));
  };
  const bench::ScenarioResult want = bench::run_scenario(s, alone, 7, bench::ScenarioOptions{});
  const std::unique_ptr<bench::TeamWorld> world = make_team_world({base});
  const bench::ScenarioResult got = bench::run_team(s, bench::cases_of(s), *world, 7, bench::ScenarioOptions{});
  ASSERT_EQ(got.cases.size(), 2u);  // the robot, then the team
  EXPECT_EQ(got.cases[1].run.case_name, "team");
  ASSERT_EQ(want.cases.size(), 1u);
  const auto& a = want.cases[0].metrics.values;
  const auto& b = got.cases[0].metrics.values;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, b[i].first);
    EXPECT_TRUE(a[i].second == b[i].second || (std::isnan(a[i].second) && std::isnan(b[i].second)))
        << a[i].first << ": " << a[i].second << " alone, " << b[i].second << " in a team of one";
  }
  EXPECT_TRUE(std::isnan(got.cases[1].metrics.get("least_separation_m")));
  EXPECT_EQ(got.cases[1].metrics.get("robot_contacts.count"), 0.0);
}

TEST(TeamTest, TwoRobotsDrivenAtEachOtherMeetAndTheTeamsMetricsSaySo) {
  const bench::Scenario s = forward(0.5, 2.0);
  const std::vector<bench::Case> members = {{"west", {}, {}, {}}, {"east", {}, {}, {}}};
  const std::unique_ptr<bench::TeamWorld> world =
      make_team_world({robot_at(-0.5, 0.0, 0.0), robot_at(0.5, 0.02, std::numbers::pi)});
  const bench::ScenarioResult r = bench::run_team(s, members, *world, 3, bench::ScenarioOptions{});
  ASSERT_EQ(r.cases.size(), 3u);
  EXPECT_TRUE(r.complete());
  const bench::Metrics& team = r.cases[2].metrics;
  EXPECT_GE(team.get("robot_contacts.count"), 1.0);
  // They meet about 1.15 s in (0.68 m apart, closing at up to 1 m/s) and push until the drive ends.
  EXPECT_GT(team.get("robot_contacts.time_s"), 0.5);
  EXPECT_GT(team.get("robot_contacts.max_impulse_n_s"), 0.05);
  EXPECT_LT(team.get("least_separation_m"), 0.0);          // Box2D's slop: touching
  EXPECT_GT(team.get("least_separation_m"), -0.01);        // not through each other
  for (std::size_t i = 0; i < 2; ++i) {
    // Each touched only the other: its own contact time is the team's.
    EXPECT_NEAR(r.cases[i].metrics.get("contact.time_s"), team.get("robot_contacts.time_s"), 0.02) << members[i].name;
    EXPECT_EQ(r.cases[i].run.case_name, members[i].name);
  }
  // The same two robots apart (3 m): no contact; their separation is what the start gave less the
  // distance they drove toward each other.
  const std::unique_ptr<bench::TeamWorld> apart =
      make_team_world({robot_at(-3.0, 0.0, 0.0), robot_at(3.0, 2.0, std::numbers::pi)});
  const bench::ScenarioResult far = bench::run_team(s, members, *apart, 3, bench::ScenarioOptions{});
  EXPECT_EQ(far.cases[2].metrics.get("robot_contacts.count"), 0.0);
  EXPECT_GT(far.cases[2].metrics.get("least_separation_m"), 1.0);
}

// A team scenario's bands: the scenario's on every robot, a robot's own on it, the team's
// (team_expect) on the team's case alone; a collision falls outside a separation band.
TEST(TeamTest, TheTeamsBandsJudgeTheTeamAndEachRobotsItsOwn) {
  bench::Scenario s = forward(0.5, 2.0);
  s.team = {{"west", "", {}, {}, {}, {{"duration_s", 0.0, 100.0, ""}}}, {"east", "", {}, {}, {}, {}}};
  s.expect = {{"energy_j", 0.0, 1e6, ""}};
  s.team_expect = {{"least_separation_m", 0.1, 10.0, ""}, {"robot_contacts.count", 0.0, 0.0, ""}};
  bench::validate(s);
  const std::unique_ptr<bench::TeamWorld> world =
      make_team_world({robot_at(-0.5, 0.0, 0.0), robot_at(0.5, 0.02, std::numbers::pi)});
  const std::vector<bench::BandCheck> checks =
      bench::check_run(bench::run_team(s, bench::cases_of(s), *world, 3, bench::ScenarioOptions{}));
  ASSERT_EQ(checks.size(), 5u);  // west: energy, duration; east: energy; team: two
  EXPECT_EQ(checks[0].case_name, "west");
  EXPECT_EQ(checks[1].band.metric, "duration_s");
  EXPECT_EQ(checks[2].case_name, "east");
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(checks[i].passed) << checks[i].case_name << " " << checks[i].band.metric;
  }
  EXPECT_EQ(checks[3].case_name, "team");
  EXPECT_FALSE(checks[3].passed);  // they met head-on
  EXPECT_FALSE(checks[4].passed);
  EXPECT_GE(checks[4].value, 1.0);
}

TEST(TeamTest, ARobotDrivingIntoABallMovesItAndTouchesItAndTheOtherDoesNot) {
  const bench::Scenario s = forward(0.5, 1.5);
  const std::vector<bench::Case> members = {{"striker", {}, {}, {}}, {"keeper", {}, {}, {}}};
  const std::unique_ptr<bench::TeamWorld> world = make_team_world(
      {robot_at(0.0, 0.0, 0.0), robot_at(0.0, 2.0, 0.0)}, BallPlacement{plant::BallConfig{}, 0.4, 0.0});
  const bench::ScenarioResult r = bench::run_team(s, members, *world, 1, bench::ScenarioOptions{});
  const bench::Metrics& team = r.cases.back().metrics;
  EXPECT_GE(team.get("ball.touches.striker"), 1.0);
  EXPECT_EQ(team.get("ball.touches.keeper"), 0.0);  // it drove alongside, 2 m off the ball's line
  EXPECT_EQ(team.get("ball.touches"), team.get("ball.touches.striker"));
  EXPECT_GT(team.get("ball.distance_m"), 0.3);
}

TEST(TeamTest, MembersOfAnotherArenaOrPhysicsStepAreRefused) {
  plant::RobotConfig walled = robot_at(0.0, 0.0, 0.0);
  walled.arena.circles = {{1.0, 1.0, 0.1}};
  EXPECT_THROW((void)make_team_world({robot_at(0.0, 0.0, 0.0), walled}), std::invalid_argument);
  plant::RobotConfig finer = robot_at(1.0, 0.0, 0.0);
  finer.sim.physics_dt_s = 0.0005;
  EXPECT_THROW((void)make_team_world({robot_at(0.0, 0.0, 0.0), finer}), std::invalid_argument);
  EXPECT_THROW((void)make_team_world({}), std::invalid_argument);
  plant::BallConfig heavy;
  heavy.mass_kg = -1.0;
  EXPECT_THROW((void)make_team_world({robot_at(0.0, 0.0, 0.0)}, BallPlacement{heavy, 0.0, 0.0}), ConfigError);
}

}  // namespace
}  // namespace omni::rig
