// Re-initialization after events: the algebraic variables are re-solved by Newton on the
// residual, whose test does not depend on the user's tolerances (issue: a 150-bus CAPI
// feeder lost its study at rtol 1e-12 / atol 1e-14 to IDACalcIC's weighted test).
#include <fstream>
#include <sstream>

#include "kron/engine/observer.h"
#include "kron/engine/simulation.h"
#include "test_util.h"

namespace kron {
namespace {

using test::Rows;
using test::TempDir;

std::string Text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// tests/reinit/capi: radial, 30 % droop inverters under CAPI, one load set at t = 1 s.
TEST(Reinit, TightTolerancesAfterAnEventUnderCapi) {
  const std::string dir = std::string(KRON_TEST_SOURCE_DIR) + "/tests/reinit/capi";
  const std::string text = Text(dir + "/scenario.toml");
  ASSERT_NE(text.find("atol = 1e-14"), std::string::npos);
  auto run = [&](const std::string& scenario, Rows* rows) {
    auto study = Study::Build(ParseScenario(scenario, dir, "scenario.toml"), test::Plugins());
    return Simulate(*study, {rows});
  };
  Rows tight, loose;
  const SimulationResult r = run(text, &tight);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(r.t_reached, 10.0);
  std::string looser = text;
  looser.replace(looser.find("atol = 1e-14"), 12, "atol = 1e-12");
  ASSERT_TRUE(run(looser, &loose).ok);
  // Within integration error of the atol 1e-12 run, every row.
  ASSERT_EQ(tight.rows.size(), loose.rows.size());
  double worst = 0;
  for (size_t i = 0; i < tight.rows.size(); ++i)
    for (size_t k = 0; k < tight.rows[i].size(); ++k)
      worst = std::max(worst, std::abs(tight.rows[i][k] - loose.rows[i][k]));
  EXPECT_LT(worst, 1e-8);
}

// A reactive load step the AC network cannot carry: no operating point after the event,
// said so, naming the event; the rows before it are kept.
TEST(Reinit, NoOperatingPointAfterAnEventNamesTheEvent) {
  TempDir dir;
  const std::string scenario =
      dir.File("ac.toml",
               "format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
                   "\"\n[lines]\nmodel = \"kron.line.ac\"\n"
                   "[[node]]\nmodel = \"kron.inverter.droop_qv\"\nselect = \"sources\"\n"
                   "rating = \"rating\"\nD = \"rating / 3.7699111843\"\nP_star = \"0.6 * rating\"\n"
                   "[[node]]\nmodel = \"kron.load.pq\"\nselect = \"rest\"\nP_star = \"-p_load\"\n"
                   "Q_star = \"-q_load\"\n"
                   "[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"Q_star\"\nscale = 40\n"
                   "[solver]\nt_end = 1\n[record]\ninterval = 0.1\n");
  auto study = test::BuildStudy(scenario);
  Rows rows;
  const SimulationResult r = Simulate(*study, {&rows});
  EXPECT_FALSE(r.ok);
  for (const char* part : {"after the event at t = 0.5 s", "set Q_star (",
                           "ac.toml:", "no operating point", "worst in the row of"})
    EXPECT_NE(r.error.find(part), std::string::npos) << r.error;
  EXPECT_EQ(rows.rows.size(), 6u);  // t = 0 ... 0.5
}

// A load step past Γ = 1 on the lossless network is refused after the event, naming it.
TEST(Reinit, GammaAfterAnEventNamesTheEvent) {
  TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(
      dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
      "[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 30\n"
      "[solver]\nt_end = 1\n"));
  const SimulationResult r = Simulate(*study);
  EXPECT_FALSE(r.ok);
  for (const char* part :
       {"after the event at t = 0.5 s", "set P_star (", "infeasible operating point", "Γ = "})
    EXPECT_NE(r.error.find(part), std::string::npos) << r.error;
}

}  // namespace
}  // namespace kron

namespace kron {
namespace {

// After a long rotation the angles are large (θ ≈ ω_sync t ≈ −1760 rad at t = 100 s with
// ω_sync = −17.6 rad/s): a line's a_ij sin(θ_i − θ_j) is evaluated no closer than
// ε a_ij |θ|, so the re-initialization's Newton must stop at that round-off, not at a fixed
// 1e-10 (it refused this load step, ‖F‖∞ stalled at 4.2e-10). After the step the
// frequency settles at the new ω_sync = (Σ P*_units + 1.01 Σ P*_loads) / Σ D (eq. 6).
TEST(Reinit, LargeAnglesAfterALongRotation) {
  TempDir dir;
  auto study = test::BuildStudy(
      dir.File("s.toml", "format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
                             "\"\n[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\n"
                             "D = \"rating / 3.7699111843 / 100\"\nP_star = \"0.6 * rating\"\n"
                             "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = \"rest\"\n"
                             "P_star = \"-p_load\"\n[solver]\nt_end = 110\n[[event]]\nt = 100\n"
                             "select = \"loaded\"\nparam = \"P_star\"\nscale = 1.01\n"));
  const Network& net = study->network();
  double units = 0, loads = 0, d = 0;
  for (const Bus& b : net.buses) {
    if (b.rating > 0) units += 0.6 * b.rating, d += b.rating / 3.7699111843 / 100;
    loads -= b.p_load;
  }
  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT(r.theta[0], -1000.0);  // the angles did grow
  for (double w : r.omega) EXPECT_NEAR(w, (units + 1.01 * loads) / d, 1e-6);
}

}  // namespace
}  // namespace kron
