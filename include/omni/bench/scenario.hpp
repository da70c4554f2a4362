#pragma once
// An experiment as data: a sequence of commanded segments with end conditions, repeated for a number
// of cycles, once per case (gain pairs, lifted or on the ground), with the metrics to compute.
// Scenario files (YAML) are read by omni::config; the format: docs/scenarios.md.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace omni::bench {

/// What a segment commands.
enum class CommandKind {
  kStop,         ///< PWM 0
  kWheelSpeeds,  ///< values: wheel speeds, rad/s
  kBodyTwist,    ///< values: (vx m/s, vy m/s, omega rad/s) in the body frame
  kWorldTwist,   ///< values: (vx m/s, vy m/s, omega rad/s) in the world frame, turned into the body
                 ///< frame every tick with the heading the robot's own odometry estimates
  kRawPwm,       ///< values: PWM counts per wheel, open loop
  // Motion commands (docs/motion.md): the bench plans a reference from the robot's estimated pose
  // at the segment's start and sends, every tick, the body twist that tracks it.
  kGoto,         ///< motion.x_m, y_m, theta_deg: to rest at that world pose, time-optimally
  kPath,         ///< motion.waypoints: through each at motion.corner_speed_mps, at motion.speed_mps
  kCircle,       ///< motion.radius_m, speed_mps, laps: counterclockwise, from the start, heading held
  kFigureEight,  ///< motion.size_m, speed_mps, laps: a figure-eight from the start, heading held
  kIntercept,    ///< motion.target: to where the moving target will be, arriving with it
};

/// Whether the command is one of the motion commands (goto, path, circle, figure8, intercept).
[[nodiscard]] constexpr bool is_motion(CommandKind kind) noexcept {
  return kind == CommandKind::kGoto || kind == CommandKind::kPath || kind == CommandKind::kCircle ||
         kind == CommandKind::kFigureEight || kind == CommandKind::kIntercept;
}

/// When a segment ends. Distances and positions are the robot's own odometry (what a real robot
/// knows), relative to where the segment (distance) or the run (position) started.
enum class EndKind {
  kDuration,   ///< value s after the segment started
  kDistance,   ///< value m of path travelled in the segment
  kPositionX,  ///< world x has gone past value m (in the direction of travel)
  kPositionY,  ///< world y has gone past value m
  kSettled,    ///< every commanded wheel within settle_band_pct of its setpoint for hold_s
  kTurned,     ///< the heading has turned value degrees from the segment's start (the sign of value
               ///< the direction; counted through every wrap)
  kReached,    ///< motion commands: the reference has ended and the estimate is within the
               ///< segment's tolerance of its end (an intercept: of the target)
};

struct EndCondition {
  EndKind kind = EndKind::kDuration;
  double value = 1.0;
  double timeout_s = 60.0;       ///< a segment never runs longer (counted as timed out)
  double settle_band_pct = 5.0;  ///< kSettled only
  double hold_s = 0.5;           ///< kSettled only
  friend bool operator==(const EndCondition&, const EndCondition&) = default;
};

/// How close a motion segment must end to its goal.
struct Tolerance {
  double position_m = 0.01;  ///< (0, 10] m
  double heading_deg = 1.0;  ///< (0, 180] deg
  friend bool operator==(const Tolerance&, const Tolerance&) = default;
};

/// A scripted moving target (a ball): from (x_m, y_m) at the segment's start at a constant
/// velocity, or bouncing off the sides of a box when bounded.
struct TargetSpec {
  double x_m = 0.0;
  double y_m = 0.0;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  bool bounded = false;
  double x_min_m = -1.0;
  double x_max_m = 1.0;
  double y_min_m = -1.0;
  double y_max_m = 1.0;
  friend bool operator==(const TargetSpec&, const TargetSpec&) = default;
};

