// omnibench._core: the simulator, the scenario runner and the sweep, for Python (pybind11). Built
// from the same libraries the apps link and reading files through the same loaders, so that a run
// here gives the numbers `omni-bench run` gives, bit for bit (docs/python.md). The long loops
// (advance, run, sweep) run with the GIL released; run and sweep poll for Ctrl-C from the calling
// thread while they go.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "omni/bench/experiment.hpp"
#include "omni/bench/metrics.hpp"
#include "omni/bench/run_output.hpp"
#include "omni/bench/sweep.hpp"
#include "omni/bench/team.hpp"
#include "omni/config/robot_file.hpp"
#include "omni/config/scenario_file.hpp"
#include "omni/core/checks.hpp"
#include "omni/link/odometry_tracker.hpp"
#include "omni/link/sim_link.hpp"
#include "omni/plant/sim_robot.hpp"
#include "omni/rig/loaded.hpp"
#include "omni/rig/rig.hpp"
#ifdef OMNI_PYTHON_HAVE_VIEW
#include "omni/view/floor_draw.hpp"
#endif

namespace py = pybind11;

namespace omni::python {
namespace {

// One firmware tick's telemetry, a row of SimRobot.advance's first array (numpy dtype below).
struct TelemetryRow {
  double time_s;
  std::uint32_t sequence;
  std::int32_t counts[3];
  double measured_rad_s[3];
  double setpoint_rad_s[3];
  std::int16_t pwm[3];
  double battery_v;
  std::uint8_t mode;
  bool watchdog_tripped;
  std::uint32_t command_sequence;
  std::uint16_t commands_clamped;
  std::uint16_t commands_rejected;
  double odometry[3];  // x m, y m, theta rad: the bench's odometry from the counts
};

// What only the simulator knows at that tick, a row of SimRobot.advance's second array.
struct TruthRow {
  double time_s;
  double pose[3];   // x m, y m, theta rad (world)
  double twist_B[3];  // vx m/s, vy m/s, omega rad/s (body)
  double wheel_speed_rad_s[3];
  double slip_m_s[3];
  double current_a[3];
  double voltage_v[3];
  double energy_j;
  bool contact;
  double contact_impulse_n_s;
};

// One tick of a scenario's run (Run.ticks): what telemetry.csv's row holds, as numbers.
struct TickRow {
  double t_s;
  std::int32_t cycle;
  std::int32_t segment;
  std::int64_t tick;
  std::int32_t counts[3];
  double measured_rad_s[3];
  double setpoint_rad_s[3];
  std::int16_t pwm[3];
  double battery_v;
  std::uint8_t mode;
  bool watchdog_tripped;
  double odometry[3];
  std::uint8_t command;  // bench::CommandKind
  double command_values[3];
  bool has_truth;
  double true_pose[3];   // NaN without ground truth
  double true_twist_B[3];
  double true_wheel_speed_rad_s[3];
  double energy_j;
};

template <typename T, std::size_t N>
void copy3(T (&to)[N], const T* from) {
  static_assert(N == 3);
  std::memcpy(to, from, sizeof(T) * 3);
}

// The telemetry's fields that a TelemetryRow and a TickRow share, and the odometry beside them.
template <typename Row>
void fill_telemetry(Row& row, const link::Telemetry& t, const Pose2& odometry) {
  copy3(row.counts, t.counts);
  copy3(row.measured_rad_s, t.measured_rad_s);
  copy3(row.setpoint_rad_s, t.setpoint_rad_s);
  copy3(row.pwm, t.pwm);
  row.battery_v = t.battery_v;
  row.mode = static_cast<std::uint8_t>(t.mode);
  row.watchdog_tripped = t.watchdog_tripped;
  row.odometry[0] = odometry.x;
  row.odometry[1] = odometry.y;
  row.odometry[2] = odometry.theta;
}

void fill(TelemetryRow& row, const link::Telemetry& t, const Pose2& odometry) {
  row.time_s = static_cast<double>(t.time_us) * 1e-6;
  row.sequence = t.sequence;
  fill_telemetry(row, t, odometry);
  row.command_sequence = t.command_sequence;
  row.commands_clamped = t.commands_clamped;
  row.commands_rejected = t.commands_rejected;
}

void fill(TruthRow& row, const GroundTruth& g) {
  row.time_s = static_cast<double>(g.time_us) * 1e-6;
  row.pose[0] = g.X_WB.x;
  row.pose[1] = g.X_WB.y;
  row.pose[2] = g.X_WB.theta;
  row.twist_B[0] = g.twist_B.vx;
  row.twist_B[1] = g.twist_B.vy;
  row.twist_B[2] = g.twist_B.omega;
  copy3(row.wheel_speed_rad_s, g.wheel_speed_rad_s.data());
  copy3(row.slip_m_s, g.slip_m_s.data());
  copy3(row.current_a, g.current_a.data());
  copy3(row.voltage_v, g.voltage_v.data());
  row.energy_j = g.energy_j;
  row.contact = g.contact;
  row.contact_impulse_n_s = g.contact_impulse_n_s;
}

void fill(TickRow& row, const bench::TickRecord& r) {
  const link::Telemetry& t = r.telemetry;
  row.t_s = r.t_s;
  row.cycle = r.cycle;
  row.segment = r.segment;
  row.tick = r.tick;
  fill_telemetry(row, t, r.odometry);
  row.command = static_cast<std::uint8_t>(r.command);
  copy3(row.command_values, r.command_values.data());
  row.has_truth = r.truth.has_value();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const GroundTruth g = r.truth.value_or(GroundTruth{});
  const double pose[3] = {g.X_WB.x, g.X_WB.y, g.X_WB.theta};
  const double twist[3] = {g.twist_B.vx, g.twist_B.vy, g.twist_B.omega};
  for (int i = 0; i < 3; ++i) {
    row.true_pose[i] = row.has_truth ? pose[i] : nan;
    row.true_twist_B[i] = row.has_truth ? twist[i] : nan;
    row.true_wheel_speed_rad_s[i] = row.has_truth ? g.wheel_speed_rad_s[static_cast<std::size_t>(i)] : nan;
  }
  row.energy_j = row.has_truth ? g.energy_j : nan;
}

// A path argument: a str or any os.PathLike (pathlib.Path). @throws TypeError naming the argument.
std::string path_arg(const py::handle& value, const char* argument) {
  if (py::isinstance<py::str>(value)) {
    return value.cast<std::string>();
  }
  if (py::hasattr(value, "__fspath__")) {
    py::object path = py::module_::import("os").attr("fspath")(value);
    if (py::isinstance<py::str>(path)) {
      return path.cast<std::string>();
    }
  }
  throw py::type_error(std::string(argument) + ": give a path (a str or a pathlib.Path), not " +
                       py::str(py::type::of(value).attr("__name__")).cast<std::string>());
}

// omnibench.OmnibenchWarning: what the apps say on stderr before and after a run.
PyObject* warning_category = nullptr;

// Each line as a Python warning of that category (raised, where warnings are errors).
void warn(const std::vector<std::string>& lines) {
  for (const std::string& line : lines) {
    if (PyErr_WarnEx(warning_category, line.c_str(), 1) < 0) {
      throw py::error_already_set();
    }
  }
}

// A number as %g gives it: for messages.
std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

// A robot file as read: where from, and what it says (config::RobotFile keeps which keys came
// from the defaults, for the warnings).
struct PyRobotConfig {
  std::string path;
  config::RobotFile file;

