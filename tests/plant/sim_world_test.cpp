// Many robots in one Box2D world (omni/plant/sim_world.hpp): each robot's numbers are the ones it
// gives alone, bit for bit, with walls, corners and robots on top of each other; robots join and
// leave mid-run; a robot that does not fit the world is refused; Box2D's profile timer is free,
// and one body needs one velocity iteration.
#include "omni/plant/sim_world.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <thread>
#include <vector>

#include <box2d/b2_timer.h>
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include "omni/plant/sim_robot.hpp"

namespace omni::plant {
namespace {

using firmware::Mode;

// A square pen 1.2 m wide around the origin: walls the robots drive into, and corners.
ArenaConfig pen() {
  ArenaConfig a;
  a.boxes = {{0.0, 0.6, 0.65, 0.05, 0.0}, {0.0, -0.6, 0.65, 0.05, 0.0},
             {0.6, 0.0, 0.05, 0.65, 0.0}, {-0.6, 0.0, 0.05, 0.65, 0.0}};
  a.circles = {{0.2, 0.25, 0.04}};
  return a;
}

struct Drive {
  std::uint64_t seed;
  Pose2 start;
  Mode mode;
  double a, b, c;
};

RobotConfig robot(const Drive& d, const ArenaConfig& arena) {
  RobotConfig c;
  c.firmware.command_timeout_s = 0.0;
  c.sim.seed = d.seed;
  c.sim.start_pose = d.start;
  c.tolerances.wheel_radius_sd = 0.01;
  c.tolerances.motor_constant_sd = 0.03;
  c.arena = arena;
  return c;
}

// Everything a tick shows, as bytes: telemetry and ground truth.
void record(const SimRobot& r, std::vector<unsigned char>& out) {
  const auto put = [&out](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    out.insert(out.end(), b, b + n);
  };
  const auto& t = r.telemetry();
  put(t.counts, sizeof t.counts);
  put(t.measured_rad_s, sizeof t.measured_rad_s);
  put(t.pwm, sizeof t.pwm);
  const GroundTruth g = r.ground_truth();
  put(&g.X_WB, sizeof g.X_WB);
  put(&g.twist_B, sizeof g.twist_B);
  put(g.wheel_speed_rad_s.data(), sizeof g.wheel_speed_rad_s);
  put(g.current_a.data(), sizeof g.current_a);
  put(&g.energy_j, sizeof g.energy_j);
  put(&g.contact_impulse_n_s, sizeof g.contact_impulse_n_s);
  out.push_back(g.contact ? 1 : 0);
}

// Toward walls, into a corner, around the post, and two robots started on the same spot.
const std::vector<Drive> kDrives = {
    {1, {0.0, 0.0, 0.0}, Mode::kBodyTwist, -0.6, 0.0, 0.0},       // into the -x wall
    {2, {0.1, 0.1, 0.3}, Mode::kBodyTwist, 0.5, 0.5, 0.0},        // into a corner
    {3, {0.0, 0.0, 0.0}, Mode::kBodyTwist, 0.0, 0.4, 1.5},        // same spot as the first
    {4, {-0.2, -0.3, 1.0}, Mode::kRawPwm, 255, -255, 60},         // fast, skidding into walls
    {5, {0.2, 0.0, -0.5}, Mode::kBodyTwist, 0.0, 0.6, 0.0},       // into the post
};

std::vector<unsigned char> alone(const Drive& d, int ticks, const ArenaConfig& arena) {
  SimRobot r(robot(d, arena));
  (void)r.send(firmware::make_command(d.mode, d.a, d.b, d.c, 1));
  std::vector<unsigned char> out;
  for (int k = 0; k < ticks; ++k) {
    r.advance_tick();
    record(r, out);
  }
  return out;
}

// Every drive at once, each robot recorded tick by tick; step() steps them all.
template <typename Join, typename Step>
std::vector<std::vector<unsigned char>> together(int ticks, const ArenaConfig& arena, Join join, Step step) {
  std::vector<SimRobot*> robots(kDrives.size(), nullptr);
  std::vector<std::vector<unsigned char>> seen(kDrives.size());
  for (std::size_t i = 0; i < kDrives.size(); ++i) {
    const Drive& d = kDrives[i];
    robots[i] = &join(robot(d, arena), [&seen, &robots, i] { record(*robots[i], seen[i]); });
    (void)robots[i]->send(firmware::make_command(d.mode, d.a, d.b, d.c, 1));
  }
  const std::size_t per_tick = alone(kDrives[0], 1, arena).size();
  while (seen[0].size() < per_tick * static_cast<std::size_t>(ticks)) {
    step();
  }
  return seen;
}

TEST(SimWorldTest, EachRobotOnASharedOpenFloorGivesTheNumbersItGivesAlone) {
  // Robots started on the same spot and skidding: they would collide, and must not.
  constexpr int kTicks = 300;
  SimWorld world(ArenaConfig{}, 0.001);
  const auto seen = together(
      kTicks, ArenaConfig{},
      [&world](const RobotConfig& c, SimWorld::OnTick f) -> SimRobot& { return world.add(c, std::move(f)); },
      [&world] { world.step(); });
  for (std::size_t i = 0; i < kDrives.size(); ++i) {
    SCOPED_TRACE(i);
    const std::vector<unsigned char> expected = alone(kDrives[i], kTicks, ArenaConfig{});
    ASSERT_EQ(seen[i].size(), expected.size());
    EXPECT_TRUE(std::memcmp(seen[i].data(), expected.data(), expected.size()) == 0);
  }
}

TEST(SimWorldTest, InThePoolEachRobotWithWallsGivesTheNumbersItGivesAlone) {
  constexpr int kTicks = 300;  // 4.5 s: every robot reaches a wall, a corner or the post
  SimWorldPool pool;
  std::vector<const SimRobot*> robots;
  const auto seen = together(
      kTicks, pen(),
      [&pool, &robots](const RobotConfig& c, SimWorld::OnTick f) -> SimRobot& {
        SimRobot& r = pool.world_for(c).add(c, std::move(f));
        robots.push_back(&r);
        return r;
      },
      [&pool] { pool.step(); });
  int touched = 0;
  for (std::size_t i = 0; i < kDrives.size(); ++i) {
    SCOPED_TRACE(i);
    const std::vector<unsigned char> expected = alone(kDrives[i], kTicks, pen());
    ASSERT_EQ(seen[i].size(), expected.size());
    EXPECT_TRUE(std::memcmp(seen[i].data(), expected.data(), expected.size()) == 0);
    touched += robots[i]->ground_truth().contact_impulse_n_s > 0.0 ? 1 : 0;
  }
  EXPECT_EQ(touched, static_cast<int>(kDrives.size()));  // every robot met the arena
}

TEST(SimWorldTest, RobotsThatJoinAndLeaveMidRunChangeNoOtherRobotsNumbers) {
  constexpr int kTicks = 200;
  SimWorld world(ArenaConfig{}, 0.001);
  bool first_ticked = false;
  SimRobot* first = &world.add(robot(kDrives[1], ArenaConfig{}), [&first_ticked] { first_ticked = true; });
  (void)first->send(firmware::make_command(kDrives[1].mode, kDrives[1].a, kDrives[1].b, kDrives[1].c, 1));
  std::vector<unsigned char> seen;
  SimRobot* late = nullptr;
  std::vector<unsigned char> late_seen;
  for (int tick = 0; tick < kTicks;) {
    first_ticked = false;
    world.step();
    if (first_ticked) {
      record(*first, seen);
      ++tick;
      if (tick == 50) {  // another robot joins at the first's tick 50 and leaves at 120
        late = &world.add(robot(kDrives[3], ArenaConfig{}), [&late, &late_seen] { record(*late, late_seen); });
        (void)late->send(firmware::make_command(kDrives[3].mode, kDrives[3].a, kDrives[3].b, kDrives[3].c, 1));
      } else if (tick == 120) {
        world.remove(*late);
        late = nullptr;
      }
    }
  }
  EXPECT_EQ(world.size(), 1u);
  const std::vector<unsigned char> expected = alone(kDrives[1], kTicks, ArenaConfig{});
  ASSERT_EQ(seen.size(), expected.size());
  EXPECT_TRUE(std::memcmp(seen.data(), expected.data(), expected.size()) == 0);
  const std::vector<unsigned char> late_alone = alone(kDrives[3], 70, ArenaConfig{});
  ASSERT_EQ(late_seen.size(), late_alone.size());
  EXPECT_TRUE(std::memcmp(late_seen.data(), late_alone.data(), late_alone.size()) == 0);
}

TEST(SimWorldTest, ARobotOfAnotherArenaOrPhysicsStepIsRefused) {
  SimWorld world(pen(), 0.001);
  RobotConfig other = robot(kDrives[0], ArenaConfig{});
  EXPECT_THROW((void)world.add(other), std::invalid_argument);
  RobotConfig slower = robot(kDrives[0], pen());
  slower.sim.physics_dt_s = 0.0005;
  EXPECT_THROW((void)world.add(slower), std::invalid_argument);
  EXPECT_EQ(world.size(), 0u);
}

TEST(SimWorldTest, APoolSharesOneWorldOnAnOpenFloorAndGivesEachRobotWithWallsItsOwn) {
  SimWorldPool pool;
  SimWorld& open = pool.world_for(robot(kDrives[0], ArenaConfig{}));
  EXPECT_EQ(&open, &pool.world_for(robot(kDrives[2], ArenaConfig{})));
  SimWorld& walled = pool.world_for(robot(kDrives[0], pen()));
  EXPECT_NE(&walled, &open);
  const SimRobot& in_open = open.add(robot(kDrives[0], ArenaConfig{}));
  const SimRobot& in_walled = walled.add(robot(kDrives[0], pen()));
  EXPECT_THROW((void)walled.add(robot(kDrives[1], pen())), std::invalid_argument);  // its own
  EXPECT_NE(&walled, &pool.world_for(robot(kDrives[1], pen())));
  EXPECT_EQ(pool.robots(), 2u);
  pool.step();
  EXPECT_EQ(in_open.steps(), 1);
  EXPECT_EQ(in_walled.steps(), 1);
}

// A team's world (robots collide) of one robot is the robot alone, walls, corners and posts too.
TEST(SimWorldTest, ATeamOfOneRobotGivesTheNumbersItGivesAlone) {
  for (const Drive& d : kDrives) {
    const std::unique_ptr<SimWorld> team = SimWorld::team(pen(), 0.001);
    std::vector<unsigned char> seen;
    SimRobot* r = nullptr;
    r = &team->add(robot(d, pen()), [&seen, &r] { record(*r, seen); });
    (void)r->send(firmware::make_command(d.mode, d.a, d.b, d.c, 1));
    const std::vector<unsigned char> want = alone(d, 300, pen());
    while (seen.size() < want.size()) {
      team->step();
    }
    EXPECT_TRUE(seen == want) << "drive of seed " << d.seed;
  }
}

// The world-frame momentum of a robot's chassis, from its ground truth.
Eigen::Vector2d momentum(const SimRobot& r, double mass_kg) {
  const GroundTruth g = r.ground_truth();
  const double c = std::cos(g.X_WB.theta);
  const double s = std::sin(g.X_WB.theta);
  return mass_kg * Eigen::Vector2d(c * g.twist_B.vx - s * g.twist_B.vy, s * g.twist_B.vx + c * g.twist_B.vy);
}

// Two robots driven at each other: in a team's world they collide and stop against each other; the
// impact's step conserves their momentum but for the floor's small impulses in that step, and leaves
// them with no closing speed (Box2D's restitution of 0). In any other world they pass through.
TEST(SimWorldTest, TwoRobotsDrivenHeadOnInATeamsWorldCollideAndStop) {
  for (const bool team : {true, false}) {
    const std::unique_ptr<SimWorld> world =
        team ? SimWorld::team(ArenaConfig{}, 0.001) : std::make_unique<SimWorld>(ArenaConfig{}, 0.001);
    RobotConfig a;
    a.firmware.command_timeout_s = 0.0;
    a.sim.start_pose = {-0.4, 0.0, 0.0};
    RobotConfig b = a;
    b.sim.seed = 2;
    b.sim.start_pose = {0.4, 0.0, std::numbers::pi};  // facing a
    SimRobot& ra = world->add(a);
    SimRobot& rb = world->add(b);
    for (SimRobot* r : {&ra, &rb}) {
      (void)r->send(firmware::make_command(Mode::kBodyTwist, 0.5, 0.0, 0.0, 1));
    }
    const double m = a.chassis.mass_kg;
    bool hit = false;
    for (int step = 0; step < 4000 && !hit; ++step) {
      const Eigen::Vector2d pa = momentum(ra, m);
      const Eigen::Vector2d pb = momentum(rb, m);
      const double closing = (pa.x() - pb.x()) / m;
      world->step();
      hit = ra.ground_truth().contact;
      if (hit) {
        const Eigen::Vector2d dpa = momentum(ra, m) - pa;
        const Eigen::Vector2d dpb = momentum(rb, m) - pb;
        EXPECT_GT(closing, 0.5);  // they were closing at about 2 x 0.5 m/s
        EXPECT_GT(dpa.norm(), 0.4 * m * closing / 2.0);  // the impact took most of a's momentum
        EXPECT_LT((dpa + dpb).norm(), 0.05 * dpa.norm());  // what one lost the other took
        EXPECT_LT(std::abs(momentum(ra, m).x() - momentum(rb, m).x()) / m, 0.1 * closing);  // no bounce
        EXPECT_TRUE(rb.ground_truth().contact);
      }
    }
    EXPECT_EQ(hit, team) << (team ? "the team's robots never met" : "robots of a sweep's world collided");
    if (!team) {
      continue;
    }
    for (int step = 0; step < 1000; ++step) {
      world->step();
    }
    const GroundTruth ga = ra.ground_truth();
    const GroundTruth gb = rb.ground_truth();
    const double gap = gb.X_WB.x - ga.X_WB.x;
    EXPECT_GT(gap, 2.0 * a.chassis.collision_radius_m - 0.01);  // against each other, not through
    EXPECT_LT(gap, 2.0 * a.chassis.collision_radius_m + 0.01);
    EXPECT_LT(std::hypot(ga.twist_B.vx, ga.twist_B.vy), 0.05);  // stopped, pushing
    EXPECT_LT(std::hypot(gb.twist_B.vx, gb.twist_B.vy), 0.05);
    EXPECT_GT(ga.contact_impulse_n_s, 0.5);
  }
}

// A robot's contact flag is kept from a count of its touching contacts (Box2D's begin and end of
// each), not a walk of every contact it has: three robots driven into each other in a team's world
// show the flag exactly while the world lists them touching, and when one is taken away while it
// touches, the one it pushed is free of it at the next step.
TEST(SimWorldTest, ARobotsContactFlagFollowsItsTouchingContacts) {
  const std::unique_ptr<SimWorld> world = SimWorld::team(ArenaConfig{}, 0.001);
  std::vector<SimRobot*> robots;
  const Pose2 starts[] = {{-0.45, 0.0, 0.0}, {0.45, 0.0, std::numbers::pi}, {0.0, 0.5, -0.5 * std::numbers::pi}};
  for (std::size_t i = 0; i < 3; ++i) {
    RobotConfig c;
    c.firmware.command_timeout_s = 0.0;
    c.sim.seed = i + 1;
    c.sim.start_pose = starts[i];
    robots.push_back(&world->add(c));
    (void)robots.back()->send(firmware::make_command(Mode::kBodyTwist, 0.4, 0.0, 0.0, 1));  // to the middle
  }
  int touching_steps = 0;
  for (int step = 0; step < 3000; ++step) {
    world->step();
    std::vector<bool> listed(robots.size(), false);
    for (const SimWorld::RobotContact& c : world->robot_contacts()) {
      for (std::size_t i = 0; i < robots.size(); ++i) {
        listed[i] = listed[i] || c.a == robots[i] || c.b == robots[i];
      }
    }
    for (std::size_t i = 0; i < robots.size(); ++i) {
      ASSERT_EQ(robots[i]->ground_truth().contact, listed[i]) << "robot " << i << ", step " << step;
    }
    touching_steps += listed[0] ? 1 : 0;
  }
  EXPECT_GT(touching_steps, 1000);  // they met and kept pushing
  ASSERT_TRUE(robots[0]->ground_truth().contact);
  // Take away all but the first while they touch it: it walks nothing touching from the next step.
  world->remove(*robots[2]);
  world->remove(*robots[1]);
  world->step();
  EXPECT_FALSE(robots[0]->ground_truth().contact);
}

}  // namespace
}  // namespace omni::plant

