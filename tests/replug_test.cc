// A replug's synchronization and soft start (action = "replug", sync and ramp).
//  - On the IEEE 37 plug-and-play study under DAPI, a 1 s ramp of the replugged unit's
//    setpoint and secondary input keeps the frequency after the replug below its
//    excursion after the 20 % load step (without it, the unit's full setpoint against
//    zero injection is a 0.4 Hz spike), and the sharing of Theorem 4.3 is reached as
//    before.
//  - sync = false, ramp = 0 is the replug as it was, to the last bit.
//  - A machine held out while the network's frequency moved comes back, with sync, at
//    the frequency of its bus (the junction's θ'), without it at the ω it left with; a
//    droop inverter's synchronized soft start begins at its bus's frequency too.
#include <cmath>
#include <fstream>
#include <sstream>

#include "kron/engine/simulation.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// networks/ieee37/dapi_pnp.toml with its replug written `replug` (no ramp unless it says).
std::unique_ptr<Study> DapiPnp(const TempDir& dir, const std::string& replug) {
  std::string text = Read(std::string(KRON_TEST_SOURCE_DIR) + "/networks/ieee37/dapi_pnp.toml");
  // The study's own soft start out, `replug` in.
  const size_t ramp = text.find("ramp = 1.0");
  text.erase(ramp, text.find('\n', ramp) + 1 - ramp);
  const std::string from = "action = \"replug\"\n";
  text.replace(text.find(from), from.size(), from + replug);
  text.replace(text.find("network = \"ieee37.json\""), 23, "network = \"" + test::Ieee37() + "\"");
  return test::BuildStudy(dir.File("dapi_pnp.toml", text));
}

double LargestOmega(const test::Rows& rows, double from, double to, double dt) {
  double m = 0;
  for (size_t i = 0; i < rows.rows.size(); ++i) {
    const double t = double(i) * dt;
    if (t <= from || t >= to) continue;
    for (size_t c = 0; c < rows.columns.size(); ++c)
      if (rows.columns[c].rfind("omega:", 0) == 0) m = std::max(m, std::abs(rows.rows[i][c]));
  }
  return m;
}

TEST(Replug, ASoftStartKeepsTheFrequencyBelowTheLoadStep) {
  TempDir dir;
  auto soft = DapiPnp(dir, "ramp = 1.0\n");
  test::Rows rows;
  const SimulationResult r = Simulate(*soft, {&rows});
  ASSERT_TRUE(r.ok) << r.error;
  const double after_step = LargestOmega(rows, 2.0, 4.0, 0.005);
  const double after_replug = LargestOmega(rows, 6.0, 8.0, 0.005);
  EXPECT_LT(after_replug, after_step);
  // Without the ramp, the spike the issue measured (0.4 Hz = 2.5 rad/s).
  auto hard = DapiPnp(dir, "");
  test::Rows hard_rows;
  ASSERT_TRUE(Simulate(*hard, {&hard_rows}).ok);
  EXPECT_GT(LargestOmega(hard_rows, 6.0, 8.0, 0.005), 2.0);
  EXPECT_LT(after_replug, 0.1 * LargestOmega(hard_rows, 6.0, 8.0, 0.005));
  // The ramp ends at 7 s; at 12 s Theorem 4.3: ω = 0, P_e,i / P̄_i equal for all 16.
  const Network& net = soft->network();
  double ratio = -1, spread = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    if (!(net.buses[b].rating > 0)) continue;
    EXPECT_NEAR(r.omega[b], 0.0, 1e-6) << net.buses[b].id;
    const double q = r.p_e[b] / net.buses[b].rating;
    if (ratio < 0) ratio = q;
    spread = std::max(spread, std::abs(q - ratio));
  }
  EXPECT_LT(spread, 1e-6);
  EXPECT_NEAR(ratio, 0.7759, 1e-4);  // docs/case-study-ieee37.md: 0.7759 after the replug
}

TEST(Replug, WithoutSyncAndRampItIsTheReplugAsItWas) {
  TempDir dir;
  auto plain = DapiPnp(dir, "");
  auto explicit_off = DapiPnp(dir, "sync = false\nramp = 0\n");
  test::Rows a, b;
  ASSERT_TRUE(Simulate(*plain, {&a}).ok);
  ASSERT_TRUE(Simulate(*explicit_off, {&b}).ok);
  EXPECT_EQ(a.rows, b.rows);
}

