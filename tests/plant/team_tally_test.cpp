#include "omni/plant/team_tally.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "omni/plant/sim_robot.hpp"
#include "omni/plant/sim_world.hpp"

namespace omni::plant {
namespace {

// The least gap of every pair, each pair's hypot taken: what the tally skips some of.
double brute_force_least_gap(const SimWorld& world, double so_far) {
  for (std::size_t i = 0; i < world.size(); ++i) {
    for (std::size_t j = i + 1; j < world.size(); ++j) {
      const Pose2 a = world.robot(i).ground_truth().X_WB;
      const Pose2 b = world.robot(j).ground_truth().X_WB;
      so_far = std::min(so_far, std::hypot(a.x - b.x, a.y - b.y) - world.robot(i).config().chassis.collision_radius_m -
                                    world.robot(j).config().chassis.collision_radius_m);
    }
  }
  return so_far;
}

// Robots of three sizes driving across each other: the tally's least separation is, after every
// step, the one every pair's hypot gives, bit for bit, and its robot contacts begin and end.
TEST(TeamTallyTest, LeastSeparationIsEveryPairsAndContactsAreCounted) {
  const std::unique_ptr<SimWorld> world = SimWorld::team(ArenaConfig{}, 0.001);
  const double radii[] = {0.12, 0.16, 0.2};
  for (int i = 0; i < 7; ++i) {
    RobotConfig c;
    c.firmware.command_timeout_s = 0.0;
    c.chassis.collision_radius_m = radii[i % 3];
    c.sim.seed = static_cast<std::uint64_t>(i + 1);
    c.sim.start_pose = {0.9 * std::cos(i * 0.9), 0.9 * std::sin(i * 0.9), 0.0};
    // Each drives towards the middle (body frame: the start's heading is 0).
    const double vx = -0.4 * std::cos(i * 0.9);
    const double vy = -0.4 * std::sin(i * 0.9);
    (void)world->add(c).send(firmware::make_command(firmware::Mode::kBodyTwist, vx, vy, 0.0));
  }
  TeamTally tally;
  double expected = std::numeric_limits<double>::infinity();
  double time_touching_s = 0.0;
  for (int k = 0; k < 4000; ++k) {
    world->step();
    tally.observe(*world);
    expected = brute_force_least_gap(*world, expected);
    ASSERT_EQ(tally.least_separation_m(), expected) << "step " << k;
    time_touching_s += world->robot_contacts().empty() ? 0.0 : world->physics_dt_s();
  }
  EXPECT_LT(tally.least_separation_m(), 0.01);  // they met in the middle
  EXPECT_GE(tally.robot_contacts(), 1);
  EXPECT_GT(time_touching_s, 0.1);
  EXPECT_EQ(tally.robot_contact_time_s(), time_touching_s);
  EXPECT_GT(tally.max_impulse_n_s(), 0.0);
}

}  // namespace
}  // namespace omni::plant
