// Decentralized integral control, eq. (20)/(21), against its closed forms. With the leak
// ε_i on the participating inverters V_IS, the steady state has p_i = ω/ε_i, u_i = −p_i,
// and summing the droop rows gives
//     ω_sync = Σ_V P*_i / (Σ_inverters D_i + Σ_{V_IS} 1/ε_i),
//     P_e,i = P*_i − D_i ω_sync + u_i   (u_i = 0 off V_IS),  P_e,i = P*_i at loads.
// Without leak the frequency is restored exactly (and the equilibrium is a family,
// Lemma 4.1, so there is no single steady state to solve for).
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

std::string IntegralScenario(const TempDir& dir, const std::string& select, double k, double eps,
                             const std::string& extra = "") {
  return test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
                             "[[node]]\nlayer = \"control\"\nmodel = \"kron.secondary.integral\"\n"
                             "select = " +
                                 select + "\nk = " + std::to_string(k) +
                                 "\nepsilon = " + std::to_string(eps) + "\n" + extra);
}

struct Expected {
  double omega = 0;
  std::vector<double> p_e;
};

Expected ClosedForm(const Study& study, const std::vector<size_t>& participants, double eps) {
  const Network& net = study.network();
  double sum_p = 0, sum_d = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    double p = 0, d = 0;
    study.NodeParam(b, "P_star", &p);
    sum_p += p;
    if (study.NodeParam(b, "D", &d)) sum_d += d;
  }
  Expected e;
  e.omega = sum_p / (sum_d + double(participants.size()) / eps);
  e.p_e.resize(net.buses.size());
  for (size_t b = 0; b < net.buses.size(); ++b) {
    double p = 0, d = 0;
    study.NodeParam(b, "P_star", &p);
    e.p_e[b] = study.NodeParam(b, "D", &d) ? p - d * e.omega : p;
  }
  for (size_t b : participants) e.p_e[b] -= e.omega / eps;
  return e;
}

std::vector<size_t> Sources(const Network& net) {
  std::vector<size_t> s;
  for (size_t b = 0; b < net.buses.size(); ++b)
    if (net.buses[b].rating > 0) s.push_back(b);
  return s;
}

TEST(IntegralControl, LeakySteadyStateMatchesTheClosedForm) {
  TempDir dir;
  double previous = HUGE_VAL;
  for (double eps : {1.0, 0.1, 0.01}) {
    auto study = test::BuildStudy(IntegralScenario(dir, "\"sources\"", 1.0, eps));
    const Expected e = ClosedForm(*study, Sources(study->network()), eps);
    const SteadyState s = SolveSteadyState(*study);
    EXPECT_NEAR(s.omega[0], e.omega, 1e-12) << "eps " << eps;
    for (size_t b = 0; b < e.p_e.size(); ++b) EXPECT_NEAR(s.p_e[b], e.p_e[b], 1e-10) << b;
    // The frequency error shrinks with the leak (and is far below primary droop's).
    EXPECT_LT(std::abs(s.omega[0]), previous);
    previous = std::abs(s.omega[0]);
  }
  EXPECT_LT(previous, 0.01 * 0.1756);
}

TEST(IntegralControl, LeakySimulationFromAFlatStart) {
  TempDir dir;
  // A small k makes p_i ≈ ω/ε quasi-static, an extra damping 1/ε_i per inverter: the
  // slowest synchronizing mode then decays at about λ₂ ε (≈ 1.4 ε /s here), so ε = 1
  // settles well within 30 s.
  auto study = test::BuildStudy(
      IntegralScenario(dir, "\"sources\"", 0.05, 1.0,
                       "[solver]\nt_end = 30\nrtol = 1e-10\natol = 1e-12\ninit = \"flat\"\n"));
  const Expected e = ClosedForm(*study, Sources(study->network()), 1.0);
  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  for (size_t b = 0; b < e.p_e.size(); ++b) {
    EXPECT_NEAR(r.omega[b], e.omega, 1e-8) << b;
    EXPECT_NEAR(r.p_e[b], e.p_e[b], 1e-8) << b;
  }
}

TEST(IntegralControl, PartialParticipation) {
  TempDir dir;
  const std::string ids = "[\"DG799\", \"DG701\", \"DG730\", \"DG740\"]";
  auto study = test::BuildStudy(IntegralScenario(dir, ids, 1.0, 0.05));
  const Network& net = study->network();
  std::vector<size_t> part;
  for (const char* id : {"DG799", "DG701", "DG730", "DG740"})
    part.push_back(net.BusIndex(id, "test"));
  const Expected e = ClosedForm(*study, part, 0.05);
  const SteadyState s = SolveSteadyState(*study);
  EXPECT_NEAR(s.omega[0], e.omega, 1e-12);
  for (size_t b = 0; b < e.p_e.size(); ++b)
    EXPECT_NEAR(s.p_e[b], e.p_e[b], 1e-10) << net.buses[b].id;
}

