// Heterogeneous units against the closed forms (paper, section II-E): synchronous
// machines (eq. 10), inverters with a measurement lag (eq. 11) and frequency-dependent
// loads have the equilibria of first-order droop, with every D_i counted in
//     ω_sync = Σ_V P*_i / Σ_{units with D} D_i   (eq. 6),   P_e,i = P*_i − D_i ω_sync,
// they are stable for Γ < 1 (a load step decays to the new equilibrium), and every
// secondary controller drives them unchanged: under DAPI ω → 0 and the participants
// share as Theorem 4.3 says.
#include <cmath>
#include <set>

#include "kron/engine/generator.h"
#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

constexpr const char* kD = "rating / 3.7699111843";

std::string List(const std::vector<std::string>& ids) {
  std::string s = "[";
  for (size_t i = 0; i < ids.size(); ++i) s += (i ? ", \"" : "\"") + ids[i] + "\"";
  return s + "]";
}

// A scenario with machines, lag inverters and droop inverters on the given source buses,
// frequency-dependent loads (D = 0.02 pu·s/rad) on `freq_loads`, constant power elsewhere.
std::string Mixed(const TempDir& dir, const std::string& network,
                  const std::vector<std::string>& machines, const std::vector<std::string>& lags,
                  const std::vector<std::string>& droops,
                  const std::vector<std::string>& freq_loads, const std::string& extra) {
  std::string s = "format = \"kron-scenario/1\"\nnetwork = \"" + network + "\"\n";
  auto block = [&](const std::string& model, const std::vector<std::string>& ids,
                   const std::string& params) {
    if (!ids.empty())
      s += "[[node]]\nmodel = \"" + model + "\"\nselect = " + List(ids) + "\n" + params;
  };
  const std::string unit =
      std::string("D = \"") + kD + "\"\nP_star = \"0.6 * rating\"\nrating = \"rating\"\n";
  block("kron.machine.sync2", machines, unit + "M = \"0.2 * rating / 3.7699111843\"\n");
  block("kron.inverter.droop_lag", lags, unit + "T = 0.05\n");
  block("kron.inverter.droop", droops, unit);
  block("kron.load.frequency_dependent", freq_loads, "D = 0.02\nP_star = \"-p_load\"\n");
  s += "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = \"rest\"\nP_star = \"-p_load\"\n" +
       extra;
  return dir.File("scenario.toml", s);
}

const std::vector<std::string> kMachines = {"DG799", "DG701", "DG742"};
const std::vector<std::string> kLags = {"DG730", "DG740", "DG725"};
const std::vector<std::string> kDroops = {"DG712", "DG718", "DG724", "DG722", "DG728",
                                          "DG731", "DG732", "DG735", "DG736", "DG775"};
const std::vector<std::string> kFreqLoads = {"701", "712", "738"};

// ω_sync and the injections of eq. (6) for the parameters the study holds now.
std::pair<double, std::vector<double>> ClosedForm(const Context& study) {
  const Network& net = study.network();
  double sum_p = 0, sum_d = 0, p = 0, d = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    study.NodeParam(b, "P_star", &p), sum_p += p;
    if (study.NodeParam(b, "D", &d)) sum_d += d;
  }
  const double w = sum_p / sum_d;
  std::vector<double> p_e(net.buses.size());
  for (size_t b = 0; b < net.buses.size(); ++b) {
    d = 0;
    study.NodeParam(b, "P_star", &p), study.NodeParam(b, "D", &d);
    p_e[b] = p - d * w;
  }
  return {w, p_e};
}

TEST(Devices, MixedUnitsHaveTheEquilibriaOfFirstOrderDroop) {
  TempDir dir;
  auto mixed =
      test::BuildStudy(Mixed(dir, test::Ieee37(), kMachines, kLags, kDroops, kFreqLoads, ""));
  const SteadyState s = SolveSteadyState(*mixed);
  const auto [w, p_e] = ClosedForm(mixed->initial());
  ASSERT_EQ(s.omega.size(), 1u);
  EXPECT_NEAR(s.omega[0], w, 1e-12);
  for (size_t b = 0; b < p_e.size(); ++b)
    EXPECT_NEAR(s.p_e[b], p_e[b], 1e-10) << mixed->network().buses[b].id;
  // The same angles as with first-order droop everywhere (same D_i).
  std::vector<std::string> all = kDroops;
  all.insert(all.end(), kMachines.begin(), kMachines.end());
  all.insert(all.end(), kLags.begin(), kLags.end());
  auto droop = test::BuildStudy(Mixed(dir, test::Ieee37(), {}, {}, all, kFreqLoads, ""));
  const SteadyState sd = SolveSteadyState(*droop);
  for (size_t b = 0; b < s.theta.size(); ++b) EXPECT_NEAR(s.theta[b], sd.theta[b], 1e-10);
  // The machine's ω and the lag inverter's filtered s sit at ω_sync and P_e.
  const Network& net = mixed->network();
  const size_t m = net.BusIndex("DG799", ""), l = net.BusIndex("DG730", "");
  EXPECT_NEAR(s.y[mixed->VariableIndex(m, "omega", "electrical", "test")], w, 1e-12);
  EXPECT_NEAR(s.y[mixed->VariableIndex(l, "s", "electrical", "test")], p_e[l], 1e-10);
}

