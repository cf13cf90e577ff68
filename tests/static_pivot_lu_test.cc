// The static-pivot elimination against KLU: on random trees with cycles laid over them
// (a ring through some of their unknowns, as a communication layer adds, and random
// chords, as a meshed network has), with a dense border of unknowns without a diagonal,
// where it must refuse (a fill beyond its budget) and where it must give the matrix to
// KLU (a pivot below the threshold, unscaled and scaled).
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
// dominant. With `border`, three more unknowns n, n + 1, n + 2 with a zero diagonal, as
// the steady state's border has: the first coupled both ways to every 7th unknown (a
// cut bus); the second in the rows of every 5th unknown and in none of its own but the
// border's (a synchronous frequency, whose reference row is in the border); the third
// coupled to the second only (a reference angle).
struct TestMatrix {
  SparsePattern pattern;
  std::vector<double> values;

  TestMatrix(size_t n, size_t stride, size_t chords, uint64_t seed, bool border = false) {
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
    const size_t nb = border ? 3 : 0;
    diag.resize(n + nb, 0.0);
    if (border) {
      for (size_t i = 0; i < n; i += 7) couple(i, n);
      for (size_t i = 3; i < n; i += 5) {
        rows.push_back(int32_t(i)), cols.push_back(int32_t(n + 1)), v.push_back(u(rng));
        diag[i] += std::abs(v.back());
      }
      couple(n, n + 1);
      couple(n + 1, n + 2);
    }
    for (size_t i = 0; i < n; ++i) {
      rows.push_back(int32_t(i)), cols.push_back(int32_t(i));
      v.push_back((1.0 + diag[i]) * (u(rng) < 0 ? -1.0 : 1.0));
    }
    pattern = assembly::BuildPattern(long(n + nb), rows, cols);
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

// A border without a diagonal, left to the dense LU with partial pivoting at the end:
// AMD's order of the rest ends with it, the frequency-like column enters without fill,
// and the solve gives x to 1e-11 (KLU, on the same matrices, is off by up to 3e-11).
TEST(StaticPivotLu, SolvesADenseBorderWithoutADiagonal) {
  for (uint64_t seed : {11, 12}) {
    const size_t n = 3000, border = 3;
    const TestMatrix a(n, 3, 0, seed, true);
    Elimination e;
    for (size_t b = n; b < n + border; ++b) e.border_unknowns.push_back(int64_t(b));
    e.border = border;
    SparseLu lu(a.pattern, e);
    ASSERT_STREQ(lu.method(), "static");
    ASSERT_TRUE(lu.Factor(a.values.data()));
    EXPECT_STREQ(lu.method(), "static");
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> x(n + border);
    for (double& xi : x) xi = u(rng);
    std::vector<double> b = test::Times(a.pattern, a.values, x);
    lu.Solve(b.data());
    for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(b[i], x[i], 1e-11) << "unknown " << i;
    // Without the border AMD takes the last of them early (one neighbour), and its zero
    // diagonal is a pivot to refuse.
    SparseLu plain(a.pattern, Elimination{});
    ASSERT_STREQ(plain.method(), "static");
    ASSERT_TRUE(plain.Factor(a.values.data()));
    EXPECT_STREQ(plain.method(), "klu");
  }
}

// Unknowns appended to a plan (the steady state's frequencies on the integrator's): the
// matrix [[A, c], [e_rᵀ, 0]], with c in every 5th row and r in the plan's border, solved
// by the plan of A with c appended gives x to 1e-11 (KLU, on the whole matrix with its
// zero diagonal, is off by up to 2e-9 here).
TEST(StaticPivotLu, SolvesWithAnUnknownAppended) {
  const size_t n = 3000, r = 1234;
  const TestMatrix a(n, 3, 0, 13);
  Elimination e;
  e.border_unknowns = {int64_t(r)};
  e.border = 1;
  SparseLu lu(a.pattern, e);
  ASSERT_STREQ(lu.method(), "static");
  ASSERT_EQ(lu.StaticBorder(), std::vector<int64_t>{int64_t(r)});
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> c(n, 0.0);
  for (size_t i = 2; i < n; i += 5) c[i] = u(rng);
  StaticPivotLu::Appended appended;
  appended.count = 1;
  appended.columns = c.data();
  appended.rows = {{0, int64_t(r), 1.0}};
  ASSERT_TRUE(lu.FactorAppended(a.values.data(), SparseLu::kKluThreshold, appended));
  // The whole matrix, for its product with x.
  std::vector<int32_t> rows, cols;
  std::vector<double> v;
  for (long col = 0; col < a.pattern.n; ++col)
    for (long q = a.pattern.colptr[size_t(col)]; q < a.pattern.colptr[size_t(col) + 1]; ++q)
      rows.push_back(a.pattern.rowind[size_t(q)]), cols.push_back(int32_t(col)),
          v.push_back(a.values[size_t(q)]);
  for (size_t i = 0; i < n; ++i)
    if (c[i] != 0.0) rows.push_back(int32_t(i)), cols.push_back(int32_t(n)), v.push_back(c[i]);
  rows.push_back(int32_t(n)), cols.push_back(int32_t(r)), v.push_back(1.0);
  const SparsePattern whole = assembly::BuildPattern(long(n + 1), rows, cols);
  std::vector<double> values(size_t(whole.nnz()), 0.0);
  for (size_t q = 0; q < v.size(); ++q) values[size_t(whole.slot[q])] += v[q];
  std::vector<double> x(n + 1);
  for (double& xi : x) xi = u(rng);
  std::vector<double> b = test::Times(whole, values, x);
  lu.Solve(b.data());
  for (size_t i = 0; i <= n; ++i) EXPECT_NEAR(b[i], x[i], 1e-11) << "unknown " << i;
  // An appended row with an entry outside the border, or a row or column beyond the
  // appended unknowns, is refused, and the plan stays.
  for (const StaticPivotLu::Appended::Entry& bad :
       {StaticPivotLu::Appended::Entry{0, int64_t(r + 1), 1.0}, {1, int64_t(r), 1.0},
        {0, int64_t(n + 1), 1.0}}) {
    appended.rows = {bad};
    EXPECT_FALSE(lu.FactorAppended(a.values.data(), SparseLu::kKluThreshold, appended));
    EXPECT_STREQ(lu.method(), "static");
  }
}

// A pivot small against the entry below it, in a row whose entries are all small: the
// unscaled test refuses it, KLU's row-scaled one takes it (as KLU would). A pivot small
// in its own row too is refused by both at KLU's threshold and taken at a smaller one.
TEST(StaticPivotLu, TakesAPivotKluTakesOnScaledRows) {
  // Rows (0: 1e-4 x0 + 2e-4 x1 + 1e-4 x2, 1: x0 + 5 x1 + x2, 2: x0 + x1 + 4 x2), a
  // triangle, eliminated in the order 0, 1, 2.
  const SparsePattern p =
      assembly::BuildPattern(3, {0, 1, 2, 0, 1, 2, 0, 1, 2}, {0, 0, 0, 1, 1, 1, 2, 2, 2});
  const std::vector<double> scaled = {1e-4, 1.0, 1.0, 2e-4, 5.0, 1.0, 1e-4, 1.0, 4.0};
  auto lu = StaticPivotLu::Plan(p, Elimination{.order = {0, 1, 2}});
  ASSERT_NE(lu, nullptr);
  ASSERT_TRUE(lu->Factor(scaled.data(), SparseLu::kKluThreshold));
  const std::vector<double> x = {1.0, -2.0, 0.5};
  std::vector<double> b = test::Times(p, scaled, x);
  lu->Solve(b.data());
  for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(b[i], x[i], 1e-12);
  // Row 0 (1e-6 x0 + x1 + x2): its pivot 1e-6 of its row, 1e-6 of its column.
  const std::vector<double> small = {1e-6, 1.0, 1.0, 1.0, 5.0, 1.0, 1.0, 1.0, 4.0};
  EXPECT_FALSE(lu->Factor(small.data(), SparseLu::kKluThreshold));
  ASSERT_TRUE(lu->Factor(small.data(), 1e-8));
  b = test::Times(p, small, x);
  lu->Solve(b.data());
  for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(b[i], x[i], 1e-9);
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
  ASSERT_TRUE(lu->Factor(a.values.data(), SparseLu::kKluThreshold));
  ASSERT_TRUE(lu->Factor(b.values.data(), SparseLu::kKluThreshold));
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
  // Not a permutation:
  EXPECT_EQ(StaticPivotLu::Plan(ring.pattern, Elimination{.order = {0, 1, 2}}), nullptr);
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
  auto lu = StaticPivotLu::Plan(p, Elimination{.order = {0, 1, 2}});
  ASSERT_NE(lu, nullptr);
  EXPECT_FALSE(lu->Factor(values.data(), SparseLu::kKluThreshold));
  SparseLu sparse(p, Elimination{.order = {0, 1, 2}});
  EXPECT_STREQ(sparse.method(), "static");
  // Factored with unknowns appended, the refusal is the caller's: the method stays.
  EXPECT_FALSE(sparse.FactorAppended(values.data(), SparseLu::kKluThreshold, {}));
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
