// What the LU tests share: A x for a matrix in pattern order, and one solve by an LU and
// by KLU checked against the x it came from.
#ifndef KRON_TESTS_LU_TEST_UTIL_H_
#define KRON_TESTS_LU_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "assembly/sparse_pattern.h"
#include "solver/sparse_lu.h"

namespace kron::test {

inline std::vector<double> Times(const assembly::SparsePattern& p,
                                 const std::vector<double>& values, const std::vector<double>& x) {
  std::vector<double> y(size_t(p.n), 0.0);
  for (long c = 0; c < p.n; ++c)
    for (long s = p.colptr[size_t(c)]; s < p.colptr[size_t(c) + 1]; ++s)
      y[size_t(p.rowind[size_t(s)])] += values[size_t(s)] * x[size_t(c)];
  return y;
}

/// b = A x for a random x (from `seed`), solved by `lu` and by `klu`, both factored with
/// `values`: each gives x to 1e-11; the solve of −b (`negated`) gives −x to the bit; a b
/// with one entry NaN or infinite is refused (Solve false) by both.
inline void ExpectSolvesLikeKlu(solver::SparseLu& lu, solver::SparseLu& klu,
                                const assembly::SparsePattern& p,
                                const std::vector<double>& values, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(size_t(p.n));
  for (double& xi : x) xi = u(rng);
  const std::vector<double> b = Times(p, values, x);
  std::vector<double> xl = b, xk = b, xn = b, xkn = b;
  EXPECT_TRUE(lu.Solve(xl.data()));
  EXPECT_TRUE(klu.Solve(xk.data()));
  EXPECT_TRUE(lu.Solve(xn.data(), true));
  EXPECT_TRUE(klu.Solve(xkn.data(), true));
  for (size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(xl[i], x[i], 1e-11) << "unknown " << i;
    EXPECT_NEAR(xl[i], xk[i], 1e-11) << "unknown " << i;
    EXPECT_EQ(xn[i], -xl[i]) << "unknown " << i << ", b negated";
    EXPECT_EQ(xkn[i], -xk[i]) << "unknown " << i << ", b negated (KLU)";
  }
  for (const double bad : {std::nan(""), 1.0 / 0.0}) {
    std::vector<double> bl = b, bk = b;
    const size_t at = std::uniform_int_distribution<size_t>(0, b.size() - 1)(rng);
    bl[at] = bk[at] = bad;
    EXPECT_FALSE(lu.Solve(bl.data())) << bad << " at unknown " << at;
    EXPECT_FALSE(klu.Solve(bk.data())) << bad << " at unknown " << at << " (KLU)";
  }
}

}  // namespace kron::test

#endif  // KRON_TESTS_LU_TEST_UTIL_H_