/// What a motion command asks (the fields its command uses; the others keep their defaults).
/// Positions are world frame, in the odometry's frame (which starts at the robot's start pose).
struct MotionSpec {
  double x_m = 0.0;        ///< goto
  double y_m = 0.0;        ///< goto
  double theta_deg = 0.0;  ///< goto: the heading at the goal
  std::vector<std::array<double, 2>> waypoints;  ///< path: 1 to kMaxWaypoints points (x, y), m
  double speed_mps = 0.0;         ///< path, circle, figure8: cruise speed; (0, 10] m/s
  double corner_speed_mps = 0.0;  ///< path: speed through each inner waypoint; [0, speed]
  double radius_m = 0.0;          ///< circle; (0, 100] m
  double size_m = 0.0;            ///< figure8: its length (its width is half); (0, 100] m
  double laps = 1.0;              ///< circle, figure8; (0, 1000]
  TargetSpec target;              ///< intercept
  Tolerance tolerance;
  friend bool operator==(const MotionSpec&, const MotionSpec&) = default;
};

/// Waypoints a path may hold (what the firmware's fixed-size path holds too).
inline constexpr int kMaxWaypoints = 32;

struct Segment {
  std::string name;
  CommandKind command = CommandKind::kStop;
  std::array<double, 3> values{0.0, 0.0, 0.0};
  MotionSpec motion;  ///< motion commands only
  EndCondition until;
  /// Every command of the segment asks for a kick (firmware::Command::kick): the robot's firmware
  /// fires its kicker at each tick it finds it charged while the segment runs.
  bool kick = false;
  friend bool operator==(const Segment&, const Segment&) = default;
};

/// Where the motion commands' pose comes from.
enum class PoseSource {
  kOdometry,  ///< the robot's own odometry (what the paper's robot has)
  kCamera,    ///< an overhead camera, as RoboCup SSL vision: ground truth sampled at a frame rate
              ///< with seeded noise, latency and dropped frames, fused with the odometry
};

/// "odometry" or "camera", as scenario files spell it.
[[nodiscard]] const char* to_string(PoseSource source) noexcept;

/// Where the motion commands' tracker runs.
enum class Tracker {
  kBench,  ///< "offboard": the bench plans and tracks, and sends body twists every tick
  kRobot,  ///< "onboard": the firmware plans and tracks on its own odometry (its motion modes); the
           ///< bench sends the goal, path or curve and scores what the robot reports
};

/// "bench" or "robot", as scenario files spell it.
[[nodiscard]] const char* to_string(Tracker tracker) noexcept;

/// The overhead camera (simulated robots only: it samples ground truth). Defaults near SSL vision.
struct CameraSpec {
  double rate_hz = 60.0;         ///< frames a second; (0, 1000]
  double position_sd_m = 0.003;  ///< noise on x and y, each; [0, 1] m
  double heading_sd_deg = 0.5;   ///< noise on the heading; [0, 90] deg
  double latency_s = 0.03;       ///< from capture to the bench; [0, 1] s
  double drop_pct = 1.0;         ///< frames lost; [0, 100] %
  double gain = 0.2;             ///< the share of a frame's disagreement with the estimate taken; (0, 1]
  friend bool operator==(const CameraSpec&, const CameraSpec&) = default;
};

/// Robot settings a case changes (the rest comes from the robot file).
struct CaseOverrides {
  std::optional<double> kp;
  std::optional<double> ki;
  std::optional<double> period_s;
  std::optional<bool> lifted;
  std::optional<PoseSource> pose_source;  ///< in place of the scenario's
  std::optional<Tracker> tracker;         ///< in place of the scenario's
  std::optional<int> cycles;              ///< in place of the scenario's; [1, 10000]
  friend bool operator==(const CaseOverrides&, const CaseOverrides&) = default;
};

/// A band a metric must fall in (closed, [lo, hi]): `run --check` judges each case's value,
/// `sweep --check` the stated statistic of the runs (docs/scenarios.md, "Expectations").
struct Expectation {
  std::string metric;
  double lo = 0.0;
  double hi = 0.0;
  std::string statistic;  ///< empty: a run's value; else a sweep's: count, mean, sd, min, p5, p50, p95, max
  friend bool operator==(const Expectation&, const Expectation&) = default;
};

/// The statistics a sweep expectation may name, as sweep prints them.
[[nodiscard]] const std::vector<std::string>& sweep_statistics();

