// libFuzzer: any text as a telemetry.csv for `omni-bench analyze`. It is replayed to its end or
// refused with a FileError naming the file first; nothing else may happen.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "omni/bench/csv_replay.hpp"
#include "omni/core/checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  omni::link::RobotInfo info;  // the paper's robot
  try {
    omni::bench::CsvReplayLink replay(text, "fuzz.csv", info);
    omni::link::TickSample t;
    std::size_t rows = 0;
    (void)replay.send(omni::firmware::make_command(omni::firmware::Mode::kStop, 0.0, 0.0, 0.0, 1u));
    while (replay.next(t) == omni::link::LinkStatus::kOk) {
      ++rows;
    }
    if (rows != replay.size() || rows == 0) {
      std::abort();
    }
  } catch (const omni::FileError& e) {
    if (std::string(e.what()).rfind("fuzz.csv", 0) != 0) {
      std::abort();
    }
  }
  return 0;
}
