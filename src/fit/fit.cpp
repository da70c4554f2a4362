#include "omni/fit/fit.hpp"
#include "omni/fit/sysid.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>

#include "omni/config/scenario_file.hpp"
#include "omni/core/kinematics.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/link/odometry_tracker.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/rig/rig.hpp"

#include "fit_shared.hpp"

namespace omni::fit {
namespace {

// The step of a finite difference, as a share of a value's scale: large beside the staircase of
// whole encoder counts, small beside the values themselves.
constexpr double kJacobianStep = 0.01;
// The simplex's first size, as a share of each value's scale.
constexpr double kFirstStep = 0.05;
// Restarts of the simplex from its best, while a restart lowers the cost by this share or more.
constexpr int kRestarts = 8;
constexpr double kRestartGain = 0.005;
// The length of the blocks the replays' score is cut into for its covariance: long beside the
// residuals' memory (lag 50 ticks correlation 0.26), short beside a record (blocks of 0.25-1 s gave
// the same errors; 2 s, five blocks a record, too small ones).
constexpr double kBlockS = 1.0;

// The scale of a value: its start, or a share of its range when it starts at 0.
double scale_of(const plant::FreeParameter& p, double start) {
  const double span = p.bounds.hi - p.bounds.lo;
  return std::abs(start) > 1e-12 ? std::abs(start) : 1e-2 * span;
}

const char* nlopt_words(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "converged";
    case NLOPT_STOPVAL_REACHED:
      return "cost reached its target";
    case NLOPT_FTOL_REACHED:
      return "the cost stopped falling (ftol)";
    case NLOPT_XTOL_REACHED:
      return "the values stopped moving (xtol)";
    case NLOPT_MAXEVAL_REACHED:
      return "the evaluation budget ran out";
    case NLOPT_MAXTIME_REACHED:
      return "the time budget ran out";
    case NLOPT_ROUNDOFF_LIMITED:
      return "round-off limited";
    default:
      return "NLopt failed";
  }
}

// Every record's residuals at one configuration (the replays', then the measured records'), on up
// to `threads` threads, in record order.
class Evaluator {
 public:
  Evaluator(const Records& records, int threads) : records_(records), threads_(std::max(1, threads)) {}

  std::size_t size() const { return records_.replays.size() + records_.measured.size(); }

  std::vector<double> one(std::size_t k, const plant::RobotConfig& robot) const {
    return k < records_.replays.size() ? residuals(records_.replays[k], robot)
                                       : residuals(records_.measured[k - records_.replays.size()], robot);
  }

  std::vector<std::vector<double>> all(const plant::RobotConfig& robot) const {
    std::vector<std::vector<double>> out(size());
    for (std::size_t first = 0; first < size(); first += static_cast<std::size_t>(threads_)) {
      std::vector<std::future<std::vector<double>>> running;
      const std::size_t last = std::min(size(), first + static_cast<std::size_t>(threads_));
      for (std::size_t k = first + 1; k < last; ++k) {
        running.push_back(std::async(std::launch::async, [this, k, &robot] { return one(k, robot); }));
      }
      out[first] = one(first, robot);
      for (std::size_t k = first + 1; k < last; ++k) {
        out[k] = running[k - first - 1].get();
      }
    }
    ++evaluations_;
    return out;
  }

  static double cost(const std::vector<std::vector<double>>& r) {
    double sum = 0.0;
    for (const auto& one : r) {
      for (const double v : one) {
        sum += v * v;
      }
    }
    return sum;
  }

  int evaluations() const { return evaluations_; }

 private:
  const Records& records_;
  int threads_;
  mutable int evaluations_ = 0;
};

// One BOBYQA pass over the values `active` (indices into free), the others held at values.
struct Pass {
  const std::vector<plant::FreeParameter>& free;
  const std::vector<std::size_t>& active;
  std::vector<double>& values;  // every free value, in free's order
  const std::vector<double>& scale;
  const plant::RobotConfig& start;
  const Evaluator& evaluate;
  const Options& options;
  double best = std::numeric_limits<double>::infinity();
  bool converged = true;  // false: the budget ran out

  plant::RobotConfig robot_at(const std::vector<double>& v) const {
    plant::RobotConfig robot = start;
    for (std::size_t i = 0; i < free.size(); ++i) {
      free[i].set(robot, v[i]);
    }
    return robot;
  }

