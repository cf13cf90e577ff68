// Tertiary control against the paper's closed forms: the economic dispatch (9)/(31),
// Theorem 5.1 (DC = AC on a tree), Theorem 5.2 (droop with D = β/α reaches the optimum),
// Theorem 3.4 (droop for a setpoint), the KKT conditions with binding limits, and the
// refusal of bad requests.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <algorithm>
#include <numeric>

#include "assembly/system.h"
#include "kron/engine/dispatch.h"
#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "test_util.h"

namespace kron {
namespace {

// Costs for the 16 inverters of the IEEE 37 feeder (pu cost per pu²).
const char* kAlpha =
    "{ DG799 = 1.0, DG701 = 1.5, DG712 = 4.0, DG742 = 3.0, DG718 = 2.5, DG725 = 5.0, "
    "DG724 = 2.0, DG722 = 2.0, DG728 = 3.5, DG730 = 1.2, DG731 = 2.2, DG732 = 2.8, "
    "DG735 = 3.2, DG736 = 6.0, DG740 = 1.8, DG775 = 4.5 }";

std::string DispatchBlock(const std::string& alpha = kAlpha, const std::string& more = "") {
  return "[dispatch]\nselect = \"sources\"\nalpha = " + alpha + "\n" + more;
}

// Σ_V P*_i of the droop scenario (P* = 0.6 rating at the sources, −p_load elsewhere).
double TotalPStar(const Network& net, double share = 0.6) {
  double s = 0;
  for (const Bus& b : net.buses) s += b.rating > 0 ? share * b.rating : -b.p_load;
  return s;
}

TEST(Dispatch, UnconstrainedEqualsTheClosedForm) {
  test::TempDir dir;
  auto study = test::BuildStudy(test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843",
                                                    "0.6 * rating", DispatchBlock()));
  const auto costs = DispatchCosts(study->initial());
  ASSERT_EQ(costs.size(), 16u);
  // λ = Σ_V P*_i / Σ 1/α_i, computed here from the network file.
  double inv = 0;
  for (const auto& [b, alpha] : costs) inv += 1 / alpha;
  const double lambda = TotalPStar(study->network()) / inv;
  ASSERT_LT(lambda, 0);  // the inverters' setpoints fall short of the load
  for (bool ac : {false, true}) {
    const DispatchResult r = SolveDispatch(study->initial(), ac);
    ASSERT_EQ(r.units.size(), 16u);
    EXPECT_TRUE(r.units_at_limit.empty());
    EXPECT_TRUE(r.lines_at_limit.empty());
    double cost = 0;
    for (size_t k = 0; k < r.units.size(); ++k) {
      EXPECT_NEAR(r.u[k], -lambda / r.alpha[k], 1e-9) << (ac ? "AC " : "DC ") << k;
      EXPECT_NEAR(r.alpha[k] * r.u[k], -lambda, 1e-9);  // equal marginal costs
      cost += 0.5 * r.alpha[k] * r.u[k] * r.u[k];
    }
    EXPECT_NEAR(r.cost, cost, 1e-12);
    // The balance holds at every bus: P_e = P* + u at the units, P* elsewhere.
    double total = 0;
    for (size_t b = 0; b < r.p_e.size(); ++b) total += r.p_e[b];
    EXPECT_NEAR(total, 0.0, 1e-10);
    EXPECT_NEAR(r.p_e[r.units[0]], 0.6 * study->network().buses[r.units[0]].rating + r.u[0],
                1e-9);
  }
  const UnconstrainedDispatch closed = SolveUnconstrainedDispatch(study->initial());
  EXPECT_NEAR(closed.lambda, lambda, 1e-14);
}

// The designed D_i add up to the study's D_i at the same buses.
void ExpectSumOfDroopKept(const Study& study, const std::vector<std::pair<size_t, double>>& droop) {
  double designed = 0, before = 0, v = 0;
  for (const auto& [b, d] : droop) {
    designed += d;
    ASSERT_TRUE(study.NodeParam(b, "D", &v));
    before += v;
  }
  EXPECT_NEAR(designed, before, 1e-12);
}

// The IEEE 37 droop scenario with the costs, optionally under DAPI over a ring.
std::string EconomicScenario(const test::TempDir& dir, bool dapi, const std::string& more = "") {
  return dir.File(
      dapi ? "dapi.toml" : "primary.toml",
      "format = \"kron-scenario/1\"\nname = \"econ\"\nnetwork = \"" + test::Ieee37() +
          "\"\n[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\n"
          "rating = \"rating\"\nD = \"rating / 3.7699111843\"\nP_star = \"0.6 * rating\"\n"
          "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = \"rest\"\n"
          "P_star = \"-p_load\"\n" +
          (dapi ? test::DapiBlocks() : "") + DispatchBlock() + more);
}

// Theorem 5.2: droop with D_i = β/α_i reaches the dispatch optimum: under DAPI (ω = 0),
// simulated from a flat start, and under primary droop alone (at ω_sync = Σ P* / Σ D).
TEST(Dispatch, DroopWithBetaOverAlphaReachesTheOptimum) {
  test::TempDir dir;
  auto study = test::BuildStudy(EconomicScenario(
      dir, true, "[solver]\nt_end = 20.0\nrtol = 1e-10\natol = 1e-12\ninit = \"flat\"\n"));
  const DispatchResult opt = SolveDispatch(study->initial(), true);
  const double beta = 0.25;
  const auto droop = EconomicDroop(study->initial(), beta);
  ASSERT_EQ(droop.size(), 16u);
  for (size_t k = 0; k < droop.size(); ++k)
    EXPECT_DOUBLE_EQ(droop[k].second, beta / opt.alpha[k]);
  const std::string designed = dir.Path("designed.toml");
  WriteScenarioWithDroop(*study, droop, designed, "test");
  auto econ = test::BuildStudy(designed);
  // Both the inverter and its DAPI controller carry D_i = β/α_i.
  for (const auto& [b, d] : droop) {
    double v = 0;
    ASSERT_TRUE(econ->NodeParam(b, "D", &v));
    EXPECT_DOUBLE_EQ(v, d);
    ASSERT_TRUE(econ->NodeParam(b, "D", &v, "comm"));
    EXPECT_DOUBLE_EQ(v, d);
  }
  const SimulationResult sim = Simulate(*econ);
  ASSERT_TRUE(sim.ok) << sim.error;
  for (size_t k = 0; k < opt.units.size(); ++k) {
    const size_t b = opt.units[k];
    EXPECT_NEAR(sim.p_e[b], opt.p_e[b], 1e-8) << study->network().buses[b].id;
    EXPECT_LT(std::abs(sim.omega[b]), 1e-8);
  }

  auto primary = test::BuildStudy(EconomicScenario(dir, false));
  WriteScenarioWithDroop(*primary, EconomicDroop(primary->initial(), beta), designed, "test");
  auto droop_only = test::BuildStudy(designed);
  const SteadyState s = SolveSteadyState(*droop_only);
  double sum_d = 0;
  for (const auto& [b, d] : droop) sum_d += d;
  EXPECT_NEAR(s.omega[0], TotalPStar(study->network()) / sum_d, 1e-12);
  for (size_t k = 0; k < opt.units.size(); ++k)
    EXPECT_NEAR(s.p_e[opt.units[k]], opt.p_e[opt.units[k]], 1e-9);
  // β ≤ 0 keeps Σ D_i: ω_sync of the original droop is kept.
  ExpectSumOfDroopKept(*primary, EconomicDroop(primary->initial(), 0.0));
}

// Theorem 5.1: on a tree the DC and AC problems have the same minimizer, also when a line
// limit binds, with a sin(θ_i − θ_j) = a (δ_i − δ_j) on every line.
TEST(Dispatch, DcAndAcAgreeOnATreeWithABindingLine) {
  test::TempDir dir;
  auto free_study = test::BuildStudy(EconomicScenario(dir, false));
  ASSERT_TRUE(free_study->topology().radial);
  const DispatchResult free_dc = SolveDispatch(free_study->initial(), false);
  // The most loaded line relative to its capacity, and a limit at 80 % of its flow.
  // The limit sin γ goes halfway between the two largest |ξ_l| / a_l, so one line binds.
  const std::vector<double> a = free_study->system().LineSlopes();
  std::vector<size_t> order(a.size());
  std::iota(order.begin(), order.end(), 0);
  auto ratio = [&](size_t l) { return std::abs(free_dc.flow[l]) / a[l]; };
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return ratio(x) > ratio(y); });
  const size_t worst = order[0];
  ASSERT_LT(ratio(order[1]), 0.99 * ratio(worst));
  const double limit = 0.5 * (ratio(worst) + ratio(order[1]));  // sin γ
  char gamma[64];
  std::snprintf(gamma, sizeof gamma, "gamma = %.17g\n", std::asin(limit));
  auto study = test::BuildStudy(EconomicScenario(dir, false, gamma));
  const DispatchResult dc = SolveDispatch(study->initial(), false), ac = SolveDispatch(study->initial(), true);
  ASSERT_EQ(dc.lines_at_limit, std::vector<size_t>{worst});
  ASSERT_EQ(ac.lines_at_limit, std::vector<size_t>{worst});
  for (size_t k = 0; k < dc.u.size(); ++k) EXPECT_NEAR(dc.u[k], ac.u[k], 1e-7);
  for (size_t l = 0; l < a.size(); ++l) EXPECT_NEAR(dc.flow[l], ac.flow[l], 1e-7);
  EXPECT_NEAR(std::abs(dc.flow[worst]), limit * a[worst], 1e-8);
  EXPECT_GT(dc.cost, free_dc.cost);

  // KKT, independently: the line splits the tree into the subtree S below it and the
  // rest; within each part the units share at one marginal cost m = (what the part's
  // units must supply) / Σ 1/α, and the importing part has the higher price.
  const Topology& topo = study->topology();
  const Network& net = study->network();
  const size_t child = topo.parent_line[net.lines[worst].to] == long(worst) ? net.lines[worst].to
                                                                          : net.lines[worst].from;
  std::vector<bool> in_s(net.buses.size(), false);
  in_s[child] = true;
  for (size_t b : topo.bfs_order)  // parents come first in BFS order
    if (topo.parent_line[b] >= 0 && b != child) {
      const Line& pl = net.lines[topo.parent_line[b]];
      in_s[b] = in_s[pl.from == b ? pl.to : pl.from];
    }
  // Flow into S through the line at its limit, in the direction of the free optimum.
  const double into_s = (child == net.lines[worst].to ? 1.0 : -1.0) *
                        std::copysign(limit * a[worst], free_dc.flow[worst]);
  double need_s = into_s, need_rest = -into_s, inv_s = 0, inv_rest = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    const double p_star = net.buses[b].rating > 0 ? 0.6 * net.buses[b].rating : -net.buses[b].p_load;
    (in_s[b] ? need_s : need_rest) += p_star;
  }
  for (size_t k = 0; k < dc.units.size(); ++k)
    (in_s[dc.units[k]] ? inv_s : inv_rest) += 1 / dc.alpha[k];
  const double m_s = -need_s / inv_s, m_rest = -need_rest / inv_rest;
  for (size_t k = 0; k < dc.units.size(); ++k)
    EXPECT_NEAR(dc.alpha[k] * dc.u[k], in_s[dc.units[k]] ? m_s : m_rest, 1e-8) << k;
  // The balance multipliers are the nodal prices: the side's marginal cost at every bus.
  for (size_t b = 0; b < net.buses.size(); ++b)
    EXPECT_NEAR(dc.price[b], in_s[b] ? m_s : m_rest, 1e-7) << net.buses[b].id;
  // Dual feasibility: the limit binds against the importing side.
  EXPECT_GT(into_s > 0 ? m_s : m_rest, into_s > 0 ? m_rest : m_s);
}

