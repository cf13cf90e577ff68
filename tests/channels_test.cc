// Sampled, delayed and lossy communication links (engine/src/assembly/channel.h).
//  - Sampling with a zero-order hold converges to the continuous link as the period goes
//    to 0, at first order (the held value lags by T/2 on average): 4.7e-3, 4.6e-4 and
//    4.6e-5 rad/s at T = 10, 1 and 0.1 ms on two inverters through a load step. (Not
//    1e-8 at 0.1 ms, as the issue hoped: a hold lags by T/2, so during a transient the
//    error is of the order of T times the rates of change.)
//  - DAPI's steady state (ω = 0, p_i/D_i equal: Theorem 4.3) does not depend on the
//    links' sampling, delay or losses once the run settles: IEEE 37 with T = 20 ms,
//    τ = 50 ms and 10 % loss.
//  - Two equal inverters under DAPI over one link delayed by τ. Compared time-stamped
//    (own_value = "sent", both ends use values of t − τ) the difference mode has the
//    characteristic P(s) + Q(s) e^{−sτ} = 0 with P(s) = k D² s² + (2 k D a + D²) s and
//    Q(s) = 2 w (D s + 2 a) (a: the line's slope): one crossing frequency Ω*, hence a
//    delay limit τ* with e^{−iΩ*τ*} = −P(iΩ*)/Q(iΩ*) in closed form (docs/models.md):
//    stable at 0.9 τ* and 0.98 τ*, unstable at 1.02 τ* and 1.1 τ*. Compared live (each end its own value now, the default)
//    |P(iΩ)| > |Q(iΩ)| at every Ω: stable at any delay, here 3 τ*.
//  - Loss 1 on a link is the link failed; the losses follow their seed bit for bit, and a
//    Gilbert channel loses the fraction and the bursts it is given.
#include <cmath>
#include <complex>

#include "assembly/channel.h"
#include "kron/engine/simulation.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

// Two inverter buses A and B (P̄ = 1, D = 0.1, P* = 0.5, each with a 0.5 pu load), one
// line of x = 0.01; or three in a path A–B–C. DAPI with k = 0.2 over `layer`.
std::unique_ptr<Study> Inverters(const TempDir& dir, int n, const std::string& layer,
                                 const std::string& extra) {
  std::string buses, lines;
  const char* ids[] = {"A", "B", "C"};
  for (int i = 0; i < n; ++i) {
    buses += std::string(i ? ", " : "") + "{\"id\": \"" + ids[i] +
             "\", \"p_load\": 0.5, \"rating\": 1.0}";
    if (i) lines += std::string(i > 1 ? ", " : "") + "{\"from\": \"" + ids[i - 1] + "\", \"to\": \"" +
                    ids[i] + "\", \"x\": 0.01}";
  }
  dir.File("net.json", "{\"format\": \"kron-network/1\", \"buses\": [" + buses +
                           "], \"lines\": [" + lines + "]}");
  return test::BuildStudy(dir.File(
      "s.toml",
      "format = \"kron-scenario/1\"\nnetwork = \"net.json\"\n"
      "[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\nrating = 1.0\nD = 0.1\n"
      "P_star = 0.5\n"
      "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = \"loaded\"\nP_star = \"-p_load\"\n"
      "[[layer]]\nname = \"comm\"\nmodel = \"kron.link.consensus\"\n" +
          layer +
          "[[node]]\nlayer = \"comm\"\nmodel = \"kron.secondary.dapi\"\nselect = \"sources\"\n"
          "k = 0.2\nD = 0.1\n"
          "[[event]]\nt = 0.5\nselect = [\"A\"]\nparam = \"P_star\"\nmodel = "
          "\"kron.load.constant_power\"\nscale = 1.2\n" +
          extra));
}

std::vector<double> Omega(const Study& study, const std::string& bus) {
  test::Rows rows;
  const SimulationResult r = Simulate(study, {&rows});
  EXPECT_TRUE(r.ok) << r.error;
  std::vector<double> out;
  for (size_t i = 0; i < rows.rows.size(); ++i) out.push_back(rows.At(i, "omega:" + bus));
  return out;
}

