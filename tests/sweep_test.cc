// kron sweep against closed forms: the loading level and a droop scale move the
// synchronous frequency to ω = ΣP*/ΣD in every case; an N-1 outage under DAPI drops the
// D-weighted frequency to −P_e,k/Σ_{i≠k}D_i, which decays as e^{−t/k} (Σ_i k ṗ_i =
// Σ_i D_i θ̇_i); placements move ω with the units' setpoints; the metrics of a known
// trajectory; seeded draws reproducible alone and in threads; refusals naming the line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "kron/engine/steady_state.h"
#include "kron/engine/sweep.h"
#include "sweep/sweep_metrics.h"
#include "sweep/sweep_spec.h"
#include "test_util.h"

namespace kron {
namespace {

const std::string kSource = KRON_TEST_SOURCE_DIR;
const std::string kNetwork = kSource + "/networks/ieee37/ieee37.json";
constexpr double kTwoPi = 2 * M_PI;
constexpr double kDroop = 3.7699111843;  // D_i = rating / 3.77 in the IEEE 37 studies

// Primary droop on IEEE 37 without events, from the steady state: every case ends where
// it starts. `extra` adds blocks.
std::string PrimaryScenario(const std::string& loads = "rest", const std::string& extra = "") {
  return "format = \"kron-scenario/1\"\nnetwork = \"" + kNetwork +
         "\"\n[[node]]\nmodel = \"kron.inverter.droop\"\nselect = \"sources\"\n"
         "rating = \"rating\"\nD = \"rating / 3.7699111843\"\nP_star = \"0.6 * rating\"\n"
         "[[node]]\nmodel = \"kron.load.constant_power\"\nselect = \"" +
         loads + "\"\nP_star = \"-p_load\"\n" + extra +
         "[solver]\nt_end = 1.0\n[record]\ninterval = 0.01\n";
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::unique_ptr<Sweep> MakeSweep(const test::TempDir& dir, const std::string& scenario,
                                 const std::string& body) {
  dir.File("base.toml", scenario);
  const std::string text = "format = \"kron-sweep/1\"\nscenario = \"base.toml\"\n" + body;
  return Sweep::Parse(text, dir.Path(""), "sweep.toml", test::Plugins());
}

struct Totals {
  double rating = 0, load = 0;
};
Totals IeeeTotals(const Study& s) {
  Totals t;
  for (const Bus& b : s.network().buses) t.rating += b.rating, t.load += b.p_load;
  return t;
}

std::map<size_t, SweepRow> RunAll(const Sweep& s, int jobs = 1) {
  std::vector<size_t> all(s.size());
  for (size_t k = 0; k < all.size(); ++k) all[k] = k;
  std::map<size_t, SweepRow> rows;
  SweepOptions o;
  o.jobs = jobs;
  s.Run(all, o, [&](const SweepRow& r) { rows[r.index] = r; });
  return rows;
}

TEST(Sweep, LoadLevelAndDroopScaleGiveTheSynchronousFrequency) {
  test::TempDir dir;
  auto s = MakeSweep(dir, PrimaryScenario(),
                     "[[vary]]\nload = \"scale\"\nrange = { from = 0.6, to = 1.4, steps = 4 }\n"
                     "[[vary]]\nparam = \"D\"\nmode = \"scale\"\nvalues = [1.0, 2.0]\n");
  ASSERT_EQ(s->size(), 10u);
  char level[40];  // the range's second value, from + (to − from)·1/4, as the table writes it
  std::snprintf(level, sizeof level, "%.17g", 0.6 + (1.4 - 0.6) * 1.0 / 4.0);
  EXPECT_EQ(s->CaseParams(3), (std::vector<std::string>{level, "2"}));
  const Totals tot = IeeeTotals(s->base());
  for (const auto& [k, row] : RunAll(*s)) {
    ASSERT_EQ(row.status, "ok") << row.error;
    const double load = 0.6 + 0.2 * double(k / 2), scale = k % 2 ? 2.0 : 1.0;
    // ω_sync = Σ P*_i / Σ D_i over inverters and loads (Theorem 3.2's ω).
    const double omega = (0.6 * tot.rating - load * tot.load) / (scale * tot.rating / kDroop);
    const SweepMetrics& m = row.metrics;
    EXPECT_NEAR(m.f_final_hz, omega / kTwoPi, 1e-10) << "case " << k;
    EXPECT_NEAR(m.f_nadir_hz, omega / kTwoPi, 1e-10);  // a steady run: no dip
    EXPECT_LT(m.rocof_max_hz_s, 1e-8);
    EXPECT_EQ(m.settling_time_s, 0.0);
    EXPECT_LT(m.sharing_error_max, 1e-10);  // u_i = 0: the droop law itself
    EXPECT_GT(m.steps, 0);
    // Γ and the line loading of the steady state with the case's loads.
    auto study = Study::Build(ReadScenario(dir.Path("base.toml")), test::Plugins());
    Context c(*study);
    for (size_t b = 0; b < study->network().buses.size(); ++b) {
      double p = 0;
      if (!c.BusRole(b, Role::kDroop, &p) && c.BusRole(b, Role::kPowerSetpoint, &p))
        c.SetBusRole(b, Role::kPowerSetpoint, p * load);
      if (c.BusRole(b, Role::kDroop, &p)) c.SetBusRole(b, Role::kDroop, p * scale);
    }
    const SteadyState st = SolveSteadyState(c);
    EXPECT_NEAR(m.gamma_initial, st.feasibility.gamma, 1e-12);
    double worst = 0;
    for (const Line& l : study->network().lines)
      worst = std::max(worst, std::abs(st.theta[l.from] - st.theta[l.to]));
    EXPECT_NEAR(m.line_loading_max, worst / (M_PI / 2), 1e-8);
  }
}

// Rows of one run: t, the recorded ω, P_e.
struct Rows : Observer {
  RecordLayout layout;
  std::vector<double> t;
  std::vector<std::vector<double>> v;
  void Start(const Study&, const RecordLayout& l) override { layout = l; }
  void Row(double time, const std::vector<double>& values) override {
    t.push_back(time), v.push_back(values);
  }
};

TEST(Sweep, UnitOutageUnderDapiDropsTheWeightedFrequencyAndRestoresIt) {
  test::TempDir dir;
  std::string base = ReadText(kSource + "/networks/ieee37/dapi.toml");
  base.replace(base.find("network = \"ieee37.json\""), 23, "network = \"" + kNetwork + "\"");
  auto s = MakeSweep(dir, base, "[[vary]]\ncontingency = \"unit\"\nt = 1.0\n");
  ASSERT_EQ(s->size(), 16u);  // every inverter
  const Totals tot = IeeeTotals(s->base());
  std::set<std::string> units;
  for (size_t k = 0; k < s->size(); ++k) {
    Rows rows;
    const SweepRow row = s->Run(k, {}, {&rows});
    ASSERT_EQ(row.status, "ok") << row.error;
    const std::string unit = row.params[0];
    units.insert(unit);
    const Network& net = s->base().network();
    const size_t out = net.BusIndex(unit, "test");
    // Before: proportional sharing P_e,k = r_k L / Σr (Theorem 4.3 with Theorem 3.3). At
    // t > 1: Σ_{i≠k} D_i ω_i = −P_e,k e^{−(t−1)/k_i}, k_i = 0.2.
    const double p_out = net.buses[out].rating * tot.load / tot.rating;
    const double d_rest = (tot.rating - net.buses[out].rating) / kDroop;
    size_t at = 0;
    while (rows.t[at] < 1.5 - 1e-9) ++at;
    double weighted = 0;
    for (size_t i = 0; i < rows.layout.buses.size(); ++i)
      if (rows.layout.buses[i] != out)
        weighted += net.buses[rows.layout.buses[i]].rating / kDroop * rows.v[at][i];
    EXPECT_NEAR(weighted / d_rest, -p_out / d_rest * std::exp(-0.5 / 0.2), 1e-4 * p_out / d_rest)
        << unit;
    const SweepMetrics& m = row.metrics;
    // The nadir: no higher than the weighted frequency just after the outage.
    EXPECT_LE(m.f_nadir_hz, -p_out / d_rest * std::exp(-0.01 / 0.2) / kTwoPi) << unit;
    EXPECT_GE(m.t_nadir_s, 1.0);
    EXPECT_LT(m.t_nadir_s, 1.05);
    // Theorem 4.3 on the 15 left: ω back to 0, p_i/D_i equal.
    EXPECT_NEAR(m.f_final_hz, 0.0, 1e-8);
    EXPECT_LT(m.sharing_error_max, 1e-6);
    EXPECT_GT(m.settling_time_s, 0.0);
    EXPECT_LT(m.settling_time_s, 2.0);
    // RoCoF over 0.1 s: at least the weighted frequency's fall over the window after the
    // outage (a bus falls at least as fast as the weighted mean), at most the nadir's depth.
    EXPECT_GE(m.rocof_max_hz_s, p_out / d_rest * std::exp(-0.11 / 0.2) / 0.1 / kTwoPi);
    EXPECT_LE(m.rocof_max_hz_s, -m.f_nadir_hz / 0.1 * (1 + 1e-9));
  }
  EXPECT_EQ(units.size(), 16u);
}

TEST(Sweep, PlacementsMoveTheFrequencyWithTheirSetpoints) {
  test::TempDir dir;
  // Two more units placed at load buses; each supplies its bus's own load.
  const std::string placed =
      "[[node]]\nmodel = \"kron.inverter.droop\"\nselect = { most_loaded = 2 }\nD = 0.05\n"
      "P_star = \"p_load\"\n";
  auto s = MakeSweep(dir, PrimaryScenario("loaded", placed),
                     "[[vary]]\nplace = 2\namong = [\"701\", \"713\", \"727\", \"730\"]\n"
                     "replace = \"{most_loaded = 2}\"\ncombinations = true\n");
  ASSERT_EQ(s->size(), 6u);  // C(4, 2)
  EXPECT_EQ(s->CaseParams(0)[0], "701 713");
  EXPECT_EQ(s->CaseParams(5)[0], "727 730");
  const Totals tot = IeeeTotals(s->base());
  const Network& net = s->base().network();
  for (const auto& [k, row] : RunAll(*s, 2)) {  // two threads bind placements at once
    ASSERT_EQ(row.status, "ok") << row.error;
    double supplied = 0;
    for (const std::string& id : {row.params[0].substr(0, 3), row.params[0].substr(4)})
      supplied += net.buses[net.BusIndex(id, "test")].p_load;
    const double omega =
        (0.6 * tot.rating + supplied - tot.load) / (tot.rating / kDroop + 2 * 0.05);
    EXPECT_NEAR(row.metrics.f_final_hz, omega / kTwoPi, 1e-10) << row.params[0];
  }
}

TEST(Sweep, RandomDrawsAreTheSameAloneAndInThreads) {
  test::TempDir dir;
  auto s = MakeSweep(dir, PrimaryScenario(),
                     "seed = 7\n[[vary]]\nparam = \"P_star\"\nmodel = \"kron.load.constant_power\"\n"
                     "mode = \"scale\"\nper_bus = true\ndraws = 6\n"
                     "random = { distribution = \"normal\", mean = 1.0, std = 0.2, low = 0.5, "
                     "high = 1.5 }\n"
                     "[[vary]]\nparam = \"D\"\nrandom = { distribution = \"uniform\", low = 0.05, "
                     "high = 0.1 }\ndraws = 2\n");
  ASSERT_EQ(s->size(), 12u);
  const auto one = RunAll(*s, 1), two = RunAll(*s, 2);
  std::set<double> finals;
  const Totals tot = IeeeTotals(s->base());
  for (size_t k = 0; k < s->size(); ++k) {
    ASSERT_EQ(one.at(k).status, "ok");
    SweepRow alone = s->Run(k, {});
    for (SweepRow* r : {&alone, const_cast<SweepRow*>(&two.at(k))}) {
      r->metrics.wall_s = one.at(k).metrics.wall_s;
      r->metrics.simulate_s = one.at(k).metrics.simulate_s;
      EXPECT_EQ(SweepCsvRow(*r), SweepCsvRow(one.at(k)));
    }
    finals.insert(one.at(k).metrics.f_final_hz);
    // The drawn load lies within the truncation: ω ΣD = ΣP*_inv − Σ s_b p_b.
    const double d = std::stod(one.at(k).params[1]);
    EXPECT_GE(d, 0.05);
    EXPECT_LT(d, 0.1);
    const double drawn_load = 0.6 * tot.rating - one.at(k).metrics.f_final_hz * kTwoPi * 16 * d;
    EXPECT_GT(drawn_load, 0.5 * tot.load);
    EXPECT_LT(drawn_load, 1.5 * tot.load);
  }
  EXPECT_EQ(finals.size(), 12u);  // every case its own draw
  EXPECT_EQ(one.at(3).params[0], "draw 1");
}

TEST(Sweep, DrawsHaveTheirDistributionsMoments) {
  sweep::Distribution normal{sweep::Distribution::Kind::kNormal, 2.0, 0.5};
  sweep::Distribution lognormal{sweep::Distribution::Kind::kLognormal, 0.1, 0.3};
  const int n = 40000;
  double sn = 0, sn2 = 0, sl = 0;
  for (int k = 0; k < n; ++k) {
    const double x = sweep::Draw(normal, 3, 1, uint64_t(k), "test");
    sn += x, sn2 += x * x;
    sl += std::log(sweep::Draw(lognormal, 3, 2, uint64_t(k), "test"));
  }
  const double mean = sn / n, var = sn2 / n - mean * mean;
  EXPECT_NEAR(mean, 2.0, 4 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(var), 0.5, 0.01);
  EXPECT_NEAR(sl / n, 0.1, 4 * 0.3 / std::sqrt(n));
  EXPECT_EQ(sweep::Uniform(1, 2, 3, 4), sweep::Uniform(1, 2, 3, 4));
  EXPECT_NE(sweep::Uniform(1, 2, 3, 4), sweep::Uniform(1, 2, 3, 5));
}

TEST(Sweep, MetricsOfAKnownTrajectory) {
  // ω = −c t on [0, 1], then −c: nadir −c first at t = 1, RoCoF c, inside a band b from
  // t = 1 − b/c on (rows every 0.01 s).
  const double c = 2.0;
  std::vector<double> t;
  std::vector<std::vector<double>> w;
  for (int k = 0; k <= 300; ++k) {
    t.push_back(0.01 * k);
    w.push_back({-c * std::min(t.back(), 1.0), -0.5 * c * std::min(t.back(), 1.0)});
  }
  sweep::MetricsSpec spec;
  spec.band_hz = 0.105 / kTwoPi;  // 0.105 rad/s
  SweepMetrics m;
  sweep::Metrics::FromRows(t, w, spec, 0.25, &m);
  EXPECT_NEAR(m.f_final_hz, -0.75 * c / kTwoPi, 1e-15);
  EXPECT_NEAR(m.f_nadir_hz, -c / kTwoPi, 1e-15);
  EXPECT_NEAR(m.t_nadir_s, 1.0, 1e-12);
  EXPECT_NEAR(m.rocof_max_hz_s, c / kTwoPi, 1e-9);
  // The first bus leaves the band last: |−c t + c| > 0.105 until t = 0.9475, so the rows
  // are inside from t = 0.95 on; counted from t_e = 0.25.
  EXPECT_NEAR(m.settling_time_s, 0.95 - 0.25, 1e-12);
}

TEST(Sweep, EventTimesAndFailedOrSlowCasesAreRows) {
  test::TempDir dir;
  const std::string step = "[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"P_star\"\nscale = 1.2\n";
  auto s = MakeSweep(dir, PrimaryScenario("rest", step),
                     "combine = \"zip\"\n[[vary]]\nevent = 1\nvalues = [0.2, 0.6, 0.6]\n"
                     "[[vary]]\nload = \"scale\"\nvalues = [1.0, 1.0, 30.0]\n");
  ASSERT_EQ(s->size(), 3u);
  auto rows = RunAll(*s);
  for (size_t k : {0, 1}) {
    ASSERT_EQ(rows[k].status, "ok") << rows[k].error;
    const double te = k == 0 ? 0.2 : 0.6;
    EXPECT_GE(rows[k].metrics.t_nadir_s, te);
    EXPECT_LT(rows[k].metrics.t_nadir_s, te + 0.1);
  }
  EXPECT_EQ(rows[2].status, "failed");  // 30 × the load: Γ ≥ 1
  EXPECT_NE(rows[2].error.find("Γ"), std::string::npos) << rows[2].error;
  SweepOptions slow;
  slow.case_timeout = 1e-9;
  const SweepRow late = s->Run(0, slow);
  EXPECT_EQ(late.status, "timeout");
  EXPECT_NE(late.error.find("case timeout"), std::string::npos) << late.error;
  const std::string line = SweepCsvRow(rows[2]);
  EXPECT_EQ(line.substr(0, 2), "2,");
  EXPECT_NE(line.find(",failed,\""), std::string::npos) << line;  // the message quoted
  EXPECT_EQ(SweepCsvHeader(*s).substr(0, 35), "case,event1_t,load,status,error,f_f");
}

TEST(Sweep, RefusalsNameTheSweepFilesLine) {
  test::TempDir dir;
  const std::string base = PrimaryScenario();
  auto refused = [&](const std::string& body, const std::string& what) {
    try {
      MakeSweep(dir, base, body);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused("[[vary]]\nparam = \"Dx\"\nvalues = [1.0]\n", "sweep.toml:3: unknown parameter 'Dx'");
  refused("[[vary]]\nparam = \"D\"\nvalues = []\n", "sweep.toml:5: 'values' is empty");
  refused("\n[[vary]]\nload = \"scale\"\nrange = { from = 1, to = 2, steps = 0 }\n",
          "sweep.toml:6: 'steps'");
  refused("[[vary]]\nplace = 5\namong = [\"701\", \"713\"]\nreplace = \"sources\"\ndraws = 2\n",
          "sweep.toml:3: a placement of 5 units among 2 candidate buses");
  refused("[[vary]]\nload = \"scale\"\nvalues = [1.0]\nsteps = 3\n",
          "sweep.toml:6: unknown key 'steps'");
  refused("combine = \"zip\"\n[[vary]]\nload = \"scale\"\nvalues = [1.0, 2.0]\n"
          "[[vary]]\nparam = \"D\"\nvalues = [1.0]\n",
          "sweep.toml:7: combine = \"zip\" needs axes of one length");
  refused("[[vary]]\ncontingency = \"link\"\nt = 0.5\n", "sweep.toml:3: a link contingency needs");
  refused("[[vary]]\nevent = 2\nvalues = [0.5]\n", "sweep.toml:3: the base scenario has 0");
  refused("[[vary]]\nparam = \"D\"\nrandom = { distribution = \"normal\", mean = 1 }\ndraws = 3\n",
          "sweep.toml:5: a normal distribution needs mean and std");
  auto s = MakeSweep(dir, base, "[[vary]]\nload = \"scale\"\nvalues = [1.0, 2.0]\n");
  EXPECT_THROW(s->Run(2, {}), Error);
  try {
    s->CaseParams(2);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("case 2 is out of range: the sweep has 2 cases"),
              std::string::npos);
  }
  EXPECT_NE(s->fingerprint(), MakeSweep(dir, base, "[[vary]]\nload = \"scale\"\nvalues = [1.0]\n")
                                  ->fingerprint());
}

}  // namespace
}  // namespace kron
