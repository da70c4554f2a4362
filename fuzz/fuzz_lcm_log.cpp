// libFuzzer: any bytes as an LCM log file for `omni-bench analyze`. The reader either replays it
// or refuses it with a runtime_error naming the file; a replay runs to its end without a crash.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "omni/link/log_replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/omni_fuzz_log_" + std::to_string(getpid()) + ".lcmlog";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
      std::abort();
    }
    if (size > 0) {
      (void)std::fwrite(data, 1, size, f);
    }
    std::fclose(f);
  }
  try {
    omni::link::LogReplayLink replay(path, "r");
    omni::link::TickSample t;
    std::size_t ticks = 0;
    while (replay.next(t) == omni::link::LinkStatus::kOk) {
      ++ticks;
    }
    if (ticks != replay.size()) {
      std::abort();
    }
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).find(path) == std::string::npos) {
      std::abort();  // a refusal names the file
    }
  }
  return 0;
}
