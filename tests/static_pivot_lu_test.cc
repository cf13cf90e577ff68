// The static-pivot elimination against KLU: on random trees with cycles laid over them
// (a ring through some of their unknowns, as a communication layer adds, and random
// chords, as a meshed network has), where it must refuse (a fill beyond its budget) and
// where it must give the matrix to KLU (a pivot KLU would not take).
#include "solver/static_pivot_lu.h"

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
using solver::StaticPivotLu;

// A random matrix on a random tree of n unknowns (parent[i] < i; four in ten continue
// the last one's lateral, as a feeder's buses do), plus a ring through every `stride`-th
// unknown (stride 0: none) and `chords` random couplings; values unsymmetric, pivots
// dominant.
struct TestMatrix {
  SparsePattern pattern;
  std::vector<double> values;

  TestMatrix(size_t n, size_t stride, size_t chords, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<int32_t> rows, cols;
    std::vector<double> v, diag(n, 0.0);
    auto couple = [&](size_t i, size_t j) {
      const double a = u(rng), b = u(rng);
      rows.push_back(int32_t(i)), cols.push_back(int32_t(j)), v.push_back(a);
      rows.push_back(int32_t(j)), cols.push_back(int32_t(i)), v.push_back(b);
      diag[i] += std::abs(a) + std::abs(b), diag[j] += std::abs(a) + std::abs(b);
    };
    std::vector<std::vector<size_t>> children(n);
    for (size_t i = 1; i < n; ++i) {  // a feeder-like tree: often a continued lateral
      const size_t p =
          u(rng) < -0.2 ? i - 1 : std::uniform_int_distribution<size_t>(0, i - 1)(rng);
      couple(p, i);
      children[p].push_back(i);
    }
    if (stride > 0) {  // the ring visits its unknowns in the tree's depth-first order
      std::vector<size_t> ring, stack = {0};
      for (size_t visited = 0; !stack.empty(); ++visited) {
        const size_t i = stack.back();
        stack.pop_back();
        if (visited % stride == 0) ring.push_back(i);
        stack.insert(stack.end(), children[i].rbegin(), children[i].rend());
      }
      for (size_t k = 0; k < ring.size(); ++k) couple(ring[k], ring[(k + 1) % ring.size()]);
    }
    std::uniform_int_distribution<size_t> any(0, n - 1);
    for (size_t k = 0; k < chords; ++k) {
      const size_t i = any(rng), j = any(rng);
      if (i != j) couple(i, j);
    }
    for (size_t i = 0; i < n; ++i) {
      rows.push_back(int32_t(i)), cols.push_back(int32_t(i));
      v.push_back((1.0 + diag[i]) * (u(rng) < 0 ? -1.0 : 1.0));
    }
    pattern = assembly::BuildPattern(long(n), rows, cols);
    values.assign(size_t(pattern.nnz()), 0.0);
    for (size_t q = 0; q < v.size(); ++q) values[size_t(pattern.slot[q])] += v[q];
  }
};

// A x = b solved by the elimination (AMD's order) and by KLU: both give x to 1e-11.
void ExpectSameSolveAsKlu(const TestMatrix& a, uint64_t seed) {
  SparseLu lu(a.pattern, Elimination{}), klu(a.pattern, Elimination{}, "klu");
  ASSERT_STREQ(lu.method(), "static");
  ASSERT_TRUE(lu.Factor(a.values.data()));
  ASSERT_TRUE(klu.Factor(a.values.data()));
  EXPECT_STREQ(lu.method(), "static");  // no pivot handed to KLU
  EXPECT_GT(lu.FactorNonzeros(), a.pattern.nnz() + a.pattern.n);  // the cycles filled
  test::ExpectSolvesLikeKlu(lu, klu, a.pattern, a.values, seed);
}

TEST(StaticPivotLu, SolvesTreesWithARingAsKluDoes) {
  for (uint64_t seed : {1, 2, 3}) ExpectSameSolveAsKlu(TestMatrix(3000, 3, 0, seed), seed);
}

TEST(StaticPivotLu, SolvesMeshedTreesAsKluDoes) {
  for (uint64_t seed : {4, 5}) ExpectSameSolveAsKlu(TestMatrix(3000, 0, 40, seed), seed);
  ExpectSameSolveAsKlu(TestMatrix(3000, 4, 20, 6), 6);
}

// A refactorization with new values gives the new matrix's solution: the plan keeps no
// value of the first.
TEST(StaticPivotLu, RefactorsInPlace) {
  TestMatrix a(500, 2, 10, 7), b = a;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  for (double& v : b.values) v *= u(rng);  // the same pattern, new values
  auto lu = StaticPivotLu::Plan(a.pattern);
  ASSERT_NE(lu, nullptr);
  ASSERT_TRUE(lu->Factor(a.values.data()));
  ASSERT_TRUE(lu->Factor(b.values.data()));
  std::vector<double> x(500, 1.0), rhs = test::Times(b.pattern, b.values, x);
  lu->Solve(rhs.data());
  for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(rhs[i], 1.0, 1e-12) << "unknown " << i;
}

// A dense matrix fills beyond the budget: not planned, and SparseLu keeps KLU.
TEST(StaticPivotLu, RefusesAFillBeyondItsBudget) {
  const size_t n = 300;
  std::vector<int32_t> rows, cols;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) rows.push_back(int32_t(i)), cols.push_back(int32_t(j));
  const SparsePattern dense = assembly::BuildPattern(long(n), rows, cols);
  EXPECT_EQ(StaticPivotLu::Plan(dense), nullptr);
  EXPECT_STREQ(SparseLu(dense, Elimination{}).method(), "klu");
  const TestMatrix ring(1000, 3, 0, 9);
  EXPECT_EQ(StaticPivotLu::Plan(ring.pattern, {0, 1, 2}), nullptr);  // not a permutation
  // 1500 random chords: a random graph, whose fill is far beyond the budget.
  const TestMatrix scattered(3000, 0, 1500, 10);
  EXPECT_EQ(StaticPivotLu::Plan(scattered.pattern), nullptr);
}

// A triangle (no tree, so the tree elimination refuses it) whose first pivot in the
// order given is 0: the elimination refuses the pivot and KLU, pivoting, takes over.
TEST(StaticPivotLu, HandsAPivotItCannotTakeToKlu) {
  const SparsePattern p =
      assembly::BuildPattern(3, {0, 1, 2, 0, 1, 2, 0, 1, 2}, {0, 0, 0, 1, 1, 1, 2, 2, 2});
  const std::vector<double> values = {0.0, 1.0, 1.0, 1.0, 2.0, 1.0, 1.0, 1.0, 3.0};
  auto lu = StaticPivotLu::Plan(p, {0, 1, 2});
  ASSERT_NE(lu, nullptr);
  EXPECT_FALSE(lu->Factor(values.data()));
  SparseLu sparse(p, Elimination{{0, 1, 2}, 0});
  EXPECT_STREQ(sparse.method(), "static");
  ASSERT_TRUE(sparse.Factor(values.data()));
  EXPECT_STREQ(sparse.method(), "klu");
  const std::vector<double> x = {1.0, -2.0, 0.5};
  std::vector<double> b = test::Times(p, values, x);
  sparse.Solve(b.data());
  for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(b[i], x[i], 1e-14);
}

}  // namespace
}  // namespace kron
