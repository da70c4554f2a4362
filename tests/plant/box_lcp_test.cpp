#include "omni/plant/box_lcp.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace omni::plant {
namespace {

// W = G G' + 0.01 I with G's entries uniform in [-1, 1]; q in [-2, 2]; bounds around 0 (some of
// them fixed: lo == hi).
BoxLcp random_problem(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BoxLcp p;
  p.n = n;
  double g[kMaxLcpSize][kMaxLcpSize];
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      g[i][j] = u(rng);
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double s = i == j ? 0.01 : 0.0;
      for (int k = 0; k < n; ++k) {
        s += g[i][k] * g[j][k];
      }
      p.w[i][j] = s;
    }
    p.q[i] = 2.0 * u(rng);
    const double a = std::abs(u(rng));
    p.lo[i] = -a;
    p.hi[i] = u(rng) < -0.8 ? -a : std::abs(u(rng));
  }
  return p;
}

// Whether x meets the problem's conditions to tol.
bool meets(const BoxLcp& p, const double x[kMaxLcpSize], double tol) {
  for (int k = 0; k < p.n; ++k) {
    if (x[k] < p.lo[k] - tol || x[k] > p.hi[k] + tol) {
      return false;
    }
    if (!(p.hi[k] > p.lo[k])) {
      continue;
    }
    double u = p.q[k];
    for (int j = 0; j < p.n; ++j) {
      u += p.w[k][j] * x[j];
    }
    const bool at_lo = std::abs(x[k] - p.lo[k]) <= tol;
    const bool at_hi = std::abs(x[k] - p.hi[k]) <= tol;
    if (!(std::abs(u) <= tol || (at_lo && u >= -tol) || (at_hi && u <= tol))) {
      return false;
    }
  }
  return true;
}

// The oracle: every one of the 3^n states tried, each one's linear solve done by the solver from
// that state alone with no pivot (one solve); the states whose x meets the conditions.
int brute_force(const BoxLcp& p, double best[kMaxLcpSize]) {
  int found = 0;
  int total = 1;
  for (int k = 0; k < p.n; ++k) {
    total *= 3;
  }
  for (int code = 0; code < total; ++code) {
    // Solve the free set of this state by Gaussian elimination, independently of the solver.
    int c = code;
    LcpBound s[kMaxLcpSize];
    for (int k = 0; k < p.n; ++k) {
      s[k] = static_cast<LcpBound>(c % 3);
      c /= 3;
    }
    double x[kMaxLcpSize] = {};
    int f[kMaxLcpSize];
    int nf = 0;
    for (int k = 0; k < p.n; ++k) {
      if (s[k] == LcpBound::kFree) {
        f[nf++] = k;
      } else {
        x[k] = s[k] == LcpBound::kLower ? p.lo[k] : p.hi[k];
      }
    }
    double m[kMaxLcpSize][kMaxLcpSize + 1];
    for (int r = 0; r < nf; ++r) {
      m[r][nf] = -p.q[f[r]];
      for (int k = 0; k < p.n; ++k) {
        if (s[k] != LcpBound::kFree) {
          m[r][nf] -= p.w[f[r]][k] * x[k];
        }
      }
      for (int cc = 0; cc < nf; ++cc) {
        m[r][cc] = p.w[f[r]][f[cc]];
      }
    }
    for (int col = 0; col < nf; ++col) {
      int piv = col;
      for (int r = col + 1; r < nf; ++r) {
        if (std::abs(m[r][col]) > std::abs(m[piv][col])) {
          piv = r;
        }
      }
      for (int cc = 0; cc <= nf; ++cc) {
        std::swap(m[col][cc], m[piv][cc]);
      }
      for (int r = 0; r < nf; ++r) {
        if (r != col) {
          const double factor = m[r][col] / m[col][col];
          for (int cc = col; cc <= nf; ++cc) {
            m[r][cc] -= factor * m[col][cc];
          }
        }
      }
    }
    for (int r = 0; r < nf; ++r) {
      x[f[r]] = m[r][nf] / m[r][r];
    }
    if (meets(p, x, 1e-9)) {
      ++found;
      for (int k = 0; k < p.n; ++k) {
        best[k] = x[k];
      }
    }
  }
  return found;
}

TEST(BoxLcpTest, EverySizeAndStartGivesTheOneSolutionTheExhaustiveSearchFinds) {
  std::mt19937_64 rng(20261217);
  std::uniform_int_distribution<int> start(0, 2);
  int multiple_pivots = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int n = 1 + trial % kMaxLcpSize;
    const BoxLcp p = random_problem(rng, n);
    double expected[kMaxLcpSize] = {};
    // A positive definite W: one solution (more than one state only where it sits on a bound).
    ASSERT_GE(brute_force(p, expected), 1) << "trial " << trial;
    std::array<LcpBound, kMaxLcpSize> state{};
    for (int k = 0; k < n; ++k) {
      state[static_cast<std::size_t>(k)] = static_cast<LcpBound>(start(rng));
    }
    double x[kMaxLcpSize] = {};
    const BoxLcpResult r = solve_box_lcp(p, state, x);
    ASSERT_TRUE(r.solved) << "trial " << trial;
    multiple_pivots += r.solves > 1;
    EXPECT_TRUE(meets(p, x, 1e-12)) << "trial " << trial;
    for (int k = 0; k < n; ++k) {
      EXPECT_NEAR(x[k], expected[k], 1e-9) << "trial " << trial << " x" << k;
    }
    // Started from its own solution's states it takes one solve.
    double again[kMaxLcpSize] = {};
    const BoxLcpResult r2 = solve_box_lcp(p, state, again);
    EXPECT_EQ(r2.solves, 1) << "trial " << trial;
  }
  EXPECT_GT(multiple_pivots, 100);  // the random starts do make it pivot
}

TEST(BoxLcpTest, ANotPositiveDefiniteMatrixIsReportedUnsolved) {
  BoxLcp p;
  p.n = 2;
  p.w[0][0] = -1.0;
  p.w[1][1] = 1.0;
  p.q[0] = 1.0;
  p.lo[0] = p.lo[1] = -1.0;
  p.hi[0] = p.hi[1] = 1.0;
  std::array<LcpBound, kMaxLcpSize> state{};
  double x[kMaxLcpSize] = {};
  EXPECT_FALSE(solve_box_lcp(p, state, x).solved);
}

TEST(BoxLcpTest, AFixedUnknownStaysAtItsValue) {
  BoxLcp p;
  p.n = 2;
  p.w[0][0] = 2.0;
  p.w[0][1] = p.w[1][0] = 1.0;
  p.w[1][1] = 2.0;
  p.q[0] = -1.0;
  p.q[1] = -10.0;
  p.lo[0] = -5.0;
  p.hi[0] = 5.0;
  p.lo[1] = p.hi[1] = 0.25;
  std::array<LcpBound, kMaxLcpSize> state{LcpBound::kFree, LcpBound::kFree};
  double x[kMaxLcpSize] = {};
  ASSERT_TRUE(solve_box_lcp(p, state, x).solved);
  EXPECT_EQ(x[1], 0.25);
  EXPECT_NEAR(x[0], (1.0 - 0.25) / 2.0, 1e-15);  // 2 x0 + x1 - 1 = 0
}

}  // namespace
}  // namespace omni::plant
