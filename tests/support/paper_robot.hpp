#pragma once
// The shipped paper robot as its file gives it (robots/paper.yaml); OMNI_SOURCE_DIR is the source
// tree (a compile definition of the test program).

#include <string>

#include "omni/config/robot_file.hpp"
#include "omni/plant/robot_config.hpp"

namespace omni::testing {

inline plant::RobotConfig paper_robot() {
  return config::load_robot_file(std::string(OMNI_SOURCE_DIR) + "/robots/paper.yaml").config;
}

}  // namespace omni::testing
