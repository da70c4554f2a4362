// libFuzzer: any text as a robot file. It is either a valid robot (then it round-trips through
// to_yaml) or refused with a FileError that names the file; nothing else may happen.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "omni/config/robot_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const omni::plant::RobotConfig config = omni::config::parse_robot_config(text, "fuzz.yaml");
    const omni::plant::RobotConfig again =
        omni::config::parse_robot_config(omni::config::to_yaml(config), "again.yaml");
    if (omni::config::to_yaml(again) != omni::config::to_yaml(config)) {
      std::abort();  // an accepted file must read back to the same robot
    }
  } catch (const omni::config::FileError& e) {
    if (std::string(e.what()).rfind("fuzz.yaml", 0) != 0) {
      std::abort();  // every refusal names the file first
    }
  }
  return 0;
}