// A line's own angle limit (its attribute gamma) overrides the [dispatch] one: the line
// to DG799, limited to 60 % of its unconstrained flow, binds alone.
TEST(Dispatch, LineOwnAngleLimitBinds) {
  test::TempDir dir;
  auto free_study = test::BuildStudy(EconomicScenario(dir, false));
  const Network& net = free_study->network();
  const DispatchResult free_dc = SolveDispatch(free_study->initial(), false);
  const size_t dg799 = net.BusIndex("DG799", "");
  size_t line = 0;
  while (net.lines[line].from != dg799 && net.lines[line].to != dg799) ++line;
  const double a = free_study->system().LineSlopes()[line];
  const double sin_gamma = 0.6 * std::abs(free_dc.flow[line]) / a;
  Network limited = net;
  limited.lines[line].extra.emplace_back("gamma", std::asin(sin_gamma));
  const std::string path = dir.Path("limited.json");
  WriteNetwork(limited, path);
  std::string text;
  {
    std::ifstream in(EconomicScenario(dir, false));
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t at = text.find(test::Ieee37());
  text.replace(at, test::Ieee37().size(), path);
  auto study = test::BuildStudy(dir.File("limited.toml", text));
  for (bool ac : {false, true}) {
    const DispatchResult r = SolveDispatch(study->initial(), ac);
    ASSERT_EQ(r.lines_at_limit, std::vector<size_t>{line}) << (ac ? "AC" : "DC");
    EXPECT_NEAR(std::abs(r.flow[line]), sin_gamma * a, 1e-8);
  }
  Network bad = net;
  bad.lines[line].extra.emplace_back("gamma", 2.0);
  WriteNetwork(bad, path);
  auto refused = test::BuildStudy(dir.File("limited.toml", text));
  test::ExpectError([&] { SolveDispatch(refused->initial(), false); },
                    {"limited.json", "angle limit gamma = 2", "(0, π/2)"});
}

// A generation limit: the cheap unit saturates at P̄; KKT: the free units share at one
// marginal cost m, the saturated one runs below it (α u ≤ m), and Σ P_e balances.
TEST(Dispatch, GenerationLimitSatisfiesKkt) {
  test::TempDir dir;
  const std::string cheap =
      "{ DG799 = 0.01, DG701 = 1.5, DG712 = 4.0, DG742 = 3.0, DG718 = 2.5, DG725 = 5.0, "
      "DG724 = 2.0, DG722 = 2.0, DG728 = 3.5, DG730 = 1.2, DG731 = 2.2, DG732 = 2.8, "
      "DG735 = 3.2, DG736 = 6.0, DG740 = 1.8, DG775 = 4.5 }";
  // Setpoints at half the rating: the units must add 0.557 pu, more than DG799's 0.25 pu
  // of headroom.
  auto study = test::BuildStudy(test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843",
                                                    "0.5 * rating", DispatchBlock(cheap)));
  const Network& net = study->network();
  for (bool ac : {false, true}) {
    const DispatchResult r = SolveDispatch(study->initial(), ac);
    ASSERT_EQ(r.units_at_limit.size(), 1u);
    const size_t sat = r.units_at_limit[0];
    EXPECT_EQ(net.buses[r.units[sat]].id, "DG799");
    EXPECT_NEAR(r.p_e[r.units[sat]], net.buses[r.units[sat]].rating, 1e-8);
    // Water-filling by hand: the others supply the rest at m = need / Σ 1/α.
    double need = -TotalPStar(net, 0.5) - r.u[sat], inv = 0;
    for (size_t k = 0; k < r.units.size(); ++k)
      if (k != sat) inv += 1 / r.alpha[k];
    const double m = need / inv;
    for (size_t k = 0; k < r.units.size(); ++k) {
      if (k == sat) continue;
      EXPECT_NEAR(r.alpha[k] * r.u[k], m, 1e-8) << k;
    }
    EXPECT_LT(r.alpha[sat] * r.u[sat], m);
  }
}

