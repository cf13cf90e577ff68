// Theorem 3.2: a synchronized state exists iff Γ = ‖A⁻¹ξ‖∞ < 1. On two buses,
// g —(x = 0.5)— l with load L at l, the flow is ξ = L and a = 2, so Γ = L / 2.
#include <cmath>
#include <cstdio>

#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "kron/engine/generator.h"
#include "test_util.h"

namespace kron {
namespace {

using test::ExpectError;
using test::TempDir;

std::string TwoBus(const TempDir& dir, double load) {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "{\"format\": \"kron-network/1\", \"buses\": [{\"id\": \"g\", \"rating\": 3}, "
                "{\"id\": \"l\", \"p_load\": %.17g}], \"lines\": [{\"from\": \"g\", \"to\": \"l\", "
                "\"x\": 0.5}]}",
                load);
  return dir.File("two.json", buf);
}

TEST(Feasibility, GammaIsFlowOverCapacity) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(dir, TwoBus(dir, 0.8), "1", "0.3"));
  const SteadyState s = SolveSteadyState(*study);
  EXPECT_NEAR(s.feasibility.gamma, 0.4, 1e-14);
  EXPECT_NEAR(s.feasibility.flow, 0.8, 1e-14);
  EXPECT_NEAR(s.feasibility.capacity, 2.0, 1e-14);
  EXPECT_NEAR(s.omega[0], (0.3 - 0.8) / 1.0, 1e-14);
  EXPECT_NEAR(std::sin(s.theta[0] - s.theta[1]), 0.4, 1e-12);
}

TEST(Feasibility, JustBelowOneSolves) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, TwoBus(dir, 1.998), "1", "0.3", "[solver]\nt_end = 1\n[record]\ninterval = 0.5\n"));
  const SteadyState s = SolveSteadyState(*study);
  EXPECT_NEAR(s.feasibility.gamma, 0.999, 1e-12);
  EXPECT_NEAR(s.theta[0] - s.theta[1], std::asin(0.999), 1e-10);
  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(r.omega[0], 0.3 - 1.998, 1e-8);
}

TEST(Feasibility, AtOrAboveOneRefusedNamingGammaAndLine) {
  TempDir dir;
  for (double load : {2.0, 2.002, 5.0}) {
    auto study = test::BuildStudy(test::DroopScenario(dir, TwoBus(dir, load), "1", "0.3"));
    ExpectError([&] { SolveSteadyState(*study); },
                {"infeasible", "Γ = ", "binding line g–l", "Theorem 3.2"});
    ExpectError(
        [&] {
          test::SimulateInto(*study, dir.Path("out"));
        },
        {"Γ = ", "binding line g–l"});
  }
  EXPECT_FALSE(std::filesystem::exists(dir.Path("out/summary.json")));  // refused before writing
}

TEST(Feasibility, MeshedNetworkReportsTheDcApproximation) {
  TempDir dir;
  const std::string net = dir.File("ring.json",
                                   "{\"format\": \"kron-network/1\", \"buses\": ["
                                   "{\"id\": \"a\", \"rating\": 1}, {\"id\": \"b\", \"p_load\": "
                                   "0.3}, {\"id\": \"c\", \"p_load\": 0.2}],"
                                   "\"lines\": [{\"from\": \"a\", \"to\": \"b\", \"x\": 0.2}, "
                                   "{\"from\": \"b\", \"to\": \"c\", \"x\": 0.2},"
                                   "{\"from\": \"c\", \"to\": \"a\", \"x\": 0.2}]}");
  auto study = test::BuildStudy(test::DroopScenario(dir, net, "1", "0.5"));
  const SteadyState s = SolveSteadyState(*study);
  EXPECT_FALSE(s.feasibility.exact);
  EXPECT_NE(DescribeFeasibility(*study, s.feasibility).find("DC approximation"), std::string::npos);
  EXPECT_NEAR(s.omega[0], 0.0, 1e-12);  // P* = load
  EXPECT_NEAR(s.p_e[1], -0.3, 1e-10);
  EXPECT_LT(s.residual_norm, 1e-11);
}

