// kron analyze: the paper's steady-state quantities for a scenario, without integration.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>

#include "commands.h"
#include "kron/engine/analysis.h"
#include "kron/engine/plugin_registry.h"
#include "kron/engine/reports.h"
#include "kron/engine/scenario.h"
#include "kron/engine/study.h"

namespace kron::cli {

int Analyze(const Common& c, const std::string& scenario, bool json) {
  PluginRegistry registry;
  auto study = LoadStudy(c, scenario, registry);
  const Network& net = study->network();
  Context context(*study);
  const Analysis a = Analyze(context);
  if (json) {
    std::printf("%s\n", AnalysisJson(net, a).c_str());
    return 0;
  }
  const SteadyState& s = a.steady;
  for (size_t i = 0; i < s.omega.size(); ++i) {
    std::string island;  // (built by appends: GCC 12 misreports "[" + std::to_string(i))
    if (s.omega.size() > 1) island.append("[").append(std::to_string(i)).append("]");
    std::printf("ω_sync%s = %+.10f rad/s\n", island.c_str(), s.omega[i]);
  }
  std::printf("%s\n", DescribeFeasibility(*study, s.feasibility).c_str());
  // The five most loaded lines, |ξ| / a descending.
  std::vector<size_t> by_load(net.lines.size());
  for (size_t l = 0; l < by_load.size(); ++l) by_load[l] = l;
  const size_t shown = std::min<size_t>(5, by_load.size());
  std::partial_sort(by_load.begin(), by_load.begin() + long(shown), by_load.end(),
                    [&](size_t x, size_t y) { return a.Loading(x) > a.Loading(y); });
  std::printf("most loaded lines (ξ from → to, a, |ξ|/a, θ_i − θ_j = arcsin(ξ/a) on a tree):\n");
  for (size_t i = 0; i < shown; ++i) {
    const size_t l = by_load[i];
    std::printf("  %-16s ξ = %+.6f pu  a = %.6g pu  %.6f  Δθ = %+.8f rad\n",
                net.LineName(l).c_str(), a.dc.flows[l], a.dc.capacities[l], a.Loading(l),
                s.theta[net.lines[l].from] - s.theta[net.lines[l].to]);
  }
  std::printf("loading margin: every load × %.6f reaches Γ = 1 (binding line %s)\n", a.margin.scale,
              a.margin.binding_line >= 0 ? net.LineName(a.margin.binding_line).c_str() : "-");
  if (a.share_min <= a.share_max)
    std::printf("sharing P_e,i / P̄_i over the sources: %.6f … %.6f%s\n", a.share_min, a.share_max,
                a.share_max - a.share_min < 1e-9 ? " (equal: Theorem 3.3)" : "");
  if (a.outside_limits.empty())
    std::printf("injection limits 0 ≤ P_e,i ≤ P̄_i: met at every source\n");
  else
    for (const std::string& id : a.outside_limits)
      std::printf("injection limits: bus %s outside [0, P̄]\n", id.c_str());
  for (const LayerSummary& l : a.layers)
    std::printf("layer %s: algebraic connectivity λ2 = %.6g\n", l.name.c_str(),
                l.algebraic_connectivity);
  const auto& ev = a.eigenvalues;
  const size_t zeros = a.rotation_zeros;
  if (ev.empty()) {
    std::printf("small-signal eigenvalues: not computed (%s)\n", a.eigenvalues_note.c_str());
  } else {
    std::printf(
        "small-signal eigenvalues (%s %zu, after %zu rotation zero%s): %s; rightmost",
        a.eigenvalues_complete ? "Kron-reduced, all" : "sparse shift-invert Arnoldi, the rightmost",
        ev.size(), zeros, zeros == 1 ? "" : "s", a.small_signal_stable ? "stable" : "NOT stable");
    for (size_t i = zeros; i < std::min(ev.size(), zeros + 5); ++i)
      std::printf(" %.6g%+.6gi", ev[i].real(), ev[i].imag());
    std::printf("\n");
  }
  return 0;
}

}  // namespace kron::cli