  static double objective(unsigned n, const double* x, double* /*grad*/, void* data) {
    Pass& p = *static_cast<Pass*>(data);
    std::vector<double> v = p.values;
    for (unsigned j = 0; j < n; ++j) {
      v[p.active[j]] = x[j] * p.scale[p.active[j]];
    }
    const double c = Evaluator::cost(p.evaluate.all(p.robot_at(v)));
    p.best = std::min(p.best, c);
    if (p.options.progress) {
      p.options.progress(p.evaluate.evaluations(), c, p.best);
    }
    return c;
  }

  std::string run() {
    const auto n = static_cast<unsigned>(active.size());
    nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, n);
    std::vector<double> x(n), lo(n), hi(n), step(n);
    for (unsigned j = 0; j < n; ++j) {
      const std::size_t i = active[j];
      x[j] = values[i] / scale[i];
      lo[j] = lower_of(free[i]) / scale[i];
      hi[j] = free[i].bounds.hi / scale[i];
      x[j] = std::clamp(x[j], lo[j], hi[j]);
      step[j] = std::min(kFirstStep, 0.4 * (hi[j] - lo[j]));
    }
    nlopt_set_lower_bounds(opt, lo.data());
    nlopt_set_upper_bounds(opt, hi.data());
    nlopt_set_initial_step(opt, step.data());
    nlopt_set_min_objective(opt, &Pass::objective, this);
    nlopt_set_xtol_rel(opt, 1e-5);
    nlopt_set_ftol_rel(opt, 1e-10);
    nlopt_set_stopval(opt, 0.0);
    // The budget is the pass's, restarts included.
    const int budget = options.max_evaluations > 0 ? options.max_evaluations : 150 * static_cast<int>(n);
    const int first = evaluate.evaluations();
    nlopt_set_maxeval(opt, budget);
    double minimum = 0.0;
    nlopt_result result = nlopt_optimize(opt, x.data(), &minimum);
    // The simplex shrinks onto a step of the staircase: started again from its best with its first
    // size, it goes on down while that pays.
    for (int k = 0; k < kRestarts && result > 0 && result != NLOPT_MAXEVAL_REACHED && minimum > 0.0; ++k) {
      const int left = budget - (evaluate.evaluations() - first);
      if (left <= 0) {
        result = NLOPT_MAXEVAL_REACHED;
        break;
      }
      nlopt_set_maxeval(opt, left);
      const double before = minimum;
      result = nlopt_optimize(opt, x.data(), &minimum);
      if (minimum > (1.0 - kRestartGain) * before) {
        break;
      }
    }
    converged = result != NLOPT_MAXEVAL_REACHED;
    nlopt_destroy(opt);
    if (result < 0) {
      throw std::runtime_error(std::string("fit: NLopt failed (") + nlopt_words(result) + ")");
    }
    for (unsigned j = 0; j < n; ++j) {
      values[active[j]] = x[j] * scale[active[j]];
    }
    return nlopt_words(result);
  }
};

// The residuals of every record, one vector.
std::vector<double> stacked(const std::vector<std::vector<double>>& r) {
  std::vector<double> out;
  for (const auto& one : r) {
    out.insert(out.end(), one.begin(), one.end());
  }
  return out;
}