TEST(Feasibility, EachIslandRunsAtItsOwnFrequency) {
  TempDir dir;
  const std::string net =
      dir.File("two_islands.json",
               "{\"format\": \"kron-network/1\", \"buses\": ["
               "{\"id\": \"g1\", \"rating\": 1}, {\"id\": \"l1\", \"p_load\": 0.4},"
               "{\"id\": \"g2\", \"rating\": 2}, {\"id\": \"l2\", \"p_load\": 0.1}],"
               "\"lines\": [{\"from\": \"g1\", \"to\": \"l1\", \"x\": 0.1}, {\"from\": \"g2\", "
               "\"to\": \"l2\", \"x\": 0.1}]}");
  auto study = test::BuildStudy(test::DroopScenario(dir, net, "rating", "0.2 * rating"));
  const SteadyState s = SolveSteadyState(*study);
  ASSERT_EQ(s.omega.size(), 2u);
  EXPECT_NEAR(s.omega[0], (0.2 - 0.4) / 1.0, 1e-12);
  EXPECT_NEAR(s.omega[1], (0.4 - 0.1) / 2.0, 1e-12);
}

TEST(Feasibility, IslandWithoutDroopIsRefused) {
  TempDir dir;
  const std::string net = dir.File("n.json",
                                   "{\"format\": \"kron-network/1\", \"buses\": ["
                                   "{\"id\": \"g1\", \"rating\": 1}, {\"id\": \"l1\", \"p_load\": "
                                   "0.4}, {\"id\": \"l2\", \"p_load\": 0.1},"
                                   "{\"id\": \"l3\", \"p_load\": 0.1}], \"lines\": [{\"from\": "
                                   "\"g1\", \"to\": \"l1\", \"x\": 0.1},"
                                   "{\"from\": \"l2\", \"to\": \"l3\", \"x\": 0.1}]}");
  auto study = test::BuildStudy(test::DroopScenario(dir, net, "1", "0"));
  ExpectError([&] { SolveSteadyState(*study); },
              {"island containing bus l2", "no unit with droop"});
}

}  // namespace
}  // namespace kron

