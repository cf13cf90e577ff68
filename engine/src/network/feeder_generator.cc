// Synthetic radial feeders (see generator.h). Every new bus attaches to a bus with a
// smaller index, so index order is a topological order of the tree and reverse index
// order accumulates subtree sums in O(n).
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "kron/engine/error.h"
#include "kron/engine/generator.h"

namespace kron {
namespace {

// 12.47 kV overhead conductors, ohm per km (positive sequence).
constexpr double kTrunkR = 0.19, kTrunkX = 0.39;      // 336 kcmil ACSR
constexpr double kLateralR = 0.55, kLateralX = 0.45;  // #2 ACSR
constexpr double kBaseKv = 12.47, kBaseMva = 1.0;

}  // namespace

Network GenerateFeeder(const FeederSpec& spec) {
  if (spec.buses < 2) throw Error("generate feeder: --buses must be at least 2");
  if (!(spec.source_fraction > 0 && spec.source_fraction < 1))
    throw Error("generate feeder: source fraction must be in (0, 1)");
  const size_t n = spec.buses;
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::geometric_distribution<int> lateral_extra(1.0 / 8.0);
  const double z_base = kBaseKv * kBaseKv / kBaseMva;

  Network net;
  net.name = "feeder-" + std::to_string(n) + "-seed" + std::to_string(spec.seed);
  net.base_mva = kBaseMva;
  net.base_kv = kBaseKv;
  net.frequency_hz = 60.0;
  net.buses.resize(n);
  net.lines.reserve(n - 1);
  std::vector<size_t> parent(n, 0);

  auto add_line = [&](size_t from, size_t to, bool trunk) {
    const double km = (50.0 + 200.0 * unit(rng)) / 1000.0;
    Line l;
    l.from = from;
    l.to = to;
    l.r = (trunk ? kTrunkR : kLateralR) * km / z_base;
    l.x = (trunk ? kTrunkX : kLateralX) * km / z_base;
    net.lines.push_back(l);
    parent[to] = from;
  };

  // The trunk: a path of about √n buses from the head bus.
  const size_t trunk = std::min(n, std::max<size_t>(5, size_t(std::sqrt(double(n)))));
  for (size_t i = 1; i < trunk; ++i) add_line(i - 1, i, true);
  // Laterals: paths of geometric length (mean 8) hung from random existing buses,
  // which makes laterals branch into sub-laterals as the feeder grows.
  size_t next = trunk;
  while (next < n) {
    size_t at = std::uniform_int_distribution<size_t>(0, next - 1)(rng);
    const size_t len = std::min<size_t>(n - next, 1 + lateral_extra(rng));
    for (size_t k = 0; k < len; ++k, ++next) {
      add_line(at, next, false);
      at = next;
    }
  }

  // Sources (rating > 0, no load) at a random share of the buses, loads elsewhere.
  double total_load = 0, total_raw = 0;
  for (size_t i = 0; i < n; ++i) {
    Bus& b = net.buses[i];
    b.id = std::to_string(i + 1);
    if (i > 0 && unit(rng) < spec.source_fraction) {
      b.rating = 0.5 + unit(rng);
      total_raw += b.rating;
    } else {
      b.p_load = (5.0 + 55.0 * unit(rng)) / 1000.0;
      b.q_load = 0.4 * b.p_load;
      total_load += b.p_load;
    }
  }
  if (total_raw == 0) {  // tiny feeders: make sure there is one source
    net.buses[n - 1].p_load = net.buses[n - 1].q_load = 0;
    net.buses[n - 1].rating = 1.0;
    total_raw = 1.0;
  }
  for (Bus& b : net.buses) b.rating *= 1.5 * total_load / total_raw;

  // Γ of the proportional operating point: sources inject rating·load/Σrating.
  const double share = total_load / (1.5 * total_load);
  std::vector<double> subtree(n);
  for (size_t i = 0; i < n; ++i) subtree[i] = net.buses[i].rating * share - net.buses[i].p_load;
  double gamma = 0;
  for (size_t i = n - 1; i > 0; --i) {
    subtree[parent[i]] += subtree[i];
    gamma = std::max(gamma, std::abs(subtree[i]) * net.lines[i - 1].x);
  }
  if (gamma > spec.gamma_target) {
    const double s = spec.gamma_target / gamma;
    for (Bus& b : net.buses) {
      b.p_load *= s;
      b.q_load *= s;
      b.rating *= s;
    }
  }
  net.bus_index.Reserve(n);
  for (size_t i = 0; i < n; ++i) net.bus_index.Insert(net.buses[i].id);
  return net;
}

}  // namespace kron