// The covariance of the score J^T r over the residuals' sources, the meat of the sandwich
// (J^T J)^-1 M (J^T J)^-1 (docs/fit.md, "Uncertainty"). Measured values: J^T J (their residuals are
// in their resolutions). Replays: their counts since the first tick carry every earlier error on, so
// ticks are far from independent (lag-1 correlation 0.94 measured); each count residual is taken as
// its change from the tick before, e_t = r_t - r_(t-1), with the Jacobian summed over the ticks
// after, J~_t = sum over l >= t of J_l (so J~^T e = J^T r exactly), and the score is cut into blocks of
// kBlockS: M = G / (G - 1) sum over blocks of g g^T, g = sum of J~^T e in the block. With more replay
// records than values, each record's score J_rec^T r_rec a cluster of its own as well, and the
// larger of the two kept (what one record cannot show, such as its battery drawn once, shows
// between records).
Eigen::MatrixXd score_covariance(const Records& records, const std::vector<std::vector<double>>& parts,
                                 const Eigen::MatrixXd& J) {
  const Eigen::Index m = J.cols();
  Eigen::MatrixXd blocks = Eigen::MatrixXd::Zero(m, m);
  Eigen::MatrixXd clusters = Eigen::MatrixXd::Zero(m, m);
  Eigen::MatrixXd measured = Eigen::MatrixXd::Zero(m, m);
  int block_count = 0;
  Eigen::Index row = 0;
  constexpr int kPerTick = 6;  // per wheel: counts, PWM
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const auto n = static_cast<Eigen::Index>(parts[k].size());
    if (k >= records.replays.size()) {
      const Eigen::MatrixXd Jm = J.middleRows(row, n);
      measured += Jm.transpose() * Jm;
      row += n;
      continue;
    }
    const Record& record = records.replays[k];
    const double period = link::robot_info(case_robot(record, record.robot)).period_s;
    const auto per_block = static_cast<Eigen::Index>(std::max(1.0, std::round(kBlockS / period)));
    const Eigen::Index ticks = n / kPerTick;
    const Eigen::Map<const Eigen::VectorXd> r(parts[k].data(), n);
    // J~ for the count rows: suffix sums over ticks, row by row.
    Eigen::MatrixXd tilde = J.middleRows(row, n);
    for (Eigen::Index t = ticks - 2; t >= 0; --t) {
      for (Eigen::Index w = 0; w < 3; ++w) {
        tilde.row(t * kPerTick + 2 * w) += tilde.row((t + 1) * kPerTick + 2 * w);
      }
    }
    Eigen::VectorXd g = Eigen::VectorXd::Zero(m);
    for (Eigen::Index t = 0; t < ticks; ++t) {
      for (Eigen::Index c = 0; c < kPerTick; ++c) {
        const Eigen::Index i = t * kPerTick + c;
        const bool count = c % 2 == 0;
        const double e = count ? r(i) - (t > 0 ? r(i - kPerTick) : 0.0) : r(i);
        g += tilde.row(i).transpose() * e;
      }
      if ((t + 1) % per_block == 0 || t + 1 == ticks) {
        blocks += g * g.transpose();
        ++block_count;
        g.setZero();
      }
    }
    const Eigen::VectorXd whole = J.middleRows(row, n).transpose() * r;
    clusters += whole * whole.transpose();
    row += n;
  }
  const auto replays = static_cast<double>(records.replays.size());
  if (block_count > 1) {
    blocks *= static_cast<double>(block_count) / static_cast<double>(block_count - 1);
  }
  if (replays > static_cast<double>(m) && replays > 1.0) {
    clusters *= replays / (replays - 1.0);
    // The larger, value by value: the one whose diagonal is larger, in the sum over the values.
    const double a = (blocks.diagonal().array() / (blocks.diagonal().array() + clusters.diagonal().array() + 1e-300)).sum();
    if (a < 0.5 * static_cast<double>(m)) {
      blocks = clusters;
    }
  }
  return blocks + measured;
}

// Refuses a log record whose robot ran other firmware modes than its segments command (a log replayed
// under another scenario than the one that ran: a new user's fit went on at a residual of 54). A
// segment's first ticks may still show the mode before it (the command is in force from the tick
// after it is sent).
void check_modes(const Record& record) {
  int wrong = 0;
  std::size_t first_wrong = 0;
  int segments = 1;
  for (std::size_t k = 1; k < record.ticks.size(); ++k) {
    const RecordTick& t = record.ticks[k];
    if (t.segment != record.ticks[k - 1].segment) {
      ++segments;
    }
    if (t.telemetry.mode != bench::mode_of(t.command)) {
      first_wrong = wrong == 0 ? k : first_wrong;
      ++wrong;
    }
  }
  if (wrong > 2 * segments) {
    throw std::invalid_argument(record.source + ": at " + std::to_string(wrong) + " of " +
                                std::to_string(record.ticks.size()) +
                                " ticks its robot ran another mode than the scenario's segment commands (the first at "
                                "tick " + std::to_string(first_wrong) + "): is it a record of this scenario?");
  }
}

}  // namespace

Record record_of(const bench::CaseRun& run, const bench::Case& c, const plant::RobotConfig& robot,
                 std::string source) {
  if (run.ticks.size() < 2) {
    throw std::invalid_argument(source + ": a record needs two ticks or more (it has " +
                                std::to_string(run.ticks.size()) + ")");
  }
  Record out;
  out.source = std::move(source);
  out.case_settings = c;
  out.seed = run.seed;
  out.robot = robot;
  out.ticks.reserve(run.ticks.size());
  for (const bench::TickRecord& t : run.ticks) {
    out.ticks.push_back({t.command, t.segment, t.telemetry, t.truth ? std::optional<Pose2>(t.truth->X_WB) : std::nullopt});
  }
  return out;
}

