// Contexts: a run changes its own state, never the study; many runs of one study at once.
#include "kron/engine/context.h"

#include <thread>
#include <vector>

#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

// Every load +20 % at 0.5 s, DG712 unplugged at 1 s and DG742's gain changed at 1.2 s,
// under DAPI: events of each kind that change the run's state.
std::unique_ptr<Study> EventfulStudy(const TempDir& dir) {
  return test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
      test::DapiBlocks() +
          "[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"
          "[[event]]\nt = 1.0\naction = \"unplug\"\nselect = [\"DG712\"]\n"
          "[[event]]\nt = 1.2\nlayer = \"comm\"\nselect = [\"DG742\"]\nparam = \"k\"\nset = 0.5\n"
          "[[event]]\nt = 1.5\naction = \"trip\"\nline = [\"702\", \"713\"]\n"
          "[solver]\nt_end = 3\n[record]\ninterval = 0.05\n"));
}

// Bit for bit: the final state and every counter.
void ExpectIdentical(const SimulationResult& a, const SimulationResult& b) {
  ASSERT_TRUE(a.ok) << a.error;
  ASSERT_TRUE(b.ok) << b.error;
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.yp, b.yp);
  EXPECT_EQ(a.p_e, b.p_e);
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  EXPECT_EQ(a.stats.newton_iters, b.stats.newton_iters);
  EXPECT_EQ(a.stats.residual_evals, b.stats.residual_evals);
}

TEST(Context, EventsLeaveTheStudyUnchanged) {
  TempDir dir;
  auto study = EventfulStudy(dir);
  const Network& net = study->network();
  const size_t load = net.BusIndex("701", ""), unit = net.BusIndex("DG712", "");
  double p0 = 0;
  ASSERT_TRUE(study->NodeParam(load, "P_star", &p0));
  Context run(*study);
  const SimulationResult first = Simulate(*study, run);
  // The run's context holds what the events did ...
  double p = 0;
  run.NodeParam(load, "P_star", &p);
  EXPECT_DOUBLE_EQ(p, 1.2 * p0);
  EXPECT_FALSE(run.BusInService(unit));
  EXPECT_EQ(run.topology().n_islands, 2u);
  // ... the study does not, and a second run from it is the same run.
  study->NodeParam(load, "P_star", &p);
  EXPECT_DOUBLE_EQ(p, p0);
  EXPECT_TRUE(study->initial().BusInService(unit));
  EXPECT_EQ(study->topology().n_islands, 1u);
  ExpectIdentical(first, Simulate(*study));
  // So is a steady state after the run.
  EXPECT_EQ(SolveSteadyState(*study).y, SolveSteadyState(*study).y);
}

TEST(Context, TwoThreadsGiveTheRunsOfOne) {
  TempDir dir;
  auto study = EventfulStudy(dir);
  const SimulationResult alone = Simulate(*study);
  // Two threads of ten runs each, so that runs overlap whatever the scheduler does.
  constexpr int kRuns = 10;
  std::vector<SimulationResult> in_thread[2];
  auto runs = [&](int k) {
    for (int i = 0; i < kRuns; ++i) in_thread[k].push_back(Simulate(*study));
  };
  std::thread a(runs, 0), b(runs, 1);
  a.join();
  b.join();
  for (const auto& results : in_thread)
    for (const SimulationResult& r : results) ExpectIdentical(alone, r);
}

