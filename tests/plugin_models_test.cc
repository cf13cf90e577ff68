// The first-party plugins, tested through the C ABI alone (as an outside author's
// plugin would be): declarations, residual at a known equilibrium, Jacobian against
// finite differences, bad parameters refused.
#include <cmath>
#include <complex>

#include "kron/sdk/testkit.h"
#include "test_util.h"

namespace kron {
namespace {

using test::ExpectError;
using test::Plugins;
using test::TempDir;

const kron_model& Model(const std::string& id) { return Plugins().Require(id, "test"); }

kron_layout Layout(const kron_model& m) {
  kron_layout l{};
  l.struct_size = sizeof l;
  char err[128];
  EXPECT_EQ(m.bind(m.model_data, &l, err, sizeof err), 0);
  return l;
}

TEST(DroopInverter, Declarations) {
  const kron_model& m = Model("kron.inverter.droop");
  EXPECT_EQ(m.kind, KRON_MODEL_NODE);
  const kron_layout l = Layout(m);
  ASSERT_EQ(l.n_vars, 1u);
  EXPECT_STREQ(l.vars[0].name, "theta");
  EXPECT_EQ(l.vars[0].kind, KRON_VAR_DIFFERENTIAL);
  EXPECT_TRUE(l.vars[0].flags & KRON_VAR_ANGLE);
  ASSERT_EQ(l.n_inputs, 1u);
  EXPECT_STREQ(l.inputs[0].name, "u");
  EXPECT_EQ(l.inputs[0].unconnected_value, 0.0);
  ASSERT_EQ(l.n_outputs, 1u);
  EXPECT_STREQ(l.outputs[0].name, "omega");
  EXPECT_EQ(l.outputs[0].derivative, 1);
  ASSERT_EQ(l.n_ports, 1u);
  EXPECT_STREQ(l.ports[0].layer, "electrical");
  ASSERT_EQ(l.ports[0].n_quantities, 1u);
  EXPECT_EQ(l.ports[0].quantities[0].flow_coef, 1.0);
  ASSERT_EQ(m.n_params, 3u);
  EXPECT_TRUE(m.params[0].flags & KRON_PARAM_REQUIRED);
  EXPECT_STREQ(m.params[0].unit, "pu*s/rad");
}

TEST(DroopInverter, ResidualVanishesAtEquilibrium) {
  // D θ̇ = P* − P_e + u with D = 0.5, θ̇ = −0.25, P* = 0.75, u = 0.125 → P_e = 1.
  const kron_model& m = Model("kron.inverter.droop");
  const double params[3] = {0.5, 0.75, 1.0}, y = 0.3, yp = -0.25, u = 0.125, p_e = 1.0;
  kron_batch b{sizeof b, 1, params, &y, &yp, &u};
  double r = 99;
  ASSERT_EQ(m.residual(m.model_data, &b, 0.0, &r), 0);
  EXPECT_EQ(r + p_e, 0.0);
  // The sign of each term: more setpoint, input or less injection accelerate.
  const double yp2 = 0.0;
  kron_batch b2{sizeof b2, 1, params, &y, &yp2, &u};
  m.residual(m.model_data, &b2, 0.0, &r);
  EXPECT_DOUBLE_EQ(r, -0.75 - 0.125);
}

TEST(DroopInverter, BatchOfManyInstances) {
  const kron_model& m = Model("kron.inverter.droop");
  std::vector<double> params, y(1000), yp(1000), u(1000), r(1000);
  for (int k = 0; k < 1000; ++k) {
    params.insert(params.end(), {1.0 + k, 0.01 * k, 0.0});
    yp[k] = 0.5;
    u[k] = -0.001 * k;
  }
  kron_batch b{sizeof b, 1000, params.data(), y.data(), yp.data(), u.data()};
  ASSERT_EQ(m.residual(m.model_data, &b, 0.0, r.data()), 0);
  for (int k = 0; k < 1000; ++k) EXPECT_DOUBLE_EQ(r[k], (1.0 + k) * 0.5 - 0.01 * k + 0.001 * k);
}

TEST(ConstantPowerLoad, DeclarationsAndEquilibrium) {
  const kron_model& m = Model("kron.load.constant_power");
  const kron_layout l = Layout(m);
  ASSERT_EQ(l.n_vars, 1u);
  EXPECT_EQ(l.vars[0].kind, KRON_VAR_ALGEBRAIC);
  EXPECT_TRUE(l.vars[0].flags & KRON_VAR_ANGLE);
  EXPECT_EQ(l.n_inputs, 0u);
  // 0 = P* − P_e: a load of 0.5 pu (P* = −0.5) balances an injection of −0.5 pu.
  const double p = -0.5, y = 0.1, yp = 7.0, p_e = -0.5;
  kron_batch b{sizeof b, 1, &p, &y, &yp, nullptr};
  double r = 99;
  ASSERT_EQ(m.residual(m.model_data, &b, 0.0, &r), 0);
  EXPECT_EQ(r + p_e, 0.0);
}

TEST(InductiveLine, DeclarationsAndFlows) {
  const kron_model& m = Model("kron.line.inductive");
  EXPECT_EQ(m.kind, KRON_MODEL_EDGE);
  const kron_layout l = Layout(m);
  EXPECT_EQ(l.n_vars, 0u);
  ASSERT_EQ(l.n_ports, 1u);
  ASSERT_EQ(l.ports[0].n_quantities, 1u);
  EXPECT_STREQ(l.ports[0].quantities[0].potential, "theta");
  // a = E_i E_j / x = 1.1 · 0.9 / 0.5; θ_i − θ_j = π/6 → P_ij = a / 2, P_ji = −P_ij.
  const double params[3] = {0.5, 1.1, 0.9}, pot[2] = {0.2 + M_PI / 6, 0.2};
  kron_batch b{sizeof b, 1, params, pot, nullptr, nullptr};
  double flows[2];
  ASSERT_EQ(m.residual(m.model_data, &b, 0.0, flows), 0);
  EXPECT_NEAR(flows[0], 1.1 * 0.9 / 0.5 / 2, 1e-15);
  EXPECT_EQ(flows[1], -flows[0]);
  double d[4];
  ASSERT_EQ(m.jacobian(m.model_data, &b, 0.0, d, nullptr, nullptr), 0);
  const double a_cos = 1.1 * 0.9 / 0.5 * std::cos(M_PI / 6);
  EXPECT_NEAR(d[0], a_cos, 1e-15);
  EXPECT_NEAR(d[1], -a_cos, 1e-15);
  EXPECT_NEAR(d[2], -a_cos, 1e-15);
  EXPECT_NEAR(d[3], a_cos, 1e-15);
}

// Integral control at its leaky equilibrium: ω = ε p, ṗ = 0, u = −p (eq. 21).
// The output u of a model: its variable, and the gain (constant × parameter) applied.
void ExpectOutput(const kron_model& m, const char* name, int var, double gain, int gain_param) {
  kron_layout layout{};
  layout.struct_size = sizeof layout;
  char err[256];
  ASSERT_EQ(m.bind(m.model_data, &layout, err, sizeof err), 0);
  ASSERT_EQ(layout.n_outputs, 1u);
  EXPECT_STREQ(layout.outputs[0].name, name);
  EXPECT_EQ(layout.outputs[0].var, var);
  EXPECT_EQ(layout.outputs[0].gain, gain);
  EXPECT_EQ(layout.outputs[0].gain_param, gain_param);
}

TEST(IntegralControl, ResidualVanishesAtEquilibrium) {
  const kron_model& m = Model("kron.secondary.integral");
  const double params[2] = {0.5, 0.2}, y = 0.3, yp = 0, omega = 0.2 * 0.3;
  kron_batch b{sizeof b, 1, params, &y, &yp, &omega};
  double r = 99;
  ASSERT_EQ(m.residual(m.model_data, &b, 0.0, &r), 0);
  EXPECT_NEAR(r, 0.0, 1e-16);
  // A positive frequency error drives p up: k ṗ = ω − ε p.
  const double yp2 = 0.1;
  kron_batch b2{sizeof b2, 1, params, &y, &yp2, &omega};
  m.residual(m.model_data, &b2, 0.0, &r);
  EXPECT_NEAR(r, 0.5 * 0.1, 1e-16);
  ExpectOutput(m, "u", 0, -1.0, -1);  // u = −p
}

// DAPI at consensus: z the same at both ends of a link (no flow), ω = 0, ż = 0, u = −D z.
TEST(Dapi, ResidualVanishesAtEquilibrium) {
  const kron_model& m = Model("kron.secondary.dapi");
  const kron_model& link = Model("kron.link.consensus");
  const double params[2] = {1.5, 0.05}, y = 0.4, yp = 0, omega = 0;
  kron_batch b{sizeof b, 1, params, &y, &yp, &omega};
  double r = 99;
  ASSERT_EQ(m.residual(m.model_data, &b, 0.0, &r), 0);
  EXPECT_EQ(r, 0.0);
  ExpectOutput(m, "u", 0, -1.0, 1);  // u = −D z, D being parameter 1
  const double w = 2.0, pots[2] = {0.4, 0.4};
  double flows[2] = {99, 99};
  kron_batch bl{sizeof bl, 1, &w, pots, nullptr, nullptr};
  ASSERT_EQ(link.residual(link.model_data, &bl, 0.0, flows), 0);
  EXPECT_EQ(flows[0], 0.0);
  EXPECT_EQ(flows[1], 0.0);
  // Off consensus the link pulls the larger z down (its flow enters F_z with +1).
  const double apart[2] = {0.5, 0.4};
  kron_batch b2{sizeof b2, 1, &w, apart, nullptr, nullptr};
  link.residual(link.model_data, &b2, 0.0, flows);
  EXPECT_NEAR(flows[0], w * 0.1, 1e-15);
  EXPECT_NEAR(flows[1], -w * 0.1, 1e-15);
}

// The tertiary supervisor: λ = α u − β ω (zero residual at that value), and its discrete
// step writes D = β / α into its one target.
TEST(EconomicTertiary, MarginalCostAndDiscreteStep) {
  const kron_model& m = Model("kron.tertiary.economic");
  const double params[3] = {2.0, 0.3, 1.0}, in[2] = {0.05, -0.1};  // alpha, beta, period; u, ω
  const double lambda = 2.0 * 0.05 - 0.3 * -0.1, yp = 0;
  kron_batch b{sizeof b, 1, params, &lambda, &yp, in};
  double r = 99;
  ASSERT_EQ(m.residual(m.model_data, &b, 0.0, &r), 0);
  EXPECT_NEAR(r, 0.0, 1e-16);
  const BoundModel bound(m, "test");
  const kron_layout& l = bound.layout();
  ASSERT_NE(l.event, nullptr);
  ASSERT_EQ(l.n_targets, 1u);
  EXPECT_EQ(l.targets[0].role, KRON_ROLE_DROOP);  // the droop, whatever the unit calls it
  EXPECT_STREQ(m.params[l.period_param].name, "period");
  double target = 99;
  char err[64] = {0};
  ASSERT_EQ(l.event(m.model_data, &b, 0.0, &target, err, sizeof err), 0);
  EXPECT_DOUBLE_EQ(target, 0.3 / 2.0);
}

TEST(EconomicTertiary, BadParametersAreRefusedNamingTheBus) {
  TempDir dir;
  auto build = [&](const std::string& params) {
    return test::BuildStudy(test::DroopScenario(
        dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
        "[[node]]\nlayer = \"tertiary\"\nmodel = \"kron.tertiary.economic\"\nselect = "
        "\"sources\"\n" + params));
  };
  ExpectError([&] { build("alpha = 0.0\nbeta = 0.1\n"); },
              {"bus DG799 (kron.tertiary.economic)", "parameter alpha = 0", "must be > 0"});
  ExpectError([&] { build("alpha = 1.0\nbeta = -0.1\n"); },
              {"kron.tertiary.economic", "parameter beta = -0.1", "must be > 0"});
  ExpectError([&] { build("alpha = 1.0\nbeta = 0.1\nperiod = -1.0\n"); },
              {"kron.tertiary.economic", "parameter period = -1"});
  ExpectError([&] { build("beta = 0.1\n"); }, {"kron.tertiary.economic needs parameter 'alpha'"});
  ExpectError([&] { build("alpha = 1.0\nbeta = 0.1\nperiod = \"rating\"\n"); },
              {"kron.tertiary.economic", "every instance of a supervisor must have the same "
                                         "period 'period'"});
  ExpectError([&] { build("alpha = {}\nbeta = 0.1\n"); },
              {"scenario.toml:", "parameter 'alpha' has an empty table of bus values"});
}

TEST(SecondaryControl, BadParametersAreRefusedNamingTheBus) {
  TempDir dir;
  auto layer = [&](const std::string& link_w, const std::string& k, const std::string& D) {
    return test::DroopScenario(
        dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
        "[[layer]]\nname = \"comm\"\nselect = \"sources\"\ngraph = \"ring\"\n"
        "model = \"kron.link.consensus\"\nw = " +
            link_w +
            "\n"
            "[[node]]\nlayer = \"comm\"\nmodel = \"kron.secondary.dapi\"\nselect = \"sources\"\n"
            "k = " +
            k + "\nD = " + D + "\n");
  };
  ExpectError([&] { test::BuildStudy(layer("1.0", "0.0", "0.05")); },
              {"bus DG799 (kron.secondary.dapi)", "parameter k = 0", "must be > 0"});
  ExpectError([&] { test::BuildStudy(layer("1.0", "1.0", "-0.05")); },
              {"kron.secondary.dapi", "parameter D = -0.05", "must be > 0"});
  ExpectError(
      [&] { test::BuildStudy(layer("-1.0", "1.0", "0.05")); },
      {"scenario.toml:14: link DG", "(kron.link.consensus)", "parameter w = -1", "must be >= 0"});
  ExpectError([&] { test::BuildStudy(layer("1.0", "\"0 / 0\"", "0.05")); },
              {"kron.secondary.dapi", "not a finite number"});
  ExpectError(
      [&] {
        test::BuildStudy(test::DroopScenario(
            dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
            "[[node]]\nlayer = \"control\"\nmodel = \"kron.secondary.integral\"\n"
            "select = \"sources\"\nk = 1.0\nepsilon = -0.1\n"));
      },
      {"kron.secondary.integral", "parameter epsilon = -0.1", "must be >= 0"});
}

// DAPI on a bus without an inverter: nothing takes its output u.
TEST(Dapi, ControllerOnABusWithoutAnInverterIsRefused) {
  TempDir dir;
  ExpectError(
      [&] {
        test::BuildStudy(test::DroopScenario(
            dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
            "[[layer]]\nname = \"comm\"\nselect = [\"DG799\", \"702\"]\ngraph = \"path\"\n"
            "model = \"kron.link.consensus\"\n"
            "[[node]]\nlayer = \"comm\"\nmodel = \"kron.secondary.dapi\"\n"
            "select = [\"DG799\", \"702\"]\nk = 1.0\nD = 0.05\n"));
      },
      {"bus 702", "output 'u' of kron.secondary.dapi", "reaches nothing"});
}

// Device models at a synchronized state ω, with network injection P_e and input u: the
// swing row of the machine, the lag inverter's rows and the frequency-dependent load's
// row vanish where the droop row D ω = P* − P_e + u does.
TEST(Devices, ResidualsVanishAtTheDroopEquilibrium) {
  const double D = 0.4, P = 0.7, u = 0.05, p_e = 0.9, w = (P - p_e + u) / D;
  {
    const kron_model& m = Model("kron.machine.sync2");
    const double params[4] = {0.3, D, P, 0.0}, y[2] = {1.2, w}, yp[2] = {w, 0.0};
    kron_batch b{sizeof b, 1, params, y, yp, &u};
    double r[2] = {99, 99};
    ASSERT_EQ(m.residual(m.model_data, &b, 0.0, r), 0);
    EXPECT_NEAR(r[0], 0.0, 1e-15);
    EXPECT_NEAR(r[1] + p_e, 0.0, 1e-15);  // the engine adds +P_e to the swing row
  }
  {
    const kron_model& m = Model("kron.inverter.droop_lag");
    const double params[4] = {D, 0.05, P, 0.0}, y[2] = {1.2, p_e}, yp[2] = {w, 0.0};
    kron_batch b{sizeof b, 1, params, y, yp, &u};
    double r[2] = {99, 99};
    ASSERT_EQ(m.residual(m.model_data, &b, 0.0, r), 0);
    EXPECT_NEAR(r[0], 0.0, 1e-15);
    EXPECT_NEAR(r[1] - p_e, 0.0, 1e-15);  // the engine adds −P_e to the filter row
  }
  {
    const kron_model& m = Model("kron.load.frequency_dependent");
    const double params[2] = {D, P}, y = 1.2, yp = (P - p_e) / D, none = 0.0;
    kron_batch b{sizeof b, 1, params, &y, &yp, &none};
    double r = 99;
    ASSERT_EQ(m.residual(m.model_data, &b, 0.0, &r), 0);
    EXPECT_NEAR(r + p_e, 0.0, 1e-15);
  }
}

// kron.line.ac: at r = 0, E = 1 the inductive flow and Q_ij = (1 − cos θ_ij)/x; with
// resistance, P_ij + P_ji is the loss r |I|² and Q_ij + Q_ji is x |I|².
TEST(AcLine, FlowsConserveComplexPower) {
  const kron_model& m = Model("kron.line.ac");
  double flows[4];
  {
    const double params[2] = {0.0, 0.5}, pots[4] = {0.3, 1.0, 0.1, 1.0};
    kron_batch b{sizeof b, 1, params, pots, nullptr, nullptr};
    ASSERT_EQ(m.residual(m.model_data, &b, 0.0, flows), 0);
    EXPECT_NEAR(flows[0], std::sin(0.2) / 0.5, 1e-15);
    EXPECT_NEAR(flows[1], (1 - std::cos(0.2)) / 0.5, 1e-15);
    EXPECT_NEAR(flows[2], -flows[0], 1e-15);
  }
  const double r = 0.2, x = 0.4, pots[4] = {0.25, 1.03, -0.05, 0.97};
  const double params[2] = {r, x};
  kron_batch b{sizeof b, 1, params, pots, nullptr, nullptr};
  ASSERT_EQ(m.residual(m.model_data, &b, 0.0, flows), 0);
  const std::complex<double> vi = std::polar(pots[1], pots[0]), vj = std::polar(pots[3], pots[2]);
  const double i2 = std::norm((vi - vj) / std::complex<double>(r, x));
  EXPECT_NEAR(flows[0] + flows[2], r * i2, 1e-14);
  EXPECT_NEAR(flows[1] + flows[3], x * i2, 1e-14);
}

class JacobianCheck : public ::testing::TestWithParam<const char*> {};

TEST_P(JacobianCheck, MatchesCentralFiniteDifferences) {
  testkit::JacobianCheckOptions opt;
  opt.points = 50;
  const testkit::JacobianCheckReport r = testkit::CheckJacobian(Model(GetParam()), opt);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.ok) << r.where << " error " << r.worst_error;
  EXPECT_LT(r.worst_error, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(
    FirstParty, JacobianCheck,
    ::testing::Values("kron.inverter.droop", "kron.load.constant_power", "kron.line.inductive",
                      "kron.secondary.integral", "kron.secondary.dapi", "kron.link.consensus",
                      "kron.secondary.capi", "kron.secondary.capi_hub", "kron.link.capi",
                      "kron.machine.sync2", "kron.inverter.droop_lag",
                      "kron.load.frequency_dependent", "kron.line.uniform_rx", "kron.line.ac",
                      "kron.inverter.droop_qv", "kron.load.pq", "kron.tertiary.economic"));

TEST(InductiveLine, NonPositiveVoltageRefusedNamingTheLine) {
  TempDir dir;
  const std::string net =
      dir.File("n.json",
               "{\"format\": \"kron-network/1\", \"buses\": ["
               "{\"id\": \"g\", \"rating\": 1}, {\"id\": \"l\", \"p_load\": 0.1, \"E\": 0}],"
               "\"lines\": [{\"from\": \"g\", \"to\": \"l\", \"x\": 0.1}]}");
  ExpectError([&] { test::BuildStudy(test::DroopScenario(dir, net)); },
              {"n.json", "line g–l", "parameter E_to = 0", "must be > 0"});
}

}  // namespace
}  // namespace kron
