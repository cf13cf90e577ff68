// Several devices on one bus (system.h, "Several devices at a bus") against the closed
// forms: a bus's balance row is the sum of its devices' rows, so
//   - a droop inverter and a constant-power load at a bus are the inverter with P* − P_load;
//   - two droop inverters at a bus are one with D1 + D2 and P*1 + P*2;
//   - a machine and a frequency-dependent load are the machine with D_m + D_l, P*_m + P*_l;
//   - a bus with no device is a passive junction, 0 = P_e,i: a load with P* = 0;
// in the synchronized state to 1e-12 (θ, ω_sync and P_e), and along a transient to the
// integrator's tolerance. And the refusals: two angle owners at a bus, a port quantity the
// bus's lines do not carry.
#include <algorithm>
#include <cmath>

#include "kron/engine/dispatch.h"
#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

using test::BuildStudy;
using test::ExpectError;
using test::Ieee37;
using test::TempDir;

constexpr const char* kHead = "format = \"kron-scenario/1\"\nname = \"devices\"\n";

std::string Node(const std::string& model, const std::string& select, const std::string& params) {
  return "[[node]]\nmodel = \"" + model + "\"\nselect = " + select + "\n" + params;
}

// Droop inverters on the sources (rule D, P*) and `more` TOML, on the IEEE 37 feeder.
std::string Scenario(const TempDir& dir, const std::string& file, const std::string& more,
                     const std::string& solver = "") {
  return dir.File(file, std::string(kHead) + "network = \"" + Ieee37() + "\"\n" +
                            Node("kron.inverter.droop", "\"sources\"",
                                 "D = \"rating / 3.7699111843\"\nP_star = \"0.6 * rating\"\n") +
                            more + solver);
}

// θ (relative to the island's reference), P_e and ω_sync of two studies agree to `tol`.
void ExpectSameSteadyState(const Study& a, const Study& b, double tol = 1e-12) {
  const SteadyState sa = SolveSteadyState(a), sb = SolveSteadyState(b);
  ASSERT_EQ(sa.omega.size(), 1u);
  EXPECT_NEAR(sa.omega[0], sb.omega[0], tol);
  EXPECT_GT(std::abs(sa.omega[0]), 1e-3);  // a load that was dropped would show here
  ASSERT_EQ(sa.theta.size(), sb.theta.size());
  for (size_t i = 0; i < sa.theta.size(); ++i) {
    EXPECT_NEAR(sa.theta[i], sb.theta[i], tol) << a.network().buses[i].id;
    EXPECT_NEAR(sa.p_e[i], sb.p_e[i], tol) << a.network().buses[i].id;
  }
}

// The final θ and ω of a 2 s run with a load step at 701 at t = 0.2 s, at rtol 1e-10.
constexpr const char* kTransient =
    "[solver]\nt_end = 2\nrtol = 1e-10\natol = 1e-12\n"
    "[[event]]\nt = 0.2\nselect = [\"713\"]\nparam = \"P_star\"\nscale = 1.5\n";

void ExpectSameTransient(Study& a, Study& b, double tol) {
  const SimulationResult ra = Simulate(a), rb = Simulate(b);
  ASSERT_TRUE(ra.ok) << ra.error;
  ASSERT_TRUE(rb.ok) << rb.error;
  double moved = 0;
  for (size_t i = 0; i < ra.theta.size(); ++i) {
    EXPECT_NEAR(ra.theta[i] - ra.theta[0], rb.theta[i] - rb.theta[0], tol);
    EXPECT_NEAR(ra.omega[i], rb.omega[i], tol);
    moved = std::max(moved, std::abs(ra.omega[i] - ra.omega_sync[0]));
  }
  EXPECT_GT(moved, 1e-4);  // the step did move the frequency
}

TEST(DevicesOnBuses, InverterAndLoadAtOneBusAreTheInverterWithNettedSetpoint) {
  TempDir dir;
  // The feeder's loads stay on every bus (0 where p_load = 0), an inverter joins bus 701.
  auto shared =
      BuildStudy(Scenario(dir, "shared.toml",
                          Node("kron.load.constant_power", "\"all\"", "P_star = \"-p_load\"\n") +
                              Node("kron.inverter.droop", "[\"701\"]", "D = 0.3\nP_star = 0.2\n"),
                          kTransient));
  auto netted = BuildStudy(
      Scenario(dir, "netted.toml",
               Node("kron.inverter.droop", "[\"701\"]", "D = 0.3\nP_star = \"0.2 - p_load\"\n") +
                   Node("kron.load.constant_power", "\"rest\"", "P_star = \"-p_load\"\n"),
               kTransient));
  const size_t bus = shared->network().BusIndex("701", "test");
  EXPECT_EQ(shared->NodeModel(bus), "kron.load.constant_power + kron.inverter.droop");
  ExpectSameSteadyState(*shared, *netted);
  ExpectSameTransient(*shared, *netted, 1e-7);
}

