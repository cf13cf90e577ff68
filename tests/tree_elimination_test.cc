// The tree elimination against KLU: on random trees, on trees with a dense border, and
// where it must refuse (a cycle outside the border) or give the matrix to KLU (a pivot
// KLU would not take); then whole runs, the same trajectory with either LU on a radial
// and on a meshed feeder.
#include "solver/tree_elimination.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "assembly/sparse_pattern.h"
#include "kron/engine/generator.h"
#include "solver/sparse_lu.h"
#include "test_util.h"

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

// A x for the matrix in pattern order.
std::vector<double> Times(const SparsePattern& p, const std::vector<double>& values,
                          const std::vector<double>& x) {
  std::vector<double> y(size_t(p.n), 0.0);
  for (long c = 0; c < p.n; ++c)
    for (long s = p.colptr[size_t(c)]; s < p.colptr[size_t(c) + 1]; ++s)
      y[size_t(p.rowind[size_t(s)])] += values[size_t(s)] * x[size_t(c)];
  return y;
}

void ExpectSameSolveAsKlu(const TestMatrix& a, uint64_t seed) {
  SparseLu tree(a.pattern, a.elimination), klu(a.pattern, a.elimination, "klu");
  ASSERT_STREQ(tree.method(), "tree");
  ASSERT_STREQ(klu.method(), "klu");
  ASSERT_TRUE(tree.Factor(a.values.data()));
  ASSERT_TRUE(klu.Factor(a.values.data()));
  EXPECT_STREQ(tree.method(), "tree");  // no pivot handed to KLU
  EXPECT_EQ(tree.FactorNonzeros(), klu.FactorNonzeros());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(size_t(a.pattern.n));
  for (double& xi : x) xi = u(rng);
  const std::vector<double> b = Times(a.pattern, a.values, x);
  std::vector<double> xt = b, xk = b;
  tree.Solve(xt.data());
  klu.Solve(xk.data());
  for (size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(xt[i], x[i], 1e-11) << "unknown " << i;
    EXPECT_NEAR(xt[i], xk[i], 1e-11) << "unknown " << i;
  }
}

TEST(TreeElimination, SolvesRandomTreesAsKluDoes) {
  for (uint64_t seed : {1, 2, 3}) ExpectSameSolveAsKlu(TestMatrix(2000, 0, 0, seed), seed);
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
  SparseLu lu(a.pattern, Elimination{a.elimination.order, 0});
  EXPECT_STREQ(lu.method(), "klu");
}

// [[0, 1], [1, 1]] on the tree 0 − 1: the first pivot is 0, which KLU's partial
// pivoting exchanges; the tree elimination refuses it and KLU takes over.
TEST(TreeElimination, HandsAPivotItCannotTakeToKlu) {
  const SparsePattern p = assembly::BuildPattern(2, {0, 1, 0, 1}, {0, 0, 1, 1});
  const std::vector<double> values = {0.0, 1.0, 1.0, 1.0};  // column-major
  auto tree = TreeElimination::Plan(p, {0, 1});
  ASSERT_NE(tree, nullptr);
  EXPECT_FALSE(tree->Factor(values.data()));
  const std::vector<double> small = {1e-6, 1.0, 1.0, 1.0};  // below 10⁻³ of the column
  EXPECT_FALSE(tree->Factor(small.data()));
  SparseLu lu(p, Elimination{{0, 1}, 0});
  EXPECT_STREQ(lu.method(), "tree");
  ASSERT_TRUE(lu.Factor(values.data()));
  EXPECT_STREQ(lu.method(), "klu");
  std::vector<double> b = {2.0, 3.0};  // x = (1, 2)
  lu.Solve(b.data());
  EXPECT_NEAR(b[0], 1.0, 1e-15);
  EXPECT_NEAR(b[1], 2.0, 1e-15);
}

// A generated feeder, with `ties` extra lines between random buses (cycles) when asked.
std::string Feeder(const test::TempDir& dir, size_t buses, size_t ties) {
  FeederSpec spec;
  spec.buses = buses;
  spec.seed = 3;
  Network net = GenerateFeeder(spec);
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<size_t> bus(0, buses - 1);
  for (size_t k = 0; k < ties; ++k) {
    Line l = net.lines.front();
    l.from = bus(rng), l.to = bus(rng);
    if (l.from == l.to) continue;
    l.x *= 4.0, l.r *= 4.0;
    net.lines.push_back(l);
  }
  const std::string path = dir.Path("feeder.json");
  WriteNetwork(net, path);
  return path;
}

// The whole run with the tree elimination and with KLU: the same steps to 1e-9.
void ExpectSameTrajectory(const std::string& network, const test::TempDir& dir,
                          const char* expected_method) {
  auto run = [&](const std::string& method, test::Rows* rows) {
    auto study = test::BuildStudy(test::DroopScenario(
        dir, network, "rating / 3.7699111843", "0.6 * rating",
        "[solver]\nt_end = 3\nlinear_solver = \"" + method +
            "\"\n[record]\ninterval = 0.25\nbuses = \"all\"\n[[event]]\nt = 1\nselect = "
            "\"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"));
    SimulationResult r = Simulate(*study, {rows});
    EXPECT_TRUE(r.ok) << r.error;
    return r;
  };
  test::Rows tree_rows, klu_rows;
  const SimulationResult t = run("auto", &tree_rows), k = run("klu", &klu_rows);
  EXPECT_EQ(t.stats.linear_solver, expected_method);
  EXPECT_EQ(k.stats.linear_solver, "klu");
  EXPECT_EQ(t.stats.steps, k.stats.steps);
  ASSERT_EQ(tree_rows.rows.size(), klu_rows.rows.size());
  ASSERT_GT(tree_rows.rows.size(), 10u);
  double worst = 0, moved = 0;
  for (size_t r = 0; r < tree_rows.rows.size(); ++r)
    for (size_t c = 0; c < tree_rows.columns.size(); ++c) {
      worst = std::max(worst, std::abs(tree_rows.rows[r][c] - klu_rows.rows[r][c]));
      moved = std::max(moved, std::abs(tree_rows.rows[r][c] - tree_rows.rows[0][c]));
    }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(moved, 1e-3);  // the load step moved the trajectory: not a comparison of constants
}

TEST(TreeElimination, GivesKlusTrajectoryOnARadialFeeder) {
  test::TempDir dir;
  ExpectSameTrajectory(Feeder(dir, 2000, 0), dir, "tree");
}

TEST(TreeElimination, GivesKlusTrajectoryOnAMeshedFeeder) {
  test::TempDir dir;
  ExpectSameTrajectory(Feeder(dir, 2000, 6), dir, "tree");
}

}  // namespace
}  // namespace kron
