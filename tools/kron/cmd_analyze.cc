// kron analyze: the paper's steady-state quantities for a scenario, without integration.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "kron/engine/plugin_registry.h"
#include "kron/engine/scenario.h"
#include "kron/engine/steady_state.h"
#include "kron/engine/study.h"

namespace kron::cli {

int Analyze(const Common& c, const std::string& scenario, bool json) {
  PluginRegistry registry;
  registry.LoadDefault(c.plugins);
  auto study = Study::Build(ReadScenario(scenario), registry);
  const Network& net = study->network();
  Context context(*study);
  SteadySolver solver(context);
  const LoadingMargin margin = solver.Margin();
  const SteadyState s = solver.Solve();
  const SteadySolver::DcNetwork dc = solver.Dc();  // P̃ and ξ of Theorem 3.2
  // The five most loaded lines, |ξ| / a descending.
  std::vector<size_t> by_load(net.lines.size());
  for (size_t l = 0; l < by_load.size(); ++l) by_load[l] = l;
  auto load_of = [&](size_t l) { return std::abs(dc.flows[l]) / dc.capacities[l]; };
  const size_t shown = std::min<size_t>(5, by_load.size());
  std::partial_sort(by_load.begin(), by_load.begin() + long(shown), by_load.end(),
                    [&](size_t x, size_t y) { return load_of(x) > load_of(y); });
  // Sharing (Theorem 3.3) and injection limits 0 ≤ P_e,i ≤ P̄_i over the sources.
  double share_min = HUGE_VAL, share_max = -HUGE_VAL;
  std::vector<std::string> over;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    if (net.buses[b].rating <= 0) continue;
    const double share = s.p_e[b] / net.buses[b].rating;
    share_min = std::min(share_min, share), share_max = std::max(share_max, share);
    if (s.p_e[b] < 0 || s.p_e[b] > net.buses[b].rating) over.push_back(net.buses[b].id);
  }
  const std::vector<LayerSummary> layers = study->Layers(true);
  // Small-signal stability: the rightmost eigenvalues after the rotation zeros (one per
  // island); all of them up to 3000 variables, the rightmost few above (sparse).
  std::vector<std::complex<double>> ev;
  std::string ev_note;
  bool complete = true;
  try {
    Spectrum spectrum = SmallSignalSpectrum(context, s);
    ev = std::move(spectrum.eigenvalues);
    complete = spectrum.complete;
  } catch (const Error& e) {
    ev_note = e.what();
  }
  const size_t zeros = std::min(ev.size(), s.omega.size());
  const bool stable = ev.size() > zeros && ev[zeros].real() < 0;
  if (json) {
    nlohmann::ordered_json j;
    j["omega_sync"] = s.omega;
    j["gamma"] = s.feasibility.gamma;
    j["gamma_exact"] = s.feasibility.exact;
    j["binding_line"] =
        s.feasibility.binding_line >= 0 ? net.LineName(s.feasibility.binding_line) : "";
    j["loading_margin"] = margin.scale;
    j["loading_margin_line"] = margin.binding_line >= 0 ? net.LineName(margin.binding_line) : "";
    j["share_min"] = share_min;
    j["share_max"] = share_max;
    j["outside_limits"] = over;
    nlohmann::ordered_json ls = nlohmann::ordered_json::array();
    for (const LayerSummary& l : layers)
      ls.push_back(
          {{"name", l.name},
           {"algebraic_connectivity", std::isnan(l.algebraic_connectivity)
                                          ? nlohmann::ordered_json()
                                          : nlohmann::ordered_json(l.algebraic_connectivity)}});
    j["layers"] = ls;
    // Arrays, not objects: an ordered object's insertion is linear in its size.
    nlohmann::ordered_json injections = nlohmann::ordered_json::array(),
                           flows = nlohmann::ordered_json::array();
    for (size_t b = 0; b < net.buses.size(); ++b)
      injections.push_back({{"bus", net.buses[b].id}, {"p", dc.injections[b]}});
    for (size_t l = 0; l < net.lines.size(); ++l)
      flows.push_back({{"line", net.LineName(l)},
                       {"xi", dc.flows[l]},
                       {"a", dc.capacities[l]},
                       {"theta_difference", s.theta[net.lines[l].from] - s.theta[net.lines[l].to]}});
    j["shifted_injections"] = injections;
    j["branch_flows"] = flows;
    nlohmann::ordered_json rightmost = nlohmann::ordered_json::array();
    for (size_t i = zeros; i < std::min(ev.size(), zeros + 5); ++i)
      rightmost.push_back({ev[i].real(), ev[i].imag()});
    j["eigenvalues_rightmost"] = rightmost;
    if (!ev.empty()) j["small_signal_stable"] = stable;
    if (!ev.empty()) j["eigenvalues_complete"] = complete;
    if (!ev_note.empty()) j["eigenvalues_note"] = ev_note;
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  for (size_t i = 0; i < s.omega.size(); ++i)
    std::printf("ω_sync%s = %+.10f rad/s\n",
                s.omega.size() > 1 ? ("[" + std::to_string(i) + "]").c_str() : "", s.omega[i]);
  std::printf("%s\n", DescribeFeasibility(*study, s.feasibility).c_str());
  std::printf("most loaded lines (ξ from → to, a, |ξ|/a, θ_i − θ_j = arcsin(ξ/a) on a tree):\n");
  for (size_t i = 0; i < shown; ++i) {
    const size_t l = by_load[i];
    std::printf("  %-16s ξ = %+.6f pu  a = %.6g pu  %.6f  Δθ = %+.8f rad\n",
                net.LineName(l).c_str(), dc.flows[l], dc.capacities[l], load_of(l),
                s.theta[net.lines[l].from] - s.theta[net.lines[l].to]);
  }
  std::printf("loading margin: every load × %.6f reaches Γ = 1 (binding line %s)\n", margin.scale,
              margin.binding_line >= 0 ? net.LineName(margin.binding_line).c_str() : "-");
  if (share_min <= share_max)
    std::printf("sharing P_e,i / P̄_i over the sources: %.6f … %.6f%s\n", share_min, share_max,
                share_max - share_min < 1e-9 ? " (equal: Theorem 3.3)" : "");
  if (over.empty())
    std::printf("injection limits 0 ≤ P_e,i ≤ P̄_i: met at every source\n");
  else
    for (const std::string& id : over)
      std::printf("injection limits: bus %s outside [0, P̄]\n", id.c_str());
  for (const LayerSummary& l : layers)
    std::printf("layer %s: algebraic connectivity λ2 = %.6g\n", l.name.c_str(),
                l.algebraic_connectivity);
  if (ev.empty()) {
    std::printf("small-signal eigenvalues: not computed (%s)\n", ev_note.c_str());
  } else {
    std::printf("small-signal eigenvalues (%s %zu, after %zu rotation zero%s): %s; rightmost",
                complete ? "Kron-reduced, all" : "sparse shift-invert Arnoldi, the rightmost",
                ev.size(), zeros, zeros == 1 ? "" : "s", stable ? "stable" : "NOT stable");
    for (size_t i = zeros; i < std::min(ev.size(), zeros + 5); ++i)
      std::printf(" %.6g%+.6gi", ev[i].real(), ev[i].imag());
    std::printf("\n");
  }
  return 0;
}

}  // namespace kron::cli
