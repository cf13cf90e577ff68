// The IEEE European LV feeder (networks/lv-european/), islanded for an hour on the load
// shapes its OpenDSS files give (1-minute samples, imported as the network's load shapes),
// against the closed forms:
//  - primary droop: summing the droop rows over the lossless network, Σ_i D_i θ̇_i =
//    Σ P*(t), so the D-weighted frequency is ω(t) = Σ P*(t) / Σ D (eq. 6) at every
//    instant; each unit follows it up to the quasi-static lag at the shapes' kinks;
//  - DAPI (eq. 27, equal gains k): in consensus (z_i = z) the sums of the droop and the
//    DAPI rows give Σ D ω = Σ P*(t) − Σ D z and k Σ D ż = Σ D ω, so while the loads ramp
//    linearly within a minute the frequency settles at ω = k (d Σ P*/dt) / Σ D, and the
//    units share in proportion to D_i (Theorem 4.3).
#include <cmath>

#include "kron/engine/simulation.h"
#include "test_util.h"

namespace kron {
namespace {

std::string Lv(const std::string& name) {
  return std::string(KRON_TEST_SOURCE_DIR) + "/networks/lv-european/" + name;
}

struct LvRun {
  std::unique_ptr<Study> study;
  test::Rows rows;
  std::vector<size_t> units;          // the buses with an inverter
  double sum_p_units = 0, sum_d = 0;  // Σ P* and Σ D of the inverters
  std::vector<double> weight;         // D_i / Σ D per unit
};

LvRun Simulated(const std::string& name) {
  LvRun r;
  r.study = test::BuildStudy(Lv(name));
  const SimulationResult res = Simulate(*r.study, {&r.rows});
  EXPECT_TRUE(res.ok) << res.error;
  const Context& c = r.study->initial();
  for (size_t b = 0; b < r.study->network().buses.size(); ++b) {
    // The inverters, the only devices with a D; P* is theirs, the first block's at a bus
    // they share with a load.
    double d = 0, p = 0;
    if (!c.NodeParam(b, "D", &d)) continue;
    c.NodeParam(b, "P_star", &p);
    r.units.push_back(b), r.sum_d += d, r.sum_p_units += p, r.weight.push_back(d);
  }
  for (double& w : r.weight) w /= r.sum_d;
  return r;
}

// Σ P* of the loads at time t of the run: −p_load times the bus's shape, linear between
// samples, repeating, from the profile's offset.
double LoadSetpoints(const Network& net, double t, double offset) {
  double sum = 0;
  for (const Bus& b : net.buses) {
    if (b.load_shape < 0) continue;
    const LoadShape& s = net.load_shapes[size_t(b.load_shape)];
    // The samples lie in [t_0, t_0 + period): the time folded there, and between the last
    // sample and the first of the next period the line between them.
    double tau = std::fmod(t + offset - s.t[0], s.period);
    if (tau < 0) tau += s.period;
    tau += s.t[0];
    size_t k = 0;
    while (k + 1 < s.t.size() && s.t[k + 1] <= tau) ++k;
    const double t1 = k + 1 < s.t.size() ? s.t[k + 1] : s.t[0] + s.period;
    const double m1 = k + 1 < s.t.size() ? s.mult[k + 1] : s.mult[0];
    sum -= b.p_load * (s.mult[k] + (m1 - s.mult[k]) * (tau - s.t[k]) / (t1 - s.t[k]));
  }
  return sum;
}

constexpr double kOffset = 28800;  // 08:00, as the scenarios say

TEST(LvEuropean, PrimaryDroopFollowsTheLoadShapes) {
  LvRun r = Simulated("primary.toml");
  ASSERT_EQ(r.units.size(), 6u);
  ASSERT_EQ(r.rows.rows.size(), 3601u);
  const Network& net = r.study->network();
  EXPECT_EQ(net.load_shapes.size(), 55u);
  double worst_mean = 0, worst_unit = 0, lo = 1e9, hi = -1e9;
  for (size_t i = 0; i < r.rows.rows.size(); ++i) {
    const double t = double(i);
    const double omega = (r.sum_p_units + LoadSetpoints(net, t, kOffset)) / r.sum_d;
    lo = std::min(lo, omega), hi = std::max(hi, omega);
    double mean = 0;
    for (size_t u = 0; u < r.units.size(); ++u) {
      const double w = r.rows.At(i, "omega:" + net.buses[r.units[u]].id);
      mean += r.weight[u] * w;
      worst_unit = std::max(worst_unit, std::abs(w - omega));
    }
    worst_mean = std::max(worst_mean, std::abs(mean - omega));
  }
  EXPECT_LT(worst_mean, 1e-6);
  EXPECT_LT(worst_unit, 1e-5);  // the lag behind the shapes' minute kinks (7e-6 here)
  EXPECT_GT(hi - lo, 0.5);      // the shapes move the frequency by 0.96 rad/s
}

TEST(LvEuropean, DapiTracksTheLoadRampsAndShares) {
  LvRun r = Simulated("droop_dapi.toml");
  const Network& net = r.study->network();
  const double k = 0.2;  // the scenario's gain
  double worst = 0, spread = 0, largest = 0;
  for (size_t i = 0; i < r.rows.rows.size(); ++i) {
    const double t = double(i);
    double z_lo = 1e9, z_hi = -1e9;
    for (size_t b : r.units) {
      const double z = r.rows.At(i, "z:" + net.buses[b].id);
      z_lo = std::min(z_lo, z), z_hi = std::max(z_hi, z);
      largest = std::max(largest, std::abs(r.rows.At(i, "omega:" + net.buses[b].id)));
    }
    spread = std::max(spread, z_hi - z_lo);
    // Late in each minute, where the loads have ramped for 30 s and more.
    if (std::fmod(t, 60.0) < 30 || i + 1 == r.rows.rows.size()) continue;
    const double minute = std::floor(t / 60) * 60;
    const double slope =
        (LoadSetpoints(net, minute + 60, kOffset) - LoadSetpoints(net, minute, kOffset)) / 60;
    for (size_t b : r.units)
      worst = std::max(worst, std::abs(r.rows.At(i, "omega:" + net.buses[b].id) -
                                       k * slope / r.sum_d));
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(largest, 1e-3);  // the ramps' offsets reach 1.2 mrad/s
  EXPECT_LT(spread, 1e-6);   // p_i / D_i in consensus: sharing in proportion to D_i
}

}  // namespace
}  // namespace kron