TEST(DevicesOnBuses, TwoInvertersAtOneBusAreOneWithSummedDroopAndSetpoint) {
  TempDir dir;
  const std::string loads = Node("kron.load.constant_power", "\"rest\"", "P_star = \"-p_load\"\n");
  auto two = BuildStudy(
      Scenario(dir, "two.toml",
               Node("kron.inverter.droop", "[\"701\"]", "D = 0.3\nP_star = 0.2\n") +
                   Node("kron.inverter.droop", "[\"701\"]", "D = 0.1\nP_star = 0.5\n") + loads,
               kTransient));
  auto one = BuildStudy(Scenario(
      dir, "one.toml", Node("kron.inverter.droop", "[\"701\"]", "D = 0.4\nP_star = 0.7\n") + loads,
      kTransient));
  ExpectSameSteadyState(*two, *one);
  ExpectSameTransient(*two, *one, 1e-7);
}

TEST(DevicesOnBuses, MachineAndFrequencyDependentLoadAreTheMachineWithSummedDamping) {
  TempDir dir;
  const std::string loads = Node("kron.load.constant_power", "\"rest\"", "P_star = \"-p_load\"\n");
  auto shared = BuildStudy(Scenario(
      dir, "shared.toml",
      Node("kron.machine.sync2", "[\"701\"]", "M = 0.05\nD = 0.2\nP_star = 0.3\n") +
          Node("kron.load.frequency_dependent", "[\"701\"]", "D = 0.05\nP_star = -0.63\n") + loads,
      kTransient));
  auto merged = BuildStudy(Scenario(
      dir, "merged.toml",
      Node("kron.machine.sync2", "[\"701\"]", "M = 0.05\nD = 0.25\nP_star = \"0.3 - 0.63\"\n") +
          loads,
      kTransient));
  ExpectSameSteadyState(*shared, *merged);
  ExpectSameTransient(*shared, *merged, 1e-7);
}

TEST(DevicesOnBuses, BusWithoutDeviceIsAPassiveJunction) {
  TempDir dir;
  auto junctions = BuildStudy(Scenario(
      dir, "junctions.toml",
      Node("kron.load.constant_power", "\"loaded\"", "P_star = \"-p_load\"\n"), kTransient));
  auto zero_loads = BuildStudy(
      Scenario(dir, "zero.toml",
               Node("kron.load.constant_power", "\"rest\"", "P_star = \"-p_load\"\n"), kTransient));
  const size_t bus = junctions->network().BusIndex("702", "test");  // p_load = 0
  EXPECT_EQ(junctions->NodeModel(bus), "kron.bus.junction");
  EXPECT_EQ(junctions->size(), zero_loads->size());
  ExpectSameSteadyState(*junctions, *zero_loads);
  ExpectSameTransient(*junctions, *zero_loads, 1e-9);
}

TEST(DevicesOnBuses, ControllerAtASharedBusReadsTheBusFrequency) {
  // Decentralized integral control (eq. 7 with k = 1) at DG799, where a load sits too:
  // both devices offer "omega", the bus frequency; the controller still restores ω = 0.
  TempDir dir;
  auto study = BuildStudy(Scenario(
      dir, "s.toml",
      Node("kron.load.constant_power", "\"all\"", "P_star = \"-p_load - 0.01 * rating\"\n") +
          "[[node]]\nlayer = \"secondary\"\nmodel = \"kron.secondary.integral\"\nselect = "
          "[\"DG799\"]\nk = 1\n",
      "[solver]\nt_end = 40\ninit = \"flat\"\n"));
  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  for (double w : r.omega) EXPECT_NEAR(w, 0.0, 1e-6);
}

