// Scenario files: selectors, parameter rules, and every refused input with the file,
// line or element named.
#include "kron/engine/scenario.h"

#include "kron/engine/error.h"
#include "kron/engine/steady_state.h"
#include "kron/engine/study.h"
#include "test_util.h"

namespace kron {
namespace {

using test::BuildStudy;
using test::DroopScenario;
using test::ExpectError;
using test::Ieee37;
using test::TempDir;

TEST(Scenario, RulesAreEvaluatedPerBus) {
  TempDir dir;
  auto study =
      BuildStudy(DroopScenario(dir, Ieee37(), "2 * rating", "0.5 * rating + total_load / 100"));
  const Network& net = study->network();
  const size_t dg = net.BusIndex("DG799", "test"), load = net.BusIndex("701", "test");
  double D = 0, P = 0, L = 0;
  ASSERT_TRUE(study->NodeParam(dg, "D", &D));
  ASSERT_TRUE(study->NodeParam(dg, "P_star", &P));
  EXPECT_DOUBLE_EQ(D, 2 * 0.5);
  EXPECT_DOUBLE_EQ(P, 0.5 * 0.5 + net.TotalLoad() / 100);
  ASSERT_TRUE(study->NodeParam(load, "P_star", &L));
  EXPECT_DOUBLE_EQ(L, -0.63);
  EXPECT_EQ(study->NodeModel(dg), "kron.inverter.droop");
  EXPECT_EQ(study->NodeModel(load), "kron.load.constant_power");
  EXPECT_EQ(study->size(), 53u);
}

TEST(Scenario, ExplicitIdListSelector) {
  TempDir dir;
  const std::string p =
      dir.File("s.toml", "format = \"kron-scenario/1\"\nnetwork = \"" + Ieee37() +
                             "\"\n"
                             "[[node]]\nmodel = \"kron.inverter.droop\"\nselect = [\"DG799\", "
                             "\"DG701\"]\nD = 1\nP_star = 0.1\n"
                             "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = "
                             "\"rest\"\nP_star = \"-p_load + rating\"\n");
  auto study = BuildStudy(p);
  EXPECT_EQ(study->NodeModel(study->network().BusIndex("DG701", "t")), "kron.inverter.droop");
  EXPECT_EQ(study->NodeModel(study->network().BusIndex("DG712", "t")), "kron.load.constant_power");
}

TEST(ScenarioErrors, TomlSyntaxErrorHasLine) {
  TempDir dir;
  const std::string p =
      dir.File("s.toml", "format = \"kron-scenario/1\"\nnetwork = \"x.json\"\n[[node]\n");
  ExpectError([&] { ReadScenario(p); }, {"s.toml:3:", "TOML syntax error"});
}

TEST(ScenarioErrors, UnknownKeyHasLine) {
  TempDir dir;
  const std::string p = dir.File(
      "s.toml", "format = \"kron-scenario/1\"\nnetwork = \"x.json\"\n[solver]\nt_edn = 3\n");
  ExpectError([&] { ReadScenario(p); }, {"s.toml:4:", "unknown key 't_edn'"});
}

TEST(ScenarioErrors, UnknownOrderingHasLine) {
  TempDir dir;
  const std::string p = dir.File(
      "s.toml",
      "format = \"kron-scenario/1\"\nnetwork = \"x.json\"\n[solver]\nordering = \"metis\"\n");
  ExpectError([&] { ReadScenario(p); },
              {"s.toml:4:", "'ordering' must be \"auto\", \"tree\" or \"amd\""});
  const std::string q = dir.File(
      "t.toml",
      "format = \"kron-scenario/1\"\nnetwork = \"x.json\"\n[solver]\nlinear_solver = \"umfpack\"\n");
  ExpectError([&] { ReadScenario(q); },
              {"t.toml:4:", "'linear_solver' must be \"auto\" or \"klu\""});
}

TEST(ScenarioErrors, ThreadsMustBeAWholeNumberFromOne) {
  TempDir dir;
  for (const char* bad : {"0", "2.5", "-1", "1000", "\"two\""}) {
    const std::string p = dir.File("s.toml", std::string("format = \"kron-scenario/1\"\nnetwork = "
                                                         "\"x.json\"\n[solver]\nthreads = ") +
                                                 bad + "\n");
    ExpectError([&] { ReadScenario(p); }, {"s.toml:4:", "'threads'"});
  }
}

TEST(ScenarioErrors, StepLogFlagMustBeABoolean) {
  TempDir dir;
  const std::string p = dir.File(
      "s.toml", "format = \"kron-scenario/1\"\nnetwork = \"x.json\"\n[record]\nsteps = \"yes\"\n");
  ExpectError([&] { ReadScenario(p); }, {"s.toml:4:", "'steps' must be true or false"});
  // toml++ would convert a number to a boolean; the scenario asks for true or false.
  const std::string q =
      dir.File("q.toml",
               "format = \"kron-scenario/1\"\nnetwork = \"x.json\"\n[dispatch]\nalpha = 1\n"
               "generation_limits = 1\n");
  ExpectError([&] { ReadScenario(q); }, {"q.toml:5:", "'generation_limits' must be true or false"});
}

TEST(ScenarioErrors, UnknownModelId) {
  TempDir dir;
  const std::string p =
      dir.File("s.toml", "format = \"kron-scenario/1\"\nnetwork = \"" + Ieee37() +
                             "\"\n"
                             "[[node]]\nmodel = \"kron.inverter.dorp\"\nselect = \"all\"\n");
  ExpectError([&] { BuildStudy(p); },
              {"s.toml:3", "unknown model id 'kron.inverter.dorp'", "kron.inverter.droop"});
}

TEST(ScenarioErrors, MissingRequiredParameter) {
  TempDir dir;
  const std::string p =
      dir.File("s.toml",
               "format = \"kron-scenario/1\"\nnetwork = \"" + Ieee37() +
                   "\"\n"
                   "[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\nP_star = 0.1\n"
                   "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = \"rest\"\nP_star = "
                   "\"-p_load\"\n");
  ExpectError([&] { BuildStudy(p); }, {"s.toml:3", "needs parameter 'D'"});
}

TEST(ScenarioErrors, UnknownParameterName) {
  TempDir dir;
  const std::string p =
      dir.File("s.toml", "format = \"kron-scenario/1\"\nnetwork = \"" + Ieee37() +
                             "\"\n"
                             "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = "
                             "\"all\"\nP_star = 0\nDamping = 1\n");
  ExpectError([&] { BuildStudy(p); }, {"s.toml:7", "no parameter 'Damping'", "P_star"});
}

TEST(ScenarioErrors, NegativeOrNaNDroopRefusedNamingTheBus) {
  TempDir dir;
  ExpectError([&] { BuildStudy(DroopScenario(dir, Ieee37(), "-rating")); },
              {"scenario.toml:4", "bus DG799", "parameter D = -0.5", "must be > 0"});
  ExpectError([&] { BuildStudy(DroopScenario(dir, Ieee37(), "rating / 0")); },
              {"bus DG799", "not a finite number"});
  const std::string p = dir.File(
      "nan.toml",
      "format = \"kron-scenario/1\"\nnetwork = \"" + Ieee37() +
          "\"\n"
          "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = \"all\"\nP_star = nan\n");
  ExpectError([&] { BuildStudy(p); }, {"nan.toml:6", "finite"});
}

TEST(ScenarioErrors, SelectorMatchingNothing) {
  TempDir dir;
  const std::string net = dir.File(
      "n.json",
      "{\"format\": \"kron-network/1\", \"buses\": [{\"id\": \"1\"}, "
      "{\"id\": \"2\", \"p_load\": 1}], \"lines\": [{\"from\": \"1\", \"to\": \"2\", \"x\": 1}]}");
  ExpectError([&] { BuildStudy(DroopScenario(dir, net)); },
              {"scenario.toml:4", "\"sources\" matches no bus"});
}

TEST(ScenarioErrors, UnknownBusIdInSelector) {
  TempDir dir;
  const std::string p =
      dir.File("s.toml", "format = \"kron-scenario/1\"\nnetwork = \"" + Ieee37() +
                             "\"\n"
                             "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = [\"701\", "
                             "\"9999\"]\nP_star = 0\n");
  ExpectError([&] { BuildStudy(p); }, {"s.toml:3", "unknown bus '9999'"});
}

TEST(ScenarioErrors, EventOutsideTheRun) {
  TempDir dir;
  const std::string p = DroopScenario(dir, Ieee37(), "1", "0",
                                      "[solver]\nt_end = 2\n[[event]]\nt = 3\nselect = "
                                      "\"loaded\"\nparam = \"P_star\"\nscale = 2\n");
  ExpectError([&] { ReadScenario(p); },
              {"scenario.toml:", "event time 3", "outside [0, t_end = 2"});
}

TEST(ScenarioErrors, BadExpression) {
  TempDir dir;
  ExpectError([&] { BuildStudy(DroopScenario(dir, Ieee37(), "rating * (2")); },
              {"scenario.toml:8", "missing ')'"});
  ExpectError([&] { BuildStudy(DroopScenario(dir, Ieee37(), "ratng")); }, {"unknown name 'ratng'"});
}

TEST(ScenarioErrors, MissingNetworkFile) {
  TempDir dir;
  ExpectError([&] { BuildStudy(DroopScenario(dir, "nowhere.json")); },
              {"nowhere.json", "cannot open network file"});
}

}  // namespace
}  // namespace kron

