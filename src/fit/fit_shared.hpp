#pragma once
// Private to omni::fit: what the fit (fit.cpp) and the motor identification (sysid.cpp) both use.

#include "omni/plant/free_parameters.hpp"

namespace omni::fit {

/// A direction the records do not excite: a scaled normal matrix's least eigenvalue below this
/// share of its greatest (the fit: a value the records cannot see; sysid: one speed only, kS and
/// kV not told apart).
inline constexpr double kFlatShare = 1e-8;

/// The least value p may take: its lower bound, or 1e-6 of its range above it where that bound is open.
inline double lower_of(const plant::FreeParameter& p) {
  return p.bounds.lo_open ? p.bounds.lo + 1e-6 * (p.bounds.hi - p.bounds.lo) : p.bounds.lo;
}

}  // namespace omni::fit