// The IEEE 8500-node feeder on AC lines, every one of its 1177 loads kept (PQ loads),
// with a voltage-droop inverter added at each of the 200 most loaded buses: at the
// synchronized state every bus balances, P_e,i = Σ its devices' injections
// (P*_inv − D ω_sync − p_load at the shared buses, −p_load at the other loaded ones, 0 at
// the junctions); after 5 s with a load step, the shared buses' merged rows still hold
// with the bus frequency θ' of the run.
TEST(DevicesOnBuses, Ieee8500KeepsItsLoadsBesideTwoHundredInverters) {
  TempDir dir;
  const std::string path = dir.File(
      "s.toml",
      std::string(kHead) + "network = \"" + KRON_TEST_SOURCE_DIR +
          "/networks/opendss/IEEETestCases/8500-Node/Master.dss\"\n"
          "[lines]\nmodel = \"kron.line.ac\"\n" +
          Node("kron.load.pq", "\"loaded\"", "P_star = \"-p_load\"\nQ_star = \"-q_load\"\n") +
          Node("kron.inverter.droop_qv", "{most_loaded = 200}",
               "D = \"total_load / 0.4 / 200\"\nP_star = \"total_load / 200\"\n"
               "n_Q = 0.05\n") +
          "[solver]\nt_end = 5\n[record]\nbuses = {most_loaded = 2}\n"
          "[[event]]\nt = 1\nselect = {most_loaded = 10}\nparam = \"P_star\"\n"
          "model = \"kron.load.pq\"\nscale = 1.2\n");
  auto study = BuildStudy(path);
  const Network& net = study->network();
  size_t loads = 0, inverters = 0;
  double total = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    const std::string m = study->NodeModel(b);
    loads += m.find("kron.load.pq") != std::string::npos;
    inverters += m.find("kron.inverter.droop_qv") != std::string::npos;
    double p = 0;
    if (m.find("kron.load.pq") != std::string::npos) {
      ASSERT_TRUE(study->NodeParam(b, "P_star", &p));  // the load comes first at its bus
      total -= p;
    }
  }
  EXPECT_EQ(loads, 1177u);
  EXPECT_EQ(inverters, 200u);
  EXPECT_NEAR(total, net.TotalLoad(), 1e-12);

  // Injection of the devices at bus b for bus frequency w.
  const double d = net.TotalLoad() / 0.4 / 200, p_inv = net.TotalLoad() / 200;
  auto injection = [&](size_t b, double w, double load_scale) {
    const std::string m = study->NodeModel(b);
    double p = m.find("kron.load.pq") != std::string::npos ? -load_scale * net.buses[b].p_load : 0;
    if (m.find("droop_qv") != std::string::npos) p += p_inv - d * w;
    return p;
  };
  const SteadyState s = SolveSteadyState(*study);
  EXPECT_LT(s.feasibility.gamma, 1.0);
  EXPECT_LT(s.residual_norm, 1e-9);
  for (size_t b = 0; b < net.buses.size(); ++b)
    EXPECT_NEAR(s.p_e[b], injection(b, s.omega[0], 1.0), 1e-9) << net.buses[b].id;

  const SimulationResult r = Simulate(*study);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(r.t_reached, 5.0);
  std::vector<size_t> stepped;  // the 10 most loaded buses, whose loads were scaled
  for (size_t b = 0; b < net.buses.size(); ++b) stepped.push_back(b);
  std::stable_sort(stepped.begin(), stepped.end(),
                   [&](size_t a, size_t b) { return net.buses[a].p_load > net.buses[b].p_load; });
  stepped.resize(10);
  double moved = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    const bool step = std::find(stepped.begin(), stepped.end(), b) != stepped.end();
    EXPECT_NEAR(r.p_e[b], injection(b, r.omega[b], step ? 1.2 : 1.0), 1e-6) << net.buses[b].id;
    moved = std::max(moved, std::abs(r.omega[b] - s.omega[0]));
  }
  EXPECT_GT(moved, 1e-3);
}

