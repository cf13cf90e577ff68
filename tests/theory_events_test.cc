// Events against the closed forms: after each switching event the simulated steady state
// is the theory's for the network and units then in service.
//  - Unplug under DAPI (Theorem 4.3 over the remaining inverters): ω = 0 and the units in
//    service inject P*_i − D_i ω_p, ω_p = Σ_{in service} P* / Σ_{remaining} D_i; the
//    unplugged unit injects 0. After the replug, the original steady state.
//  - Line trip under primary droop (eq. 6 per island): island k runs at
//    ω_k = Σ_k P* / Σ_k D and its inverters inject P*_i − D_i ω_k. After the reclose, one
//    island again.
//  - Link failure under DAPI, then one unit's gain k_i changed and a load step: on a ring
//    one failed link leaves a path, so Theorem 4.3 (which holds for any k_i > 0) still
//    gives the sharing; on a path it splits the participants in two, each side integrates
//    the frequency error at its own rate, and p_i/D_i no longer agree across the cut
//    while the frequency is still restored.
#include <cmath>
#include <fstream>
#include <set>

#include "kron/engine/simulation.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

constexpr const char* kD = "rating / 3.7699111843";

std::string Dapi(const std::string& graph) { return test::DapiBlocks("\"sources\"", graph); }

std::string Solver(double t_end) {
  return "[solver]\nt_end = " + std::to_string(t_end) + "\nrtol = 1e-10\natol = 1e-12\n";
}

SimulationResult RunToEnd(Context& run) {
  SimulationResult r = Simulate(run.study(), run);
  EXPECT_TRUE(r.ok) << r.error;
  return r;
}

// Expected frequency and injection of every bus when the buses in `group` (one island, or
// the participants of one secondary controller) share Σ_group P* in proportion to D over
// the units in `sharing`; `out` are unplugged. `omega_shared` is the frequency the group
// runs at: the droop ω_k, or 0 under secondary control.
struct Expectation {
  std::vector<double> omega, p_e;
};

void Share(const Context& study, const std::set<size_t>& group, const std::set<size_t>& out,
           bool restored, Expectation* e) {
  const Network& net = study.network();
  e->omega.resize(net.buses.size());
  e->p_e.resize(net.buses.size());
  double sum_p = 0, sum_d = 0, p = 0, d = 0;
  for (size_t b : group) {
    if (out.count(b)) continue;
    study.NodeParam(b, "P_star", &p), sum_p += p;
    if (study.NodeParam(b, "D", &d)) sum_d += d;
  }
  const double omega = sum_p / sum_d;
  for (size_t b : group) {
    study.NodeParam(b, "P_star", &p);
    d = 0;
    study.NodeParam(b, "D", &d);
    e->omega[b] = restored ? 0.0 : omega;
    e->p_e[b] = out.count(b) ? 0.0 : p - d * omega;
  }
}

void ExpectState(const Context& study, const SimulationResult& r, const Expectation& e,
                 double tol) {
  const Network& net = study.network();
  for (size_t b = 0; b < net.buses.size(); ++b) {
    EXPECT_NEAR(r.omega[b], e.omega[b], tol) << "omega at bus " << net.buses[b].id;
    EXPECT_NEAR(r.p_e[b], e.p_e[b], tol) << "P_e at bus " << net.buses[b].id;
  }
}

std::set<size_t> AllBuses(const Network& net) {
  std::set<size_t> s;
  for (size_t b = 0; b < net.buses.size(); ++b) s.insert(b);
  return s;
}

TEST(Events, UnplugUnderDapiGivesTheTheoryForTheRemainingInverters) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), kD, "0.6 * rating",
      Dapi("ring") + "[[event]]\nt = 1.0\naction = \"unplug\"\nselect = [\"DG712\"]\n" +
          Solver(15.0)));
  Context run(*study);
  const SimulationResult r = RunToEnd(run);
  const Network& net = study->network();
  Expectation e;
  Share(run, AllBuses(net), {net.BusIndex("DG712", "")}, true, &e);
  ExpectState(run, r, e, 1e-8);
  EXPECT_NEAR(r.p_e[net.BusIndex("DG712", "")], 0.0, 1e-12);
}

TEST(Events, UnplugThatSplitsTheLayerIsReported) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), kD, "0.6 * rating",
      Dapi("ring") + "[[event]]\nt = 1.0\naction = \"unplug\"\nselect = [\"DG712\", \"DG730\"]\n" +
          Solver(3.0)));
  Context run(*study);
  const SimulationResult r = RunToEnd(run);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("layer 'comm' is split into 2 groups"), std::string::npos)
      << r.warnings[0];
  EXPECT_EQ(run.Layers()[0].nodes, 14u);
  EXPECT_EQ(run.Layers()[0].links, 12u);
}

