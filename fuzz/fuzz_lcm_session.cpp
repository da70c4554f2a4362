// libFuzzer: a whole run over LCM against a robot that behaves as the input says. The input is a
// script: how the robot answers the bench's first parameter update (the right answer, a wrong
// client, silence; another period or wheel radius; a lockstep or real-time robot), and then, tick by
// tick, what it publishes: the next telemetry, a duplicate, a gap, a reordered pair, a late tick of
// the epoch before a reset, a tick without its ground truth, silence, a reset by someone else, a
// command of another bench. When the script is used up the robot behaves. The run is a shipped
// scenario or a short one of its own, through omni::rig over memq:// (LcmLink and the runner).
// Invariants, the link's promises: the run returns, or the robot is refused with a message; a run
// either completes with every tick taken once and in order, or ends incomplete with a reason; a
// tick of another epoch is never taken; every metric is a number or NaN with its reason; no call
// waits past the link's timeout.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "fuzz_support.hpp"

#include "omni/bench/experiment.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/link/lcm_bus.hpp"
#include "omni/link/lcm_codec.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/params_t.hpp"
#include "omni/rig/rig.hpp"
#include "omni/step_reply_t.hpp"
#include "omni/step_request_t.hpp"

namespace {

using omni::fuzz::broken;

using omni::link::Channels;

// The link's timeout here, and how far past it a call may return on a loaded machine.
constexpr double kTimeoutS = 0.004;
constexpr double kSlackS = 1.0;
// A tick of another epoch carries this battery voltage: a run that takes one has used it.
constexpr double kForeignMark = 666.0;

// The input, a byte at a time; zeros once it is used up (and then the robot behaves).
class Script {
 public:
  Script(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  [[nodiscard]] bool done() const { return pos_ >= size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

// What the robot does at a tick of the script.
enum class Act : std::uint8_t {
  kNext, kDuplicate, kGap, kReorder, kLateForeign, kNoTruth, kSilence, kResetElsewhere,
  kOtherBench, kCount
};

// A robot on the bus that answers as the script says (single-threaded: its handlers run inside the
// bench's waits on the same memq bus).
class ScriptedRobot {
 public:
  ScriptedRobot(lcm::LCM& bus, Script& script, bool lockstep, std::uint8_t identity)
      : bus_(bus), script_(script), channels_(omni::link::channels_for("f")), lockstep_(lockstep),
        identity_(identity), subscriptions_(bus) {
    subscriptions_.add(channels_.params, &ScriptedRobot::on_params, this);
    subscriptions_.add(channels_.step, &ScriptedRobot::on_step, this);
    subscriptions_.add(channels_.command, &ScriptedRobot::on_command, this);
    info_ = omni::link::robot_info(omni::plant::RobotConfig{});
    info_.bus_name = "f";
    info_.source = "fuzz";
    info_.lockstep = lockstep;
    if (identity % 7 == 1) {
      info_.period_s = 0.02;  // another robot: refused
    } else if (identity % 7 == 2) {
      info_.geometry.wheel_radius_m = 0.03;
    }
  }

 private:
  void on_params(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    omni::params_t m{};
    if (!omni::link::decode_bytes(rbuf->data, rbuf->data_size, m)) {
      return;
    }
    if (m.reset) {
      late_ = last_;  // what may arrive late after the reset
      ++epoch_;
      sequence_ = 0;
      publish(Act::kNext);  // the tick at t = 0 of the new epoch
    }
    const std::uint8_t how = script_.byte();
    if (how % 11 == 1 || (!answered_ && identity_ % 7 == 3)) {
      return;  // silence: the bench times out
    }
    omni::status_t s{};
    omni::link::encode_info(info_, s);
    s.epoch = epoch_;
    s.params_client = how % 11 == 2 ? m.client + 1 : m.client;  // 2: an answer to someone else
    s.params_sequence = m.sequence;
    bus_.publish(channels_.status, &s);
    answered_ = true;
  }

  void on_step(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    omni::step_request_t m{};
    if (!lockstep_ || !omni::link::decode_bytes(rbuf->data, rbuf->data_size, m)) {
      return;
    }
    const Act act = next_act();
    if (act == Act::kSilence) {
      return;
    }
    publish(act);
    omni::step_reply_t reply{};
    reply.sequence = m.sequence;
    reply.ticks_done = 1;
    bus_.publish(channels_.step_reply, &reply);
  }

  void on_command(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    omni::command_t m{};
    if (!omni::link::decode_bytes(rbuf->data, rbuf->data_size, m) || m.client == kOtherClient) {
      return;
    }
    last_command_ = static_cast<std::uint32_t>(m.sequence);
    if (!lockstep_) {  // a real-time robot: a tick after each command
      const Act act = next_act();
      if (act != Act::kSilence) {
        publish(act);
      }
    }
  }

  Act next_act() {
    if (script_.done()) {
      return Act::kNext;
    }
    return static_cast<Act>(script_.byte() % static_cast<std::uint8_t>(Act::kCount));
  }

  void send_tick(const omni::link::Telemetry& t, std::int32_t epoch, bool truth) {
    const omni::telemetry_t m = omni::link::encode_telemetry(t, static_cast<std::int64_t>(t.sequence) * 15000, epoch);
    bus_.publish(channels_.telemetry, &m);
    if (truth) {
      omni::link::TruthSample g;
      g.X_WB.x = 0.001 * t.sequence;
      const omni::ground_truth_t gt = omni::link::encode_ground_truth(g, epoch, m.sequence);
      bus_.publish(channels_.ground_truth, &gt);
    }
  }

  omni::link::Telemetry make_tick() {
    omni::link::Telemetry t;
    t.sequence = ++sequence_;
    t.command_sequence = last_command_;
    t.battery_v = 12.0;
    for (int i = 0; i < 3; ++i) {
      counts_[i] += static_cast<std::int32_t>(script_.byte() % 9) - 4;
      t.counts[i] = counts_[i];
      t.measured_rad_s[i] = 0.1 * counts_[i];
    }
    return t;
  }

  void publish(Act act) {
    switch (act) {
      case Act::kNext:
      case Act::kNoTruth:
      case Act::kSilence:
      case Act::kCount: {
        last_ = make_tick();
        send_tick(*last_, epoch_, act != Act::kNoTruth);
        break;
      }
      case Act::kDuplicate:
        if (!last_) {
          last_ = make_tick();
        }
        send_tick(*last_, epoch_, true);
        break;
      case Act::kGap:
        sequence_ += 1 + script_.byte() % 5;
        last_ = make_tick();
        send_tick(*last_, epoch_, true);
        break;
      case Act::kReorder: {
        const omni::link::Telemetry first = make_tick();
        last_ = make_tick();
        send_tick(*last_, epoch_, true);
        send_tick(first, epoch_, true);
        break;
      }
      case Act::kLateForeign: {
        omni::link::Telemetry late = late_.value_or(make_tick());
        late.sequence += 1000;
        late.battery_v = kForeignMark;
        send_tick(late, epoch_ - 1, true);
        last_ = make_tick();
        send_tick(*last_, epoch_, true);
        break;
      }
      case Act::kResetElsewhere: {
        ++epoch_;
        sequence_ = 0;
        omni::status_t s{};
        omni::link::encode_info(info_, s);
        s.epoch = epoch_;
        s.params_client = kOtherClient;
        bus_.publish(channels_.status, &s);
        last_ = make_tick();
        send_tick(*last_, epoch_, true);
        break;
      }
      case Act::kOtherBench: {
        const omni::command_t other = omni::link::encode_command(
            omni::firmware::make_command(omni::firmware::Mode::kStop, 0.0, 0.0, 0.0, 5u), 0, kOtherClient);
        bus_.publish(channels_.command, &other);
        last_ = make_tick();
        send_tick(*last_, epoch_, true);
        break;
      }
    }
  }

  static constexpr std::int64_t kOtherClient = 0x5eed;

  lcm::LCM& bus_;
  Script& script_;
  Channels channels_;
  bool lockstep_;
  std::uint8_t identity_;
  omni::link::RobotInfo info_;
  std::int32_t epoch_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint32_t last_command_ = 0;
  std::int32_t counts_[3] = {0, 0, 0};
  bool answered_ = false;
  std::optional<omni::link::Telemetry> last_;
  std::optional<omni::link::Telemetry> late_;
  omni::link::Subscriptions subscriptions_;
};

// Times each call of the link it wraps: none may wait past the link's timeout (plus slack).
class TimedLink final : public omni::link::RobotLink {
 public:
  explicit TimedLink(std::unique_ptr<omni::link::RobotLink> inner) : inner_(std::move(inner)) {}
  [[nodiscard]] const omni::link::RobotInfo& info() const override { return inner_->info(); }
  omni::link::LinkStatus send(const omni::link::Command& c) override { return inner_->send(c); }
  omni::link::LinkStatus next(omni::link::TickSample& tick) override {
    const auto start = std::chrono::steady_clock::now();
    const omni::link::LinkStatus status = inner_->next(tick);
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
        2 * kTimeoutS + kSlackS) {
      broken("next() waited past the link's timeout");
    }
    return status;
  }
  bool set_gains(double kp, double ki) override { return inner_->set_gains(kp, ki); }
  bool set_period(double period_s) override { return inner_->set_period(period_s); }
  bool set_conditions(const omni::link::Conditions& c) override { return inner_->set_conditions(c); }
  [[nodiscard]] std::string why_lost() const override { return inner_->why_lost(); }

 private:
  std::unique_ptr<omni::link::RobotLink> inner_;
};

omni::bench::Scenario short_scenario() {
  omni::bench::Scenario s;
  s.name = "short";
  omni::bench::Segment drive;
  drive.command = omni::bench::CommandKind::kWheelSpeeds;
  drive.values = {0.0, 5.0, -5.0};
  drive.until.value = 0.15;
  omni::bench::Segment stop;
  stop.until.value = 0.06;
  s.sequence = {drive, stop};
  s.cycles = 2;
  s.metrics.cycle_error = true;
  s.metrics.step_response = omni::bench::StepResponseSpec{};
  s.metrics.speed_limits = true;
  return s;
}

const std::vector<omni::bench::Scenario>& scenarios() {
  static const std::vector<omni::bench::Scenario> all = [] {
    std::vector<omni::bench::Scenario> out;
    // The shipped scenarios, shortened (one cycle, two cases, segments of at most 0.3 s or 5 cm)
    // so that an input costs milliseconds: their shapes (cases, end conditions, metrics) are the
    // point here, not their length.
    for (const std::string& name : omni::config::shipped_scenarios()) {
      omni::bench::Scenario s = omni::config::load_scenario(omni::config::resolve_scenario_path(name));
      s.cycles = 1;
      if (s.cases.size() > 2) {
        s.cases.resize(2);
      }
      const auto shorten = [](std::vector<omni::bench::Segment>& sequence) {
        for (omni::bench::Segment& seg : sequence) {
          seg.until.timeout_s = std::min(seg.until.timeout_s, 0.6);
          seg.until.value = std::min(seg.until.value, seg.until.kind == omni::bench::EndKind::kDuration ? 0.3 : 0.05);
          seg.until.hold_s = std::min(seg.until.hold_s, 0.1);
        }
      };
      shorten(s.sequence);
      for (omni::bench::Case& c : s.cases) {
        shorten(c.sequence);
      }
      out.push_back(s);
    }
    out.push_back(short_scenario());
    return out;
  }();
  return all;
}

void check(const omni::bench::ScenarioResult& result) {
  for (const omni::bench::CaseResult& c : result.cases) {
    if (c.run.complete != (c.run.incomplete_cause == omni::bench::IncompleteCause::kNone)) {
      broken("complete, or incomplete with a cause");
    }
    if (!c.run.complete && c.run.incomplete_reason.empty()) {
      broken("an incomplete run says why");
    }
    for (std::size_t k = 0; k < c.run.ticks.size(); ++k) {
      const omni::bench::TickRecord& t = c.run.ticks[k];
      if (t.telemetry.battery_v == kForeignMark) {
        broken("a tick of another epoch was taken");
      }
      if (k > 0 && static_cast<std::int32_t>(t.telemetry.sequence - c.run.ticks[k - 1].telemetry.sequence) <= 0) {
        broken("every tick once and in order");
      }
    }
    for (const auto& [name, value] : c.metrics.values) {
      if (!std::isfinite(value) && !(std::isnan(value) && !c.metrics.reason(name).empty())) {
        std::fprintf(stderr, "metric %s = %g\n", name.c_str(), value);
        broken("every metric a number, or NaN with its reason");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) {
    return 0;
  }
  Script script(data, size);
  const auto& all = scenarios();
  const std::uint8_t pick = script.byte();
  const omni::bench::Scenario& scenario = all[pick % all.size()];
  const std::uint8_t mode = script.byte();
  const bool robot_lockstep = mode % 2 == 0;
  const bool link_lockstep = mode % 13 == 5 ? !robot_lockstep : robot_lockstep;  // now and then wrong
  const std::uint8_t identity = script.byte();

  // One bus for every input (as fuzz_robot_session: LCM's own allocations would otherwise make
  // libFuzzer's leak check scan after every input).
  static const auto bus = std::make_shared<lcm::LCM>("memq://");
  while (bus->handleTimeout(0) > 0) {
  }
  ScriptedRobot robot(*bus, script, robot_lockstep, identity);
  omni::rig::LinkSpec spec;
  spec.kind = omni::rig::LinkSpec::Kind::kLcm;
  spec.name = "f";
  spec.lockstep = link_lockstep;
  spec.timeout_s = kTimeoutS;
  const omni::rig::Rig rig(spec, omni::plant::RobotConfig{}, "fuzz.yaml", bus);
  const omni::bench::LinkFactory inner = rig.factory();
  const omni::bench::LinkFactory timed = [&inner](const omni::bench::Case& c, std::uint64_t seed) {
    return std::unique_ptr<omni::link::RobotLink>(new TimedLink(inner(c, seed)));
  };
  try {
    omni::bench::ScenarioOptions options;
    options.keep_ticks = true;
    check(omni::bench::run_scenario(scenario, timed, scenario.seed, options));
  } catch (const std::exception& e) {
    if (std::string(e.what()).empty()) {
      broken("a refusal says why");  // a robot that never answered, another robot, a wrong flag
    }
  }
  return 0;
}