  // A path, or a shipped robot's name, as a scenario's robot: names it (config::resolve_robot_path).
  static PyRobotConfig load(const std::string& path_or_name) {
    const std::string path = config::resolve_robot_path(path_or_name, "");
    return {path, config::load_robot_file(path)};
  }
  static PyRobotConfig load_arg(const py::object& path) { return load(path_arg(path, "RobotConfig.load(path)")); }

  // What the file left to the defaults and what in it is unlikely, as omni-bench says them.
  [[nodiscard]] std::vector<std::string> warnings() const { return rig::robot_assumptions(path, file); }
};

// A scenario file as read, with the robot it names (rig::Loaded).
struct PyScenario {
  rig::Loaded loaded;

  static PyScenario load(const py::object& name_or_path) {
    return {rig::load(path_arg(name_or_path, "Scenario.load(name_or_path)"), "")};
  }
};

// Runs fn on a thread of its own with the GIL released, polling the calling thread for Ctrl-C
// (Python's signal handlers run only there) every 50 ms: on a signal cancel is set, fn ends its
// work early, and the signal's exception (KeyboardInterrupt) is raised. fn's exception is rethrown.
template <typename Fn>
void run_interruptibly(std::atomic<bool>& cancel, Fn&& fn) {
  std::exception_ptr failure;
  std::atomic<bool> done{false};
  bool signalled = false;
  {
    py::gil_scoped_release release;
    std::thread worker([&]() {
      try {
        fn();
      } catch (...) {
        failure = std::current_exception();
      }
      done = true;
    });
    while (!done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (!done && !signalled) {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) {
          signalled = true;
          cancel = true;
        }
      }
    }
    worker.join();
  }
  if (signalled) {
    throw py::error_already_set();
  }
  if (failure) {
    std::rethrow_exception(failure);
  }
}

using bench::Metrics;

// A scenario's run: its metrics per case, metrics.json's text, and each case's ticks if kept.
struct PyRun {
  bench::ScenarioResult result;

