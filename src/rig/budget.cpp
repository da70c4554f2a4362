#include "omni/rig/budget.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "omni/link/sim_link.hpp"
#include "omni/plant/sim_robot.hpp"
#include "omni/rig/rig.hpp"

namespace omni::rig {
namespace {

bench::OdometryBudgetProbe::Wheels wheels_of(const plant::SimRobot& robot) {
  bench::OdometryBudgetProbe::Wheels w;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    w.angle_rad[k] = robot.plant().wheel(i).angle_rad;
    w.counts[k] = robot.plant().counts(i);
  }
  return w;
}

// One case's probe, fed by its robot's steps and its run's ticks.
struct CaseProbe {
  explicit CaseProbe(const plant::SimRobot& robot)
      : probe(robot.nominal_kinematics(), OmniKinematics(robot.instance().geometry),
              robot.config().counts_per_rev(), robot.config().sim.physics_dt_s) {}

  void on_step(const plant::SimRobot& robot, bool ticked) {
    if (!probe.started()) {
      return;
    }
    const Pose2 now = robot.plant().pose();
    path_m += std::hypot(now.x - last.x, now.y - last.y);
    last = now;
    const auto& t = robot.telemetry();
    probe.step(wheels_of(robot), robot.plant().twist_B(), ticked,
               {t.setpoint_rad_s[0], t.setpoint_rad_s[1], t.setpoint_rad_s[2]});
  }

  void on_tick(const plant::SimRobot& robot, const bench::TickRecord& tick) {
    const Pose2 truth = robot.plant().pose();
    if (!probe.started()) {
      probe.start(wheels_of(robot), truth);
      last = truth;
      t0_s = tick.t_s;
    }
    budget = probe.budget(truth, path_m);
    duration_s = tick.t_s - t0_s;
  }

  bench::OdometryBudgetProbe probe;
  bench::OdometryBudget budget;
  Pose2 last;
  double path_m = 0.0;
  double t0_s = 0.0;
  double duration_s = 0.0;
};

}  // namespace

BudgetedRun run_with_budget(const bench::Scenario& scenario, const plant::RobotConfig& base,
                            std::uint64_t seed, const bench::ScenarioOptions& options) {
  if (scenario.kinematics_check) {
    throw std::invalid_argument("scenario " + scenario.name +
                                ": a kinematics_check drives nothing, so its odometry has no error to split");
  }
  std::vector<std::unique_ptr<CaseProbe>> probes;
  plant::SimRobot* robot = nullptr;  // the case running now
  const bench::LinkFactory factory = [&](const bench::Case& c, std::uint64_t case_seed) {
    auto link = std::make_unique<link::SimLink>(case_robot(base, c, case_seed));
    robot = &link->robot();
    probes.push_back(std::make_unique<CaseProbe>(*robot));
    CaseProbe* probe = probes.back().get();
    robot->set_step_observer([probe](const plant::SimRobot& r, bool ticked) { probe->on_step(r, ticked); });
    return std::unique_ptr<link::RobotLink>(std::move(link));
  };
  bench::ScenarioOptions run_options = options;
  run_options.tick_callback_for = [&](const bench::Case& c) -> bench::TickCallback {
    bench::TickCallback also = options.tick_callback_for ? options.tick_callback_for(c) : bench::TickCallback{};
    CaseProbe* probe = probes.back().get();
    plant::SimRobot* case_robot_now = robot;
    return [probe, case_robot_now, also](const bench::CaseRun& run, const bench::TickRecord& tick) {
      probe->on_tick(*case_robot_now, tick);
      if (also) {
        also(run, tick);
      }
    };
  };
  BudgetedRun out;
  out.result = bench::run_scenario(scenario, factory, seed, run_options);
  for (std::size_t i = 0; i < out.result.cases.size(); ++i) {
    out.cases.push_back({out.result.cases[i].run.case_name, probes[i]->budget, probes[i]->duration_s});
  }
  return out;
}

}  // namespace omni::rig
