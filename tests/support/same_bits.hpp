#pragma once
// Bit-for-bit equality of doubles, for the round trips and runs that must agree exactly (a NaN
// equals the same NaN; -0 is not +0).

#include <cstring>

namespace omni::testing {

/// True when a and b have the same bits.
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace omni::testing
