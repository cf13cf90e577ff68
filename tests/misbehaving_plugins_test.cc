// Plugins that misbehave: a residual or Jacobian that turns NaN, or returns an error code,
// stops the run at once with the model, bus and variable named (IDA would take a NaN for a
// converged iterate and step on with it, for ever); a residual that writes past its rows
// is caught by the plugin check's guard zone (kron plugins check, testkit::CheckJacobian).
#include "kron/engine/simulation.h"
#include "kron/sdk/testkit.h"
#include "test_util.h"

namespace kron {
namespace {

const std::string kBad = KRON_TEST_BAD_PLUGIN_DIR;

// The IEEE 37 droop study with `model` as every load, run for 2 s.
SimulationResult RunWithLoads(const std::string& lib, const std::string& model) {
  PluginRegistry r;
  r.LoadDirectory(KRON_TEST_PLUGIN_DIR);
  EXPECT_TRUE(r.LoadFile(kBad + "/" + lib));
  test::TempDir dir;
  auto study = Study::Build(
      ParseScenario("format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
                        "\"\n[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\n"
                        "D = \"rating / 3.7699111843\"\nP_star = \"0.6 * rating\"\n[[node]]\n"
                        "model = \"" +
                        model +
                        "\"\nselect = \"rest\"\nP_star = \"-p_load\"\n"
                        "[solver]\nt_end = 2\n",
                    dir.Path(""), "s.toml"),
      r);
  return Simulate(*study);
}

TEST(MisbehavingPlugins, NanResidualStopsTheRunNamingModelBusAndVariable) {
  const SimulationResult r = RunWithLoads("libbad_nan_residual.so", "test.nan_load");
  EXPECT_FALSE(r.ok);
  EXPECT_LT(r.t_reached, 0.5 + 1e-9);
  EXPECT_NE(r.error.find("the residual is nan in the row of theta of test.nan_load at bus 712"),
            std::string::npos)
      << r.error;
}

TEST(MisbehavingPlugins, ErrorCodeStopsTheRunNamingModelAndCode) {
  const SimulationResult r = RunWithLoads("libbad_failing_residual.so", "test.failing_load");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("test.failing_load (s.toml:8) returned -7 from its residual"),
            std::string::npos)
      << r.error;
}

TEST(MisbehavingPlugins, NanJacobianStopsTheRunNamingTheEntry) {
  const SimulationResult r = RunWithLoads("libbad_nan_jacobian.so", "test.nan_jacobian_load");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("the Jacobian (d/dy) is nan in the row of theta of "
                         "test.nan_jacobian_load at bus"),
            std::string::npos)
      << r.error;
}

TEST(MisbehavingPlugins, WritesPastItsRowsAreCaughtByTheCheck) {
  PluginRegistry r;
  ASSERT_TRUE(r.LoadFile(kBad + "/libbad_overrun.so"));
  const testkit::JacobianCheckReport rep =
      testkit::CheckJacobian(r.Require("test.overrun_load", "test"));
  EXPECT_FALSE(rep.ok);
  EXPECT_NE(rep.error.find("writes past its residual rows (1 values): at 1"), std::string::npos)
      << rep.error;
  // The first-party plugins stay inside theirs.
  PluginRegistry first;
  first.LoadDirectory(KRON_TEST_PLUGIN_DIR);
  for (const ModelInfo& m : first.models()) {
    const testkit::JacobianCheckReport ok = testkit::CheckJacobian(*m.model);
    EXPECT_TRUE(ok.ok) << m.model->id << ": " << ok.error << ok.where;
  }
}

}  // namespace
}  // namespace kron
