// Output files, consistent starts, and what a failed run leaves behind.
#include "kron/engine/simulation.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(Simulation, WritesTimeseriesAndSummary) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
      "[solver]\nt_end = 2\n[record]\ninterval = 0.1\nbuses = [\"DG799\", \"701\"]\n"));
  const SimulationResult r = test::SimulateInto(*study, dir.Path("out"));
  ASSERT_TRUE(r.ok) << r.error;
  const auto rows = Lines(dir.Path("out/timeseries.csv"));
  ASSERT_EQ(rows.size(), 1u + 21u);  // header, t = 0, 0.1, ..., 2
  EXPECT_EQ(rows[0], "t,omega:DG799,omega:701,P_e:DG799,P_e:701");
  EXPECT_EQ(rows.back().substr(0, 2), "2,");
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir.Path("out/summary.json")));
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["t_end"], 2.0);
  EXPECT_NEAR(j["final"]["omega"]["DG799"].get<double>(), r.omega_sync[0], 1e-7);
  EXPECT_NEAR(j["final"]["P_e"]["701"].get<double>(), -0.63, 1e-7);
  EXPECT_TRUE(j["final"]["theta"].contains("701"));
  for (const char* k : {"steps", "newton_iters", "residual_evals", "jacobian_evals", "wall_s",
                        "residual_s", "jacobian_s", "factor_s", "solve_s"})
    EXPECT_TRUE(j["solver"].contains(k)) << k;
  EXPECT_GT(j["solver"]["steps"].get<long>(), 0);
}

TEST(Simulation, SteadyStartStaysPut) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843",
                                                    "0.6 * rating", "[solver]\nt_end = 3\n"));
  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  for (double w : r.omega) EXPECT_NEAR(w, r.omega_sync[0], 1e-9);
  // The angles rotate at ω_sync: θ(3) − θ*(0) = 3 ω_sync at the reference bus.
  EXPECT_NEAR(r.theta[0], 3 * r.omega_sync[0], 1e-7);
}

// Angles are defined up to a rotation, which under droop grows as ω_sync t. The error
// control takes each island's reference angle out, so the same load step integrates the
// same way at t = 1 s and at t = 300 s, when every angle has rotated by ~50 rad.
TEST(Simulation, AccuracyDoesNotDependOnTheRotatingFrame) {
  TempDir dir;
  auto run = [&](double t_event) {
    char extra[512];
    std::snprintf(extra, sizeof extra,
                  "[[event]]\nt = %g\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"
                  "[solver]\nt_end = %g\nrtol = 1e-6\natol = 1e-8\n"
                  "[record]\ninterval = 0.01\nbuses = [\"DG799\"]\n",
                  t_event, t_event + 1.0);
    auto study = test::BuildStudy(test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843",
                                                      "0.6 * rating", extra));
    const std::string out = dir.Path("out" + std::to_string(int(t_event)));
    const SimulationResult r = test::SimulateInto(*study, out);
    EXPECT_TRUE(r.ok) << r.error;
    std::vector<double> omega;  // the second after the event
    for (const std::string& row : Lines(out + "/timeseries.csv")) {
      double t = 0, w = 0;
      if (std::sscanf(row.c_str(), "%lf,%lf", &t, &w) == 2 && t > t_event + 1e-9) omega.push_back(w);
    }
    return omega;
  };
  const std::vector<double> early = run(1.0), late = run(300.0);
  ASSERT_EQ(early.size(), late.size());
  ASSERT_GT(early.size(), 90u);
  double worst = 0;
  for (size_t i = 0; i < early.size(); ++i) worst = std::max(worst, std::abs(early[i] - late[i]));
  EXPECT_LT(worst, 1e-7);  // the frequency dips by 0.5 rad/s; rtol 1e-6
}

// On a radial network the depth-first postorder is fill-free: L and U hold exactly the
// Jacobian's entries and the diagonal once more.
TEST(Simulation, TreeOrderIsFillFree) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
      "[solver]\nt_end = 1\n[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"P_star\"\n"
      "scale = 1.2\n"));
  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.stats.unknowns, long(r.y.size()));
  EXPECT_EQ(r.stats.factor_nonzeros, r.stats.jacobian_nonzeros + r.stats.unknowns);
}

