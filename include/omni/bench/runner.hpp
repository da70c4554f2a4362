#pragma once
// Runs one case of a scenario on any robot link, tick by tick, and hands every tick on as it comes:
// to a metrics sink, to a callback (a streaming CSV, a live view) and, unless told not to, to the
// run's list of ticks. A long run need not hold its ticks: docs/metrics.md, "Streaming".

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "omni/bench/motion_reference.hpp"
#include "omni/bench/scenario.hpp"
#include "omni/core/se2.hpp"
#include "omni/link/robot_link.hpp"

namespace omni::bench {

/// One firmware tick as the bench saw it.
struct TickRecord {
  int cycle = 0;
  int segment = 0;                  ///< index into the case's sequence
  std::int64_t tick = 0;            ///< firmware ticks since the run started, from the sequence
  double t_s = 0.0;                 ///< since the run started: tick x T
  link::Telemetry telemetry;
  Pose2 odometry;                   ///< X_WB from the encoder counts (what the robot knows)
  std::optional<link::TruthSample> truth;
  CommandKind command = CommandKind::kStop;
  std::array<double, 3> command_values{0, 0, 0};  ///< as sent (a world twist or a motion command's
                                                  ///< tracker output: a body twist)
  std::optional<MotionSample> motion;  ///< a motion segment's reference at this tick
};

/// Where one segment of one cycle lies in the run's ticks (indices count every tick the run saw,
/// whether the run keeps them or not).
struct SegmentSpan {
  int cycle = 0;
  int segment = 0;
  std::size_t first = 0;  ///< index of its first tick
  std::size_t last = 0;   ///< index of its last tick; first - 1 when the run ended before it had one
  bool timed_out = false;
};

/// Why a run ended before its sequence did.
enum class IncompleteCause {
  kNone,         ///< the run is complete
  kNoTelemetry,  ///< no telemetry came before the first segment
  kNoAck,        ///< the robot answered but never showed the run's first command in force
  kLost,         ///< the robot stopped sending telemetry during the sequence
  kInterrupted,  ///< the run was cancelled (Ctrl-C or SIGTERM in the apps)
  kRefused,      ///< the robot cannot take what an onboard motion segment needs (a pose, waypoints)
};

/// The cause as a word for files: "none", "no_telemetry", "no_ack", "lost", "interrupted",
/// "refused".
[[nodiscard]] const char* to_string(IncompleteCause cause) noexcept;

/// Everything one case run produced.
struct CaseRun {
  std::string case_name;
  link::RobotInfo info;
  std::uint64_t seed = 0;
  std::vector<Segment> sequence;  ///< the sequence that ran
  std::vector<TickRecord> ticks;  ///< ticks[0] is the state before the first segment; empty if
                                  ///< the run was told not to keep them (RunOptions::keep_ticks)
  std::size_t tick_count = 0;     ///< ticks the run saw: ticks.size() when it keeps them
  std::vector<SegmentSpan> spans;
  bool complete = true;
  IncompleteCause incomplete_cause = IncompleteCause::kNone;
  std::string incomplete_reason;  ///< the cause in a sentence, for people; empty when complete
  std::int64_t telemetry_stale = 0;  ///< duplicates or late ones (sequence not newer): ignored
  std::int64_t telemetry_gaps = 0;   ///< ticks whose telemetry never came (sequence skipped)
};

/// Called every so many ticks with (ticks done, a rough total), for progress lines; may be empty.
using Progress = std::function<void(std::size_t, std::size_t)>;

/// Called with every tick the run records, ticks[0] first, as soon as it is recorded. run is the
/// run so far: its info, sequence and counters, the spans of the segments already over and, if it
/// keeps them, its ticks up to this one. Called on the thread that runs the case; it must not throw.
using TickCallback = std::function<void(const CaseRun& run, const TickRecord& tick)>;

/// Takes a run as it happens, in this order: add(ticks[0]); then per segment of each cycle
/// begin_span(cycle, segment), add() for each of its ticks, end_span(timed_out). A run that ends
/// early still ends the segment it was in (which may have had no tick). replay() gives a kept run
/// to a sink in the same order, so a sink's result is the same live or replayed, bit for bit.
class RunSink {
 public:
  virtual ~RunSink() = default;
  /// A segment starts: the next tick added is its first.
  virtual void begin_span(int cycle, int segment) = 0;
  /// The next tick of the run.
  virtual void add(const TickRecord& tick) = 0;
  /// The segment begun last is over: the last tick added was its last (if it had any).
  virtual void end_span(bool timed_out) = 0;
};

/// The segments of a run that hit their timeout, each as "NAME, cycle C" (an unnamed one as
/// "sequence[K]"), in the order they ran; what `segments_timed_out` counts.
[[nodiscard]] std::vector<std::string> timed_out_segments(const CaseRun& run);

/// Feeds a run's kept ticks and its spans to sink in the order run_case does.
void replay(const CaseRun& run, RunSink& sink);

/// How run_case runs and what it keeps and tells.
struct RunOptions {
  Progress progress;                          ///< may be empty
  const std::atomic<bool>* cancel = nullptr;  ///< the run ends incomplete once it reads true
  TickCallback on_tick;                       ///< may be empty
  bool keep_ticks = true;    ///< false: CaseRun::ticks stays empty and memory does not grow per tick
  RunSink* sink = nullptr;   ///< fed every span boundary and tick (the metrics); may be null
  /// The robot's motion settings and PWM limit, for a sequence with motion commands (goto, path,
  /// ...): the robot file's, which the bench's tracker keeps to. Such a sequence without them is
  /// refused (std::invalid_argument) before anything is sent.
  std::optional<MotionSetup> motion;
  /// More than 1: each motion tick's sample carries the rest of its plan at this many points
  /// (MotionSample::ahead), for a view to draw. It changes no number.
  std::size_t plan_ahead_points = 0;
};

/// The firmware mode the bench sends a segment's command in when it tracks on the bench: a twist
/// (world twists turned into body twists) and every motion command as a body twist.
[[nodiscard]] firmware::Mode mode_of(CommandKind kind);

/// Runs the case on the link: a stop command and the first tick that shows it in force (to read the
/// counters and fix the start, see docs/lcm.md), then the
/// sequence for scenario.cycles cycles. Every tick the segment's command is sent again (keeping the
/// robot's watchdog fed); a world twist is turned into a body twist with the odometry heading. With
/// a simulated link and a variation in the scenario, the battery voltage is drawn per cycle
/// (RandomStream::kRun) and each wheel's rolling resistance per segment (kSegment) from seed.
/// A lost link, or options.cancel becoming true (Ctrl-C), ends the run with complete = false and
/// its cause, after a stop command to the robot.
[[nodiscard]] CaseRun run_case(link::RobotLink& link, const Scenario& scenario, const Case& c,
                               std::uint64_t seed, const RunOptions& options);

/// The same, keeping every tick: run_case(link, scenario, c, seed, {progress, cancel}).
[[nodiscard]] CaseRun run_case(link::RobotLink& link, const Scenario& scenario, const Case& c,
                               std::uint64_t seed, const Progress& progress = {},
                               const std::atomic<bool>* cancel = nullptr);

}  // namespace omni::bench