// Theorem 3.4: D_i = β (P*_i − P_set,i) makes the droop steady state inject P_set.
TEST(Dispatch, SetpointDesignReachesTheSetpoint) {
  test::TempDir dir;
  auto study = test::BuildStudy(EconomicScenario(dir, false));
  const Network& net = study->network();
  // Proportional to ratings, carrying the whole load: P_set,i = P̄_i Σ p_load / Σ P̄.
  std::vector<std::pair<size_t, double>> setpoint;
  std::string csv = "bus,P_set\n";
  for (size_t b = 0; b < net.buses.size(); ++b)
    if (net.buses[b].rating > 0) {
      setpoint.emplace_back(b, net.buses[b].rating * net.TotalLoad() / net.TotalRating());
      csv += net.buses[b].id + "," + std::to_string(setpoint.back().second) + "\n";
    }
  const auto read = ReadSetpoint(dir.File("set.csv", csv), net);
  ASSERT_EQ(read.size(), setpoint.size());
  // Tilt two units against each other, keeping the balance.
  setpoint[0].second += 0.01, setpoint[1].second -= 0.01;
  Context context(*study);
  const auto droop = SetpointDroop(context, setpoint);
  const std::string designed = dir.Path("designed.toml");
  WriteScenarioWithDroop(*study, droop, designed, "test");
  auto shaped = test::BuildStudy(designed);
  const SteadyState s = SolveSteadyState(*shaped);
  for (const auto& [b, p_set] : setpoint) EXPECT_NEAR(s.p_e[b], p_set, 1e-9) << net.buses[b].id;
  for (const auto& [b, d] : droop) EXPECT_GT(d, 0);
  ExpectSumOfDroopKept(*study, droop);
}

