// Whole runs with each elimination against KLU: the same steps and the same trajectory to
// 1e-9, with the tree elimination on a radial and on a meshed feeder (a few cycles, cut
// into its border), with the static-pivot elimination on a feeder with a DAPI ring over
// its inverters and on one meshed beyond the tree elimination's border; the steady state
// with the static-pivot elimination and its border (a DAPI ring) against KLU's; and a run
// with IDA's vector operations on two threads against one.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kron/engine/generator.h"
#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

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

// The whole run of the feeder under proportional droop with `rest` (the scenario's
// blocks after the nodes), its rows into `rows`.
SimulationResult RunDroop(const test::TempDir& dir, const std::string& network,
                          const std::string& rest, test::Rows* rows) {
  auto study = test::BuildStudy(
      test::DroopScenario(dir, network, "rating / 3.7699111843", "0.6 * rating", rest));
  SimulationResult r = Simulate(*study, {rows});
  EXPECT_TRUE(r.ok) << r.error;
  return r;
}

// The whole run with "auto" (expected to pick `expected_method`) and with KLU.
void ExpectSameTrajectory(const std::string& network, const test::TempDir& dir,
                          const char* expected_method, const std::string& blocks = "") {
  auto run = [&](const std::string& method, test::Rows* rows) {
    return RunDroop(dir, network,
                    blocks + "[solver]\nt_end = 3\nlinear_solver = \"" + method +
                        "\"\n[record]\ninterval = 0.25\nbuses = \"all\"\n[[event]]\nt = "
                        "1\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n",
                    rows);
  };
  test::Rows auto_rows, klu_rows;
  const SimulationResult a = run("auto", &auto_rows), k = run("klu", &klu_rows);
  EXPECT_EQ(a.stats.linear_solver, expected_method);
  EXPECT_EQ(k.stats.linear_solver, "klu");
  EXPECT_EQ(a.stats.steps, k.stats.steps);
  ASSERT_EQ(auto_rows.rows.size(), klu_rows.rows.size());
  ASSERT_GT(auto_rows.rows.size(), 10u);
  double worst = 0, moved = 0;
  for (size_t r = 0; r < auto_rows.rows.size(); ++r)
    for (size_t c = 0; c < auto_rows.columns.size(); ++c) {
      worst = std::max(worst, std::abs(auto_rows.rows[r][c] - klu_rows.rows[r][c]));
      moved = std::max(moved, std::abs(auto_rows.rows[r][c] - auto_rows.rows[0][c]));
    }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(moved, 1e-3);  // the load step moved the trajectory: not a comparison of constants
}

TEST(Elimination, TreeGivesKlusTrajectoryOnARadialFeeder) {
  test::TempDir dir;
  ExpectSameTrajectory(Feeder(dir, 2000, 0), dir, "tree");
}

TEST(Elimination, TreeGivesKlusTrajectoryOnAMeshedFeeder) {
  test::TempDir dir;
  ExpectSameTrajectory(Feeder(dir, 2000, 6), dir, "tree");
}

TEST(Elimination, StaticGivesKlusTrajectoryWithADapiRing) {
  test::TempDir dir;
  ExpectSameTrajectory(Feeder(dir, 2000, 0), dir, "static", test::DapiBlocks());
}

// 150 tie lines: more cut buses than the tree elimination's border takes, so "auto"
// orders by AMD and the static-pivot elimination factors.
TEST(Elimination, StaticGivesKlusTrajectoryOnAHeavilyMeshedFeeder) {
  test::TempDir dir;
  ExpectSameTrajectory(Feeder(dir, 2000, 150), dir, "static");
}

