// libFuzzer: any text as a scenario file, and as a measurements file. Each is parsed or refused
// with a FileError that names the file; an accepted scenario also runs its validation rules and
// reads back to itself through to_yaml.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "omni/config/measurements_file.hpp"
#include "omni/config/scenario_file.hpp"

namespace {

void expect_named(const omni::config::FileError& e, const char* source) {
  if (std::string(e.what()).rfind(source, 0) != 0) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const omni::bench::Scenario s = omni::config::parse_scenario(text, "fuzz.yaml");
    omni::bench::validate(s);  // an accepted file is valid
    (void)omni::bench::cases_of(s);
    if (!(omni::config::parse_scenario(omni::config::to_yaml(s), "again.yaml") == s)) {
      std::abort();  // an accepted file must read back to the same scenario
    }
  } catch (const omni::config::FileError& e) {
    expect_named(e, "fuzz.yaml");
  }
  try {
    (void)omni::config::parse_measurements(text, "m.yaml");
  } catch (const omni::config::FileError& e) {
    expect_named(e, "m.yaml");
  }
  return 0;
}