// Machines (eq. 10) on the sources; DG712's is unplugged at 1 s, every load steps +30 %
// at 1.5 s while it is out, and it is replugged at 3 s.
std::unique_ptr<Study> Machines(const TempDir& dir, bool sync) {
  return test::BuildStudy(dir.File(
      sync ? "sync.toml" : "nosync.toml",
      "format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
          "\"\n[[node]]\nmodel = \"kron.machine.sync2\"\nselect = \"sources\"\nrating = "
          "\"rating\"\nM = \"0.02 * rating\"\nD = \"rating / 3.7699111843\"\nP_star = \"0.6 * "
          "rating\"\n[[node]]\nmodel = \"kron.load.constant_power\"\nselect = \"rest\"\nP_star "
          "= \"-p_load\"\n"
          "[[event]]\nt = 1\naction = \"unplug\"\nselect = [\"DG712\"]\n"
          "[[event]]\nt = 1.5\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.3\n"
          "[[event]]\nt = 3\naction = \"replug\"\nselect = [\"DG712\"]\nsync = " +
          std::string(sync ? "true" : "false") +
          "\n[solver]\nt_end = 3.000001\nrtol = 1e-9\natol = 1e-11\n[record]\ninterval = "
          "0.001\nbuses = [\"DG712\", \"712\"]\n"));
}

TEST(Replug, ASynchronizedMachineStartsAtItsBussFrequency) {
  TempDir dir;
  for (bool sync : {true, false}) {
    auto study = Machines(dir, sync);
    test::Rows rows;
    const SimulationResult r = Simulate(*study, {&rows});
    ASSERT_TRUE(r.ok) << r.error;
    // Rows at t = 1 s (before the unplug) and 3 s (before the replug); the run ends 1 µs
    // after the replug, before the machine's own dynamics (ω' ~ 30 rad/s² there) move it.
    const size_t bus = study->network().BusIndex("DG712", "test");
    const double left = rows.At(1000, "omega:DG712");  // the ω it held from t = 1 s
    const double net = rows.At(3000, "omega:712");
    EXPECT_NEAR(rows.At(3000, "omega:DG712"), net, 1e-6);  // a junction, following 712
    EXPECT_GT(std::abs(net - left), 0.1);                  // the network moved on
    EXPECT_NEAR(r.omega[bus], sync ? net : left, 1e-3) << (sync ? "sync" : "no sync");
  }
}

// Primary droop, DG712 replugged at 3 s with a 1 s soft start: synchronized, its setpoint
// starts at D ω_net (the droop line through zero power at the network's frequency), so
// it starts at the frequency of its bus; unsynchronized, at P* = 0 and zero injection,
// at ω = 0, 0.31 rad/s away.
TEST(Replug, ASynchronizedSoftStartBeginsAtTheNetworksFrequency) {
  TempDir dir;
  for (bool sync : {true, false}) {
    auto study = test::BuildStudy(test::DroopScenario(
        dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
        "[[event]]\nt = 1\naction = \"unplug\"\nselect = [\"DG712\"]\n"
        "[[event]]\nt = 3\naction = \"replug\"\nselect = [\"DG712\"]\nramp = 1\nsync = " +
            std::string(sync ? "true" : "false") +
            "\n[solver]\nt_end = 3.000001\nrtol = 1e-9\natol = 1e-11\n[record]\ninterval = "
            "0.001\nbuses = [\"DG712\", \"712\"]\n"));
    test::Rows rows;
    const SimulationResult r = Simulate(*study, {&rows});
    ASSERT_TRUE(r.ok) << r.error;
    const double net = rows.At(3000, "omega:712");
    EXPECT_LT(net, -0.3);
    const size_t bus = study->network().BusIndex("DG712", "test");
    EXPECT_NEAR(r.omega[bus], sync ? net : 0.0, 1e-3) << (sync ? "sync" : "no sync");
  }
}

TEST(Replug, SyncAndRampAreForReplugsOnly) {
  TempDir dir;
  test::ExpectError(
      [&] {
        test::BuildStudy(test::DroopScenario(
            dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
            "[[event]]\nt = 1\naction = \"unplug\"\nselect = [\"DG712\"]\nramp = 1\n"));
      },
      {"scenario.toml:", "takes no 'sync' or 'ramp'"});
  test::ExpectError(
      [&] {
        test::BuildStudy(test::DroopScenario(
            dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
            "[[event]]\nt = 1\naction = \"replug\"\nselect = [\"DG712\"]\nramp = -1\n"));
      },
      {"scenario.toml:", "'ramp' must be ≥ 0"});
}

}  // namespace
}  // namespace kron
