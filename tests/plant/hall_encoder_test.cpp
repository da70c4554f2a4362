#include "omni/plant/hall_encoder.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace omni::plant {
namespace {

constexpr double kTurn = 2.0 * std::numbers::pi;

TEST(HallEncoderTest, CountsWholeEdgesBothWays) {
  HallEncoder dut(550.0, 0.0, 0.0, 0.0, 1);
  dut.update(kTurn);  // one turn: 550 edges
  EXPECT_EQ(dut.counts(), 550);
  dut.update(kTurn + 0.9 * kTurn / 550.0);  // not yet the next edge
  EXPECT_EQ(dut.counts(), 550);
  dut.update(-0.5 * kTurn);  // back a turn and a half
  EXPECT_EQ(dut.counts(), -275);
}

TEST(HallEncoderTest, PhaseMovesTheFirstEdge) {
  HallEncoder dut(550.0, 0.75, 0.0, 0.0, 1);
  dut.update(0.3 * kTurn / 550.0);  // 0.3 counts of travel crosses the edge at 0.25
  EXPECT_EQ(dut.counts(), 1);
  EXPECT_EQ(dut.ideal_counts(), 1);
}

TEST(HallEncoderTest, MissedEdgesLoseTheirShareOfCounts) {
  HallEncoder dut(550.0, 0.0, 0.1, 0.0, 42);
  dut.update(100.0 * kTurn);  // 55000 edges, each missed with p = 0.1
  EXPECT_EQ(dut.ideal_counts(), 55000);
  // Binomial: mean 49500, sd sqrt(55000 * 0.1 * 0.9) = 70: five sd is 350.
  EXPECT_NEAR(static_cast<double>(dut.counts()), 49500.0, 350.0);
}

TEST(HallEncoderTest, SpuriousEdgesAddCounts) {
  HallEncoder dut(550.0, 0.0, 0.0, 0.05, 42);
  for (int k = 1; k <= 1000; ++k) {
    dut.update(k * 0.1 * kTurn);  // 55 edges a step
  }
  // 55000 edges, 5 % doubled: mean 57750, sd sqrt(55000 * 0.05 * 0.95) = 51: five sd is 256.
  EXPECT_NEAR(static_cast<double>(dut.counts()), 57750.0, 260.0);
}

}  // namespace
}  // namespace omni::plant
