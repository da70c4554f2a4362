// A team's world on the bus (omni/link/world_node.hpp, served as omni-sim --world serves it, and
// rig's team world over LCM), on memq:// in one process: a team run in lockstep gives the numbers
// of the same run in process, bit for bit, every member's and the team's; a member cannot be
// stepped or driven alone; members that join out of order are refused; a bad step request is
// dropped.

#include <cmath>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "omni/config/robot_file.hpp"
#include "omni/link/lcm_link.hpp"
#include "omni/link/world_node.hpp"
#include "omni/rig/loaded.hpp"
#include "omni/rig/rig.hpp"
#include "omni/rig/team.hpp"
#include "omni/step_request_t.hpp"
#include "omni/world_step_t.hpp"

namespace omni::rig {
namespace {

// Members as omni-sim --world builds them from a loaded team scenario.
std::vector<link::WorldNode::Member> world_members(const Loaded& l, const TeamSetup& t) {
  std::vector<link::WorldNode::Member> out;
  for (std::size_t i = 0; i < t.robots.size(); ++i) {
    out.push_back({l.scenario.team[i].name, t.robots[i]});
  }
  return out;
}

link::WorldNode::Options world_options(const TeamSetup& t, const std::string& name) {
  link::WorldNode::Options o;
  o.name = name;
  o.lockstep = true;
  if (t.ball) {
    o.ball = link::WorldNode::Ball{t.ball->ball, t.ball->x_m, t.ball->y_m};
  }
  o.describe_config = [](const plant::RobotConfig& c) { return config::to_yaml(c); };
  return o;
}

void expect_same_numbers(const bench::ScenarioResult& want, const bench::ScenarioResult& got) {
  ASSERT_EQ(want.cases.size(), got.cases.size());
  for (std::size_t c = 0; c < want.cases.size(); ++c) {
    SCOPED_TRACE(want.cases[c].run.case_name);
    EXPECT_EQ(want.cases[c].run.case_name, got.cases[c].run.case_name);
    EXPECT_EQ(want.cases[c].run.complete, got.cases[c].run.complete);
    const auto& a = want.cases[c].metrics.values;
    const auto& b = got.cases[c].metrics.values;
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].first, b[i].first);
      EXPECT_TRUE(a[i].second == b[i].second || (std::isnan(a[i].second) && std::isnan(b[i].second)))
          << a[i].first << ": " << a[i].second << " in process, " << b[i].second << " over LCM";
    }
  }
}

// A team scenario in process and over memq in lockstep, with the world called `world`.
void same_over_lcm(const std::string& scenario, const std::string& world, std::uint64_t seed) {
  const Loaded l = load(std::string(OMNI_SOURCE_DIR) + "/scenarios/" + scenario, "");
  const TeamSetup t = team_setup(l);
  bench::ScenarioOptions options;
  options.motion = motion_setup(l.robot);
  const bench::ScenarioResult want = run_team_scenario(l, t, seed, options);

  lcm::LCM bus("memq://");
  link::WorldNode node(bus, world_members(l, t), world_options(t, world));
  const std::unique_ptr<bench::TeamWorld> team = make_lcm_team_world(bus, lcm_team_spec(l, t, world, true, 2.0));
  const bench::ScenarioResult got = run_team_scenario(l, t, seed, options, team.get());
  expect_same_numbers(want, got);
  EXPECT_EQ(node.epoch(), 1);  // the world built at start, then the run's
  EXPECT_EQ(node.messages_dropped(), 0);
  for (std::size_t i = 0; i < node.size(); ++i) {
    EXPECT_EQ(node.server(i).messages_dropped(), 0) << i;
  }
  EXPECT_NE(got.firmware.find("a team's world on the bus"), std::string::npos) << got.firmware;
}

TEST(LcmTeamTest, TeamCrossInLockstepGivesTheInProcessNumbersBitForBit) {
  same_over_lcm("team-cross.yaml", "", 1);
  same_over_lcm("team-cross.yaml", "field", 5);  // a named world, another seed
}

