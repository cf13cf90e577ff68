// CAPI, eq. (22)–(23), as a hub node linked to every participant over a star layer,
// against Theorem 4.2 and Corollary 4.5: the frequency is restored (ω = 0), p_i = D_i q
// with q = Σ_V P* / Σ_{V_IS} D_i, participants inject P*_i − D_i q, the others P*_i. With
// every inverter taking part these are the primary-droop injections P*_i − D_i ω_sync.
// DAPI over a complete graph tends to CAPI as the link weights grow.
#include <cmath>
#include <fstream>
#include <sstream>

#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

constexpr const char* kD = "rating / 3.7699111843";

std::string Capi(const std::string& select, double k, const std::string& D = kD) {
  return "[[layer]]\nname = \"capi\"\nselect = " + select +
         "\ngraph = \"star\"\nhub = \"799\"\nmodel = \"kron.link.capi\"\n"
         "[[node]]\nlayer = \"capi\"\nmodel = \"kron.secondary.capi\"\nselect = " +
         select + "\nD = \"" + D +
         "\"\n"
         "[[node]]\nlayer = \"capi\"\nmodel = \"kron.secondary.capi_hub\"\nselect = [\"799\"]\n"
         "k = " +
         std::to_string(k) + "\n";
}

std::string Dapi(const std::string& k, double w) {
  return test::DapiBlocks("\"sources\"", "complete", k, w);
}

// Theorem 4.2 / Corollary 4.5 for the participants `part` (empty: every inverter).
void ExpectTheorem(const Context& study, std::vector<std::string> part,
                   const std::vector<double>& omega, const std::vector<double>& p_e, double tol) {
  const Network& net = study.network();
  std::vector<bool> in(net.buses.size(), part.empty());
  for (const std::string& id : part) in[net.BusIndex(id, "test")] = true;
  double sum_p = 0, sum_d = 0, p = 0, d = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    study.NodeParam(b, "P_star", &p), sum_p += p;
    if (in[b] && study.NodeParam(b, "D", &d)) sum_d += d;
  }
  const double q = sum_p / sum_d;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    study.NodeParam(b, "P_star", &p);
    const double expected = in[b] && study.NodeParam(b, "D", &d) ? p - d * q : p;
    EXPECT_NEAR(omega[b], 0.0, tol) << net.buses[b].id;
    EXPECT_NEAR(p_e[b], expected, tol) << net.buses[b].id;
  }
}

TEST(Capi, SteadyStateRestoresFrequencyAndKeepsPrimarySharing) {
  TempDir dir;
  auto study = test::BuildStudy(
      test::DroopScenario(dir, test::Ieee37(), kD, "0.6 * rating", Capi("\"sources\"", 0.5)));
  const SteadyState s = SolveSteadyState(*study);
  ASSERT_EQ(s.omega.size(), 1u);
  ExpectTheorem(study->initial(), {}, std::vector<double>(s.p_e.size(), s.omega[0]), s.p_e, 1e-10);
}

TEST(Capi, PartialParticipation) {
  TempDir dir;
  const std::string ids = "[\"DG701\", \"DG730\", \"DG740\"]";
  auto study = test::BuildStudy(
      test::DroopScenario(dir, test::Ieee37(), kD, "0.6 * rating", Capi(ids, 0.5)));
  const SteadyState s = SolveSteadyState(*study);
  ExpectTheorem(study->initial(), {"DG701", "DG730", "DG740"},
                std::vector<double>(s.p_e.size(), s.omega[0]), s.p_e, 1e-10);
}

// From the synchronized state (a flat start leaves the hub's Σ D at 0, where its q row
// is singular: see docs/models.md).
TEST(Capi, SimulatedThroughALoadStep) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), kD, "0.6 * rating",
      Capi("\"sources\"", 0.2) +
          "[[event]]\nt = 1.0\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"
          "[solver]\nt_end = 12\nrtol = 1e-10\natol = 1e-12\n"));
  Context run(*study);
  const SimulationResult r = Simulate(*study, run);
  ASSERT_TRUE(r.ok) << r.error;
  ExpectTheorem(run, {}, r.omega, r.p_e, 1e-8);
}

TEST(Capi, UnplugOfAParticipantLeavesTheSumsOfTheHub) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), kD, "0.6 * rating",
      Capi("\"sources\"", 0.2) + "[[event]]\nt = 1.0\naction = \"unplug\"\nselect = [\"DG730\"]\n"
                                 "[solver]\nt_end = 10\nrtol = 1e-10\natol = 1e-12\n"));
  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  const Network& net = study->network();
  const size_t out = net.BusIndex("DG730", "");
  double sum_p = 0, sum_d = 0, p = 0, d = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    if (b == out) continue;
    study->NodeParam(b, "P_star", &p), sum_p += p;
    if (study->NodeParam(b, "D", &d)) sum_d += d;
  }
  for (size_t b = 0; b < net.buses.size(); ++b) {
    study->NodeParam(b, "P_star", &p);
    d = 0;
    study->NodeParam(b, "D", &d);
    EXPECT_NEAR(r.omega[b], 0.0, 1e-8);
    EXPECT_NEAR(r.p_e[b], b == out ? 0.0 : p - d * sum_p / sum_d, 1e-8) << net.buses[b].id;
  }
}

