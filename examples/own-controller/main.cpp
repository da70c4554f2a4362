// my-bench: omni-bench with one more wheel controller, "pi-ff" (pi_feedforward.hpp). Every
// omni-bench command works as it does there; a robot file chooses the controller with
//   firmware: {wheel_controller: pi-ff, controller_params: {kff: 9.5}}

#include <cstdio>
#include <exception>
#include <memory>

#include "omni/cli/bench_main.hpp"
#include "omni/plant/controllers.hpp"
#include "pi_feedforward.hpp"

int main(int argc, char** argv) {
  try {
    omni::plant::register_wheel_controller(
        {"pi-ff",
         "the paper's PI plus a velocity feedforward kff x setpoint",
         {{"kff", 0.0, 0.0, 50.0, "PWM counts per rad/s", "feedforward gain"}},
         [](const omni::plant::ControllerParams& p, const omni::plant::RobotConfig&) {
           return std::make_shared<PiFeedforward<double>>(p.at("kff"));
         }});
  } catch (const std::exception& e) {  // a registration refused: a name taken, a bad parameter
    std::fprintf(stderr, "my-bench: %s\n", e.what());
    return 2;
  }
  return omni::apps::bench_main(argc, argv);
}