TEST(Context, ACopyIsIndependent) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(dir, test::Ieee37()));
  const size_t unit = study->network().BusIndex("DG799", "");
  Context a(*study);
  a.SetNodeParam(unit, "P_star", 0.5);
  Context b = a;
  b.SetNodeParam(unit, "P_star", 0.25);
  double pa = 0, pb = 0;
  a.NodeParam(unit, "P_star", &pa);
  b.NodeParam(unit, "P_star", &pb);
  EXPECT_DOUBLE_EQ(pa, 0.5);
  EXPECT_DOUBLE_EQ(pb, 0.25);
  // The steady state follows each context's own setpoint: Σ P* differs by 0.25.
  const double wa = SolveSteadyState(a).omega[0], wb = SolveSteadyState(b).omega[0];
  double sum_d = 0, d = 0;
  for (size_t k = 0; k < study->network().buses.size(); ++k)
    if (study->NodeParam(k, "D", &d)) sum_d += d;
  EXPECT_NEAR(wa - wb, 0.25 / sum_d, 1e-12);
  // A bound is checked on every context.
  test::ExpectError([&] { a.SetNodeParam(unit, "D", -1.0); }, {"bus DG799", "parameter D = -1"});
}

TEST(Context, OfAnotherStudyIsRefused) {
  TempDir dir;
  auto one = test::BuildStudy(test::DroopScenario(dir, test::Ieee37()));
  auto other = test::BuildStudy(test::DroopScenario(dir, test::Ieee37()));
  Context context(*other);
  test::ExpectError([&] { Simulate(*one, context); }, {"the context was made for another study"});
}

// A run's own parameters feed its supervisors' first step: a tertiary's cost changed in
// the context sets that unit's droop D = β/α at t = 0 of the run.
TEST(Context, SupervisorsStartOnTheRunsParameters) {
  const std::string path = std::string(KRON_TEST_SOURCE_DIR) + "/networks/ieee37/economic.toml";
  Scenario sc = ReadScenario(path);
  sc.solver.t_end = 0.5;  // before the first re-dispatch and the scenario's events
  sc.events.clear();
  auto study = Study::Build(sc, test::Plugins());
  const size_t dg799 = study->network().BusIndex("DG799", "");
  double d = 0;
  ASSERT_TRUE(study->NodeParam(dg799, "D", &d));
  EXPECT_DOUBLE_EQ(d, 0.15 / 1.0);
  Context run(*study);
  run.SetNodeParam(dg799, "alpha", 4.0, "tertiary");
  ASSERT_TRUE(Simulate(*study, run).ok);
  run.NodeParam(dg799, "D", &d);
  EXPECT_DOUBLE_EQ(d, 0.15 / 4.0);
  study->NodeParam(dg799, "D", &d);
  EXPECT_DOUBLE_EQ(d, 0.15 / 1.0);  // the study keeps its own
}

// Events start from the context's switching state: a line the context has open can be
// reclosed, and tripping it again is refused.
TEST(Context, EventsStartFromTheContextsState) {
  TempDir dir;
  auto study = test::BuildStudy(
      test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
                          "[[event]]\nt = 0.5\naction = \"reclose\"\nline = [\"702\", \"713\"]\n"
                          "[solver]\nt_end = 1\n"));
  const Network& net = study->network();
  size_t line = 0;
  for (size_t l = 0; l < net.lines.size(); ++l)
    if (net.LineName(l) == "702–713" || net.LineName(l) == "713–702") line = l;
  // From the study's own state (every line closed) the reclose changes nothing: refused.
  test::ExpectError([&] { Simulate(*study); }, {"reclose", "is already closed"});
  Context open(*study);
  open.SetLineInService(line, false);
  EXPECT_EQ(open.topology().n_islands, 2u);
  const SimulationResult r = Simulate(*study, open);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.n_islands, 1u);
  EXPECT_EQ(open.topology().n_islands, 1u);
}

// The final islands come with the result (kron simulate prints a frequency per island).
TEST(Context, TheResultHasTheFinalIslands) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
      "[[event]]\nt = 0.5\naction = \"trip\"\nline = [\"702\", \"713\"]\n[solver]\nt_end = 1\n"));
  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.n_islands, 2u);
  EXPECT_EQ(study->topology().n_islands, 1u);
  const size_t a = study->network().BusIndex("713", ""), b = study->network().BusIndex("799", "");
  EXPECT_NE(r.island[a], r.island[b]);
}

}  // namespace
}  // namespace kron
