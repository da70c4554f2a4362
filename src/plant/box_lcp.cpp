#include "omni/plant/box_lcp.hpp"

#include <algorithm>
#include <cmath>

namespace omni::plant {
namespace {

constexpr int kMaxSolves = 64;     // far above the one to three a contact step takes
constexpr int kBlockTries = 3;     // block pivots without progress before the single pivots
constexpr double kRelative = 1e-12;

// Solves a x = b in place for a symmetric positive definite a (n x n, n <= 6) by Cholesky; false
// when a pivot is not positive.
bool cholesky_solve(double a[kMaxLcpSize][kMaxLcpSize], double b[kMaxLcpSize], int n) noexcept {
  for (int j = 0; j < n; ++j) {
    double d = a[j][j];
    for (int k = 0; k < j; ++k) {
      d -= a[j][k] * a[j][k];
    }
    if (!(d > 0.0)) {
      return false;
    }
    a[j][j] = std::sqrt(d);
    for (int i = j + 1; i < n; ++i) {
      double s = a[i][j];
      for (int k = 0; k < j; ++k) {
        s -= a[i][k] * a[j][k];
      }
      a[i][j] = s / a[j][j];
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = b
    double s = b[i];
    for (int k = 0; k < i; ++k) {
      s -= a[i][k] * b[k];
    }
    b[i] = s / a[i][i];
  }
  for (int i = n - 1; i >= 0; --i) {  // L' x = y
    double s = b[i];
    for (int k = i + 1; k < n; ++k) {
      s -= a[k][i] * b[k];
    }
    b[i] = s / a[i][i];
  }
  return true;
}

}  // namespace

BoxLcpResult solve_box_lcp(const BoxLcp& p, std::array<LcpBound, kMaxLcpSize>& state,
                           double x[kMaxLcpSize]) noexcept {
  const int n = p.n;
  BoxLcpResult result;
  bool fixed[kMaxLcpSize] = {};
  for (int k = 0; k < n; ++k) {
    fixed[k] = !(p.hi[k] > p.lo[k]);
    if (fixed[k]) {
      state[static_cast<std::size_t>(k)] = LcpBound::kLower;
    }
  }
  int fewest_broken = n + 1;
  int tries = 0;
  while (result.solves < kMaxSolves) {
    int free[kMaxLcpSize];
    int n_free = 0;
    for (int k = 0; k < n; ++k) {
      const LcpBound s = state[static_cast<std::size_t>(k)];
      if (s == LcpBound::kFree) {
        free[n_free++] = k;
      } else {
        x[k] = s == LcpBound::kLower ? p.lo[k] : p.hi[k];
      }
    }
    // W_FF x_F = -(q_F + W_FB x_B)
    double a[kMaxLcpSize][kMaxLcpSize];
    double b[kMaxLcpSize];
    for (int r = 0; r < n_free; ++r) {
      const int i = free[r];
      b[r] = -p.q[i];
      for (int k = 0; k < n; ++k) {
        if (state[static_cast<std::size_t>(k)] != LcpBound::kFree) {
          b[r] -= p.w[i][k] * x[k];
        }
      }
      for (int c = 0; c < n_free; ++c) {
        a[r][c] = p.w[i][free[c]];
      }
    }
    ++result.solves;
    if (!cholesky_solve(a, b, n_free)) {
      return result;
    }
    for (int r = 0; r < n_free; ++r) {
      x[free[r]] = b[r];
    }

    int broken[kMaxLcpSize];
    int n_broken = 0;
    for (int k = 0; k < n; ++k) {
      if (fixed[k]) {
        continue;
      }
      const LcpBound s = state[static_cast<std::size_t>(k)];
      if (s == LcpBound::kFree) {
        const double tol = kRelative * std::max(std::abs(p.lo[k]), std::abs(p.hi[k]));
        if (x[k] < p.lo[k] - tol || x[k] > p.hi[k] + tol) {
          broken[n_broken++] = k;
        }
        continue;
      }
      double u = p.q[k];
      double scale = std::abs(p.q[k]);
      for (int j = 0; j < n; ++j) {
        u += p.w[k][j] * x[j];
        scale += std::abs(p.w[k][j] * x[j]);
      }
      const double tol = kRelative * scale;
      if ((s == LcpBound::kLower && u < -tol) || (s == LcpBound::kUpper && u > tol)) {
        broken[n_broken++] = k;
      }
    }
    if (n_broken == 0) {
      for (int r = 0; r < n_free; ++r) {
        const int k = free[r];
        x[k] = std::clamp(x[k], p.lo[k], p.hi[k]);
      }
      result.solved = true;
      return result;
    }
    int pivots = n_broken;  // a block pivot: every broken condition changes state
    if (n_broken < fewest_broken) {
      fewest_broken = n_broken;
      tries = 0;
    } else if (tries < kBlockTries) {
      ++tries;
    } else {
      pivots = 1;  // Murty's rule: the lowest broken index alone
    }
    for (int m = 0; m < pivots; ++m) {
      const int k = broken[m];
      LcpBound& s = state[static_cast<std::size_t>(k)];
      s = s != LcpBound::kFree ? LcpBound::kFree
                               : (x[k] < p.lo[k] ? LcpBound::kLower : LcpBound::kUpper);
    }
  }
  return result;
}

}  // namespace omni::plant