TEST(Events, ReplugRestoresTheOriginalSteadyState) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), kD, "0.6 * rating",
      Dapi("ring") + "[[event]]\nt = 1.0\naction = \"unplug\"\nselect = [\"DG712\"]\n" +
          "[[event]]\nt = 5.0\naction = \"replug\"\nselect = [\"DG712\"]\n" + Solver(20.0)));
  Context run(*study);
  const SimulationResult r = RunToEnd(run);
  Expectation e;
  Share(run, AllBuses(study->network()), {}, true, &e);
  ExpectState(run, r, e, 1e-8);
}

TEST(Events, LineTripSplitsTheFeederIntoTwoIslandsAtTheirOwnFrequencies) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), kD, "0.6 * rating",
      "[[event]]\nt = 1.0\naction = \"trip\"\nline = [\"702\", \"713\"]\n" + Solver(10.0)));
  Context run(*study);
  const SimulationResult r = RunToEnd(run);
  const Topology& topo = run.topology();
  ASSERT_EQ(topo.n_islands, 2u);
  std::set<size_t> island[2];
  for (size_t b = 0; b < topo.island.size(); ++b) island[topo.island[b]].insert(b);
  Expectation e;
  Share(run, island[0], {}, false, &e);
  Share(run, island[1], {}, false, &e);
  ExpectState(run, r, e, 1e-8);
  // Two different frequencies: the split is real.
  const size_t a = study->network().BusIndex("713", ""), b = study->network().BusIndex("799", "");
  EXPECT_GT(std::abs(r.omega[a] - r.omega[b]), 1e-3);
}

TEST(Events, RecloseJoinsTheIslandsAgain) {
  TempDir dir;
  auto study = test::BuildStudy(
      test::DroopScenario(dir, test::Ieee37(), kD, "0.6 * rating",
                          "[[event]]\nt = 1.0\naction = \"trip\"\nline = [\"702\", \"713\"]\n"
                          "[[event]]\nt = 4.0\naction = \"reclose\"\nline = [\"702\", \"713\"]\n" +
                              Solver(12.0)));
  Context run(*study);
  const SimulationResult r = RunToEnd(run);
  EXPECT_EQ(run.topology().n_islands, 1u);
  Expectation e;
  Share(run, AllBuses(study->network()), {}, false, &e);
  ExpectState(run, r, e, 1e-8);
}

TEST(Events, AnIslandWithoutDroopStopsTheRunAndKeepsTheOutput) {
  TempDir dir;
  auto study = test::BuildStudy(
      test::DroopScenario(dir, test::Ieee37(), kD, "0.6 * rating",
                          "[[event]]\nt = 0.5\naction = \"trip\"\nline = [\"744\", \"729\"]\n"
                          "[solver]\nt_end = 2.0\n[record]\ninterval = 0.1\n"));
  const SimulationResult r = test::SimulateInto(*study, dir.Path("out"));
  EXPECT_FALSE(r.ok);
  for (const char* part :
       {"after the event at t = 0.5 s", "island containing bus 729", "no unit with droop"})
    EXPECT_NE(r.error.find(part), std::string::npos) << r.error;
  std::ifstream csv(dir.Path("out") + "/timeseries.csv");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 1 + 6);  // header, t = 0 ... 0.5
}

// A DAPI layer over `graph`, the link DG712–DG742 failed at 1 s, DG712's gain changed at
// 1.5 s, every load +20 % at 2 s: the final state.
SimulationResult LinkFailureThenLoadStep(const TempDir& dir, const std::string& graph,
                                         std::unique_ptr<Study>* study,
                                         std::unique_ptr<Context>* run) {
  *study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), kD, "0.6 * rating",
      Dapi(graph) +
          "[[event]]\nt = 1.0\naction = \"link_down\"\nlayer = \"comm\"\n"
          "link = [\"DG712\", \"DG742\"]\n"
          "[[event]]\nt = 1.5\nlayer = \"comm\"\nselect = [\"DG712\"]\nparam = \"k\"\nset = 2.0\n"
          "[[event]]\nt = 2.0\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n" +
          Solver(15.0)));
  *run = std::make_unique<Context>(**study);
  return RunToEnd(**run);
}