// A robot with a kicker pushes the ball and kicks it: the kick travels in command_t, the ball's
// kicks and end in world_t.
TEST(LcmTeamTest, BallPushsKickGivesTheInProcessNumbersBitForBit) { same_over_lcm("ball-push.yaml", "", 1); }

// A team of two with a ball: its touches and distance travel in world_t.
TEST(LcmTeamTest, ABallsFiguresComeOverTheBusAsInProcess) {
  const Loaded l = load(std::string(OMNI_SOURCE_DIR) + "/scenarios/team-cross.yaml", "");
  Loaded with_ball = l;
  with_ball.scenario.team.resize(2);
  bench::BallSpec ball;
  ball.x_m = 0.0;  // team-cross's robots cross the middle
  ball.y_m = 0.0;
  with_ball.scenario.ball = ball;
  with_ball.scenario.team_expect.clear();
  const TeamSetup t = team_setup(with_ball);
  const bench::ScenarioResult want = run_team_scenario(with_ball, t, 3, bench::ScenarioOptions{});
  ASSERT_GT(want.cases.back().metrics.get("ball.distance_m"), 0.0) << "the ball was not pushed: no test";

  lcm::LCM bus("memq://");
  link::WorldNode node(bus, world_members(with_ball, t), world_options(t, ""));
  const std::unique_ptr<bench::TeamWorld> team =
      make_lcm_team_world(bus, lcm_team_spec(with_ball, t, "", true, 2.0));
  expect_same_numbers(want, run_team_scenario(with_ball, t, 3, bench::ScenarioOptions{}, team.get()));
}

TEST(LcmTeamTest, AMemberIsNeverSteppedOrDrivenAlone) {
  const Loaded l = load(std::string(OMNI_SOURCE_DIR) + "/scenarios/team-cross.yaml", "");
  const TeamSetup t = team_setup(l);
  lcm::LCM bus("memq://");
  link::WorldNode node(bus, world_members(l, t), world_options(t, ""));
  const std::string first = l.scenario.team[0].name;
  try {
    link::LcmLink alone(bus, link::LcmLink::Options{first, true, 1.0, link::RobotSetup{}, 0});
    FAIL() << "a world's member was taken for a robot alone";
  } catch (const link::LinkSetupError& e) {
    EXPECT_NE(std::string(e.what()).find("is a member of the team's world '(unnamed)'"), std::string::npos)
        << e.what();
  }
  // Its own step request is dropped and counted; the world did not move.
  omni::step_request_t step{};
  step.sequence = 1;
  step.ticks = 5;
  bus.publish(first + "/STEP", &step);
  while (bus.handleTimeout(10) > 0) {
  }
  EXPECT_EQ(node.server(0).messages_dropped(), 1);
  EXPECT_EQ(node.steps(), 0);
}

// A viewer watches a member: the world's steps bring its ticks; it sends no step request of its own.
TEST(LcmTeamTest, AWatchedMemberIsWaitedForNotStepped) {
  const Loaded l = load(std::string(OMNI_SOURCE_DIR) + "/scenarios/team-cross.yaml", "");
  const TeamSetup t = team_setup(l);
  lcm::LCM bus("memq://");
  link::WorldNode node(bus, world_members(l, t), world_options(t, ""));
  link::LcmLink::Options o{l.scenario.team[0].name, false, 1.0, std::nullopt, 0};
  o.watch = true;
  link::LcmLink watcher(bus, o);
  omni::world_step_t step{};
  step.client = 9;
  step.sequence = 1;
  step.max_steps = 100;
  bus.publish("WORLD_STEP", &step);
  link::TickSample tick;
  ASSERT_EQ(watcher.next(tick), link::LinkStatus::kOk);
  EXPECT_EQ(tick.telemetry.sequence, 2u);  // the tick after the one at t = 0
  EXPECT_TRUE(tick.truth.has_value());
  EXPECT_EQ(node.server(0).messages_dropped(), 0);  // no step request of its own
  EXPECT_EQ(node.steps(), 15);                      // one firmware period of 15 physics steps
}