Record load_record(const std::string& telemetry_csv, const std::string& scenario_file, const std::string& robot_file,
                   std::optional<std::uint64_t> seed) {
  const rig::CsvRecord r = rig::open_csv_record(telemetry_csv, scenario_file, robot_file, seed);
  if (r.scenario.variation.battery_sd_v > 0.0 || r.scenario.variation.rolling_resistance_sd > 0.0) {
    throw std::invalid_argument(telemetry_csv + ": its scenario draws seeded variation (" + r.scenario_path +
                                ": variation), which the fit's replay does not draw: record a run without it");
  }
  const bench::Case c = bench::cases_of(r.scenario).front();
  const plant::RobotConfig base = r.robot;
  const std::unique_ptr<link::RobotLink> replay = rig::csv_replay_factory(telemetry_csv, base)(c, r.seed);
  bench::RunOptions options;
  options.keep_ticks = true;
  options.motion = rig::motion_setup(base);
  const bench::CaseRun run = bench::run_case(*replay, r.scenario, c, r.seed, options);
  if (!run.complete) {
    throw std::invalid_argument(telemetry_csv + ": cannot be a record: " + run.incomplete_reason);
  }
  Record out = record_of(run, c, base, telemetry_csv);
  out.robot_from = r.robot_file;  // (a CSV has no mode column for check_modes)
  return out;
}

Record load_log_record(const std::string& log, const std::string& scenario_file, const std::string& name,
                       const std::string& robot_file, std::optional<std::uint64_t> seed) {
  if (scenario_file.empty()) {
    throw std::invalid_argument(log + ": an LCM log names no scenario; give --scenario");
  }
  const std::string scenario_path = config::resolve_scenario_path(scenario_file);
  const bench::Scenario scenario = config::load_scenario(scenario_path);
  bench::refuse_team(scenario);
  const std::vector<bench::Case> cases = bench::cases_of(scenario);
  if (cases.size() != 1) {
    throw std::invalid_argument(scenario_path + ": " + std::to_string(cases.size()) +
                                " cases; a log record is of one: give a scenario of one case");
  }
  if (scenario.variation.battery_sd_v > 0.0 || scenario.variation.rolling_resistance_sd > 0.0) {
    throw std::invalid_argument(log + ": its scenario draws seeded variation (" + scenario_path +
                                ": variation), which the fit's replay does not draw: record a run without it");
  }
  const bench::Case& c = cases.front();
  if (c.overrides.tracker.value_or(scenario.tracker) == bench::Tracker::kRobot) {
    throw std::invalid_argument(log + ": an onboard run (tracker: robot): the replay drives the wheels by the "
                                "bench's commands and cannot drive the robot's own tracker");
  }
  const std::unique_ptr<link::RobotLink> replay = rig::log_replay_factory(log, name)(c, seed.value_or(scenario.seed));
  plant::RobotConfig base;
  std::string from;
  if (!robot_file.empty()) {
    base = config::load_robot_config(robot_file);
    from = robot_file;
  } else if (!replay->info().config_yaml.empty()) {
    base = config::parse_robot_config(replay->info().config_yaml, log + " (the robot's status)");
    from = "the configuration the robot's status carried in " + log;
  } else {
    from = config::resolve_robot_path(scenario.robot, scenario_path);
    base = config::load_robot_config(from);
    from += " (the scenario's robot: the log's robot did not say its configuration)";
  }
  const std::uint64_t used_seed = seed.value_or(scenario.seed);
  bench::RunOptions options;
  options.keep_ticks = true;
  options.motion = rig::motion_setup(base);
  const bench::CaseRun run = bench::run_case(*replay, scenario, c, used_seed, options);
  if (!run.complete) {
    throw std::invalid_argument(log + ": cannot be a record: " + run.incomplete_reason);
  }
  Record out = record_of(run, c, base, log);
  out.robot_from = from;
  check_modes(out);
  return out;
}

plant::RobotConfig case_robot(const Record& record, const plant::RobotConfig& robot) {
  plant::RobotConfig out = rig::case_robot(robot, record.case_settings, record.seed);
  // How the record was made, not what the robot is: on a stand or on the floor, the arena, the
  // physics step (a stand record replayed on the floor fitted its friction to 0.00005 of 0.03).
  const plant::RobotConfig made = rig::case_robot(record.robot, record.case_settings, record.seed);
  out.sim.lifted = made.sim.lifted;
  out.sim.physics_dt_s = made.sim.physics_dt_s;
  out.sim.start_pose = made.sim.start_pose;
  out.arena = made.arena;
  return out;
}

