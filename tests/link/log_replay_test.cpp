#include "omni/link/log_replay.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/lcm_log.hpp"
#include "../support/onboard_goto.hpp"

#include "omni/bench/experiment.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/lcm_link.hpp"
#include "omni/link/sim_node.hpp"

namespace omni::link {
namespace {

using omni::testing::Recorder;
using omni::testing::write;

// A recording: status, some telemetry from before the run, the run's first command, its ticks (in
// epoch 1, as after a reset); with late_after, a telemetry and truth of the epoch before the reset
// (sequence 68) arrives late after that tick.
std::string record(const std::vector<std::uint32_t>& run_ticks, int late_after = -1) {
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
  write(log, "r/TELEMETRY", encode_telemetry(early, 0, 0), 2);  // before the run: skipped
  write(log, "r/COMMAND", encode_command(firmware::make_command(firmware::Mode::kStop, 0.0, 0.0, 0.0, 1), 3), 3);
  for (std::uint32_t s : run_ticks) {
    Telemetry t;
    t.sequence = s;
    t.counts[0] = static_cast<std::int32_t>(s * 10);
    t.command_sequence = 1;  // the run's first command in force
    write(log, "r/TELEMETRY", encode_telemetry(t, s * 15000LL, 1), 4 + s);
    TruthSample g;
    g.X_WB.x = s;
    write(log, "r/GROUND_TRUTH", encode_ground_truth(g, 1, static_cast<std::int32_t>(s)), 4 + s);
    if (static_cast<int>(s) == late_after) {
      Telemetry stale;
      stale.sequence = 68;
      stale.command_sequence = 1;
      write(log, "r/TELEMETRY", encode_telemetry(stale, 68 * 15000LL, 0), 4 + s);
      TruthSample wrong;
      wrong.X_WB.x = -1.0;
      write(log, "r/GROUND_TRUTH", encode_ground_truth(wrong, 0, static_cast<std::int32_t>(s)), 4 + s);
    }
  }
  return path;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// A sync word and a header whose channel and data lengths are the ones given.
std::string bad_header(std::uint32_t channel_length, std::uint32_t data_length) {
  std::string h = {'\xED', '\xA1', '\xDA', '\x01'};
  h += std::string(16, '\0');  // event number, timestamp
  for (const std::uint32_t v : {channel_length, data_length}) {
    for (int shift = 24; shift >= 0; shift -= 8) {
      h += static_cast<char>((v >> shift) & 0xFFu);
    }
  }
  return h + "r/TELEMETRY";
}

// LCM 1.3.1's own reader wrote through a null pointer on a data length of 2^31-1 or below 0
// (fuzz_lcm_log); headers that do not fit the file are passed over, and the events after them read.
TEST(LogReplayLinkTest, HeadersWhoseLengthsDoNotFitTheFileArePassedOver) {
  const std::string path = record({4, 5, 6});
  const std::string good = slurp(path);
  spit(path, bad_header(11, 0x7FFFFFFFu) + bad_header(11, 0xFFFFFFFFu) + bad_header(0x80000000u, 4) +
                 bad_header(0, 4) + bad_header(11, 1u << 30) + good);
  LogReplayLink dut(path, "r");
  EXPECT_EQ(dut.size(), 3u);
  // Only those: the whole file made of them holds no events at all.
  spit(path, bad_header(11, 0x7FFFFFFFu) + bad_header(11, 0xFFFFFFFFu));
  EXPECT_THROW(LogReplayLink(path, "r"), std::runtime_error);
}

// A recording cut off in its last event (the logger killed): the events before it are read.
TEST(LogReplayLinkTest, ARecordingCutOffMidEventKeepsTheEventsBeforeIt) {
  const std::string path = record({4, 5, 6});
  const std::string good = slurp(path);
  spit(path, good.substr(0, good.size() - 5));  // into tick 6's GROUND_TRUTH
  LogReplayLink dut(path, "r");
  ASSERT_EQ(dut.size(), 3u);
  TickSample t;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(dut.next(t), LinkStatus::kOk);
    EXPECT_EQ(t.truth.has_value(), k < 2) << "tick " << t.telemetry.sequence;
  }
}

TEST(LogReplayLinkTest, ServesTheRunsTicksWithTheirTruth) {
  LogReplayLink dut(record({4, 5, 6}), "r");
  EXPECT_EQ(dut.size(), 3u);
  EXPECT_TRUE(dut.info().simulated);
  TickSample t;
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  // What record() wrote for sequence s = 4: counts 10 s, x = s m, utime s x 15 ms.
  EXPECT_EQ(t.telemetry.sequence, 4u);
  EXPECT_EQ(t.telemetry.counts[0], 40);
  EXPECT_EQ(t.truth->X_WB.x, 4.0);
  EXPECT_EQ(t.utime_us, 60000u);
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  EXPECT_EQ(dut.next(t), LinkStatus::kLost);  // the end of the recording
}

TEST(LogReplayLinkTest, ATickOfAnotherEpochIsNotTheRunsNorIsItsTruth) {
  LogReplayLink dut(record({4, 5, 6}, 4), "r");
  ASSERT_EQ(dut.size(), 3u);  // not refused as a gap, and the stale tick not served
  TickSample t;
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  EXPECT_EQ(t.telemetry.sequence, 4u);
  EXPECT_EQ(t.truth->X_WB.x, 4.0);  // not the old epoch's truth for sequence 4
  ASSERT_EQ(dut.next(t), LinkStatus::kOk);
  EXPECT_EQ(t.telemetry.sequence, 5u);
}

TEST(LogReplayLinkTest, RefusesARecordingWithLostTicks) {
  try {
    LogReplayLink dut(record({4, 5, 7}), "r");
    ADD_FAILURE() << "accepted a gap";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lost 1 tick(s) after tick 5"), std::string::npos) << e.what();
  }
}

TEST(LogReplayLinkTest, AnOnboardRunReplaysFromItsRecordingToTheLiveMetrics) {
  // tracker: robot: the replay takes the pose the runner sets (the recording holds what the robot
  // did with it: its pose, reference and motion state in every telemetry).
  bench::Scenario s = testing::onboard_goto(0.3, -0.2);
  s.sequence[0].motion.tolerance.position_m = 0.02;
  s.sequence[0].motion.tolerance.heading_deg = 10.0;  // it arrives 3 to 4 deg off
  bench::Segment rest;
  rest.until.value = 0.2;
  s.sequence.push_back(rest);
  const plant::RobotConfig robot;
  bench::ScenarioOptions options;
  options.motion = bench::MotionSetup{robot.motion, robot.firmware.pwm_limit};
  const std::string path = ::testing::TempDir() + "omni_replay_onboard.lcmlog";
  bench::ScenarioResult live;
  {
    lcm::LogFile log(path, "w");
    Recorder recorder{&log};
    lcm::LCM bus("memq://");
    lcm::Subscription* all = bus.subscribe("robot/.*", &Recorder::on, &recorder);
    all->setQueueCapacity(kQueueCapacity);
    SimNode node(bus, robot, SimNode::Options{"robot", true, "test", {}, {}});
    live = bench::run_scenario(
        s,
        [&bus](const bench::Case&, std::uint64_t seed) {
          RobotSetup reset;
          reset.seed = seed;
          return std::unique_ptr<RobotLink>(new LcmLink(bus, LcmLink::Options{"robot", true, 0.5, reset, 0}));
        },
        4, options);
    while (bus.handleTimeout(10) > 0) {  // the last messages into the log
    }
    bus.unsubscribe(all);
  }
  ASSERT_TRUE(live.complete()) << live.cases[0].run.incomplete_reason;
  const bench::ScenarioResult replayed = bench::run_scenario(
      s,
      [&path](const bench::Case&, std::uint64_t) {
        return std::unique_ptr<RobotLink>(new LogReplayLink(path, "robot"));
      },
      4, options);
  ASSERT_TRUE(replayed.complete()) << replayed.cases[0].run.incomplete_reason;
  const bench::Metrics& a = live.cases[0].metrics;
  const bench::Metrics& b = replayed.cases[0].metrics;
  EXPECT_EQ(a.get("segments_timed_out"), 0.0);
  EXPECT_TRUE(std::isfinite(a.get("tracking.final_position_error_m")));
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t k = 0; k < a.values.size(); ++k) {
    const double x = a.values[k].second;
    const double y = b.values[k].second;
    EXPECT_EQ(a.values[k].first, b.values[k].first);
    EXPECT_TRUE(std::memcmp(&x, &y, sizeof x) == 0 || (std::isnan(x) && std::isnan(y)))
        << a.values[k].first << ": " << x << " vs " << y;
  }
}

TEST(LogReplayLinkTest, RefusesAnUnreadableFile) {
  EXPECT_THROW(LogReplayLink("/nonexistent/x.lcmlog", "r"), std::runtime_error);
}

// A file that is not an LCM log at all (text, random bytes) is told so, not asked whether the
// recording began late (which a log with events but none of the run's is asked).
TEST(LogReplayLinkTest, AFileWithNoEventIsNotAnLcmLog) {
  const std::string path = record({4, 5, 6});
  for (const std::string& text : {std::string("time,x,y\n0,1,2\n"), std::string(4096, '\x5a')}) {
    spit(path, text);
    try {
      LogReplayLink dut(path, "r");
      ADD_FAILURE() << "read";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(path + ": not an LCM log: it holds no event"));
    }
  }
  spit(path, slurp(record({4, 5, 6})));
  try {
    LogReplayLink dut(path, "other");  // events, none on this robot's channels
    ADD_FAILURE() << "read";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("was the recording started after the run?"));
  }
}

}  // namespace
}  // namespace omni::link