  // {case: {name: as_python(value)}} of each case's list (values, series or reasons).
  template <typename List, typename Convert>
  [[nodiscard]] py::dict per_case(List Metrics::*list, Convert as_python) const {
    py::dict out;
    for (const bench::CaseResult& c : result.cases) {
      py::dict values;
      for (const auto& [name, value] : c.metrics.*list) {
        values[py::str(name)] = as_python(value);
      }
      out[py::str(c.run.case_name)] = values;
    }
    return out;
  }
  [[nodiscard]] py::dict metrics() const {
    return per_case(&Metrics::values, [](double v) { return py::float_(v); });
  }
  [[nodiscard]] py::dict series() const {
    return per_case(&Metrics::series, [](const std::vector<double>& v) {
      return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
    });
  }
  [[nodiscard]] py::dict reasons() const {
    return per_case(&Metrics::reasons, [](const std::string& why) { return py::str(why); });
  }
  [[nodiscard]] std::vector<std::string> case_names() const {
    std::vector<std::string> names;
    for (const bench::CaseResult& c : result.cases) {
      names.push_back(c.run.case_name);
    }
    return names;
  }
  [[nodiscard]] py::array ticks(const std::string& case_name) const {
    const bench::CaseResult* c = result.find(case_name);
    if (c == nullptr) {
      std::string known;
      for (const std::string& n : case_names()) {
        known += (known.empty() ? "" : ", ") + n;
      }
      throw py::key_error("no case '" + case_name + "' in this run (its cases: " + known + ")");
    }
    if (c->run.ticks.empty() && c->run.tick_count > 0) {
      throw std::invalid_argument("case '" + case_name + "': its ticks were not kept; run(..., keep_ticks=True) keeps them");
    }
    py::array_t<TickRow> rows(static_cast<py::ssize_t>(c->run.ticks.size()));
    TickRow* out = rows.mutable_data();
    std::memset(out, 0, sizeof(TickRow) * c->run.ticks.size());
    for (std::size_t i = 0; i < c->run.ticks.size(); ++i) {
      fill(out[i], c->run.ticks[i]);
    }
    return rows;
  }
};

// The simulated robot, stepped from Python: plant::SimRobot and the bench's odometry of its counts.
class PySimRobot {
 public:
  PySimRobot(const PyRobotConfig& config, std::optional<std::uint64_t> seed, bool record_view)
      : config_(config.file.config) {
    warn(config.warnings());
    if (seed) {
      config_.sim.seed = *seed;
    }
    robot_ = std::make_unique<plant::SimRobot>(config_);
    odometry_ = std::make_unique<link::OdometryTracker>(link::robot_info(config_));
    odometry_->start(robot_->telemetry(), robot_->ground_truth().X_WB);
#ifdef OMNI_PYTHON_HAVE_VIEW
    auto run = std::make_shared<view::RunInfo>();
    run->number = 1;
    run->info = link::robot_info(config_);
    run->config = config_;
    run->config_known = true;
    run->label = "Python";
    run_ = run;
    if (record_view) {
      view_ = std::make_unique<view::ViewState>(run_);
      view_tick();
    }
#else
    if (record_view) {
      throw std::invalid_argument("SimRobot(record_view=True): this module was built without the viewer's "
                                  "drawing (Dear ImGui, Debian's libimgui-dev)");
    }
#endif
  }

  bool send(firmware::Mode mode, std::array<double, 3> values) {
    const firmware::CommandStatus status =
        robot_->send(firmware::make_command(mode, values[0], values[1], values[2], ++sequence_));
    return status == firmware::CommandStatus::kAccepted;
  }

  void advance_tick() {
    robot_->advance_tick();
    odometry_->update(robot_->telemetry());
    view_tick();
  }

  py::tuple advance(std::int64_t n_ticks) {
    if (n_ticks < 0) {
      throw std::invalid_argument("advance(n_ticks): n_ticks is " + std::to_string(n_ticks) + "; give 0 or more");
    }
    py::array_t<TelemetryRow> telemetry(static_cast<py::ssize_t>(n_ticks));
    py::array_t<TruthRow> truth(static_cast<py::ssize_t>(n_ticks));
    TelemetryRow* t = telemetry.mutable_data();
    TruthRow* g = truth.mutable_data();
    std::memset(t, 0, sizeof(TelemetryRow) * static_cast<std::size_t>(n_ticks));  // the padding too: rows
    std::memset(g, 0, sizeof(TruthRow) * static_cast<std::size_t>(n_ticks));      // compare as bytes
    in_chunks(n_ticks, [&](std::int64_t i) {
      robot_->advance_tick();
      odometry_->update(robot_->telemetry());
      view_tick();
      fill(t[i], robot_->telemetry(), odometry_->pose());
      fill(g[i], robot_->ground_truth());
    });
    return py::make_tuple(telemetry, truth);
  }

  void skip(std::int64_t n_ticks) {
    if (n_ticks < 0) {
      throw std::invalid_argument("skip(n_ticks): n_ticks is " + std::to_string(n_ticks) + "; give 0 or more");
    }
    in_chunks(n_ticks, [&](std::int64_t) {
      robot_->advance_tick();
      odometry_->update(robot_->telemetry());
      view_tick();
    });
  }