// The economic dispatch bounds a unit's own generation, 0 ≤ P*_unit + u ≤ P̄, whatever
// else its bus carries: a load of 0.6 pu beside the 0.5 pu unit at DG799 (P* = 0.3) is
// demand, so the unit may still go down to u = −0.3, and the DC optimum is that of the
// same load one line away, at bus 799 (the DC problem's flows move, its units' u do not).
TEST(DevicesOnBuses, DispatchBoundsTheUnitNotItsBus) {
  TempDir dir;
  auto scenario = [&](const std::string& file, const std::string& bus) {
    return dir.File(file,
                    std::string(kHead) + "network = \"" + Ieee37() + "\"\n" +
                        Node("kron.inverter.droop", "\"sources\"",
                             "D = \"rating / 3.7699111843\"\nP_star = \"0.6 * rating\"\n"
                             "rating = \"rating\"\n") +
                        Node("kron.load.constant_power", "\"rest\"", "P_star = \"-p_load\"\n") +
                        Node("kron.load.constant_power", "[\"" + bus + "\"]", "P_star = -0.6\n") +
                        "[dispatch]\nselect = \"sources\"\nalpha = \"1 / rating\"\n");
  };
  auto shared = BuildStudy(scenario("shared.toml", "DG799"));
  auto moved = BuildStudy(scenario("moved.toml", "799"));
  Context cs(*shared), cm(*moved);
  const DispatchResult a = SolveDispatch(cs, false), b = SolveDispatch(cm, false);
  ASSERT_EQ(a.u.size(), b.u.size());
  for (size_t k = 0; k < a.u.size(); ++k) EXPECT_NEAR(a.u[k], b.u[k], 1e-7) << k;
  const size_t dg = shared->network().BusIndex("DG799", "t");
  for (size_t k = 0; k < a.units.size(); ++k)
    if (a.units[k] == dg) EXPECT_LT(a.u[k], 0.2 + 1e-9);  // within [−0.3, 0.2]
}

// [record] variables at a bus with a PQ load and a voltage-droop inverter: theta and E are
// the bus's (one column), q is each device's own, named by model.
TEST(DevicesOnBuses, RecordingTellsTheDevicesApart) {
  TempDir dir;
  const std::string head = std::string(kHead) + "network = \"" + Ieee37() +
                           "\"\n[lines]\nmodel = \"kron.line.ac\"\nr = 0\n" +
                           Node("kron.inverter.droop_qv", "\"sources\"",
                                "D = \"rating / 3.7699111843\"\nP_star = \"0.6 * rating\"\n") +
                           Node("kron.load.pq", "\"all\"", "P_star = \"-p_load\"\n") +
                           "[solver]\nt_end = 0.1\n[record]\nbuses = [\"DG799\"]\n";
  auto ok = BuildStudy(
      dir.File("ok.toml", head + "variables = [\"theta\", \"E\", \"Q_e\", \"kron.load.pq.q\", "
                                 "\"kron.inverter.droop_qv.q\"]\n"));
  test::Rows rows;
  const SimulationResult r = Simulate(*ok, {&rows});
  ASSERT_TRUE(r.ok) << r.error;
  const size_t last = rows.rows.size() - 1;
  const double q_load = rows.At(last, "kron.load.pq.q:DG799");
  const double q_inverter = rows.At(last, "kron.inverter.droop_qv.q:DG799");
  EXPECT_NEAR(q_load, 0.0, 1e-9);  // Q* = 0: a DG bus has no reactive demand
  EXPECT_GT(std::abs(q_inverter), 1e-4);
  EXPECT_NEAR(q_inverter + q_load, rows.At(last, "Q_e:DG799"), 1e-8);  // the bus's Q balance
  auto bad = BuildStudy(dir.File("bad.toml", head + "variables = [\"q\"]\n"));
  ExpectError([&] { Simulate(*bad); },
              {"'q' names different quantities of two devices at bus DG799",
               "kron.inverter.droop_qv.q", "kron.load.pq.q"});
}

TEST(DevicesOnBusesErrors, TwoAngleOwnersAtABus) {
  TempDir dir;
  const std::string p =
      Scenario(dir, "s.toml",
               Node("kron.machine.sync2", "[\"701\"]", "M = 0.05\nD = 0.2\nP_star = 0.3\n") +
                   Node("kron.machine.sync2", "[\"701\"]", "M = 0.05\nD = 0.2\nP_star = 0.3\n") +
                   Node("kron.load.constant_power", "\"rest\"", "P_star = \"-p_load\"\n"));
  ExpectError([&] { BuildStudy(p); }, {"bus 701", "two devices own the potential 'theta'",
                                       "s.toml:9", "s.toml:15", "at most one owner per bus"});
}

TEST(DevicesOnBusesErrors, PortQuantityTheLinesDoNotCarry) {
  TempDir dir;
  const std::string p =
      Scenario(dir, "s.toml",
               Node("kron.inverter.droop_qv", "[\"701\"]", "D = 0.2\nP_star = 0.3\n") +
                   Node("kron.load.constant_power", "\"rest\"", "P_star = \"-p_load\"\n"));
  ExpectError([&] { BuildStudy(p); },
              {"s.toml:9", "bus 701", "kron.inverter.droop_qv", "'E'", "do not carry"});
}

}  // namespace
}  // namespace kron