TEST(Channels, SamplingConvergesToTheContinuousLinkAtFirstOrder) {
  TempDir dir;
  const std::string solver =
      "[solver]\nt_end = 1.5\nrtol = 1e-10\natol = 1e-12\n[record]\ninterval = 0.01\n";
  const std::vector<double> ideal =
      Omega(*Inverters(dir, 2, "select = \"sources\"\ngraph = \"path\"\nw = 0.1\n", solver), "A");
  std::vector<double> error;
  for (double period : {1e-2, 1e-3, 1e-4}) {
    const auto sampled = Omega(*Inverters(dir, 2,
                                          "select = \"sources\"\ngraph = \"path\"\nw = 0.1\n"
                                          "period = " + std::to_string(period) + "\n",
                                          solver),
                               "A");
    ASSERT_EQ(sampled.size(), ideal.size());
    double e = 0;
    for (size_t i = 0; i < ideal.size(); ++i) e = std::max(e, std::abs(sampled[i] - ideal[i]));
    error.push_back(e);
  }
  // e(T) ≈ C T: a tenth of the period, a tenth of the error (within a factor of 2).
  for (size_t i = 0; i + 1 < error.size(); ++i) {
    EXPECT_GT(error[i] / error[i + 1], 5.0) << "period " << i;
    EXPECT_LT(error[i] / error[i + 1], 20.0) << "period " << i;
  }
  EXPECT_GT(error.back(), 0.0);
  EXPECT_LT(error.back(), 1e-4 * error.front() / 1e-2 * 2);
}

// w = 0.5 rather than the case study's 5: sampled every 20 ms a consensus 70 times faster
// than the sampling rings at half the sampling rate, barely damped (docs/models.md), and
// does not settle within a test's horizon; a stable design's steady state is the theory's.
TEST(Channels, DapiSteadyStateDoesNotDependOnTheLinks) {
  TempDir dir;
  auto study = [&](const std::string& channel) {
    return test::BuildStudy(test::DroopScenario(
        dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
        "[[layer]]\nname = \"comm\"\nselect = \"sources\"\ngraph = \"ring\"\nmodel = "
        "\"kron.link.consensus\"\nw = 0.5\n" +
            channel +
            "[[node]]\nlayer = \"comm\"\nmodel = \"kron.secondary.dapi\"\nselect = \"sources\"\n"
            "k = 0.2\nD = \"rating / 3.7699111843\"\n"
            "[[event]]\nt = 1.0\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"
            "[solver]\nt_end = 30.0\nrtol = 1e-8\natol = 1e-10\n"));
  };
  auto lossy = study("period = 0.02\ndelay = 0.05\nloss = 0.1\nseed = 7\n");
  const SimulationResult r = Simulate(*lossy, {});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_GT(r.stats.channel_updates, 1000);
  const SimulationResult ideal = Simulate(*study(""), {});
  ASSERT_TRUE(ideal.ok) << ideal.error;
  const Network& net = lossy->network();
  double ratio = -1, spread = 0;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    EXPECT_NEAR(r.omega[b], 0.0, 1e-9) << net.buses[b].id;
    EXPECT_NEAR(r.p_e[b], ideal.p_e[b], 1e-7) << net.buses[b].id;
    if (!(net.buses[b].rating > 0)) continue;
    const double q = r.p_e[b] / net.buses[b].rating;
    if (ratio < 0) ratio = q;
    spread = std::max(spread, std::abs(q - ratio));
  }
  EXPECT_LT(spread, 1e-7);
}