// The elimination order changes what a step costs, not the trajectory. A ring of the
// inverters in depth-first order closes cycles through the feeder: no order is fill-free,
// and "auto" keeps AMD, which fills less than the tree order.
TEST(Simulation, OrderingChangesTheCostNotTheResult) {
  TempDir dir;
  auto run = [&](const std::string& ordering) {
    auto study = test::BuildStudy(test::DroopScenario(
        dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
        test::DapiBlocks() + "[solver]\nt_end = 3\nordering = \"" + ordering +
            "\"\n[[event]]\nt = 1\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"));
    SimulationResult r = Simulate(*study);
    EXPECT_TRUE(r.ok) << r.error;
    return r;
  };
  const SimulationResult a = run("auto"), m = run("amd"), t = run("tree");
  EXPECT_EQ(a.stats.factor_nonzeros, m.stats.factor_nonzeros);
  EXPECT_GT(t.stats.factor_nonzeros, t.stats.jacobian_nonzeros + t.stats.unknowns);
  EXPECT_GT(t.stats.factor_nonzeros, m.stats.factor_nonzeros);
  ASSERT_EQ(t.omega.size(), m.omega.size());
  for (size_t b = 0; b < m.omega.size(); ++b) {
    EXPECT_NEAR(t.omega[b], m.omega[b], 1e-9);
    EXPECT_NEAR(t.p_e[b], m.p_e[b], 1e-9);
  }
  EXPECT_GT(std::abs(m.omega[0]), 1e-6);  // still restoring: the comparison is not of zeros
}

// On a meshed network the tree order cuts one end of each line outside the spanning
// forest and orders it last (tree_ordering.h): the cost changes, not the result. Cycles
// that need more cut variables than the tree elimination takes are refused for "tree".
TEST(Simulation, TreeOrderingOnAMeshCutsItsCycles) {
  TempDir dir;
  const std::string net = dir.File(
      "mesh.json",
      R"({"format": "kron-network/1", "name": "mesh", "buses": [
  {"id": "A", "p_load": 0, "rating": 1.0}, {"id": "B", "p_load": 0, "rating": 1.0},
  {"id": "C", "p_load": 1.2, "rating": 0}],
 "lines": [{"from": "A", "to": "C", "r": 0, "x": 0.5}, {"from": "B", "to": "C", "r": 0, "x": 0.5},
  {"from": "A", "to": "B", "r": 0, "x": 1.0}]})");
  auto run = [&](const std::string& ordering) {
    auto study = test::BuildStudy(test::DroopScenario(
        dir, net, "rating", "0.5 * rating",
        "[solver]\nt_end = 2\nordering = \"" + ordering +
            "\"\n[[event]]\nt = 1\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.1\n"));
    SimulationResult r = Simulate(*study);
    EXPECT_TRUE(r.ok) << r.error;
    return r;
  };
  const SimulationResult t = run("tree"), a = run("amd");
  EXPECT_EQ(t.stats.linear_solver, "tree");
  EXPECT_EQ(a.stats.linear_solver, "static");
  ASSERT_EQ(t.y.size(), a.y.size());
  for (size_t k = 0; k < t.y.size(); ++k) EXPECT_NEAR(t.y[k], a.y[k], 1e-9);

  // A ladder of 80 rungs: 79 independent cycles, 79 cut buses.
  std::string buses, lines;
  for (int i = 0; i < 80; ++i) {
    const std::string a_id = "a" + std::to_string(i), b_id = "b" + std::to_string(i);
    buses += std::string(i ? ", " : "") + "{\"id\": \"" + a_id +
             "\", \"p_load\": 0, \"rating\": 1.0}, {\"id\": \"" + b_id +
             "\", \"p_load\": 0.5, \"rating\": 0}";
    lines += std::string(i ? ", " : "") + "{\"from\": \"" + a_id + "\", \"to\": \"" + b_id +
             "\", \"r\": 0, \"x\": 0.1}";
    if (i > 0)
      for (const char* side : {"a", "b"})
        lines += ", {\"from\": \"" + std::string(side) + std::to_string(i - 1) + "\", \"to\": \"" +
                 side + std::to_string(i) + "\", \"r\": 0, \"x\": 0.1}";
  }
  const std::string ladder = dir.File("ladder.json", R"({"format": "kron-network/1", "buses": [)" +
                                                         buses + "], \"lines\": [" + lines + "]}");
  const std::string p =
      test::DroopScenario(dir, ladder, "rating", "0.5 * rating", "[solver]\nordering = \"tree\"\n");
  test::ExpectError(
      [&] {
        auto study = test::BuildStudy(p);
        Simulate(*study);
      },
      {"scenario.toml", "ordering = \"tree\" cuts the 79 independent cycles", "at 79 variables",
       "more than the 64"});
}

