// kron.line.ac with voltage magnitudes as variables (beyond the paper's constant-E model):
//  - with r = 0 and every E held at 1 pu it is kron.line.inductive, to 1e-10;
//  - with the IEEE 37 feeder's real, non-uniform R/X, PQ loads and Q–V droop, the steady
//    state satisfies the AC power-flow equations, evaluated here independently from θ and
//    E with the series admittances, to 1e-10; the frequency and the droop rows are those
//    of eq. (6);
//  - under DAPI the frequency is restored and the injections stay close to the lossless
//    prediction P*_i − D_i ω_p (the losses are shared in proportion to D_i).
#include <cmath>
#include <complex>

#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

constexpr const char* kD = "rating / 3.7699111843";

std::string AcScenario(const TempDir& dir, const std::string& net, const std::string& inverter,
                       const std::string& load, const std::string& extra = "") {
  return dir.File("ac.toml",
                  std::string("format = \"kron-scenario/1\"\nnetwork = \"") + net +
                      "\"\n[lines]\nmodel = \"kron.line.ac\"\n"
                      "[[node]]\nmodel = \"kron.inverter.droop_qv\"\nselect = \"sources\"\n"
                      "rating = \"rating\"\nD = \"" +
                      kD + "\"\nP_star = \"0.6 * rating\"\n" + inverter +
                      "[[node]]\nmodel = \"kron.load.pq\"\nselect = \"rest\"\n"
                      "P_star = \"-p_load\"\n" +
                      load + extra);
}

std::string Lossless(const TempDir& dir) {
  Network net = ReadNetwork(test::Ieee37());
  for (Line& l : net.lines) l.r = 0;
  WriteNetwork(net, dir.Path("lossless.json"));
  return dir.Path("lossless.json");
}

TEST(AcLine, WithoutResistanceAndAtFixedVoltageItIsTheInductiveLine) {
  TempDir dir;
  const std::string net = Lossless(dir);
  auto ac = test::BuildStudy(AcScenario(dir, net, "n_Q = 0\n", "E_fixed = 1\n"));
  const SteadyState s = SolveSteadyState(*ac);
  auto dc = test::BuildStudy(test::DroopScenario(dir, net));
  const SteadyState sd = SolveSteadyState(*dc);
  EXPECT_NEAR(s.omega[0], sd.omega[0], 1e-12);
  for (size_t b = 0; b < s.theta.size(); ++b) {
    EXPECT_NEAR(s.theta[b], sd.theta[b], 1e-10);
    EXPECT_NEAR(s.p_e[b], sd.p_e[b], 1e-10);
    EXPECT_NEAR(s.y[ac->VariableIndex(b, "E", "electrical", "test")], 1.0, 1e-12);
  }
  // And a simulated load step agrees as well.
  const std::string run =
      "[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"
      "[solver]\nt_end = 2\nrtol = 1e-10\natol = 1e-12\n";
  auto ac_run = test::BuildStudy(AcScenario(dir, net, "n_Q = 0\n", "E_fixed = 1\n", run));
  const SimulationResult ra = Simulate(*ac_run);
  auto dc_run = test::BuildStudy(test::DroopScenario(dir, net, kD, "0.6 * rating", run));
  const SimulationResult rd = Simulate(*dc_run);
  ASSERT_TRUE(ra.ok && rd.ok) << ra.error << rd.error;
  for (size_t b = 0; b < ra.theta.size(); ++b) {
    EXPECT_NEAR(ra.omega[b], rd.omega[b], 1e-8);
    EXPECT_NEAR(ra.p_e[b], rd.p_e[b], 1e-8);
  }
}

// P_i and Q_i at every bus from θ and E, with g + jb = 1/(r + jx) per line.
void PowerFlow(const Network& net, const std::vector<double>& theta, const std::vector<double>& E,
               std::vector<double>* P, std::vector<double>* Q) {
  P->assign(net.buses.size(), 0.0);
  Q->assign(net.buses.size(), 0.0);
  for (const Line& l : net.lines) {
    const std::complex<double> y = 1.0 / std::complex<double>(l.r, l.x);
    for (int end = 0; end < 2; ++end) {
      const size_t i = end ? l.to : l.from, j = end ? l.from : l.to;
      const std::complex<double> vi = std::polar(E[i], theta[i]), vj = std::polar(E[j], theta[j]);
      const std::complex<double> s = vi * std::conj(y * (vi - vj));
      (*P)[i] += s.real();
      (*Q)[i] += s.imag();
    }
  }
}