/// One run of the sequence, for `cycles` cycles (the case's own, else the scenario's).
struct Case {
  std::string name;
  CaseOverrides overrides;
  std::vector<Segment> sequence;  ///< empty: the scenario's sequence
  std::vector<Expectation> expect;  ///< this case's bands, beside the scenario's
  friend bool operator==(const Case&, const Case&) = default;
};

/// Seeded variation of the conditions: battery per cycle, rolling resistance per wheel per segment.
struct Variation {
  double battery_sd_v = 0.0;           ///< per cycle, about the robot's battery_v; [0, 2] V
  double rolling_resistance_sd = 0.0;  ///< relative, per wheel per segment; [0, 0.5]
  friend bool operator==(const Variation&, const Variation&) = default;
};

/// Step response of one wheel to the first non-zero wheel setpoint of the sequence.
struct StepResponseSpec {
  int wheel = 1;               ///< 1-based
  double settle_band_pct = 5;  ///< the settling band, % of the setpoint
  friend bool operator==(const StepResponseSpec&, const StepResponseSpec&) = default;
};

/// Lateral drift when the distance along the first segment's direction of travel reaches a value.
struct DriftSpec {
  double at_distance_m = 2.5;
  friend bool operator==(const DriftSpec&, const DriftSpec&) = default;
};

/// Actual direction of travel of the run from its start to where world x reaches a value.
struct DirectionSpec {
  double at_x_m = 4.0;
  friend bool operator==(const DirectionSpec&, const DirectionSpec&) = default;
};

struct MetricsSpec {
  std::optional<StepResponseSpec> step_response;
  bool cycle_error = false;   ///< distance from each cycle's start to its end
  bool return_error = false;  ///< each cycle's end pose minus its start pose, and their centroid
  std::optional<DriftSpec> drift;
  std::optional<DirectionSpec> direction;
  bool speed_limits = false;  ///< top linear and angular speed, and acceleration, per case
  friend bool operator==(const MetricsSpec&, const MetricsSpec&) = default;
};

/// The section 4.2 kinematics check: no robot needed.
struct KinematicsCheckSpec {
  double vx = 0.5;
  double vy = 0.0;
  double omega = 0.0;
  double theta_deg = 0.0;
  friend bool operator==(const KinematicsCheckSpec&, const KinematicsCheckSpec&) = default;
};

/// A wheel fault that starts at a time of the run and lasts to its end.
struct WheelFault {
  int wheel = 0;        ///< 1..3; 0: none
  double at_s = 0.0;    ///< from the run's start; [0, 86400]
  friend bool operator==(const WheelFault&, const WheelFault&) = default;
};

/// Faults the bench injects between itself and the robot (docs/reliability.md). Chances are per
/// message, in percent [0, 100]; the link faults act in process and over LCM alike, the robot faults
/// (motor, encoder, battery) on simulated robots.
struct Faults {
  double command_loss_pct = 0.0;    ///< a command never arrives
  double telemetry_loss_pct = 0.0;  ///< a telemetry never arrives
  double duplicate_pct = 0.0;       ///< a telemetry arrives twice
  double reorder_pct = 0.0;         ///< a telemetry arrives after the next one
  double delay_s = 0.0;         ///< commands arrive this late; [0, 10] s
  double jitter_s = 0.0;        ///< plus up to this, uniform; [0, 10] s
  double cut_at_s = 0.0;        ///< nothing passes either way from here...
  double cut_s = 0.0;           ///< ...for this long (0: no cut); [0, 86400] s
  WheelFault motor_open;        ///< the wheel's motor circuit opens
  WheelFault encoder_stuck;     ///< the wheel's encoder counter holds
  double battery_sag_at_s = 0.0;        ///< the supply falls from here...
  double battery_sag_v_per_s = 0.0;     ///< ...at this rate (0: no sag); [0, 100] V/s
  double battery_min_v = 6.0;           ///< down to this floor; [0, 50] V
  [[nodiscard]] bool any() const noexcept {
    return command_loss_pct > 0 || telemetry_loss_pct > 0 || duplicate_pct > 0 || reorder_pct > 0 ||
           delay_s > 0 ||
           jitter_s > 0 || cut_s > 0 || motor_open.wheel != 0 || encoder_stuck.wheel != 0 ||
           battery_sag_v_per_s > 0;
  }
  friend bool operator==(const Faults&, const Faults&) = default;
};

