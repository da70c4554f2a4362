#pragma once
// A box-constrained linear complementarity problem (BLCP) of at most six unknowns, solved exactly:
// find x with lo <= x <= hi and u = W x + q such that, for each k,
//   x_k = lo_k and u_k >= 0,  or  x_k = hi_k and u_k <= 0,  or  lo_k < x_k < hi_k and u_k = 0.
// With W symmetric positive definite this is min 1/2 x'W x + q'x over the box, which has exactly one
// solution. The plant's contact step is one (docs/simulator.md, "The contact step"): x the three
// drive impulses and the three wheels' friction impulses, u the slips and the wheel spins.
//
// Solved by principal pivoting on which bound (or none) holds each unknown: for a guess the free
// unknowns solve one linear system (Cholesky), every unknown whose value or velocity breaks its
// condition changes state at once (a block pivot, as Judice and Pires's block principal pivoting
// does), and when that fails three times running to reduce the number of broken conditions, only
// the lowest broken index changes (Murty's least-index rule), which ends in finitely many steps
// for a positive definite W. Starting from the last step's states it takes one to three solves.

#include <array>
#include <cstdint>

namespace omni::plant {

constexpr int kMaxLcpSize = 6;

/// Which condition holds an unknown: free (u = 0), at its lower bound or at its upper bound.
enum class LcpBound : std::uint8_t { kFree, kLower, kUpper };

struct BoxLcp {
  int n = 0;                                          ///< unknowns, 1..kMaxLcpSize
  double w[kMaxLcpSize][kMaxLcpSize] = {};            ///< symmetric positive definite
  double q[kMaxLcpSize] = {};
  double lo[kMaxLcpSize] = {};                        ///< lo <= hi; lo == hi fixes the unknown
  double hi[kMaxLcpSize] = {};
};

struct BoxLcpResult {
  bool solved = false;  ///< false: W was not positive definite on a free set, or no convergence
  int solves = 0;       ///< linear solves it took
};

/// Solves `p` from the guess `state` (on return, the solution's states), writing x. A state that
/// conflicts with a fixed unknown (lo == hi) is overridden. Conditions hold to a relative 1e-12.
BoxLcpResult solve_box_lcp(const BoxLcp& p, std::array<LcpBound, kMaxLcpSize>& state,
                           double x[kMaxLcpSize]) noexcept;

}  // namespace omni::plant