// The synchronized state under DAPI with "auto" (the static-pivot elimination, the
// frequency, the reference angle and one potential of the ring in its dense border) and
// with KLU: the same state to 1e-12, and the restored frequency of Theorem 4.3 (ω = 0).
void ExpectSameSteadyStateWithDapi(const std::string& network, const test::TempDir& dir) {
  auto solve = [&](const std::string& method) {
    auto study = test::BuildStudy(test::DroopScenario(
        dir, network, "rating / 3.7699111843", "0.6 * rating",
        test::DapiBlocks() + "[solver]\nlinear_solver = \"" + method + "\"\n"));
    return SolveSteadyState(*study);
  };
  const SteadyState a = solve("auto"), k = solve("klu");
  EXPECT_EQ(a.linear_solver, "static");
  EXPECT_EQ(k.linear_solver, "klu");
  ASSERT_EQ(a.y.size(), k.y.size());
  double worst = 0, spread = 0;
  for (size_t i = 0; i < a.y.size(); ++i) {
    worst = std::max(worst, std::abs(a.y[i] - k.y[i]));
    spread = std::max(spread, std::abs(a.y[i] - a.y[0]));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(spread, 1e-3);  // a state, not zeros
  ASSERT_EQ(a.omega.size(), 1u);
  EXPECT_NEAR(a.omega[0], 0.0, 1e-12);
  EXPECT_LT(a.residual_norm, 1e-11);
}

TEST(Elimination, StaticGivesKlusSteadyStateWithADapiRing) {
  test::TempDir dir;
  ExpectSameSteadyStateWithDapi(Feeder(dir, 2000, 0), dir);
}

TEST(Elimination, StaticGivesKlusSteadyStateWithADapiRingOnAMeshedFeeder) {
  test::TempDir dir;
  ExpectSameSteadyStateWithDapi(Feeder(dir, 2000, 6), dir);
}

// A run's steady state factored on the integrator's plan (the frequencies appended to
// it) against the steady-state solver's own: the same Γ, binding line and ω_sync, and
// the run's first recorded row is the state the solver finds.
TEST(Elimination, ARunsSteadyStateOnTheIntegratorsPlanIsTheSolversOwn) {
  test::TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, Feeder(dir, 2000, 0), "rating / 3.7699111843", "0.6 * rating",
      test::DapiBlocks() + "[solver]\nt_end = 0.01\n[record]\ninterval = 0.01\nbuses = \"all\"\n"
                               "variables = [\"theta\"]\n"));
  const SteadyState own = SolveSteadyState(*study);
  test::Rows rows;
  const SimulationResult run = Simulate(*study, {&rows});
  ASSERT_TRUE(run.ok) << run.error;
  EXPECT_EQ(run.stats.linear_solver, "static");
  EXPECT_NEAR(run.feasibility.gamma, own.feasibility.gamma, 1e-12);
  EXPECT_EQ(run.feasibility.binding_line, own.feasibility.binding_line);
  ASSERT_EQ(run.omega_sync.size(), 1u);
  EXPECT_NEAR(run.omega_sync[0], own.omega[0], 1e-12);
  ASSERT_FALSE(rows.rows.empty());
  ASSERT_EQ(rows.columns.size(), rows.rows[0].size());
  size_t compared = 0;
  for (size_t c = 0; c < rows.columns.size(); ++c) {
    const std::string& name = rows.columns[c];
    if (name.rfind("theta:", 0) != 0) continue;
    const size_t bus = study->network().BusIndex(name.substr(6), "test");
    EXPECT_NEAR(rows.rows[0][c], own.theta[bus], 1e-12) << name;
    ++compared;
  }
  EXPECT_GT(compared, 1000u);
}

// [solver] threads: IDA's vector operations shared between threads on a feeder of
// 70 000 unknowns (runs over 65 536 entries are shared) give the same run to the bit.
TEST(VectorThreads, TwoThreadsGiveTheSameRunAsOne) {
  test::TempDir dir;
  const std::string network = Feeder(dir, 70000, 0);
  auto run = [&](int threads, test::Rows* rows) {
    return RunDroop(dir, network,
                    "[solver]\nt_end = 0.4\nthreads = " + std::to_string(threads) +
                        "\n[record]\ninterval = 0.1\nbuses = \"sources\"\n[[event]]\nt = "
                        "0.1\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n",
                    rows);
  };
  test::Rows one, two;
  const SimulationResult a = run(1, &one), b = run(2, &two);
  ASSERT_GT(a.stats.unknowns, 65536u);
  EXPECT_EQ(a.stats.steps, b.stats.steps);
  EXPECT_EQ(a.stats.newton_iters, b.stats.newton_iters);
  ASSERT_EQ(one.rows.size(), two.rows.size());
  ASSERT_GT(one.rows.size(), 3u);
  EXPECT_TRUE(one.rows == two.rows);
  EXPECT_NE(one.rows.front(), one.rows.back());  // the load step moved the run
}

}  // namespace
}  // namespace kron