// The delay limit of the time-stamped two-inverter DAPI, from its characteristic.
double DelayLimit(double k, double D, double w, double a) {
  const double b = std::pow(2 * k * D * a + D * D, 2) - 4 * w * w * D * D;
  const double c4 = k * k * std::pow(D, 4);
  const double x = (-b + std::sqrt(b * b + 64 * c4 * w * w * a * a)) / (2 * c4);  // Ω²
  const double omega = std::sqrt(x);
  const std::complex<double> s(0, omega);
  const std::complex<double> p = k * D * D * s * s + (2 * k * D * a + D * D) * s;
  const std::complex<double> q = 2 * w * (D * s + 2 * a);
  EXPECT_NEAR(std::abs(p), std::abs(q), 1e-9 * std::abs(q));
  // e^{−iΩτ} = −P/Q: the smallest τ > 0.
  double phase = -std::arg(-p / q);
  if (phase <= 0) phase += 2 * M_PI;
  return phase / omega;
}

double Amplitude(const std::vector<double>& a, const std::vector<double>& b, size_t from,
                 size_t to) {
  double m = 0;
  for (size_t i = from; i < to && i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

TEST(Channels, TwoInvertersLoseStabilityAtTheClosedFormDelay) {
  TempDir dir;
  const double tau = DelayLimit(0.2, 0.1, 0.1, 100.0);  // a = 1/x (the flow is ~0.05 pu)
  EXPECT_NEAR(tau, M_PI / (2 * 10.0), 0.01);             // stiff line: π / (2 · 2w/(kD))
  auto run = [&](double delay, const std::string& own) {
    auto s = Inverters(dir, 2,
                       "select = \"sources\"\ngraph = \"path\"\nw = 0.1\ndelay = " +
                           std::to_string(delay) + "\nown_value = \"" + own + "\"\n",
                       "[solver]\nt_end = 30\nrtol = 1e-8\natol = 1e-10\n[record]\ninterval = "
                       "0.01\n");
    test::Rows rows;
    EXPECT_TRUE(Simulate(*s, {&rows}).ok);
    std::vector<double> a, b;
    for (size_t i = 0; i < rows.rows.size(); ++i)
      a.push_back(rows.At(i, "omega:A")), b.push_back(rows.At(i, "omega:B"));
    // The difference mode's swing in 5–10 s against 25–30 s.
    return Amplitude(a, b, 2500, 3000) / Amplitude(a, b, 500, 1000);
  };
  EXPECT_LT(run(0.9 * tau, "sent"), 0.5);
  EXPECT_GT(run(1.1 * tau, "sent"), 2.0);
  // ... and to 2 % (decay 0.15, growth 5.8 over 20 s here).
  EXPECT_LT(run(0.98 * tau, "sent"), 0.5);
  EXPECT_GT(run(1.02 * tau, "sent"), 2.0);
  EXPECT_LT(run(3.0 * tau, "live"), 0.5);
}

TEST(Channels, TotalLossIsTheLinkFailed) {
  TempDir dir;
  dir.File("lossy.csv", "from,to,loss\nA,B,0\nB,C,0\nA,C,1\n");
  dir.File("two.csv", "from,to\nA,B\nB,C\n");
  dir.File("three.csv", "from,to\nA,B\nB,C\nA,C\n");
  const std::string solver =
      "[solver]\nt_end = 3\nrtol = 1e-9\natol = 1e-11\n[record]\ninterval = 0.01\nbuses = "
      "\"sources\"\n";
  auto lossy = Inverters(dir, 3, "graph = \"file\"\nfile = \"lossy.csv\"\nw = 0.1\nperiod = 0.01\n",
                         solver);
  auto two = Inverters(dir, 3, "graph = \"file\"\nfile = \"two.csv\"\nw = 0.1\nperiod = 0.01\n",
                       solver);
  auto all = Inverters(dir, 3, "graph = \"file\"\nfile = \"three.csv\"\nw = 0.1\n", solver);
  test::Rows a, b, c;
  ASSERT_TRUE(Simulate(*lossy, {&a}).ok);
  ASSERT_TRUE(Simulate(*two, {&b}).ok);
  ASSERT_TRUE(Simulate(*all, {&c}).ok);
  double same = 0, other = 0;
  for (size_t i = 0; i < a.rows.size(); ++i)
    for (size_t k = 0; k < a.columns.size(); ++k) {
      same = std::max(same, std::abs(a.rows[i][k] - b.rows[i][k]));
      other = std::max(other, std::abs(a.rows[i][k] - c.rows[i][k]));
    }
  EXPECT_LT(same, 1e-7);  // the integration error at rtol 1e-9 (the patterns differ)
  EXPECT_GT(other, 1e-4);  // with the third link the run differs
}

TEST(Channels, LossesFollowTheirSeed) {
  TempDir dir;
  auto run = [&](int seed) {
    auto s = test::BuildStudy(test::DroopScenario(
        dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
        "[[layer]]\nname = \"comm\"\nselect = \"sources\"\ngraph = \"ring\"\nmodel = "
        "\"kron.link.consensus\"\nw = 0.5\nperiod = 0.02\nloss = 0.3\nburst = 3\nseed = " +
            std::to_string(seed) +
            "\n[[node]]\nlayer = \"comm\"\nmodel = \"kron.secondary.dapi\"\nselect = "
            "\"sources\"\nk = 0.2\nD = \"rating / 3.7699111843\"\n"
            "[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n"
            "[solver]\nt_end = 3\n"));
    test::Rows rows;
    EXPECT_TRUE(Simulate(*s, {&rows}).ok);
    return rows.rows;
  };
  EXPECT_EQ(run(1), run(1));
  EXPECT_NE(run(1), run(2));
}

TEST(Channels, AGilbertChannelLosesItsFractionInItsBursts) {
  LinkChannel c;
  c.period = 0.01, c.loss = 0.2, c.burst = 4, c.seed = 3;
  uint8_t bad = 0;
  long lost = 0, runs = 0;
  bool previous = false;
  const long n = 400000;
  for (long k = 0; k < n; ++k) {
    const bool l = assembly::Channels::Lost(c, 12345, k, &bad);
    lost += l;
    runs += l && !previous;
    previous = l;
  }
  EXPECT_NEAR(double(lost) / double(n), 0.2, 0.005);
  EXPECT_NEAR(double(lost) / double(runs), 4.0, 0.1);
  // Independent losses (no burst): runs of 1 / (1 − loss) on average.
  c.burst = 0;
  lost = runs = 0, previous = false;
  for (long k = 0; k < n; ++k) {
    const bool l = assembly::Channels::Lost(c, 777, k, &bad);
    lost += l, runs += l && !previous, previous = l;
  }
  EXPECT_NEAR(double(lost) / double(n), 0.2, 0.005);
  EXPECT_NEAR(double(lost) / double(runs), 1.25, 0.03);
}

TEST(Channels, BadChannelsAreRefusedWithTheirLine) {
  TempDir dir;
  auto refused = [&](const std::string& layer, std::initializer_list<std::string> parts) {
    test::ExpectError([&] { Inverters(dir, 3, layer, ""); }, parts);
  };
  const std::string head = "select = \"sources\"\ngraph = \"path\"\nw = 0.1\n";
  refused(head + "delay = -0.1\n", {"s.toml:", "'delay' must be from 0 to 1000 s"});
  refused(head + "period = 0\n", {"s.toml:", "'period' must be > 0"});
  refused(head + "period = 0.1\nloss = 1.5\n", {"s.toml:", "'loss' must be a probability"});
  refused(head + "loss = 0.1\n", {"s.toml:", "they need a 'period'"});
  refused(head + "period = 0.1\nloss = 0.9\nburst = 2\n",
          {"link A–B", "losses in bursts of 2", "at most 0.666667"});
  refused(head + "own_value = \"stale\"\n", {"s.toml:", "'own_value' must be"});
  dir.File("bad.csv", "from,to,delay\nA,B,0\nB,C,-2\n");
  refused("graph = \"file\"\nfile = \"bad.csv\"\nw = 0.1\n",
          {"bad.csv: link B–C", "delay must be from 0 to 1000 s"});
}

}  // namespace
}  // namespace kron