namespace kron {
namespace {

// The loading margin of `kron analyze`: the closed form from two DC solves against a
// bisection on the load scale with the steady-state feasibility test (Γ < 1), to 1e-6.
TEST(Feasibility, LoadingMarginMatchesABisectionWithSteady) {
  test::TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(dir, test::Ieee37()));
  Context context(*study);
  const LoadingMargin m = SteadySolver(context).Margin();
  ASSERT_GT(m.scale, 1.0);
  const Network& net = study->network();
  std::vector<std::pair<size_t, double>> loads;
  double p = 0;
  for (size_t b = 0; b < net.buses.size(); ++b)
    if (study->NodeParam(b, "P_star", &p) && p < 0) loads.emplace_back(b, p);
  auto feasible = [&](double s) {
    for (const auto& [b, p0] : loads) context.SetNodeParam(b, "P_star", s * p0);
    try {
      SteadySolver(context).Check();
      return true;
    } catch (const Error&) {
      return false;
    }
  };
  double lo = 1.0, hi = 2 * m.scale;
  ASSERT_TRUE(feasible(lo));
  ASSERT_FALSE(feasible(hi));
  for (int i = 0; i < 60; ++i) (feasible(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  EXPECT_NEAR(m.scale, 0.5 * (lo + hi), 1e-6);
  // The binding line is the one Γ names at the margin.
  for (const auto& [b, p0] : loads) context.SetNodeParam(b, "P_star", 0.999999 * m.scale * p0);
  EXPECT_EQ(SteadySolver(context).Check().binding_line, m.binding_line);
}

}  // namespace
}  // namespace kron

#include <Eigen/Dense>

namespace kron {
namespace {

// Small-signal eigenvalues under primary droop against the closed form: with
// L = B diag(a_ij cos(θ_i − θ_j)) Bᵀ Kron-reduced onto the inverters,
// L_red = L_II − L_IL L_LL⁻¹ L_LI, the linearization is D δθ̇ = −L_red δθ, whose
// eigenvalues are those of −D⁻¹ L_red: real, ≤ 0, one zero (the rotation), built here
// from the network data alone.
TEST(Feasibility, SmallSignalEigenvaluesMatchTheKronReducedLaplacian) {
  test::TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(dir, test::Ieee37()));
  Context context(*study);
  const SteadyState s = SolveSteadyState(context);
  const std::vector<std::complex<double>> ev = SmallSignalEigenvalues(context, s);
  const Network& net = study->network();
  const size_t n = net.buses.size();
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(long(n), long(n));
  const std::vector<double> a = LineWeights(net);
  for (size_t l = 0; l < net.lines.size(); ++l) {
    const long i = long(net.lines[l].from), j = long(net.lines[l].to);
    const double w = a[l] * std::cos(s.theta[size_t(i)] - s.theta[size_t(j)]);
    L(i, i) += w, L(j, j) += w, L(i, j) -= w, L(j, i) -= w;
  }
  std::vector<long> inv, load;
  for (size_t b = 0; b < n; ++b) (net.buses[b].rating > 0 ? inv : load).push_back(long(b));
  auto block = [&](const std::vector<long>& r, const std::vector<long>& c) {
    Eigen::MatrixXd m(long(r.size()), long(c.size()));
    for (size_t i = 0; i < r.size(); ++i)
      for (size_t j = 0; j < c.size(); ++j) m(long(i), long(j)) = L(r[i], c[j]);
    return m;
  };
  const Eigen::MatrixXd red =
      block(inv, inv) - block(inv, load) * block(load, load).ldlt().solve(block(load, inv));
  Eigen::VectorXd d_inv_sqrt(long(inv.size()));
  for (size_t i = 0; i < inv.size(); ++i) {
    double d = 0;
    study->NodeParam(size_t(inv[i]), "D", &d);
    d_inv_sqrt(long(i)) = 1 / std::sqrt(d);
  }
  const Eigen::MatrixXd sym = -(d_inv_sqrt.asDiagonal() * red * d_inv_sqrt.asDiagonal());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> closed(sym);
  ASSERT_EQ(ev.size(), inv.size());
  for (size_t i = 0; i < ev.size(); ++i) {
    const double expected = closed.eigenvalues()(long(ev.size() - 1 - i));  // descending
    EXPECT_NEAR(ev[i].imag(), 0.0, 1e-9 * std::abs(expected) + 1e-9);
    EXPECT_NEAR(ev[i].real(), expected, 1e-8 * std::abs(expected) + 1e-9) << i;
  }
  EXPECT_NEAR(ev[0].real(), 0.0, 1e-9);  // the rotation
  EXPECT_LT(ev[1].real(), -1e-3);
}

// The rightmost eigenvalues by shift-invert Arnoldi on the sparse pencil equal the dense
// Kron-reduced ones, under droop and under DAPI; above the dense limit the analysis
// falls back to them.
TEST(Feasibility, SparseRightmostEigenvaluesMatchTheDenseOnes) {
  test::TempDir dir;
  for (const std::string& extra : {std::string(), test::DapiBlocks()}) {
    auto study = test::BuildStudy(test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843",
                                                      "0.6 * rating", extra));
    Context context(*study);
    const SteadyState s = SolveSteadyState(context);
    const std::vector<std::complex<double>> dense = SmallSignalEigenvalues(context, s);
    const std::vector<std::complex<double>> sparse = RightmostEigenvalues(context, s, 6);
    ASSERT_EQ(sparse.size(), 6u);
    for (size_t i = 0; i < sparse.size(); ++i) {
      EXPECT_NEAR(sparse[i].real(), dense[i].real(), 1e-8 * (1 + std::abs(dense[i]))) << i;
      EXPECT_NEAR(std::abs(sparse[i].imag()), std::abs(dense[i].imag()), 1e-8 * (1 + std::abs(dense[i])));
    }
  }
  // A generated feeder with 3600 inverters: past the dense limit, the rightmost few.
  const std::string net = dir.Path("f.json");
  WriteNetwork(GenerateFeeder({12000, 3, 0.3, 0.3}), net);
  auto big = test::BuildStudy(test::DroopScenario(dir, net, "rating", "0.5 * rating"));
  Context big_context(*big);
  const SteadyState s = SolveSteadyState(big_context);
  const Spectrum spectrum = SmallSignalSpectrum(big_context, s);
  EXPECT_FALSE(spectrum.complete);
  ASSERT_EQ(spectrum.eigenvalues.size(), 8u);
  EXPECT_NEAR(spectrum.eigenvalues[0].real(), 0.0, 1e-9);  // the rotation
  for (size_t i = 1; i < 8; ++i) {
    EXPECT_LT(spectrum.eigenvalues[i].real(), 0.0);
    EXPECT_NEAR(spectrum.eigenvalues[i].imag(), 0.0, 1e-9);  // droop: real spectrum
  }
}

}  // namespace
}  // namespace kron
