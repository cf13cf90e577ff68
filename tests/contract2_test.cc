// Plugin contract 2 (ABI 1.3): declared roles instead of names, extensions by id, the
// host's logger; and a plugin built against the frozen ABI 1.2 header still loads, runs
// and is analyzed by its parameter names.
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "kron/engine/analysis.h"
#include "kron/engine/dispatch.h"
#include "kron/engine/reports.h"
#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

const std::string kDir = KRON_TEST_CONTRACT2_PLUGIN_DIR;

// The first-party plugins and one of contract2_plugins.
PluginRegistry& With(const std::string& lib) {
  static std::map<std::string, std::unique_ptr<PluginRegistry>> registries;
  auto& r = registries[lib];
  if (!r) {
    r = std::make_unique<PluginRegistry>();
    r->LoadDirectory(KRON_TEST_PLUGIN_DIR);
    EXPECT_TRUE(r->LoadFile(kDir + "/" + lib)) << r->failures().back().reason;
  }
  return *r;
}

// Droop units on the sources as `model` with parameters named `d`, `p`, `rating`, loads
// elsewhere, and a [dispatch] over the units.
std::string Units(const TempDir& dir, const std::string& file, const std::string& model,
                  const std::string& d, const std::string& p, const std::string& rating) {
  return dir.File(file, "format = \"kron-scenario/1\"\nname = \"roles\"\nnetwork = \"" +
                            test::Ieee37() + "\"\n[[node]]\nmodel = \"" + model +
                            "\"\nselect = \"sources\"\n" + d + " = \"rating / 3.7699111843\"\n" +
                            p + " = \"0.6 * rating\"\n" + rating +
                            " = \"rating\"\n[[node]]\nmodel = \"kron.load.constant_power\"\n"
                            "select = \"rest\"\nP_star = \"-p_load\"\n"
                            "[dispatch]\nselect = \"sources\"\nalpha = \"1 / rating\"\n");
}

TEST(Contract2, OutsideDroopByRoleIsAnalyzedAndDispatchedLikeTheFirstParty) {
  TempDir dir;
  PluginRegistry& r = With("libc2_outside_droop.so");
  auto first = Study::Build(
      ReadScenario(Units(dir, "a.toml", "kron.inverter.droop", "D", "P_star", "rating")), r);
  auto outside = Study::Build(
      ReadScenario(Units(dir, "b.toml", "test.outside.droop", "Kp", "Pref", "Pmax")), r);
  Context ca(*first), cb(*outside);
  // steady
  const SteadyState sa = SolveSteadyState(ca), sb = SolveSteadyState(cb);
  EXPECT_EQ(sa.omega, sb.omega);
  EXPECT_EQ(sa.theta, sb.theta);
  EXPECT_EQ(sa.p_e, sb.p_e);
  // analyze: Γ, the loading margin (loads found by the setpoint role), sharing, spectrum
  const Analysis aa = Analyze(ca), ab = Analyze(cb);
  EXPECT_GT(aa.margin.scale, 1.0);
  EXPECT_EQ(AnalysisJson(first->network(), aa), AnalysisJson(outside->network(), ab));
  // dispatch: the DC and AC problems, and the economic droop D_i = β / α_i
  const DispatchReport da = SolveDispatchProblems(ca, "both"),
                       db = SolveDispatchProblems(cb, "both");
  EXPECT_EQ(DispatchJson(first->network(), da), DispatchJson(outside->network(), db));
  const auto ea = EconomicDroop(ca, 0.15), eb = EconomicDroop(cb, 0.15);
  EXPECT_EQ(ea, eb);
  // the droop design written back names the outside model's own parameter
  WriteScenarioWithDroop(*outside, eb, dir.Path("written.toml"), "test");
  std::ifstream in(dir.Path("written.toml"));
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("\nKp = { DG701 = "), std::string::npos) << text.str();
  auto written = Study::Build(ReadScenario(dir.Path("written.toml")), r);
  double kp = 0;
  ASSERT_TRUE(
      written->initial().BusRole(written->network().BusIndex("DG799", "t"), Role::kDroop, &kp));
  EXPECT_DOUBLE_EQ(kp, eb[0].second);
}

