#pragma once
// Small portable helpers for the firmware headers. The firmware part compiles as C++11 with
// -fno-exceptions -fno-rtti, without the C++ standard library: only <stdint.h>, <math.h> and
// <string.h> may be included.

#include <stdint.h>

#if defined(__cplusplus) && __cplusplus >= 201703L
#define OMNI_NODISCARD [[nodiscard]]
#else
#define OMNI_NODISCARD
#endif

namespace omni {
namespace firmware {

/// 2 pi, written out so that float and double builds round it the same way from one literal.
static const double kTwoPi = 6.283185307179586476925;

/// True when x is neither NaN nor infinite (inf - inf and NaN - NaN are NaN, never equal to anything).
template <typename Scalar>
inline bool is_finite(Scalar x) {
  const Scalar d = x - x;
  return d == d;
}

/// The unsigned integer of the same width as a signed counter type (int16_t, int32_t, int64_t).
template <typename Signed>
struct UnsignedOf;
template <>
struct UnsignedOf<int16_t> {
  typedef uint16_t type;
};
template <>
struct UnsignedOf<int32_t> {
  typedef uint32_t type;
};
template <>
struct UnsignedOf<int64_t> {
  typedef uint64_t type;
};

/// Signed difference now - before of a free-running counter, correct across wrap-around as long as
/// the true difference fits the counter type: the subtraction is done modulo 2^bits in the unsigned
/// type, then read back as two's complement.
template <typename Counter>
inline Counter count_delta(Counter now, Counter before) {
  typedef typename UnsignedOf<Counter>::type U;
  const U diff = static_cast<U>(static_cast<U>(now) - static_cast<U>(before));
  return static_cast<Counter>(diff);
}

}  // namespace firmware
}  // namespace omni
