#pragma once
// The tolerances and constants the tests of several parts share, each named once (STYLE.md: tolerances
// are named), so that the files of one test program agree and can be compiled together (unity builds).

#include <numbers>

namespace omni::testing {

/// Two computations of the same value, equal up to rounding.
inline constexpr double kExactTol = 1e-12;

/// pi as a double.
inline constexpr double kPi = std::numbers::pi;

/// The robot's sample period (the paper's T, 15 ms), s.
inline constexpr double kTickS = 0.015;

}  // namespace omni::testing
