#pragma once
// What the motion tests share: the tolerance a plan meets its closed forms with.

namespace omni::motion::testing {

/// A plan's times, positions and speeds against their hand-derived values: 1e-9 (the other parts'
/// kExactTol, tests/support/constants.hpp, is 1e-12).
inline constexpr double kExactTol = 1e-9;

}  // namespace omni::motion::testing