namespace omni::plant {
namespace {

// Box2D's profile timer is plant_world.cpp's, which costs nothing: Box2D itself calls it (a world's
// step profile reads 0 after steps that took time), and it never reads the clock.
TEST(Box2dTimerTest, Box2dsOwnCallsTakeTheFreeTimer) {
  b2World world(b2Vec2(0.0f, 0.0f));
  for (int i = 0; i < 50; ++i) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position.Set(0.5f * static_cast<float>(i), 0.0f);
    b2CircleShape circle;
    circle.m_radius = 0.2f;
    world.CreateBody(&def)->CreateFixture(&circle, 1.0f);
  }
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(20)) {
    world.Step(0.001f, 8, 3);
  }
  EXPECT_EQ(world.GetProfile().step, 0.0f);  // the library's timer: about 20 ms over the last steps' sum
  EXPECT_EQ(world.GetProfile().solve, 0.0f);
  const b2Timer timer;
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(timer.GetMilliseconds(), 0.0f);
}


// Why PlantWorld steps a world of one body with one velocity iteration: Box2D's iterations solve
// contacts and joints, and one body has neither, so one iteration and eight give the same bits. A
// body driven as a chassis is (its velocity set before each step, spinning), 2000 steps; the same
// two bodies in one world, where their contact is iterated, part after they touch.
TEST(Box2dIterationsTest, OneBodyStepsTheSameWithOneVelocityIterationAsWithEight) {
  const auto run = [](int velocity_iterations, bool two) {
    b2World world(b2Vec2(0.0f, 0.0f));
    world.SetContinuousPhysics(false);
    std::vector<b2Body*> bodies;
    for (int i = 0; i < (two ? 2 : 1); ++i) {
      b2BodyDef def;
      def.type = b2_dynamicBody;
      def.position.Set(0.3f * static_cast<float>(i), 0.0f);
      b2CircleShape circle;
      circle.m_radius = 0.16f;
      bodies.push_back(world.CreateBody(&def));
      bodies.back()->CreateFixture(&circle, 1.0f);
    }
    std::vector<float> trace;
    for (int k = 0; k < 2000; ++k) {
      const float t = 0.001f * static_cast<float>(k);
      bodies[0]->SetLinearVelocity(b2Vec2(0.4f * std::cos(3.0f * t), 0.3f * std::sin(2.0f * t)));
      bodies[0]->SetAngularVelocity(2.0f * std::sin(t));
      world.Step(0.001f, velocity_iterations, 3);
      for (const b2Body* b : bodies) {
        trace.insert(trace.end(), {b->GetPosition().x, b->GetPosition().y, b->GetAngle(),
                                   b->GetLinearVelocity().x, b->GetAngularVelocity()});
      }
    }
    return trace;
  };
  const std::vector<float> eight = run(8, false);
  const std::vector<float> one = run(1, false);
  ASSERT_EQ(one.size(), eight.size());
  EXPECT_EQ(std::memcmp(one.data(), eight.data(), one.size() * sizeof(float)), 0);
  // The check can fail: with a contact to solve, the count moves the numbers.
  const std::vector<float> two_eight = run(8, true);
  const std::vector<float> two_one = run(1, true);
  EXPECT_NE(std::memcmp(two_one.data(), two_eight.data(), two_one.size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace omni::plant