std::vector<link::Telemetry> replay(const Record& record, const plant::RobotConfig& robot) {
  plant::RobotConfig config = case_robot(record, robot);
  if (record.ticks.front().truth) {
    config.sim.start_pose = *record.ticks.front().truth;
  }
  link::SimLink sim(config);
  const OmniKinematics kinematics(config.geometry);
  std::vector<link::Telemetry> out;
  out.reserve(record.ticks.size());
  link::TickSample tick;
  std::uint32_t sequence = 0;
  for (std::size_t k = 0; k < record.ticks.size(); ++k) {
    const RecordTick& r = record.ticks[k];
    const link::Telemetry& t = r.telemetry;
    const firmware::Mode mode = k == 0 ? firmware::Mode::kStop : bench::mode_of(r.command);
    std::array<double, 3> values{0.0, 0.0, 0.0};
    if (mode == firmware::Mode::kWheelSpeeds) {
      values = {t.setpoint_rad_s[0], t.setpoint_rad_s[1], t.setpoint_rad_s[2]};
    } else if (mode == firmware::Mode::kBodyTwist) {
      const Twist2 twist = kinematics.body_twist(WheelVector(t.setpoint_rad_s[0], t.setpoint_rad_s[1], t.setpoint_rad_s[2]));
      values = {twist.vx, twist.vy, twist.omega};
    } else if (mode == firmware::Mode::kRawPwm) {
      values = {static_cast<double>(t.pwm[0]), static_cast<double>(t.pwm[1]), static_cast<double>(t.pwm[2])};
    }
    (void)sim.send(firmware::make_command(mode, values[0], values[1], values[2], ++sequence));
    (void)sim.next(tick);
    out.push_back(tick.telemetry);
  }
  return out;
}


std::vector<double> residuals(const Record& record, const plant::RobotConfig& robot) {
  const std::vector<link::Telemetry> simulated = replay(record, robot);
  const link::Telemetry& r0 = record.ticks.front().telemetry;
  const link::Telemetry& s0 = simulated.front();
  std::vector<double> out;
  out.reserve(6 * (record.ticks.size() - 1));
  for (std::size_t k = 1; k < record.ticks.size(); ++k) {
    const link::Telemetry& r = record.ticks[k].telemetry;
    const link::Telemetry& s = simulated[k];
    for (std::size_t i = 0; i < 3; ++i) {
      // Counts since the first tick (a record's counters need not start at 0), and the PWM.
      out.push_back(static_cast<double>((s.counts[i] - s0.counts[i]) - (r.counts[i] - r0.counts[i])));
      out.push_back(static_cast<double>(s.pwm[i] - r.pwm[i]));
    }
  }
  return out;
}

MeasuredRecord measured_record(const bench::Measurements& m) {
  MeasuredRecord out;
  out.source = m.file;
  std::vector<std::string> names;
  for (const auto& [id, value] : bench::measured_values(m)) {
    const std::string scenario = bench::scenario_of_report_id(id);
    if (scenario.empty()) {
      throw std::invalid_argument(m.file + ": " + id + ": no paper scenario reports it");
    }
    MeasuredValue v{id, value, 0.0, false};
    const std::string series = id.rfind("table2.", 0) == 0 ? "table2.cycle_error_cm" : "";
    if (const auto it = m.resolution.find(id); it != m.resolution.end()) {
      v.resolution = it->second;
      v.resolution_given = true;
    } else if (const auto its = m.resolution.find(series); !series.empty() && !m.values.contains(id) &&
                                                           its != m.resolution.end()) {
      v.resolution = its->second;
      v.resolution_given = true;
    } else if (value != 0.0) {
      v.resolution = 0.01 * std::abs(value);
    } else {
      throw std::invalid_argument(m.file + ": " + id + " is 0: give resolution." + id +
                                  " (how finely it was measured), which a fit weighs it by");
    }
    out.values.push_back(v);
    if (std::find(names.begin(), names.end(), scenario) == names.end()) {
      names.push_back(scenario);
    }
  }
  for (const std::string& name : names) {
    out.scenarios.push_back(config::load_scenario(config::resolve_scenario_path(name)));
  }
  return out;
}

