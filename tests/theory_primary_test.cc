// Primary droop against the closed forms of ../shared/docs/model.md:
//   ω_sync = Σ_V P*_i / Σ_inverters D_i                               (6)
//   P_e,i = P*_i − D_i ω_sync (inverters),  P_e,i = P*_i (loads)       (Thm 3.2)
//   sin(Bᵀθ*) = A⁻¹ξ with Bξ = P̃ on a tree                             (Thm 3.2)
//   P_e,i / P̄_i equal when P*_i/D_i and P*_i/P̄_i are equal             (Thm 3.3)
// checked both from `steady` and from a simulated run, on the IEEE 37 feeder and on a
// generated feeder.
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "kron/engine/generator.h"
#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

struct Theory {
  double omega = 0;
  std::vector<double> p_tilde;   // per bus
  std::vector<double> sin_diff;  // per line: ξ_ij / a_ij
};

// The closed forms, computed independently of the engine's solver.
Theory ClosedForm(const Context& study) {
  const Network& net = study.network();
  const size_t n = net.buses.size(), m = net.lines.size();
  double sum_p = 0, sum_d = 0;
  for (size_t b = 0; b < n; ++b) {
    double p = 0, d = 0;
    EXPECT_TRUE(study.NodeParam(b, "P_star", &p));
    sum_p += p;
    if (study.NodeParam(b, "D", &d)) sum_d += d;
  }
  Theory th;
  th.omega = sum_p / sum_d;
  th.p_tilde.resize(n);
  for (size_t b = 0; b < n; ++b) {
    double p = 0, d = 0;
    study.NodeParam(b, "P_star", &p);
    th.p_tilde[b] = study.NodeParam(b, "D", &d) ? p - d * th.omega : p;
  }
  // ξ = B†P̃: the least-squares solution of Bξ = P̃, exact on a tree (BᵀB is invertible).
  std::vector<Eigen::Triplet<double>> t;
  for (size_t e = 0; e < m; ++e)
    t.emplace_back(net.lines[e].from, e, 1.0), t.emplace_back(net.lines[e].to, e, -1.0);
  Eigen::SparseMatrix<double> B(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(m));
  B.setFromTriplets(t.begin(), t.end());
  const Eigen::SparseMatrix<double> BtB = B.transpose() * B;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(BtB);
  const Eigen::VectorXd xi =
      ldlt.solve(B.transpose() * Eigen::Map<const Eigen::VectorXd>(th.p_tilde.data(), long(n)));
  EXPECT_LT((B * xi - Eigen::Map<const Eigen::VectorXd>(th.p_tilde.data(), long(n)))
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  const std::vector<double> a = LineWeights(net);
  for (size_t e = 0; e < m; ++e) th.sin_diff.push_back(xi[e] / a[e]);
  return th;
}

void ExpectTheory(const Context& study, const Theory& th, const std::vector<double>& omega_per_bus,
                  const std::vector<double>& theta, const std::vector<double>& p_e, double tol) {
  const Network& net = study.network();
  for (size_t b = 0; b < net.buses.size(); ++b) {
    EXPECT_NEAR(omega_per_bus[b], th.omega, tol) << "bus " << net.buses[b].id;
    EXPECT_NEAR(p_e[b], th.p_tilde[b], tol) << "bus " << net.buses[b].id;
  }
  for (size_t e = 0; e < net.lines.size(); ++e)
    EXPECT_NEAR(std::sin(theta[net.lines[e].from] - theta[net.lines[e].to]), th.sin_diff[e], tol)
        << "line " << net.LineName(e);
  // Theorem 3.3: equal loading P_e,i / P̄_i = Σ load / Σ rating at every inverter, with
  // the load as the run now holds it (events may have changed it).
  double load = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    double p = 0;
    if (net.buses[b].rating == 0 && study.NodeParam(b, "P_star", &p)) load -= p;
  }
  for (size_t b = 0; b < net.buses.size(); ++b) {
    if (net.buses[b].rating <= 0) continue;
    EXPECT_NEAR(p_e[b] / net.buses[b].rating, load / net.TotalRating(), tol)
        << "bus " << net.buses[b].id;
  }
}

TEST(PrimaryTheory, SteadyStateOnIeee37) {
  test::TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(dir, test::Ieee37()));
  const Theory th = ClosedForm(study->initial());
  // Dispatch 0.6 · 3.8 = 2.28 pu against 2.457 pu of load: the frequency must sag.
  EXPECT_LT(th.omega, -0.1);
  const SteadyState s = SolveSteadyState(*study);
  ASSERT_EQ(s.omega.size(), 1u);
  EXPECT_NEAR(s.omega[0], th.omega, 1e-12);
  ExpectTheory(study->initial(), th, std::vector<double>(s.theta.size(), s.omega[0]), s.theta,
               s.p_e, 1e-10);
  EXPECT_TRUE(s.feasibility.exact);
  EXPECT_LT(s.residual_norm, 1e-11);
}

TEST(PrimaryTheory, SimulatedFlatStartConvergesToTheClosedForm) {
  test::TempDir dir;
  auto study = test::BuildStudy(
      test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
                          "[solver]\nt_end = 10\nrtol = 1e-10\natol = 1e-12\ninit = "
                          "\"flat\"\n[record]\ninterval = 1\n"));
  const Theory th = ClosedForm(study->initial());
  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  ExpectTheory(study->initial(), th, r.omega, r.theta, r.p_e, 1e-8);
}

TEST(PrimaryTheory, LoadStepMovesToTheNewClosedForm) {
  test::TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
      "[solver]\nt_end = 6\nrtol = 1e-10\natol = 1e-12\n[record]\ninterval = 1\n"
      "[[event]]\nt = 1\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"));
  const double omega_before = ClosedForm(study->initial()).omega;
  Context run(*study);
  const SimulationResult r = Simulate(*study, run);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(r.omega_sync[0], omega_before, 1e-12);
  const Theory after = ClosedForm(run);  // the run now holds the stepped loads
  EXPECT_LT(after.omega, omega_before);
  ExpectTheory(run, after, r.omega, r.theta, r.p_e, 1e-8);
}

TEST(PrimaryTheory, GeneratedFeeder) {
  test::TempDir dir;
  FeederSpec spec;
  spec.buses = 3000;
  spec.seed = 11;
  WriteNetwork(GenerateFeeder(spec), dir.Path("feeder.json"));
  auto study = test::BuildStudy(
      test::DroopScenario(dir, dir.Path("feeder.json"), "rating", "0.5 * rating",
                          "[solver]\nt_end = 20\nrtol = 1e-10\natol = 1e-12\ninit = "
                          "\"flat\"\n[record]\ninterval = 1\nbuses = [\"1\"]\n"));
  const Theory th = ClosedForm(study->initial());
  const SteadyState s = SolveSteadyState(*study);
  EXPECT_NEAR(s.omega[0], th.omega, 1e-12);
  EXPECT_LT(s.feasibility.gamma, 0.3 + 1e-12);  // the generator's promise
  ExpectTheory(study->initial(), th, std::vector<double>(s.theta.size(), s.omega[0]), s.theta,
               s.p_e, 1e-10);
  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  ExpectTheory(study->initial(), th, r.omega, r.theta, r.p_e, 1e-8);
}

}  // namespace
}  // namespace kron