TEST(AcLine, VoltageDroopSteadyStateSatisfiesThePowerFlowEquations) {
  TempDir dir;
  const double n_q = 0.05;
  auto study = test::BuildStudy(AcScenario(
      dir, test::Ieee37(), "n_Q = " + std::to_string(n_q) + "\n", "Q_star = \"-q_load\"\n"));
  const SteadyState s = SolveSteadyState(*study);
  const Network& net = study->network();
  std::vector<double> E(net.buses.size());
  for (size_t b = 0; b < E.size(); ++b)
    E[b] = s.y[study->VariableIndex(b, "E", "electrical", "test")];
  std::vector<double> P, Q;
  PowerFlow(net, s.theta, E, &P, &Q);
  double sum_p = 0, sum_d = 0, p = 0, d = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    study->NodeParam(b, "P_star", &p), sum_p += p;
    if (study->NodeParam(b, "D", &d)) sum_d += d;
  }
  double losses = 0, e_min = 2;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    study->NodeParam(b, "P_star", &p);
    losses += P[b];
    e_min = std::min(e_min, E[b]);
    EXPECT_NEAR(s.p_e[b], P[b], 1e-10) << net.buses[b].id;
    if (net.buses[b].rating > 0) {
      study->NodeParam(b, "D", &d);
      EXPECT_NEAR(P[b], p - d * s.omega[0], 1e-10) << net.buses[b].id;      // droop row
      EXPECT_NEAR(E[b] - 1.0 + n_q * Q[b], 0.0, 1e-10) << net.buses[b].id;  // Q–V droop row
    } else {
      EXPECT_NEAR(P[b], p, 1e-10) << net.buses[b].id;
      EXPECT_NEAR(Q[b], -net.buses[b].q_load, 1e-10) << net.buses[b].id;
    }
  }
  // Eq. (6) with the losses: the inverters also supply what the lines dissipate.
  EXPECT_NEAR(s.omega[0], (sum_p - losses) / sum_d, 1e-10);
  EXPECT_GT(losses, 1e-3);
  EXPECT_LT(e_min, 0.999);  // the voltage really moves
}

// Quadratic droop (quadratic = 1): the steady state satisfies E (E − E*) / E* + n_Q Q = 0
// at every inverter, and differs from the conventional droop's.
TEST(AcLine, QuadraticVoltageDroop) {
  TempDir dir;
  const double n_q = 0.05, e_star = 1.02;
  const std::string inv = "n_Q = 0.05\nE_star = 1.02\n";
  auto quad = test::BuildStudy(
      AcScenario(dir, test::Ieee37(), inv + "quadratic = 1\n", "Q_star = \"-q_load\"\n"));
  const SteadyState s = SolveSteadyState(*quad);
  auto conv = test::BuildStudy(AcScenario(dir, test::Ieee37(), inv, "Q_star = \"-q_load\"\n"));
  const SteadyState sc = SolveSteadyState(*conv);
  const Network& net = quad->network();
  std::vector<double> E(net.buses.size()), Ec(net.buses.size());
  for (size_t b = 0; b < E.size(); ++b) {
    E[b] = s.y[quad->VariableIndex(b, "E", "electrical", "test")];
    Ec[b] = sc.y[conv->VariableIndex(b, "E", "electrical", "test")];
  }
  std::vector<double> P, Q;
  PowerFlow(net, s.theta, E, &P, &Q);
  double diff = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    if (net.buses[b].rating <= 0) continue;
    EXPECT_NEAR(E[b] * (E[b] - e_star) / e_star + n_q * Q[b], 0.0, 1e-10) << net.buses[b].id;
    diff = std::max(diff, std::abs(E[b] - Ec[b]));
  }
  EXPECT_GT(diff, 1e-5);
}

TEST(AcLine, DapiRestoresTheFrequencyOnTheRealFeeder) {
  TempDir dir;
  auto study = test::BuildStudy(
      AcScenario(dir, test::Ieee37(), "n_Q = 0.05\n", "Q_star = \"-q_load\"\n",
                 test::DapiBlocks() +
                     "[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"
                     "[solver]\nt_end = 15\nrtol = 1e-10\natol = 1e-12\n"));
  Context run(*study);
  const SimulationResult r = Simulate(*study, run);
  ASSERT_TRUE(r.ok) << r.error;
  const Network& net = study->network();
  double sum_p = 0, sum_d = 0, p = 0, d = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    run.NodeParam(b, "P_star", &p), sum_p += p;
    if (net.buses[b].rating > 0 && run.NodeParam(b, "D", &d)) sum_d += d;
  }
  const double omega_p = sum_p / sum_d;  // lossless prediction
  double worst = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    EXPECT_NEAR(r.omega[b], 0.0, 1e-8) << net.buses[b].id;
    if (net.buses[b].rating <= 0) continue;
    run.NodeParam(b, "P_star", &p);
    run.NodeParam(b, "D", &d);
    worst = std::max(worst, std::abs(r.p_e[b] - (p - d * omega_p)));
    // Theorem 4.3 with losses: p_i/D_i equal, so (P*_i − P_e,i)/D_i is one number.
    const size_t first = net.BusIndex("DG799", "");
    double p0 = 0, d0 = 0;
    run.NodeParam(first, "P_star", &p0);
    run.NodeParam(first, "D", &d0);
    EXPECT_NEAR((p - r.p_e[b]) / d, (p0 - r.p_e[first]) / d0, 1e-8) << net.buses[b].id;
  }
  EXPECT_LT(worst, 0.01);  // within 1 % of the base of the lossless prediction
}

}  // namespace
}  // namespace kron