  // The floor as omni-view draws it: the robot now, its traces when recorded, a goal cross.
  py::array_t<std::uint8_t> render(int width, int height, std::optional<std::array<double, 2>> centre,
                                   std::optional<double> pixels_per_m, std::optional<std::array<double, 2>> goal) {
#ifdef OMNI_PYTHON_HAVE_VIEW
    if (!image_ || image_->width() != width || image_->height() != height) {
      image_ = std::make_unique<view::FloorImage>(width, height);
    }
    view::ViewState state = view_ ? *view_ : view::ViewState(run_);
    if (!view_ || goal) {  // the tick that draws the robot now and, as a motion goal, the cross
      view::Tick tick;
      tick.telemetry = robot_->telemetry();
      tick.truth = robot_->ground_truth();
      tick.run = run_;
      if (goal) {
        bench::MotionSample m;
        m.reference = robot_->ground_truth().X_WB;
        m.goal = Pose2{(*goal)[0], (*goal)[1], 0.0};
        tick.motion = m;
      }
      if (view_) {
        tick.telemetry.sequence += 1;  // a tick after the recorded ones (no count moves), not a duplicate
      }
      state.on_tick(tick);
    }
    view::Projection p;
    const Pose2 pose = robot_->ground_truth().X_WB;
    p.centre_x_m = centre ? (*centre)[0] : pose.x;
    p.centre_y_m = centre ? (*centre)[1] : pose.y;
    p.pixels_per_m = pixels_per_m.value_or(static_cast<double>(std::min(width, height)) / 3.0);
    if (!std::isfinite(p.pixels_per_m) || p.pixels_per_m <= 0.0) {
      throw std::invalid_argument("render(pixels_per_m=" + number(p.pixels_per_m) + "): give a positive scale");
    }
    p.region_w_px = width;
    p.region_h_px = height;
    std::vector<std::uint8_t> rgb;
    {
      py::gil_scoped_release release;
      rgb = image_->render(state, p);
    }
    py::array_t<std::uint8_t> out({height, width, 3});
    std::memcpy(out.mutable_data(), rgb.data(), rgb.size());
    return out;
#else
    (void)width, (void)height, (void)centre, (void)pixels_per_m, (void)goal;
    throw std::invalid_argument("render(): this module was built without the viewer's drawing (Dear ImGui, "
                                "Debian's libimgui-dev)");
#endif
  }

  [[nodiscard]] py::object telemetry() const {
    py::array_t<TelemetryRow> one(1);
    std::memset(one.mutable_data(), 0, sizeof(TelemetryRow));
    fill(one.mutable_data()[0], robot_->telemetry(), odometry_->pose());
    return one[py::int_(0)];
  }
  [[nodiscard]] py::object truth() const {
    py::array_t<TruthRow> one(1);
    std::memset(one.mutable_data(), 0, sizeof(TruthRow));
    fill(one.mutable_data()[0], robot_->ground_truth());
    return one[py::int_(0)];
  }
  [[nodiscard]] py::tuple odometry() const {
    const Pose2& p = odometry_->pose();
    return py::make_tuple(p.x, p.y, p.theta);
  }

  void set_gains(double kp, double ki) {
    if (!robot_->set_gains(kp, ki)) {
      throw std::invalid_argument("set_gains(kp=" + number(kp) + ", ki=" + number(ki) +
                                  "): each gain must be finite, in [0, 1000]");
    }
  }

  void set_conditions(std::optional<double> battery_v, std::optional<std::array<double, 3>> rolling_resistance_scale) {
    if (battery_v) {
      if (!std::isfinite(*battery_v) || *battery_v < 0.0 || *battery_v > 100.0) {
        throw std::invalid_argument("set_conditions(battery_v=" + number(*battery_v) +
                                    "): the supply voltage must be in [0, 100] V");
      }
      robot_->plant().set_battery_voltage(*battery_v);
    }
    if (rolling_resistance_scale) {
      for (int i = 0; i < 3; ++i) {
        const double s = (*rolling_resistance_scale)[static_cast<std::size_t>(i)];
        if (!std::isfinite(s) || s < 0.0 || s > 100.0) {
          throw std::invalid_argument("set_conditions(rolling_resistance_scale[" + std::to_string(i) + "]=" +
                                      number(s) + "): a scale must be in [0, 100]");
        }
      }
      for (int i = 0; i < 3; ++i) {
        robot_->plant().set_rolling_resistance_scale(i, (*rolling_resistance_scale)[static_cast<std::size_t>(i)]);
      }
    }
  }

  [[nodiscard]] double time_s() const { return robot_->time_s(); }
  [[nodiscard]] std::uint64_t ticks() const { return robot_->ticks(); }
  [[nodiscard]] double period_s() const { return config_.firmware.period_s; }
  [[nodiscard]] std::uint64_t seed() const { return config_.sim.seed; }