// In real time the bench takes its members' ticks from the world's word after each step, never from
// its once-a-second status (which repeats the last step's ticks, already taken: found when a
// real-time team run lost a member "before the first segment").
TEST(LcmTeamTest, InRealTimeTheWorldsStatusOpensNoGate) {
  const Loaded l = load(std::string(OMNI_SOURCE_DIR) + "/scenarios/team-cross.yaml", "");
  const TeamSetup t = team_setup(l);
  lcm::LCM bus("memq://");
  link::WorldNode::Options options = world_options(t, "");
  options.lockstep = false;
  link::WorldNode node(bus, world_members(l, t), options);
  const std::unique_ptr<bench::TeamWorld> team = make_lcm_team_world(bus, lcm_team_spec(l, t, "", false, 1.0));
  std::vector<std::unique_ptr<link::RobotLink>> links;
  for (std::size_t i = 0; i < t.robots.size(); ++i) {
    links.push_back(team->make_link(i, bench::Case{l.scenario.team[i].name, {}, {}, {}}, 1));
  }
  for (int k = 0; k < 3; ++k) {
    while (!node.step()) {
    }
    node.publish_world(0, 0, 1);  // after the step, as run() does
    node.publish_world();         // the status, with the same ticks
    team->step();
    for (const auto& link : links) {
      ASSERT_TRUE(link->tick_gate()->ready) << k;
      link::TickSample tick;
      EXPECT_EQ(link->next(tick), link::LinkStatus::kOk) << k;
      EXPECT_EQ(tick.telemetry.sequence, static_cast<std::uint32_t>(k + 2));
    }
  }
}

// The world goes away mid-run (omni-sim --world stopped): every member's run ends lost, saying why,
// rather than the whole run throwing away what it had (found by the new-user trial: a run folder
// left empty).
TEST(LcmTeamTest, AWorldThatStopsAnsweringEndsEveryMembersRunSayingWhy) {
  const Loaded l = load(std::string(OMNI_SOURCE_DIR) + "/scenarios/team-cross.yaml", "");
  const TeamSetup t = team_setup(l);
  lcm::LCM bus("memq://");
  auto node = std::make_unique<link::WorldNode>(bus, world_members(l, t), world_options(t, ""));
  const std::unique_ptr<bench::TeamWorld> team = make_lcm_team_world(bus, lcm_team_spec(l, t, "", true, 0.2));
  std::vector<std::unique_ptr<link::RobotLink>> links;
  for (std::size_t i = 0; i < t.robots.size(); ++i) {
    links.push_back(team->make_link(i, bench::Case{l.scenario.team[i].name, {}, {}, {}}, 1));
  }
  node.reset();  // the world is gone
  team->step();
  for (const auto& link : links) {
    ASSERT_TRUE(link->tick_gate()->ready);
    link::TickSample tick;
    EXPECT_EQ(link->next(tick), link::LinkStatus::kLost);
    EXPECT_NE(link->why_lost().find("the team's world on WORLD did not answer within 0.20 s"), std::string::npos)
        << link->why_lost();
  }
}

TEST(LcmTeamTest, AMemberThatJoinsOutOfOrderIsRefusedAndABadStepRequestDropped) {
  const Loaded l = load(std::string(OMNI_SOURCE_DIR) + "/scenarios/team-cross.yaml", "");
  const TeamSetup t = team_setup(l);
  lcm::LCM bus("memq://");
  link::WorldNode node(bus, world_members(l, t), world_options(t, ""));
  const std::unique_ptr<bench::TeamWorld> team = make_lcm_team_world(bus, lcm_team_spec(l, t, "", true, 1.0));
  const bench::Case c{l.scenario.team[1].name, {}, {}, {}};
  try {
    (void)team->make_link(1, c, 1);  // member 2 before member 1's reset began a world
    FAIL() << "a member out of order joined the world";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("its world did not take its reset"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(node.complete());  // the world built at start stands
  omni::world_step_t bad{};
  bad.sequence = 1;
  bad.max_steps = link::kMaxWorldSteps + 1;
  bus.publish("WORLD_STEP", &bad);
  while (bus.handleTimeout(10) > 0) {
  }
  EXPECT_EQ(node.messages_dropped(), 1);
  EXPECT_EQ(node.steps(), 0);
}

}  // namespace
}  // namespace omni::rig