// The largest injection difference between DAPI on a complete graph with weight w and
// CAPI, at t = 1.5 s, in the middle of the transient after a load step at t = 1 s. DAPI's
// gains k_i = c / P̄_i differ between units, so without consensus the z_i = p_i/D_i drift
// apart; with consensus enforced exactly (w → ∞) the common z obeys
// Σ k_i D_i ż = Σ D_i θ̇_i, which is CAPI's k q̇ = Σ D_j θ̇_j / Σ D_j for
// k = Σ k_i D_i / Σ D_i = 16 c / Σ P̄_i (D_i ∝ P̄_i; 16 inverters, Σ P̄_i = 3.8 pu).
double DapiMinusCapi(const TempDir& dir, double w) {
  const std::string tail =
      "[[event]]\nt = 1.0\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"
      "[solver]\nt_end = 1.5\nrtol = 1e-10\natol = 1e-12\n";
  auto capi = test::BuildStudy(test::DroopScenario(dir, test::Ieee37(), kD, "0.6 * rating",
                                                   Capi("\"sources\"", 0.5) + tail));
  const SimulationResult rc = Simulate(*capi);
  const double c = 0.5 * 3.8 / 16;
  auto dapi = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), kD, "0.6 * rating", Dapi(std::to_string(c) + " / rating", w) + tail));
  const SimulationResult rd = Simulate(*dapi);
  EXPECT_TRUE(rc.ok && rd.ok);
  double diff = 0;
  for (size_t b = 0; b < rc.p_e.size(); ++b) diff = std::max(diff, std::abs(rc.p_e[b] - rd.p_e[b]));
  return diff;
}

TEST(Capi, DapiOnACompleteGraphApproachesCapiAsWeightsGrow) {
  TempDir dir;
  const double d1 = DapiMinusCapi(dir, 0.01), d2 = DapiMinusCapi(dir, 1.0),
               d3 = DapiMinusCapi(dir, 100.0);
  EXPECT_GT(d1, 1e-4);  // the transient differs when consensus is weak
  EXPECT_LT(d2, d1 / 10);
  EXPECT_LT(d3, d2 / 10);
  EXPECT_LT(d3, 1e-5);
}

TEST(Capi, ResidualsVanishAtEquilibrium) {
  const kron_model& unit = test::Plugins().Require("kron.secondary.capi", "test");
  const kron_model& hub = test::Plugins().Require("kron.secondary.capi_hub", "test");
  const kron_model& link = test::Plugins().Require("kron.link.capi", "test");
  // Participant with D = 0.05 at ω = 0 and hub q = 0.3: m = 0, d = D, u = −D q.
  const double D = 0.05, q = 0.3, omega = 0.0;
  const double pu[1] = {D}, yu[3] = {D * omega, D, -D * q}, ypu[3] = {0, 0, 0};
  double ru[3];
  kron_batch bu{sizeof bu, 1, pu, yu, ypu, &omega};
  ASSERT_EQ(unit.residual(unit.model_data, &bu, 0.0, ru), 0);
  // The link delivers q into the u row (flow coefficient +1).
  double pots[4] = {q, 2 * D, yu[0], yu[1]}, flows[4];
  kron_batch bl{sizeof bl, 1, nullptr, pots, nullptr, nullptr};
  ASSERT_EQ(link.residual(link.model_data, &bl, 0.0, flows), 0);
  EXPECT_NEAR(ru[0], 0.0, 1e-15);
  EXPECT_NEAR(ru[1], 0.0, 1e-15);
  EXPECT_NEAR(ru[2] + flows[2], 0.0, 1e-15);
  // Hub with two such participants: s = 2D, q̇ = 0.
  const double ph[1] = {0.5}, yh[2] = {q, 2 * D}, yph[2] = {0, 0};
  double rh[2];
  kron_batch bh{sizeof bh, 1, ph, yh, yph, nullptr};
  ASSERT_EQ(hub.residual(hub.model_data, &bh, 0.0, rh), 0);
  EXPECT_NEAR(rh[0] + 2 * flows[0], 0.0, 1e-15);
  EXPECT_NEAR(rh[1] + 2 * flows[1], 0.0, 1e-15);
}

TEST(Capi, BadInputsAreRefused) {
  TempDir dir;
  auto build = [&](const std::string& extra) {
    return [&dir, extra] {
      test::BuildStudy(test::DroopScenario(dir, test::Ieee37(), kD, "0.6 * rating", extra));
    };
  };
  std::string capi = Capi("\"sources\"", 0.5);
  test::ExpectError(build(std::string(capi).replace(capi.find("k = 0.5"), 12, "k = 0.0")),
                    {"kron.secondary.capi_hub", "parameter k = 0", "must be > 0"});
  test::ExpectError(
      build(std::string(capi).replace(capi.find("hub = \"799\""), 11, "hub = \"DG701\"")),
      {"the hub bus DG701 is also selected as a participant"});
  test::ExpectError(build(std::string(capi).replace(capi.find("hub = \"799\"\n"), 12, "")),
                    {"graph = \"star\" needs hub"});
  // A participant on a bus without an inverter: its output u reaches nothing.
  test::ExpectError(build(Capi("[\"DG701\", \"702\"]", 0.5, "0.05")),
                    {"bus 702", "output 'u'", "reaches nothing"});
}

}  // namespace
}  // namespace kron