TEST(Dispatch, BadRequestsAreRefusedWithTheReason) {
  test::TempDir dir;
  auto study = [&](const std::string& extra, const std::string& p_star_load = "-p_load") {
    return test::BuildStudy(dir.File(
        "s.toml", "format = \"kron-scenario/1\"\nname = \"bad\"\nnetwork = \"" + test::Ieee37() +
                      "\"\n[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\n"
                      "rating = \"rating\"\nD = \"rating / 3.7699111843\"\n"
                      "P_star = \"0.6 * rating\"\n[[node]]\nmodel = \"kron.load.constant_power\"\n"
                      "select = \"rest\"\nP_star = \"" + p_star_load + "\"\n" + extra));
  };
  test::ExpectError([&] { SolveDispatch(study("")->initial(), false); }, {"no [dispatch] block"});
  test::ExpectError(
      [&] { SolveDispatch(study(DispatchBlock("\"rating - 0.2\""))->initial(), false); },
      {"s.toml:", "bus DG712", "alpha = 0 ", "must be finite and > 0"});
  test::ExpectError([&] { SolveDispatch(study(DispatchBlock("{ DG799 = 1.0 }"))->initial(), false); },
                    {"has no value for bus 'DG701'"});
  test::ExpectError([&] { SolveDispatch(study(DispatchBlock("{ DG799 = 1.0, X1 = 2 }"))->initial(), false); },
                    {"names bus 'X1'"});
  test::ExpectError(
      [&] { SolveDispatch(study("[dispatch]\nselect = [\"701\"]\nalpha = 1.0\n")->initial(), false); },
      {"bus 701 has no droop unit", "kron.load.constant_power"});
  test::ExpectError(
      [&] {
        SolveDispatch(study("[[node]]\nmodel = \"kron.inverter.droop\"\nselect = [\"702\"]\n"
                             "D = 0.05\nP_star = 0.0\n[dispatch]\nselect = [\"702\", \"DG799\"]\nalpha = 1.0\n")->initial(),
                      false);
      },
      {"bus 702 has rating 0", "generation_limits = false"});
  test::ExpectError([&] { SolveDispatch(study(DispatchBlock(), "-2 * p_load")->initial(), false); },
                    {"dispatch is infeasible", "must supply 4.914", "outside [0, 3.8]"});
  test::ExpectError([&] { SolveDispatch(study(DispatchBlock(kAlpha, "gamma = 0.001\n"))->initial(), true); },
                    {"AC dispatch (9) is infeasible", "γ = 0.001"});
  test::ExpectError([&] { study(DispatchBlock(kAlpha, "gamma = 1.6\n")); },
                    {"s.toml:", "'gamma'", "(0, π/2)"});
  test::ExpectError([&] { study(DispatchBlock(kAlpha, "beta = 1\n")); },
                    {"unknown key 'beta' in [dispatch]"});
  auto ok = study(DispatchBlock());
  Context ok_context(*ok);
  const Network& net = ok->network();
    std::vector<std::pair<size_t, double>> set;
  for (size_t b = 0; b < net.buses.size(); ++b)
    if (net.buses[b].rating > 0) set.emplace_back(b, net.buses[b].rating * 0.6466);
  test::ExpectError([&] { SetpointDroop(ok_context, set); }, {"breaks the power balance", "mismatch"});
  for (auto& [b, p] : set) p = net.buses[b].rating * net.TotalLoad() / net.TotalRating();
  auto indefinite = set;
  indefinite[0].second -= 0.4, indefinite[1].second += 0.4;  // DG799 now above its P*
  // A negative D_i is reported unstable, with the positive eigenvalue of −D⁻¹ L_red.
  try {
    SetpointDroop(ok_context, indefinite);
    ADD_FAILURE() << "a sign-indefinite setpoint was accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const char* part : {"sign-indefinite", "bus DG799", ": unstable", "Theorem 3.4"})
      EXPECT_NE(msg.find(part), std::string::npos) << part << "\n" << msg;
    const size_t at = msg.find("setpoint is ", msg.find("eigenvalue"));
    ASSERT_NE(at, std::string::npos) << msg;
    EXPECT_GT(std::stod(msg.substr(at + 12)), 1e-6) << msg;
  }
  // On a feeder with 10× the reactances (Γ = 0.67 under droop), nearly all of the extra
  // load from DG730, whose line then carries 1.8× its droop flow: one sign, but not
  // γ-feasible.
  auto weak = study(DispatchBlock() + "[lines]\nx = \"10 * x\"\n");
  Context weak_context(*weak);
  EXPECT_LT(SteadySolver(weak_context).Check().gamma, 0.7);
  auto far = set;
  double v = 0;
  const size_t dg730 = net.BusIndex("DG730", "");
  for (auto& [b, p] : far) {
    weak->NodeParam(b, "P_star", &v);
    p = v + 1e-4;
    if (b == dg730) p += net.TotalLoad() - net.TotalRating() * 0.6 - 1e-4 * far.size();
  }
  test::ExpectError([&] { SetpointDroop(weak_context, far); }, {"not feasible", "Γ = ", "730–DG730"});
  auto missing = set;
  missing.pop_back();
  test::ExpectError([&] { SetpointDroop(ok_context, missing); }, {"has droop", "but no setpoint"});
  test::ExpectError([&] { ReadSetpoint(dir.File("bad.csv", "bus,P_set\nDG799,abc\n"), net); },
                    {"bad.csv:2", "not a finite number"});
  test::ExpectError([&] { ReadSetpoint(dir.File("bad.csv", "bus,P_set\nNOPE,0.1\n"), net); },
                    {"bad.csv:2", "NOPE"});
}

