#include "omni/link/log_replay.hpp"

#include <lcm/lcm-cpp.hpp>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "omni/link/lcm_codec.hpp"

namespace omni::link {
namespace {

template <typename Message>
void write(lcm::LogFile& log, const std::string& channel, const Message& m, std::int64_t t) {
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(buffer.data(), 0, static_cast<int>(buffer.size()));
  lcm::LogEvent event{};
  event.timestamp = t;
  event.channel = channel;
  event.datalen = static_cast<std::int32_t>(buffer.size());
  event.data = buffer.data();
  log.writeEvent(&event);
}

// A recording: status, some telemetry from before the run, the run's first command, its ticks.
std::string record(const std::vector<std::uint32_t>& run_ticks) {
  const std::string path = ::testing::TempDir() + "omni_replay_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".lcmlog";
  lcm::LogFile log(path, "w");
  omni::status_t status{};
  RobotInfo info;
  info.name = "r";
  info.simulated = true;
  encode_info(info, status);
  write(log, "r/STATUS", status, 1);
  Telemetry early;
  early.sequence = 3;
  write(log, "r/TELEMETRY", encode_telemetry(early, 0), 2);  // before the run: skipped
  write(log, "r/COMMAND", encode_command(firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, 1), 3), 3);
  for (std::uint32_t s : run_ticks) {
    Telemetry t;
    t.sequence = s;
    t.counts[0] = static_cast<std::int32_t>(s * 10);
    t.command_sequence = 1;  // the run's first command in force
    write(log, "r/TELEMETRY", encode_telemetry(t, s * 15000LL), 4 + s);
    TruthSample g;
    g.X_WB.x = s;
    write(log, "r/GROUND_TRUTH", encode_ground_truth(g, static_cast<std::int32_t>(s)), 4 + s);
  }
  return path;
}

TEST(LogReplayLinkTest, ServesTheRunsTicksWithTheirTruth) {
  LogReplayLink dut(record({4, 5, 6}), "r");
  EXPECT_EQ(dut.size(), 3u);
  EXPECT_TRUE(dut.info().simulated);
  Telemetry t;
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  EXPECT_EQ(t.sequence, 4u);
  EXPECT_EQ(t.counts[0], 40);
  EXPECT_EQ(dut.ground_truth()->X_WB.x, 4.0);
  EXPECT_EQ(dut.time_us(), 60000u);
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  EXPECT_EQ(dut.next(t), LinkStatus::kLost);  // the end of the recording
}

TEST(LogReplayLinkTest, RefusesARecordingWithLostTicks) {
  try {
    LogReplayLink dut(record({4, 5, 7}), "r");
    ADD_FAILURE() << "accepted a gap";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lost 1 tick(s) after tick 5"), std::string::npos) << e.what();
  }
}

TEST(LogReplayLinkTest, RefusesAnUnreadableFile) {
  EXPECT_THROW(LogReplayLink("/nonexistent/x.lcmlog", "r"), std::runtime_error);
}

}  // namespace
}  // namespace omni::link