std::vector<double> simulated_values(const MeasuredRecord& record, const plant::RobotConfig& robot) {
  const bench::LinkFactory sim = [&robot](const bench::Case& c, std::uint64_t seed) {
    return std::make_unique<link::SimLink>(rig::case_robot(robot, c, seed));
  };
  bench::ScenarioOptions options;
  options.keep_ticks = false;
  options.motion = rig::motion_setup(robot);
  std::vector<bench::ScenarioResult> results;
  for (const bench::Scenario& s : record.scenarios) {
    results.push_back(bench::run_scenario(s, sim, s.seed, options));
    if (!results.back().complete()) {
      throw std::runtime_error(record.source + ": " + s.name + " did not complete on the fitted robot: " +
                               results.back().incomplete_reason());
    }
  }
  const std::vector<bench::ReportRow> rows = bench::paper_rows(results, false);  // the values only
  std::vector<double> out;
  for (const MeasuredValue& v : record.values) {
    const auto row = std::find_if(rows.begin(), rows.end(), [&v](const bench::ReportRow& r) { return r.id == v.id; });
    if (row == rows.end()) {
      throw std::runtime_error(record.source + ": " + v.id + ": the paper's scenarios reported no such value");
    }
    out.push_back(row->omnibench);
  }
  return out;
}

std::vector<double> residuals(const MeasuredRecord& record, const plant::RobotConfig& robot) {
  const std::vector<double> simulated = simulated_values(record, robot);
  std::vector<double> out;
  for (std::size_t j = 0; j < simulated.size(); ++j) {
    out.push_back((simulated[j] - record.values[j].measured) / record.values[j].resolution);
  }
  return out;
}

std::vector<ComparedTick> compare(const Record& record, const plant::RobotConfig& before,
                                  const plant::RobotConfig& after) {
  const std::vector<link::Telemetry> b = replay(record, before);
  const std::vector<link::Telemetry> a = replay(record, after);
  const link::RobotInfo info = link::robot_info(case_robot(record, record.robot));
  const std::optional<Pose2> origin = record.ticks.front().truth;
  link::OdometryTracker recorded(info);
  link::OdometryTracker on_before(info);
  link::OdometryTracker on_after(info);
  std::vector<ComparedTick> out;
  out.reserve(record.ticks.size());
  const std::uint32_t first = record.ticks.front().telemetry.sequence;
  for (std::size_t k = 0; k < record.ticks.size(); ++k) {
    const link::Telemetry& r = record.ticks[k].telemetry;
    if (k == 0) {
      recorded.start(r, origin);
      on_before.start(b[k], origin);
      on_after.start(a[k], origin);
    } else {
      (void)recorded.update(r);
      (void)on_before.update(b[k]);
      (void)on_after.update(a[k]);
    }
    ComparedTick c;
    c.t_s = static_cast<double>(r.sequence - first) * info.period_s;
    c.segment = std::to_string(record.ticks[k].segment) + " " + bench::to_string(record.ticks[k].command);
    for (std::size_t i = 0; i < 3; ++i) {
      c.recorded[i] = r.measured_rad_s[i];
      c.before[i] = b[k].measured_rad_s[i];
      c.after[i] = a[k].measured_rad_s[i];
    }
    c.path_recorded = recorded.pose();
    c.path_before = on_before.pose();
    c.path_after = on_after.pose();
    out.push_back(std::move(c));
  }
  return out;
}

void check_same_robot(const Record& record, const plant::RobotConfig& robot) {
  const link::RobotInfo theirs = link::robot_info(case_robot(record, record.robot));
  const link::RobotInfo ours = link::robot_info(case_robot(record, robot));
  const auto refuse_with = [&record](const std::string& what, double a, double b) {
    throw std::invalid_argument(record.source + ": its robot has " + what + " " + format_value(a) +
                                ", the fit's robot " + format_value(b) +
                                ": its counts mean something else (fit records of the robot you fit)");
  };
  if (theirs.period_s != ours.period_s) {
    refuse_with("firmware.period_s", theirs.period_s, ours.period_s);
  }
  if (theirs.counts_per_rev != ours.counts_per_rev) {
    refuse_with("encoder counts per wheel turn", theirs.counts_per_rev, ours.counts_per_rev);
  }
  if (record.robot.geometry.wheel_radius_m != robot.geometry.wheel_radius_m) {
    refuse_with("geometry.wheel_radius_m", record.robot.geometry.wheel_radius_m, robot.geometry.wheel_radius_m);
  }
  if (record.robot.geometry.base_radius_m != robot.geometry.base_radius_m) {
    refuse_with("geometry.base_radius_m", record.robot.geometry.base_radius_m, robot.geometry.base_radius_m);
  }
}

RecordScore score(const Record& record, const plant::RobotConfig& robot) {
  const std::vector<double> r = residuals(record, robot);
  double sum = 0.0;
  for (const double v : r) {
    sum += v * v;
  }
  return {record.source, r.size(), 0.0, std::sqrt(sum / static_cast<double>(r.size()))};
}

FitResult fit(const std::vector<Record>& records, const plant::RobotConfig& start,
              const std::vector<plant::FreeParameter>& free, const Options& options) {
  return fit(Records{records, {}}, start, free, options);
}

