// The assembled Jacobian dF/dy + cj dF/dy' (contributions scattered through the fixed
// pattern) against central finite differences of the assembled residual.
#include <algorithm>
#include <random>

#include "assembly/sparse_pattern.h"
#include "assembly/system.h"
#include "kron/engine/generator.h"
#include "test_util.h"

namespace kron {
namespace {

TEST(Assembly, PatternHasTreeSparsity) {
  test::TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(dir, test::Ieee37()));
  const assembly::System& sys = study->system();
  const auto p = assembly::BuildPattern(long(sys.size()), sys.contrib_row(), sys.contrib_col());
  // One diagonal entry per bus and two off-diagonal entries per line.
  EXPECT_EQ(p.nnz(), long(study->network().buses.size() + 2 * study->network().lines.size()));
}

// The lines are laid out in depth-first order of their later end (on a tree, the bus
// each leads to), as the nodes are of their bus: the edges' pass reads and writes the
// buses in the nodes' order. The flows into a bus are then summed from its line toward
// the root first, then from its other lines in file order.
TEST(Assembly, LinesLaidOutByTheirLaterEnd) {
  test::TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(dir, test::Ieee37()));
  const Network& net = study->network();
  const Topology topology = AnalyzeTopology(net);
  ASSERT_TRUE(topology.radial);
  const assembly::EdgeBlock& e = study->system().edges().at(0);
  ASSERT_EQ(e.count, net.lines.size());
  const auto& dfs = topology.dfs_position;
  auto earlier = [&](size_t k) { return std::min(dfs[e.from_bus[k]], dfs[e.to_bus[k]]); };
  auto later = [&](size_t k) { return std::max(dfs[e.from_bus[k]], dfs[e.to_bus[k]]); };
  std::vector<long> last_line(net.buses.size(), -1);  // per bus, of its lines to children
  std::vector<size_t> bus_at(net.buses.size());
  for (size_t b = 0; b < net.buses.size(); ++b) bus_at[dfs[b]] = b;
  for (size_t k = 0; k < e.count; ++k) {
    if (k > 0) {
      EXPECT_LT(later(k - 1), later(k)) << "line " << e.line[k];
    }
    long& last = last_line[bus_at[earlier(k)]];
    EXPECT_GT(long(e.line[k]), last) << "line " << e.line[k];
    last = long(e.line[k]);
  }
}

// On a meshed network lines share their later end; among them, the file's order. Here a
// generated feeder with 60 more lines into one bus (a sort that left ties in its own order
// fails this).
TEST(Assembly, LinesWithTheSameLaterEndKeepTheirFileOrder) {
  test::TempDir dir;
  FeederSpec spec;
  spec.buses = 300;
  Network net = GenerateFeeder(spec);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<size_t> bus(1, net.buses.size() - 1);
  for (int k = 0; k < 60; ++k) {
    Line l = net.lines.front();
    l.from = bus(rng), l.to = 0;
    net.lines.push_back(l);
  }
  WriteNetwork(net, dir.Path("meshed.json"));
  auto study = test::BuildStudy(test::DroopScenario(dir, dir.Path("meshed.json")));
  const Topology topology = AnalyzeTopology(study->network());
  ASSERT_FALSE(topology.radial);
  const assembly::EdgeBlock& e = study->system().edges().at(0);
  const auto& dfs = topology.dfs_position;
  auto later = [&](size_t k) { return std::max(dfs[e.from_bus[k]], dfs[e.to_bus[k]]); };
  size_t ties = 0;
  for (size_t k = 1; k < e.count; ++k) {
    ASSERT_LE(later(k - 1), later(k)) << "line " << e.line[k];
    if (later(k - 1) == later(k)) {
      ++ties;
      EXPECT_LT(e.line[k - 1], e.line[k]) << "lines " << e.line[k - 1] << ", " << e.line[k];
    }
  }
  EXPECT_GE(ties, 30u);
}

TEST(Assembly, JacobianMatchesFiniteDifferences) {
  test::TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(dir, test::Ieee37()));
  Context context(*study);
  assembly::System& sys = context.system();
  const size_t n = sys.size();
  const auto p = assembly::BuildPattern(long(n), sys.contrib_row(), sys.contrib_col());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<double> y(n), yp(n), fp(n), fm(n), yy(n), yyp(n);
  for (size_t k = 0; k < n; ++k) y[k] = u(rng), yp[k] = u(rng);
  const double cj = 37.5;
  ASSERT_EQ(sys.Jacobian(0.0, y.data(), yp.data()), 0);
  std::vector<double> values(p.nnz(), 0.0);
  sys.AddJacobian(p.slot, cj, values.data());
  double worst = 0;
  for (size_t j = 0; j < n; ++j) {
    const double h = 1e-6;
    yy = y, yyp = yp;
    yy[j] += h, yyp[j] += cj * h;
    sys.Residual(0.0, yy.data(), yyp.data(), fp.data());
    yy[j] -= 2 * h, yyp[j] -= 2 * cj * h;
    sys.Residual(0.0, yy.data(), yyp.data(), fm.data());
    std::vector<double> column(n, 0.0);
    for (long s = p.colptr[j]; s < p.colptr[j + 1]; ++s) column[p.rowind[s]] = values[s];
    for (size_t i = 0; i < n; ++i) {
      const double fd = (fp[i] - fm[i]) / (2 * h);
      worst = std::max(worst, std::abs(fd - column[i]) / (1 + std::abs(fd)));
    }
  }
  EXPECT_LT(worst, 1e-6);
}

// A model without a Jacobian callback gets the engine's finite differences, which
// must agree with the dual-number Jacobian of the same model.
TEST(Assembly, FiniteDifferenceDefaultMatchesTheModelJacobian) {
  test::TempDir dir;
  PluginRegistry reg;
  reg.LoadDirectory(KRON_TEST_PLUGIN_DIR);
  ASSERT_TRUE(reg.LoadFile(std::string(KRON_TEST_BAD_PLUGIN_DIR) + "/libbad_no_jacobian.so"));
  auto build = [&](const std::string& model) {
    const std::string p = dir.File(
        model + ".toml", "format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
                             "\"\n"
                             "[[node]]\nmodel = \"" +
                             model +
                             "\"\nselect = \"sources\"\nD = \"rating\"\nP_star = \"rating\"\n"
                             "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = "
                             "\"rest\"\nP_star = \"-p_load\"\n");
    return Study::Build(ReadScenario(p), reg);
  };
  auto exact = build("kron.inverter.droop"), differenced = build("test.droop_no_jacobian");
  const size_t n = exact->size();
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<double> y(n), yp(n);
  for (size_t k = 0; k < n; ++k) y[k] = u(rng), yp[k] = u(rng);
  Context exact_context(*exact), differenced_context(*differenced);
  auto &a = exact_context.system(), &b = differenced_context.system();
  ASSERT_EQ(a.Jacobian(0.0, y.data(), yp.data()), 0);
  ASSERT_EQ(b.Jacobian(0.0, y.data(), yp.data()), 0);
  ASSERT_EQ(a.dy().size(), b.dy().size());
  for (size_t q = 0; q < a.dy().size(); ++q) {
    EXPECT_NEAR(a.dy()[q], b.dy()[q], 1e-7 * (1 + std::abs(a.dy()[q]))) << q;
    EXPECT_NEAR(a.dyp_at(q), b.dyp_at(q), 1e-7 * (1 + std::abs(a.dyp_at(q)))) << q;
  }
}

}  // namespace
}  // namespace kron