// kron.tertiary.economic: D_i = β/α_i set when the study is built, and after a cost change
// at the next discrete step only; the run ends at the dispatch optimum of the new costs.
TEST(Tertiary, SetsDroopFromCostsAndRedispatchesDuringARun) {
  const std::string scenario =
      std::string(KRON_TEST_SOURCE_DIR) + "/networks/ieee37/economic.toml";
  auto study = test::BuildStudy(scenario);
  const Network& net = study->network();
  const size_t dg799 = net.BusIndex("DG799", "");
  double alpha = 0, beta = 0, d = 0;
  for (const auto& [b, a] : DispatchCosts(study->initial())) {
    ASSERT_TRUE(study->NodeParam(b, "alpha", &alpha, "tertiary"));
    ASSERT_TRUE(study->NodeParam(b, "beta", &beta, "tertiary"));
    EXPECT_EQ(alpha, a);  // the [dispatch] costs are the supervisors' costs
    ASSERT_TRUE(study->NodeParam(b, "D", &d));
    EXPECT_DOUBLE_EQ(d, beta / alpha);
    ASSERT_TRUE(study->NodeParam(b, "D", &d, "comm"));
    EXPECT_DOUBLE_EQ(d, beta / alpha);
  }
  // At t = 0 the DAPI steady state is the dispatch optimum (ω = 0).
  const SteadyState s0 = SolveSteadyState(*study);
  const DispatchResult opt0 = SolveDispatch(study->initial(), true);
  for (size_t b : opt0.units) EXPECT_NEAR(s0.p_e[b], opt0.p_e[b], 1e-9);

  // Stopped at 6.8 s, after the cost change at 6.5 s but before the step at 7 s: D of
  // DG799 is still the old one.
  {
    auto early = test::BuildStudy(scenario);
    Scenario sc = early->scenario();
    sc.solver.t_end = 6.8;
    auto part = Study::Build(sc, test::Plugins());
    Context part_run(*part);
    ASSERT_TRUE(Simulate(*part, part_run).ok);
    part_run.NodeParam(dg799, "alpha", &alpha, "tertiary");
    part_run.NodeParam(dg799, "D", &d);
    EXPECT_DOUBLE_EQ(alpha, 4.0);
    EXPECT_DOUBLE_EQ(d, beta / 1.0);
  }
  Scenario sc = study->scenario();
  sc.solver.t_end = 30.0, sc.solver.rtol = 1e-10, sc.solver.atol = 1e-12;
  auto run_study = Study::Build(sc, test::Plugins());
  Context run(*run_study);
  const SimulationResult r = Simulate(*run_study, run);
  ASSERT_TRUE(r.ok) << r.error;
  run.NodeParam(dg799, "D", &d);
  EXPECT_DOUBLE_EQ(d, beta / 4.0);
  // The closed form with the new cost and the stepped loads: λ = Σ P* / Σ 1/α.
  double total = 0, inv = 0, v = 0;
  for (size_t b = 0; b < net.buses.size(); ++b)
    if (run.NodeParam(b, "P_star", &v)) total += v;
  const auto costs = DispatchCosts(run);  // [dispatch] still has the old cost of DG799
  for (const auto& [b, a] : costs) inv += 1 / (b == dg799 ? 4 * a : a);
  const double lambda = total / inv;
  for (const auto& [b, a0] : costs) {
    const double a = b == dg799 ? 4 * a0 : a0;
    run.NodeParam(b, "P_star", &v);
    EXPECT_NEAR(r.p_e[b], v - lambda / a, 1e-8) << net.buses[b].id;
    // The supervisors' marginal costs α_i u_i − β ω_i: equal, at −λ.
    EXPECT_NEAR(r.y[run.VariableIndex(b, "lambda", "tertiary", "test")], -lambda, 1e-8);
  }
  // A supervisor where nothing has a droop coefficient is refused.
  test::TempDir dir;
  test::ExpectError(
      [&] {
        test::BuildStudy(test::DroopScenario(
            dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
            "[[node]]\nlayer = \"tertiary\"\nmodel = \"kron.tertiary.economic\"\n"
            "select = [\"701\"]\nalpha = 1.0\nbeta = 0.1\n"));
      },
      {"bus 701", "kron.tertiary.economic", "sets the droop (role), which no other node"});
}

}  // namespace
}  // namespace kron
