// TickSource: one worker that drives any robot for the view, paced, paused and stepped, by teleop
// or through the bench's runner; over SimLink, a lockstep robot on memq:// and a stand-in link.

#include "omni/view/tick_source.hpp"
#include "../support/onboard_goto.hpp"
#include "../support/stub_link.hpp"

#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "omni/config/robot_file.hpp"
#include "omni/link/sim_node.hpp"
#include "omni/rig/loaded.hpp"
#include "omni/view/view_model.hpp"

namespace omni::view {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPeriodS = 0.015;  // the default robot's T

// Takes ticks from source until done(ticks) or timeout_s, and those queued then; returns them all.
std::vector<Tick> take_until(TickSource& source, const std::function<bool(const std::vector<Tick>&)>& done,
                             double timeout_s = 10.0) {
  std::vector<Tick> ticks;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  while (!done(ticks) && Clock::now() < deadline) {
    for (Tick& t : source.take()) {
      ticks.push_back(std::move(t));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  for (Tick& t : source.take()) {
    ticks.push_back(std::move(t));
  }
  return ticks;
}

std::function<bool(const std::vector<Tick>&)> at_least(std::size_t n) {
  return [n](const std::vector<Tick>& ticks) { return ticks.size() >= n; };
}

// A scenario file written for a test (a team's, here), in the test's temporary folder; its path.
std::string scenario_file(const std::string& name, const std::string& yaml) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << yaml;
  return path;
}

// A robot that ticks whenever asked, its clock 15 ms a tick, its resets followed from outside.
class CountingLink final : public testing::StubLink {
 protected:
  std::optional<link::TickSample> make_tick(int call) override {
    link::TickSample t;
    t.telemetry.sequence = static_cast<std::uint32_t>(call + 1);
    t.utime_us = static_cast<std::uint64_t>(call + 1) * 15000;
    return t;
  }
};

ViewedRobot counting_robot(const std::shared_ptr<std::atomic<int>>& resets) {
  ViewedRobot robot;
  robot.link = std::make_unique<CountingLink>();
  robot.controls.resets_followed = [resets] { return resets->load(); };
  robot.command_from_start = false;  // as a robot on the bus
  return robot;
}

// A scenario of one segment: wheel speeds for duration_s.
bench::Scenario short_scenario(double duration_s) {
  bench::Scenario s;
  s.name = "short";
  bench::Segment drive;
  drive.command = bench::CommandKind::kWheelSpeeds;
  drive.values = {0.0, 5.0, -5.0};
  drive.until.value = duration_s;
  s.sequence = {drive};
  return s;
}

TEST(TickSourceTest, TheSimulatorsTicksComeInOrderAtTheWallClocksPace) {
  TickSource dut(sim_robot(plant::RobotConfig{}), TickSource::Options{1.0});
  const auto start = Clock::now();
  const auto ticks = take_until(dut, at_least(21));
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  ASSERT_GE(ticks.size(), 21u);
  // The first tick at once, each later one 15 ms after the one before: 20 x 15 ms at least.
  EXPECT_GE(elapsed_s, 20 * kPeriodS - 0.002);
  for (std::size_t i = 1; i < ticks.size(); ++i) {
    EXPECT_EQ(ticks[i].telemetry.sequence, ticks[i - 1].telemetry.sequence + 1);
  }
  EXPECT_TRUE(ticks.back().truth.has_value());  // simulated
  EXPECT_EQ(ticks.back().run->number, 1u);
  EXPECT_EQ(ticks.back().run->label, "teleop");
  EXPECT_TRUE(dut.can_pause());
}

TEST(TickSourceTest, APausedRobotAdvancesOneTickPerStep) {
  TickSource dut(sim_robot(plant::RobotConfig{}), TickSource::Options{1.0});
  dut.set_paused(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // a tick in flight lands
  (void)dut.take();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_TRUE(dut.take().empty());  // 100 ms: 6 ticks had it played
  EXPECT_NE(dut.status().find("paused"), std::string::npos) << dut.status();
  dut.step_once();
  dut.step_once();
  auto ticks = take_until(dut, at_least(2), 2.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_EQ(ticks.size() + dut.take().size(), 2u);
}

TEST(TickSourceTest, TeleopDrivesTheSimulatedRobot) {
  TickSource dut(sim_robot(plant::RobotConfig{}), TickSource::Options{20.0});
  dut.teleop(-0.3, 0.0, 0.0);  // the paper's forward: -x of the body frame
  const auto ticks = take_until(dut, [](const std::vector<Tick>& t) {
    return !t.empty() && t.back().truth && t.back().truth->X_WB.x < -0.1;
  });
  ASSERT_FALSE(ticks.empty());
  EXPECT_LT(ticks.back().truth->X_WB.x, -0.1);
  EXPECT_EQ(dut.status(), "teleop");
}

TEST(TickSourceTest, GainsAndPeriodReachTheRobotOrAreCountedRefused) {
  TickSource dut(sim_robot(plant::RobotConfig{}), TickSource::Options{10.0});
  dut.set_period(0.03);
  const auto ticks = take_until(dut, [](const std::vector<Tick>& t) {
    return t.size() >= 2 && t.back().telemetry.time_us - t[t.size() - 2].telemetry.time_us == 30000;
  });
  ASSERT_GE(ticks.size(), 2u);
  EXPECT_EQ(ticks.back().telemetry.time_us - ticks[ticks.size() - 2].telemetry.time_us, 30000u);
  EXPECT_EQ(dut.refused_settings(), 0);
  dut.set_gains(2000.0, 0.3);  // beyond [0, 1000]
  dut.set_period(0.0155);      // 15.5 physics steps
  (void)take_until(dut, [&dut](const std::vector<Tick>&) { return dut.refused_settings() == 2; });
  EXPECT_EQ(dut.refused_settings(), 2);
}

TEST(TickSourceTest, AScenarioRunsThroughTheBenchsRunnerAsARunOfItsOwnAndEnds) {
  TickSource dut(sim_robot(plant::RobotConfig{}), TickSource::Options{100.0});
  dut.run(short_scenario(0.3), sim_case_factory(plant::RobotConfig{}), 1);
  const auto ticks = take_until(dut, [&dut](const std::vector<Tick>&) { return dut.ended(); });
  ASSERT_TRUE(dut.ended());
  EXPECT_EQ(dut.status(), "short (done)");
  ASSERT_FALSE(ticks.empty());
  EXPECT_GT(ticks.back().run->number, 1u);  // not the teleop's robot
  EXPECT_EQ(ticks.back().run->label, "short");
  EXPECT_GT(ticks.back().telemetry.setpoint_rad_s[1], 4.9);  // the runner's command (5 rad/s) in force
  // 0.3 s of 15 ms ticks and the runner's first tick: 21 at least.
  std::size_t scenario_ticks = 0;
  for (const Tick& t : ticks) {
    scenario_ticks += t.run->number == ticks.back().run->number ? 1u : 0u;
  }
  EXPECT_GE(scenario_ticks, 20u);
}

// A motion scenario tracked on the robot (its goto mode) runs through the view's paced link, which
// hands the robot its pose; every motion tick reaches the view with the plan ahead of the robot.
TEST(TickSourceTest, AnOnboardGotoRunsAndItsTicksCarryThePlanAhead) {
  const bench::Scenario s = testing::onboard_goto(0.3, 0.0);
  TickSource dut(sim_robot(plant::RobotConfig{}), TickSource::Options{200.0});
  dut.run(s, sim_case_factory(plant::RobotConfig{}), 1, bench::MotionSetup{});
  const auto ticks = take_until(dut, [&dut](const std::vector<Tick>&) { return dut.ended(); }, 30.0);
  ASSERT_TRUE(dut.ended());
  EXPECT_EQ(dut.status(), "onboard (done)");
  std::size_t with_plan = 0;
  for (const Tick& t : ticks) {
    if (t.motion && t.motion->ahead) {
      ++with_plan;
      EXPECT_DOUBLE_EQ(t.motion->ahead->back()[0], 0.3);
    }
  }
  EXPECT_GT(with_plan, 10u);
}

TEST(TickSourceTest, EachCaseStartsARunWithTheCasesGains) {
  bench::Scenario s = short_scenario(0.05);
  bench::Case slow;
  slow.name = "slow";
  slow.overrides.kp = 0.05;
  bench::Case quick;
  quick.name = "quick";
  quick.overrides.kp = 0.4;
  s.cases = {slow, quick};
  TickSource dut(sim_robot(plant::RobotConfig{}), TickSource::Options{100.0});
  dut.run(s, sim_case_factory(plant::RobotConfig{}), 1);
  const auto ticks = take_until(dut, [&dut](const std::vector<Tick>&) { return dut.ended(); });
  std::vector<std::shared_ptr<const RunInfo>> runs;
  for (const Tick& t : ticks) {
    if (runs.empty() || runs.back()->number != t.run->number) {
      runs.push_back(t.run);
    }
  }
  ASSERT_GE(runs.size(), 2u);
  const auto& last_two = std::vector(runs.end() - 2, runs.end());
  EXPECT_EQ(last_two[0]->label, "short: slow");
  EXPECT_DOUBLE_EQ(last_two[0]->config.firmware.kp, 0.05);
  EXPECT_EQ(last_two[1]->label, "short: quick");
  EXPECT_DOUBLE_EQ(last_two[1]->config.firmware.kp, 0.4);
  EXPECT_EQ(last_two[1]->number, last_two[0]->number + 1);
}

TEST(TickSourceTest, ARobotResetOnTheBusStartsANewRun) {
  const auto resets = std::make_shared<std::atomic<int>>(0);
  TickSource dut(counting_robot(resets), TickSource::Options{50.0});
  const auto before = take_until(dut, at_least(3));
  ASSERT_FALSE(before.empty());
  EXPECT_EQ(before.back().run->number, 1u);
  EXPECT_EQ(before.back().run->label, "watching");
  *resets = 1;  // the link followed the robot into a new epoch
  const auto after = take_until(dut, [](const std::vector<Tick>& t) { return !t.empty() && t.back().run->number == 2; });
  ASSERT_FALSE(after.empty());
  EXPECT_EQ(after.back().run->number, 2u);
}

TEST(TickSourceTest, TicksNobodyTakesAreBoundedToTheNewest) {
  TickSource::Options options{1000.0};
  options.max_pending = 5;
  TickSource dut(counting_robot(std::make_shared<std::atomic<int>>(0)), options);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // 100 ms x 1000 / 15 ms: thousands
  const auto ticks = dut.take();
  ASSERT_EQ(ticks.size(), 5u);
  EXPECT_GT(ticks.front().telemetry.sequence, 5u);
  EXPECT_EQ(ticks.back().telemetry.sequence, ticks.front().telemetry.sequence + 4);
}

TEST(TickSourceTest, ALockstepRobotOnTheBusIsSteppedAtTheWallClocksPace) {
  auto bus = std::make_shared<lcm::LCM>("memq://");
  link::SimNode node(*bus, plant::RobotConfig{}, link::SimNode::Options{"r", true, "test", {}, {}});
  std::vector<Tick> ticks;
  double elapsed_s = 0.0;
  {
    TickSource dut(lcm_robot(bus, "r", 0.5, plant::RobotConfig{}, "robots/paper.yaml"), TickSource::Options{1.0});
    EXPECT_TRUE(dut.can_pause());
    const auto start = Clock::now();
    ticks = take_until(dut, at_least(11));
    elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  }  // the worker stops: the node is the test's again
  ASSERT_GE(ticks.size(), 11u);
  EXPECT_GE(elapsed_s, 10 * kPeriodS - 0.002);
  EXPECT_TRUE(ticks.back().truth.has_value());
  EXPECT_FALSE(ticks.back().run->config_known);  // this node sends no configuration
  EXPECT_EQ(ticks.back().run->config_source.rfind("gains unknown", 0), 0u);
  EXPECT_GE(node.ticks(), static_cast<std::int64_t>(ticks.size()));
  EXPECT_EQ(node.commands_received(), 0);  // watching: no command before a teleop
}

TEST(TickSourceTest, ARealTimeRobotThatFallsSilentIsShownAsNoTelemetryAndCannotBePaused) {
  auto bus = std::make_shared<lcm::LCM>("memq://");
  link::SimNode node(*bus, plant::RobotConfig{}, link::SimNode::Options{"r", false, "test", {}, {}});
  TickSource dut(lcm_robot(bus, "r", 0.05, plant::RobotConfig{}, "robots/paper.yaml"), TickSource::Options{1.0});
  EXPECT_FALSE(dut.can_pause());
  dut.set_paused(true);
  (void)take_until(dut, [&dut](const std::vector<Tick>&) { return dut.status() == "no telemetry"; }, 2.0);
  EXPECT_EQ(dut.status(), "no telemetry");  // nobody ticks this robot; and no ", paused"
}

TEST(TickSourceTest, ARecordingEndsTheSource) {
  // A log replayed by the same loop: its end is the source's, every tick shown first.
  ViewedRobot robot = counting_robot(std::make_shared<std::atomic<int>>(0));
  struct ShortLink final : testing::StubLink {
    std::optional<link::TickSample> make_tick(int call) override {
      if (call >= 4) {
        return std::nullopt;
      }
      link::TickSample t;
      t.telemetry.sequence = static_cast<std::uint32_t>(call + 1);
      t.utime_us = static_cast<std::uint64_t>(call + 2) * 15000;
      return t;
    }
  };
  robot.link = std::make_unique<ShortLink>();
  robot.end_when_lost = true;
  robot.controls = {};
  TickSource dut(std::move(robot), TickSource::Options{10.0});
  const auto ticks = take_until(dut, [&dut](const std::vector<Tick>&) { return dut.ended(); });
  EXPECT_TRUE(dut.ended());
  EXPECT_EQ(ticks.size(), 4u);
  EXPECT_EQ(dut.status(), "at the end of the recording");
}

// Whether two doubles are the same number, bit for bit (NaN included).
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The ticks of member `member` among ticks.
std::vector<const Tick*> of_member(const std::vector<Tick>& ticks, std::size_t member) {
  std::vector<const Tick*> out;
  for (const Tick& t : ticks) {
    if (t.run->member == member) {
      out.push_back(&t);
    }
  }
  return out;
}

// team-cross in the view: through bench::run_team in the rig's world, paced, it gives the numbers
// omni-bench run gives (rig::run_in_process), every case's every metric bit for bit; each member's
// ticks are a run of its own in one world; then the world stands and the teleop drives the
// selected member only.
TEST(TickSourceTest, ATeamRunsToOmniBenchsNumbersThenStandsForTeleopOfTheSelectedMember) {
  const rig::Loaded loaded = rig::load("team-cross", "");
  const bench::ScenarioResult want = rig::run_in_process(loaded, loaded.scenario.seed, {});
  TickSource dut(sim_robot(plant::RobotConfig{}), TickSource::Options{1000.0});
  dut.run_team(sim_team("team-cross", ""));
  auto ticks = take_until(dut, [&dut](const std::vector<Tick>&) { return dut.result().has_value(); }, 120.0);
  const std::optional<bench::ScenarioResult> got = dut.result();
  ASSERT_TRUE(got.has_value());
  ASSERT_TRUE(got->complete());
  ASSERT_EQ(got->cases.size(), want.cases.size());  // north, southwest, southeast, team
  for (std::size_t c = 0; c < want.cases.size(); ++c) {
    EXPECT_EQ(got->cases[c].run.case_name, want.cases[c].run.case_name);
    const auto& a = got->cases[c].metrics.values;
    const auto& b = want.cases[c].metrics.values;
    ASSERT_EQ(a.size(), b.size()) << want.cases[c].run.case_name;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].first, b[i].first);
      EXPECT_TRUE(same_bits(a[i].second, b[i].second))
          << want.cases[c].run.case_name << " " << a[i].first << ": " << a[i].second << " vs " << b[i].second;
    }
  }
  EXPECT_EQ(dut.status(), "team-cross (done): teleop");
  // Three members of one world, each a run of its own; 9.5 s of 15 ms ticks each: 633 at least.
  ASSERT_FALSE(ticks.empty());
  const std::uint32_t world = ticks.back().run->world;
  std::vector<std::uint32_t> numbers;
  for (std::size_t m = 0; m < 3; ++m) {
    const auto mine = of_member(ticks, m);
    ASSERT_GE(mine.size(), 633u) << m;
    EXPECT_EQ(mine.back()->run->world, world);
    EXPECT_EQ(mine.back()->run->members, 3u);
    EXPECT_EQ(mine.back()->run->member_name, want.cases[m].run.case_name);
    EXPECT_TRUE(mine.back()->truth.has_value());
    numbers.push_back(mine.back()->run->number);
  }
  EXPECT_NE(numbers[0], numbers[1]);
  EXPECT_NE(numbers[1], numbers[2]);
  EXPECT_FALSE(ticks.back().ball.has_value());  // team-cross has no ball

  // Standing: southwest (member 1) driven forward (-x of its body), the others stopped.
  TeamView view(ticks.front().run);
  for (const Tick& t : ticks) {
    view.on_tick(t);
  }
  dut.select_member(1);
  dut.teleop(-0.4, 0.0, 0.0);
  // The world stood at 1000 x real time while the test looked: what it queued until now is taken
  // first, so that the ticks below all come after the teleop.
  for (const Tick& t : dut.take()) {
    view.on_tick(t);
  }
  const Pose2 sw0 = view.member(1).robot_pose();
  const Pose2 n0 = view.member(0).robot_pose();
  const auto more = take_until(dut, [](const std::vector<Tick>& t) { return t.size() >= 3 * 120; }, 30.0);
  for (const Tick& t : more) {
    view.on_tick(t);
  }
  ASSERT_GE(more.size(), 3u * 120);  // 1.8 s of each member's ticks
  EXPECT_EQ(more.back().run->world, world);  // the same world, its robots where the run left them
  const Pose2 sw1 = view.member(1).robot_pose();
  EXPECT_GT(std::hypot(sw1.x - sw0.x, sw1.y - sw0.y), 0.3);  // 0.4 m/s for 1.8 s, less the run-up
  const Pose2 n1 = view.member(0).robot_pose();
  EXPECT_LT(std::hypot(n1.x - n0.x, n1.y - n0.y), 1e-3);  // stopped, and nothing came near it
}

// A team scenario file of two robots and a ball: standing at its start, the selected robot
// driven into the ball pushes it; the other stays; every tick carries the ball.
TEST(TickSourceTest, AStandingTeamsSelectedRobotPushesTheBallAndTheOtherStays) {
  const std::string path = scenario_file("omni_view_team_ball.yaml",
                                         "name: push\n"
                                         "robot: paper\n"
                                         "team:\n"
                                         "  - name: keeper\n"
                                         "    start_pose: {x_m: 0, y_m: 1, theta_deg: 0}\n"
                                         "  - name: pusher\n"
                                         "    start_pose: {x_m: 1, y_m: 0, theta_deg: 0}\n"
                                         "ball: {x_m: 0.5, y_m: 0}\n"
                                         "sequence:\n"
                                         "  - {command: stop, until: {duration_s: 1}}\n");
  TickSource dut(sim_robot(plant::RobotConfig{}), TickSource::Options{100.0});
  dut.select_member(1);
  dut.teleop(-0.5, 0.0, 0.0);  // the paper's forward, -x of the body: along -x of the world
  dut.stand_team(sim_team(path, ""));
  // 2 s of each member's 15 ms ticks.
  const auto team_ticks = [](const std::vector<Tick>& all) {  // not the teleop robot's, from before
    std::vector<Tick> out;
    std::copy_if(all.begin(), all.end(), std::back_inserter(out), [](const Tick& t) { return t.run->members == 2; });
    return out;
  };
  const auto ticks = team_ticks(
      take_until(dut, [&](const std::vector<Tick>& t) { return team_ticks(t).size() >= 2 * 134; }, 30.0));
  ASSERT_GE(ticks.size(), 2u * 134);
  EXPECT_EQ(dut.status(), "push: teleop");
  TeamView view(ticks.front().run);
  for (const Tick& t : ticks) {
    ASSERT_TRUE(t.ball.has_value());
    view.on_tick(t);
  }
  ASSERT_EQ(view.size(), 2u);
  EXPECT_EQ(view.name(0), "keeper");
  EXPECT_EQ(view.name(1), "pusher");
  const Pose2 keeper = view.member(0).robot_pose();
  EXPECT_LT(std::hypot(keeper.x - 0.0, keeper.y - 1.0), 1e-3);  // stopped where it started
  const Pose2 pusher = view.member(1).robot_pose();
  EXPECT_LT(pusher.x, 0.4);  // about 0.9 m along -x in 2 s at 0.5 m/s, less the run-up
  ASSERT_TRUE(view.ball().has_value());
  // The ball starts 0.5 m ahead of the pusher's centre; their radii, 0.16 m and 0.0215 m, meet
  // after 0.32 m, and from then on the pusher drives it: it is ahead of the pusher, along -x.
  EXPECT_LT(view.ball()->x_m, 0.4);
  EXPECT_LT(view.ball()->x_m, pusher.x);
  EXPECT_DOUBLE_EQ(view.ball()->radius_m, 0.0215);  // the SSL ball's default
  EXPECT_GT(view.ball_trace().size(), 10u);
}

// Two lockstep robots on one bus, watched at once: each a member of one world, both stepped at the
// first's pace; the teleop reaches the selected one only.
TEST(TickSourceTest, SeveralRobotsOnTheBusAreWatchedAtOnceAndTheTeleopDrivesTheSelectedOne) {
  auto bus = std::make_shared<lcm::LCM>("memq://");
  link::SimNode a(*bus, plant::RobotConfig{}, link::SimNode::Options{"a", true, "test", {}, {}});
  link::SimNode b(*bus, plant::RobotConfig{}, link::SimNode::Options{"b", true, "test", {}, {}});
  std::vector<Tick> ticks;
  double elapsed_s = 0.0;
  {
    TickSource dut(lcm_robots(bus, {"a", "b"}, 0.5, 0.25, plant::RobotConfig{}, "robots/paper.yaml"),
                   TickSource::Options{1.0});
    EXPECT_TRUE(dut.can_pause());
    EXPECT_EQ(dut.status(), "watching 2 robots");
    dut.select_member(1);
    dut.teleop(-0.3, 0.0, 0.0);
    const auto start = Clock::now();
    ticks = take_until(dut, at_least(22));
    elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
  }  // the worker stops: the nodes are the test's again
  ASSERT_GE(ticks.size(), 22u);
  EXPECT_GE(elapsed_s, 10 * kPeriodS - 0.002);  // 11 ticks each, at the wall clock's pace
  const auto of_a = of_member(ticks, 0);
  const auto of_b = of_member(ticks, 1);
  ASSERT_GE(of_a.size(), 10u);
  ASSERT_GE(of_b.size(), 10u);
  EXPECT_EQ(of_a.back()->run->member_name, "a");
  EXPECT_EQ(of_b.back()->run->member_name, "b");
  EXPECT_EQ(of_a.back()->run->world, of_b.back()->run->world);
  EXPECT_EQ(of_b.back()->run->members, 2u);
  EXPECT_NE(of_a.back()->run->number, of_b.back()->run->number);
  EXPECT_EQ(a.commands_received(), 0);  // watched only
  EXPECT_GT(b.commands_received(), 0);  // the selected one, driven
}

TEST(TickSourceTest, AWatchListOfARobotTwiceOrOfNoneIsRefused) {
  auto bus = std::make_shared<lcm::LCM>("memq://");
  EXPECT_THROW((void)lcm_robots(bus, {"a", "a"}, 0.1, 0.1, plant::RobotConfig{}, "x"), std::invalid_argument);
  EXPECT_THROW((void)lcm_robots(bus, {}, 0.1, 0.1, plant::RobotConfig{}, "x"), std::invalid_argument);
  EXPECT_THROW((void)lcm_robots(bus, {"nobody"}, 0.2, 0.05, plant::RobotConfig{}, "x"), std::runtime_error);
}

// A member whose case ends first stays in the world, stopped, and its ticks still come: the view
// draws it as it is until the team's run ends.
TEST(TickSourceTest, AMemberWhoseCaseEndsFirstStillTicksUntilTheTeamsRunEnds) {
  const std::string path = scenario_file("omni_view_team_early.yaml",
                                         "name: early\n"
                                         "robot: paper\n"
                                         "team:\n"
                                         "  - name: brief\n"
                                         "    start_pose: {x_m: 0, y_m: 1, theta_deg: 0}\n"
                                         "    sequence: [{command: stop, until: {duration_s: 0.3}}]\n"
                                         "  - name: long\n"
                                         "    start_pose: {x_m: 0, y_m: -1, theta_deg: 0}\n"
                                         "    sequence: [{command: stop, until: {duration_s: 1.5}}]\n");
  TickSource dut(sim_robot(plant::RobotConfig{}), TickSource::Options{200.0});
  dut.run_team(sim_team(path, ""));
  std::vector<Tick> ticks = take_until(dut, [&dut](const std::vector<Tick>&) { return dut.result().has_value(); }, 60.0);
  ASSERT_TRUE(dut.result().has_value());
  std::erase_if(ticks, [](const Tick& t) { return t.run->members != 2; });  // the teleop robot's, from before
  const auto brief = of_member(ticks, 0);
  const auto lasting = of_member(ticks, 1);
  // 1.5 s of 15 ms ticks: 100 of each, the brief one's past its 0.3 s (20) too.
  EXPECT_GE(lasting.size(), 100u);
  EXPECT_GE(brief.size() + 1, lasting.size());
  EXPECT_NEAR(dut.result()->cases[0].metrics.get("duration_s"), 0.3, 1e-9);  // its case ended at 0.3 s
}

TEST(TickSourceTest, AScenarioThatIsNoTeamsIsRefusedAsATeam) {
  EXPECT_THROW((void)sim_team("fig9-forward", ""), std::invalid_argument);
}

}  // namespace
}  // namespace omni::view