TEST(Events, OneFailedLinkOfARingKeepsTheSharing) {
  TempDir dir;
  std::unique_ptr<Study> study;
  std::unique_ptr<Context> run;
  const SimulationResult r = LinkFailureThenLoadStep(dir, "ring", &study, &run);
  Expectation e;
  Share(*run, AllBuses(study->network()), {}, true, &e);
  ExpectState(*run, r, e, 1e-8);
}

TEST(Events, AFailedLinkOfAPathSplitsTheConsensus) {
  TempDir dir;
  std::unique_ptr<Study> study;
  std::unique_ptr<Context> run;
  const SimulationResult r = LinkFailureThenLoadStep(dir, "path", &study, &run);
  const Network& net = study->network();
  // Frequency restored everywhere ...
  for (size_t b = 0; b < net.buses.size(); ++b)
    EXPECT_NEAR(r.omega[b], 0.0, 1e-8) << net.buses[b].id;
  // ... but the injections per rating differ between the two sides of the cut.
  const size_t a = net.BusIndex("DG712", ""), b = net.BusIndex("DG742", "");
  EXPECT_GT(std::abs(r.p_e[a] / net.buses[a].rating - r.p_e[b] / net.buses[b].rating), 1e-3);
}

TEST(Events, BadEventsAreRefusedBeforeTheRun) {
  TempDir dir;
  auto refuse = [&](const std::string& event, std::initializer_list<std::string> parts) {
    test::ExpectError(
        [&] {
          auto study = test::BuildStudy(
              test::DroopScenario(dir, test::Ieee37(), kD, "0.6 * rating", Dapi("ring") + event));
          Simulate(*study);
        },
        parts);
  };
  refuse("[[event]]\nt = 1.0\naction = \"unplug\"\nselect = [\"DG999\"]\n",
         {"unknown bus 'DG999'"});
  refuse("[[event]]\nt = 11.0\naction = \"unplug\"\nselect = [\"DG712\"]\n", {"outside [0, t_end"});
  refuse("[[event]]\nt = 1.0\naction = \"replug\"\nselect = [\"DG712\"]\n",
         {"scenario.toml:", "replug at t = 1 s", "DG712 is already in service"});
  refuse("[[event]]\nt = 1.0\naction = \"trip\"\nline = [\"799\", \"702\"]\n",
         {"no line between buses 799 and 702"});
  refuse(
      "[[event]]\nt = 1.0\naction = \"link_down\"\nlayer = \"comm\"\nlink = [\"DG712\", "
      "\"DG799\"]\n",
      {"layer 'comm' has no link between buses DG712 and DG799", "its links at DG712"});
  refuse("[[event]]\nt = 1.0\naction = \"link_down\"\nlink = [\"DG712\", \"DG742\"]\n",
         {"takes layer"});
  refuse("[[event]]\nt = 1.0\naction = \"explode\"\n", {"unknown action 'explode'"});
  refuse("[[event]]\nt = 1.0\nlayer = \"comm\"\nselect = \"loaded\"\nparam = \"k\"\nset = 2.0\n",
         {"bus 701 has no node on layer 'comm'"});
}

}  // namespace
}  // namespace kron

namespace kron {
namespace {

// The shipped studies end where the theory says (docs/case-study-ieee37.md): under DAPI
// every inverter at the same P_e/P̄ = 1.2 Σ p_load / Σ P̄; under CAPI DG712, cut off from
// the hub, at P*_i and the 15 others sharing the rest equally per rating.
TEST(Events, ShippedPlugAndPlayStudiesEndAtTheTheory) {
  const std::string dir = std::string(KRON_TEST_SOURCE_DIR) + "/networks/ieee37/";
  for (const char* file : {"dapi_pnp.toml", "capi_pnp.toml"}) {
    auto study = test::BuildStudy(dir + file);
    const SimulationResult r = Simulate(*study);
    ASSERT_TRUE(r.ok) << r.error;
    const Network& net = study->network();
    const size_t cut = net.BusIndex("DG712", "");
    const bool capi = std::string(file) == "capi_pnp.toml";
    const double load = 1.2 * net.TotalLoad(), p712 = 0.6 * net.buses[cut].rating;
    const double share = capi ? (load - p712) / (net.TotalRating() - net.buses[cut].rating)
                              : load / net.TotalRating();
    for (size_t b = 0; b < net.buses.size(); ++b) {
      EXPECT_NEAR(r.omega[b], 0.0, 1e-6) << file << " " << net.buses[b].id;
      if (net.buses[b].rating <= 0) continue;
      const double expected = capi && b == cut ? p712 : share * net.buses[b].rating;
      EXPECT_NEAR(r.p_e[b], expected, 1e-6) << file << " " << net.buses[b].id;
    }
  }
}

}  // namespace
}  // namespace kron