TEST(Devices, FrequencyDependentLoadsCountInOmegaSync) {
  TempDir dir;
  auto with = test::BuildStudy(Mixed(dir, test::Ieee37(), {}, {}, kDroops, kFreqLoads, ""));
  auto without = test::BuildStudy(Mixed(dir, test::Ieee37(), {}, {}, kDroops, {}, ""));
  const double w_with = SolveSteadyState(*with).omega[0];
  const double w_without = SolveSteadyState(*without).omega[0];
  EXPECT_NEAR(w_with, ClosedForm(with->initial()).first, 1e-12);
  EXPECT_NEAR(w_without, ClosedForm(without->initial()).first, 1e-12);
  // Σ D grows by 3 × 0.02 pu·s/rad, so the frequency sags less.
  EXPECT_GT(w_with, w_without);
  double sum_d = 0, d = 0;
  for (size_t b = 0; b < without->network().buses.size(); ++b)
    if (without->NodeParam(b, "D", &d)) sum_d += d;
  EXPECT_NEAR(w_without / w_with, 1 + 0.06 / sum_d, 1e-12);
}

TEST(Devices, ALoadStepDecaysToTheNewEquilibrium) {
  TempDir dir;
  auto study = test::BuildStudy(
      Mixed(dir, test::Ieee37(), kMachines, kLags, kDroops, kFreqLoads,
            "[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.1\n"
            "[solver]\nt_end = 25\nrtol = 1e-10\natol = 1e-12\n"));
  Context run(*study);
  const SimulationResult r = Simulate(*study, run);
  ASSERT_TRUE(r.ok) << r.error;
  const auto [w, p_e] = ClosedForm(run);
  for (size_t b = 0; b < p_e.size(); ++b) {
    EXPECT_NEAR(r.omega[b], w, 1e-8) << study->network().buses[b].id;
    EXPECT_NEAR(r.p_e[b], p_e[b], 1e-8) << study->network().buses[b].id;
  }
}

TEST(Devices, BadParametersAreRefused) {
  TempDir dir;
  auto refuse = [&](const std::string& model, const std::string& params,
                    std::initializer_list<std::string> parts) {
    const std::string s =
        dir.File("s.toml", "format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
                               "\"\n[[node]]\nmodel = \"" + model +
                               "\"\nselect = \"sources\"\nP_star = 0.1\n" + params +
                               "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = "
                               "\"rest\"\nP_star = \"-p_load\"\n");
    test::ExpectError([&] { test::BuildStudy(s); }, parts);
  };
  refuse("kron.machine.sync2", "M = 0\nD = 0.1\n",
         {"kron.machine.sync2", "parameter M = 0", "must be > 0"});
  refuse("kron.machine.sync2", "M = -1\nD = 0.1\n", {"parameter M = -1"});
  refuse("kron.machine.sync2", "D = 0.1\n", {"needs parameter 'M'"});
  refuse("kron.inverter.droop_lag", "D = 0.1\nT = 0\n",
         {"kron.inverter.droop_lag", "parameter T = 0", "must be > 0"});
  refuse("kron.load.frequency_dependent", "D = -0.1\n",
         {"kron.load.frequency_dependent", "parameter D = -0.1"});
}

// A generated feeder with every third source a machine and every third a lag inverter,
// frequency-dependent loads on every fifth loaded bus, and DAPI (D_i of each unit) on
// all sources over a ring: after a load step ω → 0 and P_e,i = P*_i − D_i ω_p,
// ω_p = Σ_V P* / Σ_sources D_i (the loads consume P*_i at ω = 0).
TEST(Devices, MixedMicrogridUnderDapi) {
  TempDir dir;
  FeederSpec spec;
  spec.buses = 300;
  spec.seed = 5;
  const Network net = GenerateFeeder(spec);
  WriteNetwork(net, dir.Path("feeder.json"));
  std::vector<std::string> machines, lags, droops, freq;
  size_t n_sources = 0, n_loaded = 0;
  for (const Bus& b : net.buses) {
    if (b.rating > 0) {
      (n_sources % 3 == 0 ? machines : n_sources % 3 == 1 ? lags : droops).push_back(b.id);
      ++n_sources;
    } else if (b.p_load != 0 && n_loaded++ % 5 == 0) {
      freq.push_back(b.id);
    }
  }
  ASSERT_GT(machines.size(), 5u);
  auto study = test::BuildStudy(
      Mixed(dir, dir.Path("feeder.json"), machines, lags, droops, freq,
            test::DapiBlocks() +
                "[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"
                "[solver]\nt_end = 30\nrtol = 1e-10\natol = 1e-12\n"));
  Context run(*study);
  const SimulationResult r = Simulate(*study, run);
  ASSERT_TRUE(r.ok) << r.error;
  double sum_p = 0, sum_d = 0, p = 0, d = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    run.NodeParam(b, "P_star", &p), sum_p += p;
    if (net.buses[b].rating > 0 && run.NodeParam(b, "D", &d)) sum_d += d;
  }
  const double omega_p = sum_p / sum_d;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    run.NodeParam(b, "P_star", &p);
    d = 0;
    if (net.buses[b].rating > 0) run.NodeParam(b, "D", &d);
    EXPECT_NEAR(r.omega[b], 0.0, 1e-8) << net.buses[b].id;
    EXPECT_NEAR(r.p_e[b], p - d * omega_p, 1e-8) << net.buses[b].id;
  }
}

}  // namespace
}  // namespace kron
