// The tree elimination against KLU: on random trees, on trees with a dense border, and
// where it must refuse (a cycle outside the border) or give the matrix to KLU (a pivot
// KLU would not take). Whole runs: elimination_trajectory_test.cc.
#include "solver/tree_elimination.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "assembly/sparse_pattern.h"
#include "lu_test_util.h"
#include "solver/sparse_lu.h"

namespace kron {
namespace {

using assembly::SparsePattern;
using solver::Elimination;
using solver::SparseLu;
using solver::TreeElimination;

// A random matrix on a random tree of n unknowns (parent[i] < i, so eliminating from n−1
// down is a postorder), plus `border` unknowns coupled to `links` random tree unknowns
// each and densely to one another; values unsymmetric, pivots dominant.
struct TestMatrix {
  SparsePattern pattern;
  std::vector<double> values;
  Elimination elimination;

  TestMatrix(size_t n, size_t border, size_t links, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const size_t m = n + border;
    std::vector<int32_t> rows, cols;
    std::vector<double> v;
    auto add = [&](size_t r, size_t c, double x) {
      rows.push_back(int32_t(r)), cols.push_back(int32_t(c)), v.push_back(x);
    };
    std::vector<double> diag(m, 0.0);
    for (size_t i = 1; i < n; ++i) {
      const size_t p = std::uniform_int_distribution<size_t>(0, i - 1)(rng);
      const double a = u(rng), b = u(rng);
      add(p, i, a), add(i, p, b);
      diag[i] += std::abs(a) + std::abs(b), diag[p] += std::abs(a) + std::abs(b);
    }
    for (size_t k = 0; k < border; ++k) {
      for (size_t j = 0; j < links; ++j) {
        const size_t t = std::uniform_int_distribution<size_t>(0, n - 1)(rng);
        const double a = u(rng), b = u(rng);
        add(n + k, t, a), add(t, n + k, b);
        diag[t] += std::abs(a) + std::abs(b), diag[n + k] += std::abs(a) + std::abs(b);
      }
      for (size_t j = 0; j < border; ++j)
        if (j != k) add(n + k, n + j, 0.1 * u(rng));
    }
    for (size_t i = 0; i < m; ++i) add(i, i, (1.0 + diag[i]) * (u(rng) < 0 ? -1.0 : 1.0));
    pattern = assembly::BuildPattern(long(m), rows, cols);
    values.assign(size_t(pattern.nnz()), 0.0);
    for (size_t q = 0; q < v.size(); ++q) values[size_t(pattern.slot[q])] += v[q];
    for (size_t k = n; k-- > 0;) elimination.order.push_back(long(k));
    for (size_t k = 0; k < border; ++k) elimination.order.push_back(long(n + k));
    elimination.border = border;
  }
};

void ExpectSameSolveAsKlu(const TestMatrix& a, uint64_t seed) {
  SparseLu tree(a.pattern, a.elimination), klu(a.pattern, a.elimination, "klu");
  ASSERT_STREQ(tree.method(), "tree");
  ASSERT_STREQ(klu.method(), "klu");
  ASSERT_TRUE(tree.Factor(a.values.data()));
  ASSERT_TRUE(klu.Factor(a.values.data()));
  EXPECT_STREQ(tree.method(), "tree");  // no pivot handed to KLU
  EXPECT_EQ(tree.FactorNonzeros(), klu.FactorNonzeros());
  test::ExpectSolvesLikeKlu(tree, klu, a.pattern, a.values, seed);
}

TEST(TreeElimination, SolvesRandomTreesAsKluDoes) {
  for (uint64_t seed : {1, 2, 3}) ExpectSameSolveAsKlu(TestMatrix(2000, 0, 0, seed), seed);
}

// The elimination as the header writes it, in the given order (here n − 1 down to 0):
// each pivot d_j = a_jj − Σ l_c u_c over j's children in the order they are eliminated,
// and the solve's sums in the same order. The tree elimination takes its unknowns from
// several stretches of the order at once: it must sum the same terms in the same order,
// to the bit.
TEST(TreeElimination, TakesChainsInTurnWithTheSameSumsAsItsOrder) {
  const size_t n = 5000;
  const TestMatrix a(n, 0, 0, 7);
  auto entry = [&](size_t r, size_t c) {
    for (int32_t s = a.pattern.colptr[c]; s < a.pattern.colptr[c + 1]; ++s)
      if (size_t(a.pattern.rowind[size_t(s)]) == r) return a.values[size_t(s)];
    return 0.0;
  };
  std::vector<long> parent(n, -1);  // the neighbour below: parent[i] < i
  for (size_t c = 1; c < n; ++c)
    for (int32_t s = a.pattern.colptr[c]; s < a.pattern.colptr[c + 1]; ++s)
      if (size_t(a.pattern.rowind[size_t(s)]) < c) parent[c] = a.pattern.rowind[size_t(s)];
  std::vector<double> d(n), l(n, 0.0), u(n, 0.0), inv_d(n);
  for (size_t j = 0; j < n; ++j) d[j] = entry(j, j);
  for (size_t j = n; j-- > 0;) {
    inv_d[j] = 1.0 / d[j];
    if (parent[j] < 0) continue;
    const size_t p = size_t(parent[j]);
    l[j] = entry(p, j) / d[j], u[j] = entry(j, p);
    d[p] -= l[j] * u[j];
  }
  std::vector<double> b(n), x(n);
  for (size_t i = 0; i < n; ++i) b[i] = std::cos(0.1 * double(i));
  x = b;
  for (size_t j = n; j-- > 0;)
    if (parent[j] >= 0) x[size_t(parent[j])] -= l[j] * x[j];
  for (size_t j = 0; j < n; ++j) {
    double v = x[j];
    if (parent[j] >= 0) v -= u[j] * x[size_t(parent[j])];
    x[j] = v * inv_d[j];
  }
  const auto tree = TreeElimination::Plan(a.pattern, a.elimination.order);
  ASSERT_NE(tree, nullptr);
  EXPECT_NE(tree->Order(), a.elimination.order);  // taken in another order
  ASSERT_TRUE(tree->Factor(a.values.data(), 1e-3));
  std::vector<double> got = b;
  ASSERT_TRUE(tree->Solve(got.data()));
  for (size_t i = 0; i < n; ++i) ASSERT_EQ(got[i], x[i]) << "unknown " << i;
}

TEST(TreeElimination, SolvesTreesWithADenseBorderAsKluDoes) {
  for (uint64_t seed : {4, 5}) ExpectSameSolveAsKlu(TestMatrix(2000, 5, 3, seed), seed);
  // One border unknown coupled to every tree unknown (an island's ω_sync).
  ExpectSameSolveAsKlu(TestMatrix(500, 1, 500, 6), 6);
  ExpectSameSolveAsKlu(TestMatrix(300, TreeElimination::kMaxBorder, 2, 7), 7);
}

TEST(TreeElimination, RefusesACycleOutsideTheBorderAndTooLargeABorder) {
  const TestMatrix a(50, 2, 2, 8);
  EXPECT_NE(TreeElimination::Plan(a.pattern, a.elimination.order, 2), nullptr);
  EXPECT_EQ(TreeElimination::Plan(a.pattern, a.elimination.order, 0), nullptr);  // a cycle
  EXPECT_EQ(TreeElimination::Plan(a.pattern, {}, 0), nullptr);
  std::vector<int64_t> identity(a.elimination.order.size());
  for (size_t k = 0; k < identity.size(); ++k) identity[k] = long(k);
  EXPECT_EQ(TreeElimination::Plan(a.pattern, identity, 2), nullptr);  // not a postorder
  const TestMatrix big(300, TreeElimination::kMaxBorder + 1, 2, 9);
  EXPECT_EQ(TreeElimination::Plan(big.pattern, big.elimination.order, big.elimination.border),
            nullptr);
  SparseLu lu(a.pattern, Elimination{.order = a.elimination.order});
  EXPECT_STREQ(lu.method(), "static");  // the general elimination takes the cycle
}

// [[0, 1], [1, 1]] on the tree 0 − 1: the first pivot is 0, which KLU's partial
// pivoting exchanges; the tree elimination refuses it and KLU takes over.
TEST(TreeElimination, HandsAPivotItCannotTakeToKlu) {
  const SparsePattern p = assembly::BuildPattern(2, {0, 1, 0, 1}, {0, 0, 1, 1});
  const std::vector<double> values = {0.0, 1.0, 1.0, 1.0};  // column-major
  auto tree = TreeElimination::Plan(p, {0, 1});
  ASSERT_NE(tree, nullptr);
  EXPECT_FALSE(tree->Factor(values.data(), SparseLu::kKluThreshold));
  const std::vector<double> small = {1e-6, 1.0, 1.0, 1.0};  // below 10⁻³ of the column
  EXPECT_FALSE(tree->Factor(small.data(), SparseLu::kKluThreshold));
  SparseLu lu(p, Elimination{.order = {0, 1}});
  EXPECT_STREQ(lu.method(), "tree");
  ASSERT_TRUE(lu.Factor(values.data()));
  EXPECT_STREQ(lu.method(), "klu");
  std::vector<double> b = {2.0, 3.0};  // x = (1, 2)
  lu.Solve(b.data());
  EXPECT_NEAR(b[0], 1.0, 1e-15);
  EXPECT_NEAR(b[1], 2.0, 1e-15);
}

}  // namespace
}  // namespace kron