TEST(Contract2, Abi12PluginLoadsRunsAndIsReadByItsNames) {
  TempDir dir;
  PluginRegistry& r = With("libc2_abi12_droop.so");
  auto old_abi = Study::Build(
      ReadScenario(Units(dir, "a.toml", "test.abi12.droop", "D", "P_star", "rating")), r);
  auto current = Study::Build(
      ReadScenario(Units(dir, "b.toml", "kron.inverter.droop", "D", "P_star", "rating")), r);
  const SteadyState a = SolveSteadyState(*old_abi), b = SolveSteadyState(*current);
  EXPECT_NEAR(a.omega[0], b.omega[0], 1e-14);
  for (size_t k = 0; k < a.p_e.size(); ++k) EXPECT_NEAR(a.p_e[k], b.p_e[k], 1e-13);
  Context ca(*old_abi), cb(*current);
  EXPECT_EQ(EconomicDroop(ca, 0.15), EconomicDroop(cb, 0.15));  // D found by its name
  const SimulationResult run = Simulate(*old_abi);
  ASSERT_TRUE(run.ok) << run.error;
}

TEST(Contract2, Abi12DiscreteStepThroughTheLayoutFields) {
  TempDir dir;
  PluginRegistry& r = With("libc2_abi12_droop.so");
  std::string text =
      "format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
      "\"\n[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\nD = 1\n"
      "P_star = \"0.6 * rating\"\n[[node]]\nmodel = \"kron.load.constant_power\"\n"
      "select = \"rest\"\nP_star = \"-p_load\"\n[[node]]\nlayer = \"tertiary\"\n"
      "model = \"test.abi12.tertiary\"\nselect = \"sources\"\nalpha = \"1 / rating\"\n"
      "beta = 0.1\n";
  auto study = Study::Build(ParseScenario(text, dir.Path("")), r);
  const Network& net = study->network();
  for (size_t b = 0; b < net.buses.size(); ++b) {
    if (!(net.buses[b].rating > 0)) continue;
    double d = 0;
    ASSERT_TRUE(study->NodeParam(b, "D", &d));
    EXPECT_DOUBLE_EQ(d, 0.1 * net.buses[b].rating) << net.buses[b].id;  // β / α_i
  }
}

TEST(Contract2, PluginWarningsReachTheRun) {
  TempDir dir;
  PluginRegistry& r = With("libc2_logging_load.so");
  auto study = Study::Build(
      ParseScenario("format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
                        "\"\n[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\n"
                        "D = 1\nP_star = \"0.6 * rating\"\n[[node]]\nmodel = "
                        "\"test.logging_load\"\nselect = \"rest\"\nP_star = \"-p_load\"\n"
                        "[solver]\nt_end = 1\n",
                    dir.Path("")),
      r);
  const SimulationResult run = Simulate(*study);
  ASSERT_TRUE(run.ok) << run.error;
  bool found = false;
  for (const std::string& w : run.warnings)
    found |= w.rfind("test.logging_load: past its horizon of 0.5 s (×", 0) == 0;
  EXPECT_TRUE(found) << (run.warnings.empty() ? "no warnings" : run.warnings[0]);
  EXPECT_NE(SummaryJson(*study, run).find("test.logging_load: past its horizon"),
            std::string::npos);
}

TEST(Contract2Errors, RoleDeclaredTwiceIsRefusedAtLoad) {
  PluginRegistry r;
  EXPECT_FALSE(r.LoadFile(kDir + "/libc2_roles_twice.so"));
  ASSERT_EQ(r.failures().size(), 1u);
  const std::string why = r.failures()[0].reason;
  EXPECT_NE(why.find("model 'test.two_droops'"), std::string::npos) << why;
  EXPECT_NE(why.find("declares the role 'droop' twice (parameter 'P_star'"), std::string::npos)
      << why;
}

TEST(Contract2Errors, ExtensionOfAnotherVersionIsRefusedAtLoad) {
  PluginRegistry r;
  EXPECT_FALSE(r.LoadFile(kDir + "/libc2_extension_v9.so"));
  ASSERT_EQ(r.failures().size(), 1u);
  const std::string why = r.failures()[0].reason;
  EXPECT_NE(why.find("model 'test.future_droop': offers extension kron.roles/9, a version this "
                     "engine does not read (it reads kron.roles/1)"),
            std::string::npos)
      << why;
}

}  // namespace
}  // namespace kron