FitResult fit(const Records& records, const plant::RobotConfig& start,
              const std::vector<plant::FreeParameter>& free, const Options& options) {
  if (records.replays.empty() && records.measured.empty()) {
    throw std::invalid_argument("fit: no records");
  }
  if (free.empty()) {
    throw std::invalid_argument("fit: no values to free (--free)");
  }
  for (const Record& r : records.replays) {
    check_same_robot(r, start);
  }
  const Evaluator evaluate(records, options.threads);
  FitResult out;
  std::vector<double> values(free.size());
  std::vector<double> scale(free.size());
  for (std::size_t i = 0; i < free.size(); ++i) {
    values[i] = free[i].get(start);
    scale[i] = scale_of(free[i], values[i]);
    out.parameters.push_back({free[i].key, free[i].unit, values[i], values[i], NAN, true, {}});
  }
  const std::vector<std::vector<double>> before = evaluate.all(start);
  out.cost_before = Evaluator::cost(before);
  // The linear start, where records on a stand give it values: the simplex begins there when that
  // costs less than the start (the values' start, their scale and their reports stay the user's).
  if (options.linear_start && !records.replays.empty()) {
    const LinearStart linear = linear_start(records.replays, start, free);
    out.linear.tried = true;
    out.linear.notes = linear.notes;
    for (const LinearValue& v : linear.values) {
      if (v.given) {
        out.linear.values.emplace_back(v.key, v.value);
      }
    }
    if (!out.linear.values.empty()) {
      out.linear.cost = Evaluator::cost(evaluate.all(linear.robot));
      if (out.linear.cost < out.cost_before) {
        out.linear.used = true;
        for (std::size_t i = 0; i < free.size(); ++i) {
          values[i] = free[i].get(linear.robot);
        }
      }
    }
  }

  std::vector<std::size_t> active(free.size());
  for (std::size_t i = 0; i < free.size(); ++i) {
    active[i] = i;
  }
  Eigen::MatrixXd inverse;  // of the normal matrix J^T J of the active values, at the optimum
  Eigen::MatrixXd meat;     // the covariance of the score J^T r (score_covariance)
  for (int pass = 1; pass <= 2; ++pass) {
    Pass p{free, active, values, scale, start, evaluate, options};
    out.stop_reason = p.run();
    out.converged = p.converged;
    out.passes = pass;
    // The Jacobian of the stacked residuals in each active value, by central differences.
    const auto robot_at = [&](const std::vector<double>& v) { return p.robot_at(v); };
    const std::vector<std::vector<double>> r0_parts = evaluate.all(robot_at(values));
    const std::vector<double> r0 = stacked(r0_parts);
    const auto n = static_cast<Eigen::Index>(r0.size());
    const auto m = static_cast<Eigen::Index>(active.size());
    Eigen::MatrixXd J(n, m);
    for (Eigen::Index j = 0; j < m; ++j) {
      const std::size_t i = active[static_cast<std::size_t>(j)];
      const double h = kJacobianStep * scale[i];
      std::vector<double> up = values;
      std::vector<double> down = values;
      up[i] = std::min(values[i] + h, free[i].bounds.hi);
      down[i] = std::max(values[i] - h, lower_of(free[i]));
      const std::vector<double> ru = stacked(evaluate.all(robot_at(up)));
      const std::vector<double> rd = stacked(evaluate.all(robot_at(down)));
      for (Eigen::Index k = 0; k < n; ++k) {
        J(k, j) = (ru[static_cast<std::size_t>(k)] - rd[static_cast<std::size_t>(k)]) / (up[i] - down[i]);
      }
    }
    const Eigen::MatrixXd normal = J.transpose() * J;
    meat = score_covariance(records, r0_parts, J);
    // Identifiability, on the normal matrix scaled to unit diagonal.
    std::vector<std::size_t> unseen;
    const Eigen::VectorXd d = normal.diagonal().cwiseSqrt();
    for (Eigen::Index j = 0; j < m; ++j) {
      if (!(d(j) > 0.0)) {
        unseen.push_back(static_cast<std::size_t>(j));
        out.parameters[active[static_cast<std::size_t>(j)]].why_not = "moves nothing the records show";
      }
    }
    if (unseen.empty()) {
      const Eigen::MatrixXd scaled = d.asDiagonal().inverse() * normal * d.asDiagonal().inverse();
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled);
      const Eigen::VectorXd& lambda = eig.eigenvalues();  // ascending
      if (lambda(0) < kFlatShare * lambda(m - 1)) {
        for (Eigen::Index j = 0; j < m; ++j) {
          if (std::abs(eig.eigenvectors()(j, 0)) > 0.3) {
            unseen.push_back(static_cast<std::size_t>(j));
            out.parameters[active[static_cast<std::size_t>(j)]].why_not =
                "lies along a direction the records cannot see (with the others named so)";
          }
        }
      } else {
        inverse = normal.inverse();
        for (Eigen::Index a = 0; a < m; ++a) {
          for (Eigen::Index b = a + 1; b < m; ++b) {
            const double corr = inverse(a, b) / std::sqrt(inverse(a, a) * inverse(b, b));
            if (std::abs(corr) > options.correlation_limit) {
              for (const auto& [one, other] : {std::pair{a, b}, std::pair{b, a}}) {
                unseen.push_back(static_cast<std::size_t>(one));
                out.parameters[active[static_cast<std::size_t>(one)]].why_not =
                    "cannot be told from " + free[active[static_cast<std::size_t>(other)]].key + " (correlation " +
                    format_value(std::round(corr * 1000.0) / 1000.0) + ")";
              }
            }
          }
        }
      }
    }
    std::sort(unseen.begin(), unseen.end());
    unseen.erase(std::unique(unseen.begin(), unseen.end()), unseen.end());
    if (unseen.empty() || pass == 2) {
      if (!unseen.empty()) {  // a second pass that still cannot see some: those stay at their start too
        for (const std::size_t j : unseen) {
          values[active[j]] = out.parameters[active[j]].start;
        }
      }
      out.correlation.assign(free.size(), std::vector<double>(free.size(), NAN));
      if (unseen.empty() && inverse.rows() == m) {
        const Eigen::MatrixXd covariance = inverse * meat * inverse;  // the sandwich
        for (Eigen::Index a = 0; a < m; ++a) {
          const std::size_t ia = active[static_cast<std::size_t>(a)];
          out.parameters[ia].standard_error = std::sqrt(covariance(a, a));
          for (Eigen::Index b = 0; b < m; ++b) {
            out.correlation[ia][active[static_cast<std::size_t>(b)]] =
                covariance(a, b) / std::sqrt(covariance(a, a) * covariance(b, b));
          }
        }
      }
      break;
    }
    // The values the records cannot tell go back to their start; the rest are fitted again.
    std::vector<std::size_t> kept;
    for (std::size_t j = 0; j < active.size(); ++j) {
      if (std::find(unseen.begin(), unseen.end(), j) == unseen.end()) {
        kept.push_back(active[j]);
      } else {
        values[active[j]] = out.parameters[active[j]].start;
        out.parameters[active[j]].identified = false;
      }
    }
    active = kept;
    if (active.empty()) {
      break;
    }
  }
  for (std::size_t i = 0; i < free.size(); ++i) {
    if (!out.parameters[i].why_not.empty()) {
      out.parameters[i].identified = false;
      out.parameters[i].standard_error = NAN;
      values[i] = out.parameters[i].start;
    }
    out.parameters[i].value = values[i];
  }
  out.robot = start;
  for (std::size_t i = 0; i < free.size(); ++i) {
    free[i].set(out.robot, values[i]);
  }
  const std::vector<std::vector<double>> after = evaluate.all(out.robot);
  out.cost_after = Evaluator::cost(after);
  for (std::size_t k = 0; k < evaluate.size(); ++k) {
    RecordScore s;
    s.source = k < records.replays.size() ? records.replays[k].source
                                           : records.measured[k - records.replays.size()].source;
    s.samples = after[k].size();
    double b = 0.0;
    double a = 0.0;
    for (std::size_t j = 0; j < after[k].size(); ++j) {
      b += before[k][j] * before[k][j];
      a += after[k][j] * after[k][j];
    }
    s.rms_before = std::sqrt(b / static_cast<double>(s.samples));
    s.rms_after = std::sqrt(a / static_cast<double>(s.samples));
    out.records.push_back(s);
  }
  for (std::size_t k = 0; k < records.measured.size(); ++k) {
    const MeasuredRecord& m = records.measured[k];
    const std::vector<std::vector<double>>::size_type at = records.replays.size() + k;
    for (std::size_t j = 0; j < m.values.size(); ++j) {
      const MeasuredValue& v = m.values[j];
      out.measured.push_back({m.source, v, v.measured + before[at][j] * v.resolution,
                              v.measured + after[at][j] * v.resolution});
    }
  }
  out.evaluations = evaluate.evaluations();
  return out;
}

}  // namespace omni::fit