 private:
  // tick(i) for i in [0, n), the GIL released, a chunk of ticks at a time: between chunks the
  // calling thread's signals are checked, so that Ctrl-C raises KeyboardInterrupt (the robot then
  // stands after the ticks run so far).
  template <typename Tick>
  static void in_chunks(std::int64_t n, Tick&& tick) {
    constexpr std::int64_t kChunk = 4096;  // about 20 ms of the paper's robot
    for (std::int64_t first = 0; first < n; first += kChunk) {
      {
        py::gil_scoped_release release;
        for (std::int64_t i = first; i < std::min(n, first + kChunk); ++i) {
          tick(i);
        }
      }
      if (PyErr_CheckSignals() != 0) {
        throw py::error_already_set();
      }
    }
  }

  // The tick just run, to the view's state when one is recorded.
  void view_tick() {
#ifdef OMNI_PYTHON_HAVE_VIEW
    if (view_) {
      view_->on_tick({robot_->telemetry(), robot_->ground_truth(), run_, std::nullopt});
    }
#endif
  }

  plant::RobotConfig config_;
  std::unique_ptr<plant::SimRobot> robot_;
  std::unique_ptr<link::OdometryTracker> odometry_;
  std::uint32_t sequence_ = 0;
#ifdef OMNI_PYTHON_HAVE_VIEW
  std::shared_ptr<const view::RunInfo> run_;
  std::unique_ptr<view::ViewState> view_;
  std::unique_ptr<view::FloorImage> image_;
#endif
};

// The scenario and robot to run: a Scenario or a name or path; a RobotConfig, a path, or None
// for the scenario's own robot.
rig::Loaded loaded_of(const py::object& scenario, const py::object& robot) {
  rig::Loaded l = py::isinstance<PyScenario>(scenario) ? scenario.cast<const PyScenario&>().loaded
                                                     : rig::load(path_arg(scenario, "scenario"), "");
  if (!robot.is_none()) {
    const PyRobotConfig r = py::isinstance<PyRobotConfig>(robot) ? robot.cast<PyRobotConfig>()
                                                                : PyRobotConfig::load(path_arg(robot, "robot"));
    l.robot_path = r.path;
    l.robot_file = r.file;
    l.robot = r.file.config;
  }
  return l;
}

PyRun run(const py::object& scenario, const py::object& robot, std::optional<std::uint64_t> seed, bool keep_ticks) {
  const rig::Loaded l = loaded_of(scenario, robot);
  std::atomic<bool> cancel{false};
  bench::ScenarioOptions options;
  options.keep_ticks = keep_ticks;
  options.cancel = &cancel;
  warn(rig::assumptions(l));
  PyRun out;
  run_interruptibly(cancel, [&]() { out.result = rig::run_in_process(l, seed.value_or(l.scenario.seed), options); });
  std::vector<std::string> after;
  for (const std::string& w : out.result.warnings) {
    after.push_back("warning: " + w);
  }
  warn(after);
  return out;
}

// A sweep's runs as arrays: the seed and completeness of each run, and runs.csv's table.
py::dict sweep(const py::object& scenario, int runs, std::uint64_t seed, int jobs, const py::object& robot,
               int batch) {
  if (runs < 1) {
    throw std::invalid_argument("sweep(runs=" + std::to_string(runs) + "): give at least 1 run");
  }
  if (jobs < 1) {
    throw std::invalid_argument("sweep(jobs=" + std::to_string(jobs) + "): give at least 1 thread");
  }
  if (batch < 1) {
    throw std::invalid_argument("sweep(batch=" + std::to_string(batch) + "): give at least 1 run per world");
  }
  const rig::Loaded l = loaded_of(scenario, robot);
  warn(rig::assumptions(l));
  std::optional<rig::TeamSetup> team;
  if (!l.scenario.team.empty()) {
    team = rig::team_setup(l);
  }
  const rig::Rig rig(rig::LinkSpec{}, l.robot_file);
  std::atomic<bool> cancel{false};
  bench::SweepOptions options;
  options.runs = runs;
  options.jobs = jobs;
  options.interrupted = &cancel;
  options.motion = rig::motion_setup(l.robot);
  options.batch = rig.batch(batch);
  if (team) {
    options.make_team = [&team]() { return team->make_world(); };
  }
  bench::SweepRows rows(bench::result_case_names(l.scenario));
  std::vector<bench::RunRow> recorded;
  bench::SweepCounts counts;
  run_interruptibly(cancel, [&]() {
    counts = bench::run_sweep(l.scenario, rig.factory(), seed, options,
                              [&](bench::SweepRun&& r) { recorded.push_back(rows.row(r)); });
  });
  const auto n = static_cast<py::ssize_t>(recorded.size());
  const auto columns = static_cast<py::ssize_t>(rows.columns().size());
  py::array_t<std::uint64_t> seeds(n);
  py::array_t<bool> complete(n);
  py::array_t<double> values({n, columns});
  auto v = values.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const bench::RunRow& r = recorded[static_cast<std::size_t>(i)];
    seeds.mutable_data()[i] = r.seed;
    complete.mutable_data()[i] = r.completed;
    for (py::ssize_t k = 0; k < columns; ++k) {
      v(i, k) = r.values[static_cast<std::size_t>(k)];
    }
  }
  // The statistics as omni-bench sweep gives them (sweep.json's summaries): bench::summarize.
  const bench::RunStats stats = bench::summarize(bench::RunTable{rows.columns(), recorded});
  py::dict summary;
  for (const bench::Summary& m : stats.summaries) {
    py::dict one;
    one["count"] = m.count;
    one["mean"] = m.mean;
    one["sd"] = m.sd;
    one["min"] = m.min;
    one["p5"] = m.p5;
    one["p50"] = m.p50;
    one["p95"] = m.p95;
    one["max"] = m.max;
    one["min_run"] = m.min_run;
    one["max_run"] = m.max_run;
    one["min_seed"] = m.min_seed;
    one["max_seed"] = m.max_seed;
    summary[py::str(m.name)] = one;
  }
  py::dict unmeasured;
  for (const bench::Unmeasured& u : stats.unmeasured) {
    unmeasured[py::str(u.name)] = u.reason;
  }
  py::list reasons;
  for (const bench::RunRow& r : recorded) {
    py::dict why;
    for (const auto& [column, text] : r.reasons) {
      why[py::str(column)] = text;
    }
    reasons.append(why);
  }
  py::dict out;
  out["columns"] = rows.columns();
  out["values"] = values;
  out["seeds"] = seeds;
  out["complete"] = complete;
  out["incomplete_runs"] = counts.incomplete_runs;
  out["reasons"] = reasons;
  out["summary"] = summary;
  out["unmeasured"] = unmeasured;
  return out;
}

}  // namespace
}  // namespace omni::python

