// kron as a library: a study from TOML text and a network made in code, no file at all.
#include <cmath>

#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

// Two droop inverters at the ends of a path, a load in the middle.
Network ThreeBuses() {
  Network net;
  net.name = "three";
  net.buses = {{"A", 0.0, 0.0, 1.0, {}}, {"L", 0.9, 0.0, 0.0, {}}, {"B", 0.0, 0.0, 0.5, {}}};
  net.lines = {{0, 1, 0.0, 0.1, {}}, {1, 2, 0.0, 0.2, {}}};
  return net;
}

constexpr const char* kDroop = R"(format = "kron-scenario/1"
name = "in memory"
[[node]]
model = "kron.inverter.droop"
select = "sources"
D = "rating"
P_star = "0.5 * rating"
[[node]]
model = "kron.load.constant_power"
select = "rest"
P_star = "-p_load"
[solver]
t_end = 2
)";

TEST(Library, StudyFromTextAndCode) {
  const Scenario sc = ParseScenario(kDroop);
  EXPECT_EQ(sc.path, "<scenario>");
  EXPECT_TRUE(sc.network_path.empty());
  auto study = Study::Build(ThreeBuses(), sc, test::Plugins());
  // Theorem 3.2: ω_sync = Σ P* / Σ D = (0.5 + 0.25 − 0.9) / 1.5.
  const double omega = (0.5 + 0.25 - 0.9) / 1.5;
  const SteadyState s = SolveSteadyState(*study);
  EXPECT_NEAR(s.omega[0], omega, 1e-12);
  // Sharing in proportion to D: P_e = P* − D ω.
  EXPECT_NEAR(s.p_e[0], 0.5 - 1.0 * omega, 1e-12);
  EXPECT_NEAR(s.p_e[2], 0.25 - 0.5 * omega, 1e-12);
  // The line flows close the balance: sin(θ_A − θ_L) = P_e,A x_AL.
  EXPECT_NEAR(std::sin(s.theta[0] - s.theta[1]), s.p_e[0] * 0.1, 1e-12);
  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  for (double w : r.omega) EXPECT_NEAR(w, omega, 1e-9);
}

TEST(Library, TextNamesItsErrorsAndResolvesPathsAgainstItsFolder) {
  test::ExpectError([] { ParseScenario("format = \"kron-scenario/1\"\n[solver\n", ".", "mine"); },
                    {"mine:2", "TOML syntax error"});
  test::ExpectError([] { ParseScenario(std::string(kDroop) + "[record]\nevery = 1\n", ".", "x"); },
                    {"x:", "every"});
  // Without a network of its own, the scenario must name one.
  test::ExpectError([] { Study::Build(ParseScenario(kDroop, ".", "mine"), test::Plugins()); },
                    {"mine: missing 'network'"});
  const std::string dir = std::string(KRON_TEST_SOURCE_DIR) + "/networks/ieee37";
  const Scenario sc = ParseScenario("network = \"ieee37.json\"\n" + std::string(kDroop), dir);
  EXPECT_EQ(sc.network_path, dir + "/ieee37.json");
  EXPECT_EQ(Study::Build(sc, test::Plugins())->network().buses.size(), 53u);
}

TEST(Library, NetworkMadeInCodeIsCheckedLikeAFile) {
  const Scenario sc = ParseScenario(kDroop);
  auto refused = [&](void (*spoil)(Network&), std::initializer_list<std::string> parts) {
    Network net = ThreeBuses();
    spoil(net);
    test::ExpectError([&] { Study::Build(net, sc, test::Plugins()); }, parts);
  };
  refused([](Network& n) { n.lines[1].to = 1; }, {"line L–L", "connects bus 'L' to itself"});
  refused([](Network& n) { n.buses[2].id = n.buses[0].id; }, {"duplicate bus id 'A'"});
  refused([](Network& n) { n.lines[0].x = 0; }, {"line A–L", "x must be > 0"});
  refused([](Network& n) { n.buses[1].p_load = std::nan(""); },
          {"bus 'L'", "p_load", "not finite"});
  refused([](Network& n) { n.lines[0].to = 7; }, {"line 0", "out of range"});
  refused([](Network& n) { n.buses.clear(), n.lines.clear(); }, {"network has no buses"});
  refused([](Network& n) { n.buses[0].rating = -1; }, {"bus 'A'", "rating must be >= 0"});
}

}  // namespace
}  // namespace kron