TEST(IntegralControl, PureIntegralRestoresTheFrequency) {
  TempDir dir;
  const std::string p =
      IntegralScenario(dir, "\"sources\"", 1.0, 0.0,
                       "[solver]\nt_end = 10\nrtol = 1e-10\natol = 1e-12\ninit = \"flat\"\n");
  auto study = test::BuildStudy(p);
  // A family of equilibria (Lemma 4.1): no single steady state to solve for.
  test::ExpectError([&] { SolveSteadyState(*study); }, {"not unique", "Lemma 4.1"});
  const SimulationResult r = test::SimulateInto(*study, dir.Path("out"));
  ASSERT_TRUE(r.ok) << r.error;
  for (double w : r.omega) EXPECT_LE(std::abs(w), 1e-8);
  // Γ is not defined at t = 0, and the run says why instead of printing NaN.
  EXPECT_TRUE(std::isnan(r.feasibility.gamma));
  const std::string why = DescribeFeasibility(*study, r.feasibility);
  for (const char* part : {"Γ is not defined at t = 0", "not unique", "Lemma 4.1"})
    EXPECT_NE(why.find(part), std::string::npos) << why;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir.Path("out/summary.json")));
  EXPECT_TRUE(j["gamma_initial"].is_null());
  EXPECT_NE(j["gamma_undefined"].get<std::string>().find("Lemma 4.1"), std::string::npos);
  // The loads are still served: the inverters together carry the whole load.
  double supplied = 0;
  for (size_t b : Sources(study->network())) supplied += r.p_e[b];
  EXPECT_NEAR(supplied, study->network().TotalLoad(), 1e-8);
  // init = "steady" is refused with the way out.
  auto steady = test::BuildStudy(IntegralScenario(dir, "\"sources\"", 1.0, 0.0));
  test::ExpectError(
      [&] {
        Simulate(*steady);
      },
      {"not unique", "init = \"flat\""});
}

// Lemma 4.1: the steady state depends on where the integrators start. Integrating
// k ṗ_i = θ̇_i gives k (p_i(t) − p_i(0)) = θ_i(t) − θ_i(0), so at the end, from θ(0) = 0,
//     c_i = k (p_i(∞) − p_i(0)) − θ_i(∞),   p_i(∞) = P*_i − P_e,i (u = −p, ω = 0),
// is one number for every unit (the common rotation): an exact invariant of each run.
// Starting two units at p = ±δ moves their final injections by most of ∓δ.
TEST(IntegralControl, DifferentInitialIntegratorsGiveDifferentSteadyStates) {
  TempDir dir;
  const std::string solver = "[solver]\nt_end = 30\nrtol = 1e-10\natol = 1e-12\ninit = \"flat\"\n";
  const double delta = 0.05, k = 1.0;
  auto a = test::BuildStudy(IntegralScenario(dir, "\"sources\"", k, 0.0, solver));
  const SimulationResult ra = Simulate(*a);
  auto b = test::BuildStudy(IntegralScenario(
      dir, "\"sources\"", k, 0.0,
      solver + "[[initial]]\nlayer = \"control\"\nselect = [\"DG799\"]\nvar = \"p\"\nvalue = " +
          std::to_string(delta) +
          "\n[[initial]]\nlayer = \"control\"\nselect = [\"DG701\"]\n"
          "var = \"p\"\nvalue = " +
          std::to_string(-delta) + "\n"));
  const SimulationResult rb = Simulate(*b);
  ASSERT_TRUE(ra.ok && rb.ok) << ra.error << rb.error;
  const Network& net = a->network();
  const size_t up = net.BusIndex("DG799", ""), down = net.BusIndex("DG701", "");
  for (const SimulationResult* r : {&ra, &rb}) {
    const bool shifted = r == &rb;
    double c0 = 0;
    for (size_t i : Sources(net)) {
      double p_star = 0;
      a->NodeParam(i, "P_star", &p_star);
      const double p0 = shifted ? (i == up ? delta : i == down ? -delta : 0.0) : 0.0;
      const double c = k * (p_star - r->p_e[i] - p0) - r->theta[i];
      if (i == Sources(net).front()) c0 = c;
      EXPECT_NEAR(c, c0, 1e-8) << net.buses[i].id;
      EXPECT_LE(std::abs(r->omega[i]), 1e-8);
    }
  }
  // Two different steady states, both with the frequency restored: the offset mostly
  // survives (less what the angle terms θ_i(∞)/k take back).
  EXPECT_LT(rb.p_e[up] - ra.p_e[up], -0.6 * delta);
  EXPECT_GT(rb.p_e[down] - ra.p_e[down], 0.6 * delta);
}

TEST(IntegralControl, InitialValuesAreCheckedAndOnlyForTheFlatStart) {
  TempDir dir;
  const std::string initial =
      "[[initial]]\nlayer = \"control\"\nselect = [\"DG799\"]\nvar = \"q\"\nvalue = 1\n";
  test::ExpectError(
      [&] { test::BuildStudy(IntegralScenario(dir, "\"sources\"", 1.0, 0.0, initial)); },
      {"scenario.toml:", "[[initial]] values are for init = \"flat\""});
  auto study = test::BuildStudy(
      IntegralScenario(dir, "\"sources\"", 1.0, 0.0, "[solver]\ninit = \"flat\"\n" + initial));
  test::ExpectError(
      [&] {
        Simulate(*study);
      },
      {"bus DG799", "kron.secondary.integral has no variable 'q'", "variables: p)"});
}

TEST(IntegralControl, ControllerOnABusWithNothingToControlIsRefused) {
  TempDir dir;
  test::ExpectError([&] { test::BuildStudy(IntegralScenario(dir, "[\"701\"]", 1.0, 0.1)); },
                    {"bus 701", "output 'u' of kron.secondary.integral", "reaches nothing"});
}

TEST(IntegralControl, TwoControllersForOneInputAreRefused) {
  TempDir dir;
  const std::string extra =
      "[[node]]\nlayer = \"control2\"\nmodel = \"kron.secondary.integral\"\nselect = "
      "[\"DG799\"]\nk = 1\n";
  test::ExpectError(
      [&] { test::BuildStudy(IntegralScenario(dir, "[\"DG799\"]", 1.0, 0.1, extra)); },
      {"bus DG799", "input 'u' of kron.inverter.droop", "layer 'control'", "layer 'control2'"});
}

}  // namespace
}  // namespace kron
