// The outside model in a real study, through the real loader, against the built-in model
// it must equal: acme.load.freqdep with P*, k_f is kron.load.frequency_dependent with
// D = −P* k_f. The same network, the same load step (which scales the acme load's damping
// with its P*, and the built-in load's D by an event of its own), the same trajectory.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "kron/engine/testkit.h"

namespace {

// Two droop inverters and two loads on a path.
kron::Network Feeder() {
  kron::Network net;
  net.name = "four";
  net.buses = {{"G1", 0.0, 0.0, 1.0, {}}, {"L1", 0.6, 0.0, 0.0, {}},
               {"L2", 0.4, 0.0, 0.0, {}}, {"G2", 0.0, 0.0, 0.8, {}}};
  net.lines = {{0, 1, 0.0, 0.1, {}}, {1, 2, 0.0, 0.15, {}}, {2, 3, 0.0, 0.1, {}}};
  return net;
}

std::string Scenario(const std::string& load_block, const std::string& events = "") {
  return R"(format = "kron-scenario/1"
[[node]]
model = "kron.inverter.droop"
select = "sources"
D = "rating"
P_star = "0.5 * rating"
[[node]]
select = "loaded"
P_star = "-p_load"
)" + load_block +
         R"(
[[event]]
t = 0.5
select = "loaded"
param = "P_star"
scale = 1.25
)" + events + R"(
[solver]
t_end = 3
rtol = 1e-10
atol = 1e-12
init = "flat"
[record]
buses = "all"
interval = 0.1
)";
}

TEST(FreqDepLoad, EqualsTheBuiltInFrequencyDependentLoad) {
  const kron::testkit::StudyRun ours = kron::testkit::RunStudy(
      Feeder(), Scenario("model = \"acme.load.freqdep\"\nk_f = 0.05\n"), {ACME_PLUGIN});
  // D = −P* k_f = 0.05 p_load.
  const kron::testkit::StudyRun theirs = kron::testkit::RunStudy(
      Feeder(), Scenario("model = \"kron.load.frequency_dependent\"\nD = \"0.05 * p_load\"\n",
                         "[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"D\"\nscale = 1.25\n"));
  ASSERT_EQ(ours.columns, theirs.columns);
  ASSERT_EQ(ours.rows.size(), theirs.rows.size());
  for (size_t i = 0; i < ours.rows.size(); ++i)
    for (size_t k = 0; k < ours.columns.size(); ++k)
      EXPECT_NEAR(ours.rows[i][k], theirs.rows[i][k], 1e-9)
          << ours.columns[k] << " at t = " << ours.t[i];
  // And both at the closed form after the step: ω = Σ P* / Σ D with the loads' D,
  // which changes with the stepped P* (D = −P* k_f): Σ D = 1.8 + 0.05 · 1.25 · 1.0.
  const double omega = (0.9 - 1.25 * 1.0) / (1.8 + 0.05 * 1.25 * 1.0);
  EXPECT_NEAR(ours.Column("omega:L1").back(), omega, 1e-8);
}

}  // namespace