namespace kron {
namespace {

// kLayer "electrical" is a constraint, any other value only a suggestion: the integral
// controller (kLayer "control") works on a layer the scenario names "secondary", with the
// same steady state; a device cannot leave the electrical layer, nor a controller enter it.
TEST(Layers, OnlyTheElectricalLayerIsAConstraint) {
  test::TempDir dir;
  auto on = [&](const std::string& layer, const std::string& model,
                const std::string& params = "k = 1.0\nepsilon = 0.5\n") {
    return test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
                               "[[node]]\nlayer = \"" + layer + "\"\nmodel = \"" + model +
                                   "\"\nselect = \"sources\"\n" + params);
  };
  const double control =
      SolveSteadyState(*test::BuildStudy(on("control", "kron.secondary.integral"))).omega[0];
  const double secondary =
      SolveSteadyState(*test::BuildStudy(on("secondary", "kron.secondary.integral"))).omega[0];
  EXPECT_EQ(control, secondary);
  test::ExpectError(
      [&] { test::BuildStudy(on("secondary", "kron.inverter.droop", "D = 1.0\nP_star = 0.0\n")); },
      {"scenario.toml:", "kron.inverter.droop", "has an electrical port",
       "cannot be placed on layer 'secondary'"});
  test::ExpectError(
      [&] {
        test::BuildStudy(dir.File(
            "s.toml", "format = \"kron-scenario/1\"\nnetwork = \"" + test::Ieee37() +
                          "\"\n[[node]]\nmodel = \"kron.secondary.integral\"\nselect = \"all\"\n"));
      },
      {"s.toml:", "needs exactly one port on layer 'electrical'"});
}

// A count that is not a whole number in range is refused quoting it (1e300 once became
// {most_loaded = 0} through an unchecked conversion).
TEST(Layers, MostLoadedCountsAreWholeNumbersInRange) {
  test::TempDir dir;
  for (const char* count : {"1e300", "0", "2.5", "-3"}) {
    const std::string p =
        test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
                            "[[node]]\nlayer = \"control\"\nmodel = \"kron.secondary.integral\"\n"
                            "select = {most_loaded = " + std::string(count) + "}\n");
    test::ExpectError([&] { ReadScenario(p); },
                      {"scenario.toml:", "'most_loaded' must be a whole number from 1"});
  }
  const std::string p =
      test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
                          "[[node]]\nlayer = \"control\"\nmodel = \"kron.secondary.integral\"\n"
                          "select = {most_loaded = 1e300}\n");
  test::ExpectError([&] { ReadScenario(p); }, {"not 1e+300"});
}

}  // namespace
}  // namespace kron
