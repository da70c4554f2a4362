#include "omni/bench/path_distance.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace omni::bench {
namespace {

// A reference-like polyline: a seeded random walk with turns, steps from 0 (a held reference) to
// a few cm, and points that fall back on the path (a figure-eight crosses itself).
std::vector<PathPoint> walk(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> step(0.0, 0.03);
  std::uniform_real_distribution<double> turn(-0.4, 0.4);
  std::bernoulli_distribution hold(0.1);
  std::vector<PathPoint> out{{0.0, 0.0}};
  double heading = 0.0;
  for (std::size_t k = 1; k < n; ++k) {
    heading += turn(rng);
    const double d = hold(rng) ? 0.0 : step(rng);
    out.push_back({out.back()[0] + d * std::cos(heading), out.back()[1] + d * std::sin(heading)});
  }
  return out;
}

TEST(PolylineDistanceTest, IsThePlainLoopBitForBit) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> off(0.0, 0.05);
  for (const std::size_t n : {1u, 2u, 3u, 9u, 10u, 17u, 100u, 1000u, 5000u}) {
    const std::vector<PathPoint> path = walk(rng, n);
    const PolylineDistance dut(path);
    std::uniform_int_distribution<std::size_t> pick(0, n - 1);
    for (int q = 0; q < 400; ++q) {
      const std::size_t k = pick(rng);
      const double x = path[k][0] + off(rng);
      const double y = path[k][1] + off(rng);
      const double plain = distance_to_polyline(x, y, path);
      // The near index is a hint: the right one, a wrong one and one past the end give the same.
      ASSERT_EQ(dut(x, y, k), plain) << "n " << n << " query " << q;
      ASSERT_EQ(dut(x, y, pick(rng)), plain) << "n " << n << " query " << q;
      ASSERT_EQ(dut(x, y, n + 7), plain) << "n " << n << " query " << q;
    }
  }
}

TEST(PolylineDistanceTest, AWindowOfThePathIsThePlainLoopOverItBitForBit) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> off(0.0, 0.05);
  const std::vector<PathPoint> path = walk(rng, 3000);
  const PolylineDistance dut(path);
  std::uniform_int_distribution<std::size_t> pick(0, path.size() - 1);
  for (int q = 0; q < 2000; ++q) {
    const std::size_t k = pick(rng);
    const std::size_t first = k > 200 ? k - 200 : 0;
    const std::size_t last = std::min(path.size() - 1, k + 200);
    const double x = path[k][0] + off(rng);
    const double y = path[k][1] + off(rng);
    ASSERT_EQ(dut(x, y, k, first, last), distance_to_polyline(x, y, path, first, last)) << "query " << q;
  }
  // A window of one point is the distance to it.
  EXPECT_EQ(dut(1.0, 2.0, 5, 7, 7), std::hypot(1.0 - path[7][0], 2.0 - path[7][1]));
  // Far from the window but near the rest of the path: the window's, not the path's.
  EXPECT_GT(dut(path[2900][0], path[2900][1], 100, 0, 200), 0.0);
}

TEST(PolylineDistanceTest, FarPointsAndPointsOnThePathAreThePlainLoop) {
  std::mt19937_64 rng(12);
  const std::vector<PathPoint> path = walk(rng, 800);
  const PolylineDistance dut(path);
  for (std::size_t k = 0; k < path.size(); k += 37) {
    EXPECT_EQ(dut(path[k][0], path[k][1], 0), 0.0);                   // on a point of the path
    EXPECT_EQ(dut(path[k][0] + 40.0, path[k][1] - 3.0, k),             // far off
              distance_to_polyline(path[k][0] + 40.0, path[k][1] - 3.0, path));
  }
}

TEST(PolylineDistanceTest, NonFiniteOrHugeValuesTakeThePlainLoop) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<PathPoint> path{{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}};
  const PolylineDistance dut(path);
  EXPECT_TRUE(std::isnan(dut(nan, 0.5, 1)) == std::isnan(distance_to_polyline(nan, 0.5, path)));
  EXPECT_EQ(dut(1e200, 0.5, 1), distance_to_polyline(1e200, 0.5, path));
  std::vector<PathPoint> broken{{0.0, 0.0}, {nan, 0.0}, {1.0, 1.0}, {2.0, 1.0}};
  const PolylineDistance with_nan(broken);
  const double a = with_nan(1.5, 1.2, 2);
  const double b = distance_to_polyline(1.5, 1.2, broken);
  EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b)));
}

}  // namespace
}  // namespace omni::bench
