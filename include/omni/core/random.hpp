#pragma once
// Seeded randomness split into independent streams, so that changing one source of variation (a
// cycle's battery voltage, say) does not reshuffle the others (the robot instance's wheel radii).

#include <cstdint>
#include <random>

namespace omni {

/// Names of the independent random streams of one master seed.
enum class RandomStream : std::uint64_t {
  kRobotInstance = 1,  ///< manufacturing tolerances: wheel radii, motor constants, mounting
  kEncoder = 2,        ///< encoder phases and edge faults, one sub-stream per wheel
  kRun = 3,            ///< per run or per cycle of a scenario (battery voltage, ...)
  kSegment = 4,        ///< per segment of a scenario (rolling resistance, ...)
  kSweep = 5,          ///< the seed of each run of a sweep
  kFaults = 6,         ///< the fault layer's draws (losses, delays, duplicates), per case
  kCamera = 7,         ///< the overhead camera's noise and dropped frames, per case
  kTeam = 8,           ///< the seed of each robot of a team but the first
};

/// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche (Steele et al., 2014).
[[nodiscard]] constexpr std::uint64_t mix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

/// The seed of stream `stream`, index `index` (a wheel, a cycle, a segment) of master seed `master`.
/// Distinct (stream, index) pairs give unrelated seeds; the same triple always gives the same seed.
[[nodiscard]] constexpr std::uint64_t derive_seed(std::uint64_t master, RandomStream stream,
                                                  std::uint64_t index = 0) noexcept {
  return mix64(mix64(mix64(master) ^ static_cast<std::uint64_t>(stream)) ^ mix64(index + 1));
}

/// The generator for one stream: std::mt19937_64, whose output sequence the C++ standard fixes, so
/// results are the same on every platform. (The std distributions are not fixed by the standard;
/// use the helpers below, which are.)
[[nodiscard]] inline std::mt19937_64 make_rng(std::uint64_t master, RandomStream stream,
                                              std::uint64_t index = 0) {
  return std::mt19937_64(derive_seed(master, stream, index));
}

/// Uniform in [0, 1) with 53 random bits: the same numbers on every platform.
[[nodiscard]] inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11U) * (1.0 / 9007199254740992.0);
}

/// Uniform in [lo, hi) from one uniform01 draw: the same numbers on every platform
/// (std::uniform_real_distribution is implementation-defined).
[[nodiscard]] inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform01(rng);
}

/// Standard normal by Box-Muller from two uniform01 draws: the same numbers on every platform
/// (std::normal_distribution is implementation-defined).
[[nodiscard]] double standard_normal(std::mt19937_64& rng);

}  // namespace omni