/// Where a team's robot starts, as scenario files give it.
struct TeamPose {
  double x_m = 0.0;        ///< [-1e4, 1e4] m
  double y_m = 0.0;        ///< [-1e4, 1e4] m
  double theta_deg = 0.0;  ///< [-360, 360] deg
  friend bool operator==(const TeamPose&, const TeamPose&) = default;
};

/// A robot of a team (a scenario's team: list): it runs at once with the others in one world, its
/// results a case of its name (docs/scenarios.md, "Teams").
struct TeamMember {
  std::string name;
  std::string robot;                  ///< a robot file (a name in robots/ or a path); empty: the scenario's
  std::optional<std::uint64_t> seed;  ///< empty: team_seed(the run's seed, its place in the team)
  std::optional<TeamPose> start_pose; ///< empty: its robot file's sim.start_pose
  std::vector<Segment> sequence;      ///< empty: the scenario's sequence
  std::vector<Expectation> expect;    ///< its bands, beside the scenario's
  friend bool operator==(const TeamMember&, const TeamMember&) = default;
};

/// A ball on a team's floor and where it starts. The defaults are the RoboCup SSL ball.
struct BallSpec {
  double x_m = 0.0;
  double y_m = 0.0;
  double mass_kg = 0.046;
  double radius_m = 0.0215;
  double rolling_resistance = 0.04;
  double restitution = 0.6;
  double friction = 0.3;
  friend bool operator==(const BallSpec&, const BallSpec&) = default;
};

struct Scenario {
  std::string name;
  std::string description;
  std::string robot = "paper";    ///< a robot file: a name in robots/ or a path
  std::uint64_t seed = 1;
  int cycles = 1;                 ///< [1, 10000]
  std::vector<Case> cases;        ///< none: one case named "default" with no overrides
  std::vector<Segment> sequence;
  Variation variation;
  Faults faults;
  MetricsSpec metrics;
  PoseSource pose_source = PoseSource::kOdometry;  ///< for the motion commands
  CameraSpec camera;                               ///< with pose_source camera
  Tracker tracker = Tracker::kBench;               ///< where the motion commands are tracked
  std::optional<KinematicsCheckSpec> kinematics_check;
  std::string notes;              ///< what the scenario chose where the paper is silent
  std::vector<Expectation> expect;  ///< bands for every case
  std::vector<TeamMember> team;     ///< a team: its robots run at once in one world (no cases then)
  std::optional<BallSpec> ball;     ///< a team's ball
  std::vector<Expectation> team_expect;  ///< bands for the team's own metrics (team_metric_names)
  friend bool operator==(const Scenario&, const Scenario&) = default;
};

/// Checks every rule. @throws omni::ConfigError naming the field and the allowed range.
void validate(const Scenario& scenario);

/// The cases to run: scenario.cases, or a team's members (a case each, of its name, sequence and
/// bands), or one default case.
[[nodiscard]] std::vector<Case> cases_of(const Scenario& scenario);

/// The names of a run's result cases: cases_of's, then "team" for a team's (run_team's result).
[[nodiscard]] std::vector<std::string> result_case_names(const Scenario& scenario);

/// The folder a case's files go in (a run folder's DIR/CASE): its name with each '/', '\\' and
/// control character as '_', and "." or ".." as "_." or "_.." ("0.3 m/s" -> "0.3 m_s").
[[nodiscard]] std::string case_folder_name(const std::string& case_name);

/// The sequence a case runs: its own, or the scenario's when it has none.
[[nodiscard]] const std::vector<Segment>& sequence_of(const Scenario& scenario, const Case& c);
/// The cycles a case runs: its own, or the scenario's.
[[nodiscard]] int cycles_of(const Scenario& scenario, const Case& c);

/// Text names of the enums, as in scenario files.
[[nodiscard]] const char* to_string(CommandKind kind) noexcept;
[[nodiscard]] const char* to_string(EndKind kind) noexcept;

}  // namespace omni::bench