using omni::python::TelemetryRow;
using omni::python::TickRow;
using omni::python::TruthRow;

PYBIND11_MODULE(_core, m) {
  using namespace omni::python;
  m.doc() = "omnibench's simulator, scenario runner and sweep (the C++ core; import omnibench)";

  PYBIND11_NUMPY_DTYPE(TelemetryRow, time_s, sequence, counts, measured_rad_s, setpoint_rad_s, pwm, battery_v, mode,
                       watchdog_tripped, command_sequence, commands_clamped, commands_rejected, odometry);
  PYBIND11_NUMPY_DTYPE(TruthRow, time_s, pose, twist_B, wheel_speed_rad_s, slip_m_s, current_a, voltage_v, energy_j,
                       contact, contact_impulse_n_s);
  PYBIND11_NUMPY_DTYPE(TickRow, t_s, cycle, segment, tick, counts, measured_rad_s, setpoint_rad_s, pwm, battery_v, mode,
                       watchdog_tripped, odometry, command, command_values, has_truth, true_pose, true_twist_B,
                       true_wheel_speed_rad_s, energy_j);

  // The errors the apps report, with the same words: a file's (naming file, line and key) and a
  // value's out of range (naming the field). Both are ValueErrors.
  static py::exception<omni::FileError> file_error(m, "FileError", PyExc_ValueError);
  static py::exception<omni::ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  file_error.attr("__doc__") = "A robot or scenario file that cannot be used: the message names the file, line and "
                               "key and says what is allowed, in omni-bench's words. A ValueError.";
  config_error.attr("__doc__") = "A robot's value out of its range outside a file: the message names the field. "
                                 "A ValueError.";
  warning_category = PyErr_NewExceptionWithDoc(
      "omnibench._core.OmnibenchWarning",
      "What omni-bench says on stderr about a run: what the robot file left to the defaults, what in the "
      "files is legal but unlikely, what the bench noticed about the robot that ran.",
      PyExc_UserWarning, nullptr);
  if (warning_category == nullptr) {
    throw py::error_already_set();
  }
  m.attr("OmnibenchWarning") = py::handle(warning_category);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) {
        std::rethrow_exception(p);
      }
    } catch (const omni::FileError& e) {
      PyErr_SetString(file_error.ptr(), e.what());
    } catch (const omni::ConfigError& e) {
      PyErr_SetString(config_error.ptr(), e.what());
    }
  });

  py::enum_<omni::firmware::Mode>(m, "Mode", "What a command's three values are (the firmware's modes).")
      .value("STOP", omni::firmware::Mode::kStop, "PWM 0, the controllers reset; the values are ignored")
      .value("WHEEL_SPEEDS", omni::firmware::Mode::kWheelSpeeds, "wheel speed setpoints, rad/s, through the PI")
      .value("BODY_TWIST", omni::firmware::Mode::kBodyTwist,
             "(vx m/s, vy m/s, omega rad/s) in the body frame, through the inverse kinematics and the PI")
      .value("RAW_PWM", omni::firmware::Mode::kRawPwm, "PWM counts per wheel, open loop");

  py::class_<PyRobotConfig>(m, "RobotConfig", "A robot file as read (docs/robot-config.md).")
      .def_static("load", &PyRobotConfig::load_arg, py::arg("path"),
                  "Reads a robot file (a path, or a shipped robot's name such as 'paper'). Raises FileError "
                  "naming the file, line and key.")
      .def_readonly("path", &PyRobotConfig::path, "The file read.")
      .def_property_readonly("warnings", &PyRobotConfig::warnings,
                             "What the file left to the defaults and what in it is legal but unlikely, each a line "
                             "as omni-bench says it (SimRobot, run and sweep give them as OmnibenchWarning).")
      .def_property_readonly("name", [](const PyRobotConfig& r) { return r.file.config.name; })
      .def_property_readonly("period_s", [](const PyRobotConfig& r) { return r.file.config.firmware.period_s; },
                             "The firmware's sample period T, s.")
      .def_property_readonly("physics_dt_s", [](const PyRobotConfig& r) { return r.file.config.sim.physics_dt_s; })
      .def_property_readonly("seed", [](const PyRobotConfig& r) { return r.file.config.sim.seed; },
                             "The seed of the robot's instance (its tolerances).")
      .def_property_readonly("wheel_radius_m", [](const PyRobotConfig& r) { return r.file.config.geometry.wheel_radius_m; },
                             "The nominal wheel radius r, m.")
      .def_property_readonly("base_radius_m", [](const PyRobotConfig& r) { return r.file.config.geometry.base_radius_m; },
                             "The nominal centre-to-wheel distance R, m.")
      .def_property_readonly("max_wheel_speed_rad_s",
                             [](const PyRobotConfig& r) { return r.file.config.firmware.max_wheel_speed_rad_s; },
                             "The firmware's wheel speed limit, rad/s: setpoints beyond it are scaled back.")
      .def_property_readonly("collision_radius_m",
                             [](const PyRobotConfig& r) { return r.file.config.chassis.collision_radius_m; },
                             "The chassis' radius, m.")
      .def("to_yaml", [](const PyRobotConfig& r) { return omni::config::to_yaml(r.file); },
           "The resolved robot as a robot file (what a run folder's robot.yaml holds).")
      .def("__repr__", [](const PyRobotConfig& r) { return "RobotConfig.load('" + r.path + "')"; });

  py::class_<PyScenario>(m, "Scenario", "A scenario file as read, with the robot it names (docs/scenarios.md).")
      .def_static("load", &PyScenario::load, py::arg("name_or_path"),
                  "Reads a scenario (a shipped name such as 'table1' or a path) and its robot. Raises "
                  "FileError naming the file, line and key.")
      .def_property_readonly("path", [](const PyScenario& s) { return s.loaded.path; })
      .def_property_readonly("name", [](const PyScenario& s) { return s.loaded.scenario.name; })
      .def_property_readonly("seed", [](const PyScenario& s) { return s.loaded.scenario.seed; },
                             "The seed a run takes unless told another.")
      .def_property_readonly("robot", [](const PyScenario& s) { return PyRobotConfig{s.loaded.robot_path, s.loaded.robot_file}; },
                             "The robot the scenario names.")
      .def_property_readonly("case_names", [](const PyScenario& s) { return omni::bench::result_case_names(s.loaded.scenario); },
                             "The cases of a run's result, in order (a team's members, then 'team').")
      .def_property_readonly("is_team", [](const PyScenario& s) { return !s.loaded.scenario.team.empty(); })
      .def("to_yaml", [](const PyScenario& s) { return omni::config::to_yaml(s.loaded.scenario); })
      .def("__repr__", [](const PyScenario& s) { return "Scenario.load('" + s.loaded.path + "')"; });

  py::class_<PySimRobot>(m, "SimRobot",
                         "The simulated robot: the plant and the firmware core, stepped a firmware tick at a time.")
      .def(py::init<const PyRobotConfig&, std::optional<std::uint64_t>, bool>(), py::arg("config"),
           py::arg("seed") = py::none(), py::arg("record_view") = false,
           "Builds the robot (its instance from seed, else from the robot file's sim.seed) and runs the "
           "firmware's first tick at t = 0; with record_view, every tick also goes to the view's state "
           "(the traces render draws). Raises ConfigError naming a field out of range.")
      .def("send", &PySimRobot::send, py::arg("mode"), py::arg("values") = std::array<double, 3>{0, 0, 0},
           "Hands a command to the firmware, in force from the next tick; False when the firmware rejects it "
           "(a value that is not finite). The firmware's watchdog (firmware.command_timeout_s, 0.5 s for the "
           "paper's robot) stops a robot that is not sent a command again within it: send every tick.")
      .def("advance_tick", &PySimRobot::advance_tick, "Runs to the next firmware tick.")
      .def("advance", &PySimRobot::advance, py::arg("n_ticks"),
           "Runs n_ticks firmware ticks (the GIL released, Ctrl-C checked every 4096 ticks); returns "
           "(telemetry, truth), NumPy structured arrays of a row per tick. Telemetry: time_s, sequence, "
           "counts[3], measured_rad_s[3], setpoint_rad_s[3], pwm[3], battery_v, mode, watchdog_tripped, "
           "command_sequence, commands_clamped, commands_rejected, odometry[3] (x m, y m, theta rad). Truth: "
           "time_s, pose[3] (world), twist_B[3] (vx, vy m/s, omega rad/s, body), wheel_speed_rad_s[3], "
           "slip_m_s[3], current_a[3], voltage_v[3], energy_j, contact, contact_impulse_n_s.")
      .def("skip", &PySimRobot::skip, py::arg("n_ticks"),
           "Runs n_ticks firmware ticks as advance does, keeping no row (the GIL released).")
      .def("render", &PySimRobot::render, py::arg("width") = 240, py::arg("height") = 240,
           py::arg("centre") = py::none(), py::arg("pixels_per_m") = py::none(), py::arg("goal") = py::none(),
           "The floor as omni-view draws it (arena, traces when recorded, the robot with its wheels' PWM, "
           "a goal's cross), rendered on the CPU without a display: an (height, width, 3) uint8 array; "
           "centred on centre (m, world), else on the robot, at pixels_per_m (default: 3 m across).")
      .def_property_readonly("telemetry", &PySimRobot::telemetry, "The last tick's telemetry (a row as advance gives).")
      .def_property_readonly("truth", &PySimRobot::truth, "Ground truth now (a row as advance gives).")
      .def_property_readonly("odometry", &PySimRobot::odometry,
                             "(x m, y m, theta rad): the pose the encoder counts give, from the true start.")
      .def("set_gains", &PySimRobot::set_gains, py::arg("kp"), py::arg("ki"),
           "New PI gains from the next tick on (bumpless). Raises ValueError outside [0, 1000].")
      .def("set_conditions", &PySimRobot::set_conditions, py::arg("battery_v") = py::none(),
           py::arg("rolling_resistance_scale") = py::none(),
           "The supply voltage, V, and each wheel's rolling resistance as a scale of the robot file's.")
      .def_property_readonly("time_s", &PySimRobot::time_s, "Simulated time, s.")
      .def_property_readonly("ticks", &PySimRobot::ticks, "Firmware ticks run (the first, at t = 0, counts).")
      .def_property_readonly("period_s", &PySimRobot::period_s, "The firmware period T, s.")
      .def_property_readonly("seed", &PySimRobot::seed, "The seed of the robot's instance.");

  py::class_<PyRun>(m, "Run", "A scenario's run: its metrics per case and, if kept, its ticks.")
      .def_property_readonly("metrics", &PyRun::metrics, "{case: {metric: value}}; NaN where there is no number.")
      .def_property_readonly("series", &PyRun::series, "{case: {metric: array per cycle}}.")
      .def_property_readonly("reasons", &PyRun::reasons, "{case: {metric: why it is NaN}}.")
      .def_property_readonly("case_names", &PyRun::case_names, "The cases run, in order.")
      .def_property_readonly("complete", [](const PyRun& r) { return r.result.complete(); },
                             "Every case ran to its end.")
      .def_property_readonly("incomplete_reason", [](const PyRun& r) { return r.result.incomplete_reason(); },
                             "Why the first incomplete case ended early, in a sentence; empty when complete.")
      .def_property_readonly("seed", [](const PyRun& r) { return r.result.seed; }, "The seed the run ran at.")
      .def_property_readonly("warnings", [](const PyRun& r) { return r.result.warnings; },
                             "What the bench noticed about the robot that ran (metrics.json's warnings).")
      .def("to_json", [](const PyRun& r) { return omni::bench::metrics_json(r.result); },
           "The run's metrics.json, as `omni-bench run --out` writes it.")
      .def("ticks", &PyRun::ticks, py::arg("case"),
           "The case's ticks as a NumPy structured array (run(..., keep_ticks=True)).");