// steps.csv has a row per integration step, and summary.json counts the same steps:
// IDA's own counters start again at every re-initialization (here two events).
TEST(Simulation, StepLogAndCountersCoverEverySegment) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
      test::DapiBlocks() +
          "[solver]\nt_end = 3\n[record]\ninterval = 0.1\nbuses = [\"DG799\"]\nsteps = true\n"
          "[[event]]\nt = 1\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"
          "[[event]]\nt = 2\naction = \"unplug\"\nselect = [\"DG799\"]\n"));
  const SimulationResult r = test::SimulateInto(*study, dir.Path("out"));
  ASSERT_TRUE(r.ok) << r.error;
  const auto rows = Lines(dir.Path("out/steps.csv"));
  ASSERT_EQ(rows[0], "t,h,order,worst_error,worst_variable");
  ASSERT_EQ(long(rows.size()) - 1, r.stats.steps);
  double t_prev = 0;
  int after_events = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    std::stringstream in(rows[i]);
    std::string t, h, q, e, var;
    std::getline(in, t, ','), std::getline(in, h, ','), std::getline(in, q, ','),
        std::getline(in, e, ','), std::getline(in, var);
    const double tv = std::stod(t), hv = std::stod(h);
    EXPECT_NEAR(tv - t_prev, hv, 1e-9 * std::max(1.0, tv)) << rows[i];  // t is the step's end
    EXPECT_GE(std::stoi(q), 1);
    EXPECT_LE(std::stoi(q), 5);
    EXPECT_GE(std::stod(e), 0.0);
    EXPECT_NE(var.find(" at bus "), std::string::npos) << var;
    if (t_prev == 1.0 || t_prev == 2.0) ++after_events;
    t_prev = tv;
  }
  EXPECT_EQ(after_events, 2);  // both events end a step exactly
  EXPECT_DOUBLE_EQ(t_prev, 3.0);
  // The integration's time in IDA's callbacks and the LU, summed over the segments, is
  // part of it.
  const SolverStats& s = r.stats;
  for (double part : {s.residual_s, s.jacobian_s, s.factor_s, s.solve_s}) EXPECT_GT(part, 0.0);
  EXPECT_LT(s.residual_s + s.jacobian_s + s.factor_s + s.solve_s,
            s.wall_s - s.steady_s - s.setup_s);
}

// From a synchronized droop state every angle turns at ω_sync ≠ 0, a rotation that moves
// no angle relative to its island's reference: the first step is IDA's full
// 0.001 (tout − t), not shrunk by |θ̇| (which gave 3.9e-7 s here).
TEST(Simulation, SynchronizedStartTakesAFullFirstStep) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
      "[solver]\nt_end = 1\n[record]\ninterval = 0.1\nbuses = []\nsteps = true\n"));
  const SimulationResult r = test::SimulateInto(*study, dir.Path("out"));
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_LT(r.omega_sync[0], -0.1);  // the frame does turn
  const auto rows = Lines(dir.Path("out/steps.csv"));
  ASSERT_GE(rows.size(), 2u);
  EXPECT_EQ(rows[1].substr(0, rows[1].find(',')), "0.0001");
}

TEST(Simulation, SolverFailureReportsAndKeepsOutput) {
  TempDir dir;
  PluginRegistry reg;
  reg.LoadDirectory(KRON_TEST_PLUGIN_DIR);
  reg.LoadFile(std::string(KRON_TEST_BAD_PLUGIN_DIR) + "/libbad_ramping_load.so");
  const std::string p = dir.File(
      "s.toml",
      "format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
          "\"\n"
          "[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\nD = \"rating\"\nP_star "
          "= \"rating\"\n"
          "[[node]]\nmodel = \"test.ramping_load\"\nselect = \"rest\"\nP_star = \"-p_load\"\n"
          "[solver]\nt_end = 10\n[record]\ninterval = 0.1\n");
  auto study = Study::Build(ReadScenario(p), reg);
  const SimulationResult r = test::SimulateInto(*study, dir.Path("out"));
  ASSERT_FALSE(r.ok);
  for (const char* part :
       {"solver failed at t = ", "step size h = ", "worst residual", " in the row of ", " at bus "})
    EXPECT_NE(r.error.find(part), std::string::npos) << r.error;
  EXPECT_GT(r.t_reached, 0.5);
  EXPECT_LT(r.t_reached, 10.0);
  const auto rows = Lines(dir.Path("out/timeseries.csv"));
  EXPECT_GT(rows.size(), 6u);  // t = 0 ... 0.5 at least
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir.Path("out/summary.json")));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_NE(j["error"].get<std::string>().find("solver failed"), std::string::npos);
}

TEST(Simulation, SameInputSameOutputBitForBit) {
  TempDir dir;
  const std::string p =
      test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
                          "[solver]\nt_end = 2\ninit = \"flat\"\n[[event]]\nt = 1\nselect = "
                          "\"loaded\"\nparam = \"P_star\"\nscale = 1.1\n");
  auto a = test::BuildStudy(p), b = test::BuildStudy(p);
  const SimulationResult ra = Simulate(*a);
  const SimulationResult rb = Simulate(*b);
  ASSERT_TRUE(ra.ok && rb.ok);
  EXPECT_EQ(ra.y, rb.y);
  EXPECT_EQ(ra.yp, rb.yp);
  EXPECT_EQ(ra.stats.steps, rb.stats.steps);
}

TEST(Simulation, EventOnAParameterTheModelLacks) {
  TempDir dir;
  auto study = test::BuildStudy(
      test::DroopScenario(dir, test::Ieee37(), "1", "0",
                          "[[event]]\nt = 1\nselect = \"all\"\nparam = \"D\"\nscale = 2\n"));
  test::ExpectError(
      [&] {
        Simulate(*study);
      },
      {"scenario.toml:", "bus 701", "kron.load.constant_power", "no parameter 'D'"});
}

}  // namespace
}  // namespace kron