#ifdef OMNI_PYTHON_HAVE_VIEW
  m.attr("has_view") = true;
#else
  m.attr("has_view") = false;
#endif
  m.def("run", &run, py::arg("scenario"), py::arg("robot") = py::none(), py::arg("seed") = py::none(),
        py::arg("keep_ticks") = false,
        "Runs a scenario (a Scenario, a shipped name or a path) in process, as `omni-bench run` does, on its "
        "robot or the one given (a RobotConfig or a path), with its seed or the one given. The GIL is "
        "released; Ctrl-C ends it with KeyboardInterrupt.");
  m.def("sweep", &sweep, py::arg("scenario"), py::arg("runs") = 100, py::arg("seed") = 1, py::arg("jobs") = 1,
        py::arg("robot") = py::none(), py::arg("batch") = 16,
        "Runs a sweep as `omni-bench sweep` does, on jobs threads (the GIL released): a dict of 'columns' "
        "(runs.csv's, '<case>/<metric>'), 'values' (a row per run), 'seeds', 'complete', 'incomplete_runs', "
        "'reasons' (per run, {column: why it is NaN}), 'summary' ({column: count, mean, sd, min, p5, p50, "
        "p95, max, min_run, max_run, min_seed, max_seed} over the complete runs, as sweep.json's) and "
        "'unmeasured' ({column: why no run gave a number}).");
}
