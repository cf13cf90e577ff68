// kron simulate, kron steady.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "commands.h"
#include "kron/engine/plugin_registry.h"
#include "kron/engine/progress.h"
#include "kron/engine/reports.h"
#include "kron/engine/results.h"
#include "kron/engine/scenario.h"
#include "kron/engine/simulation.h"
#include "kron/engine/steady_state.h"
#include "kron/engine/study.h"
#include "signal_stop.h"

namespace kron::cli {
namespace {

void PrintFrequencies(const Network& net, const std::vector<double>& omega) {
  for (size_t i = 0; i < omega.size(); ++i)
    std::printf("ω_sync%s = %+.10f rad/s  (%+.6f Hz)\n",
                omega.size() > 1 ? ("[island " + std::to_string(i) + "]").c_str() : "", omega[i],
                omega[i] / (2 * M_PI));
  (void)net;
}

}  // namespace

int Simulate(const Common& c, const std::string& scenario, const std::string& out, bool quiet) {
  PluginRegistry registry;
  auto study = LoadStudy(c, scenario, registry, false);  // the run reports the plugin log
  const Network& net = study->network();
  if (!quiet)
    std::printf("kron simulate: %s on %s (%zu buses, %zu lines, %zu variables)\n",
                (study->scenario().name.empty() ? scenario : study->scenario().name).c_str(),
                net.name.c_str(), net.buses.size(), net.lines.size(), study->size());
  ResultFiles files(out);
  TerminalProgress progress;
  SignalStop signals;  // SIGINT, SIGTERM: stop at the next step
  std::vector<Observer*> observers{&files, &signals};
  if (!quiet) observers.push_back(&progress);
  const SimulationResult r = Simulate(*study, observers);
  for (const std::string& w : r.warnings) std::fprintf(stderr, "kron: warning: %s\n", w.c_str());
  if (!r.ok) {
    const char* status = r.interrupted ? "interrupted" : "failed";
    std::fprintf(stderr,
                 "kron: %s: %s\nkron: output up to t = %g s kept in %s (summary.json "
                 "says \"status\": \"%s\")\n",
                 r.interrupted ? "stopped" : "error", r.error.c_str(), r.t_reached, out.c_str(),
                 status);
    return r.interrupted ? 128 + signals.signal() : 1;
  }
  if (quiet) return 0;
  for (const LayerSummary& l : r.layers) {
    std::printf("layer %s: %zu nodes, %zu links, algebraic connectivity λ2 = ", l.name.c_str(),
                l.nodes, l.links);
    if (std::isnan(l.algebraic_connectivity))
      std::printf("not computed (%s)\n", l.note.c_str());
    else
      std::printf("%.6g\n", l.algebraic_connectivity);
  }
  std::printf("%s\n", DescribeFeasibility(*study, r.feasibility).c_str());
  // Final frequency per island (as the run's line events left them) and the injections
  // of the sources (rating > 0).
  for (size_t i = 0; i < r.n_islands; ++i) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t b = 0; b < net.buses.size(); ++b)
      if (size_t(r.island[b]) == i) lo = std::min(lo, r.omega[b]), hi = std::max(hi, r.omega[b]);
    std::string in;  // (appended: GCC 12 misreports " in island " + std::to_string(i))
    if (r.n_islands > 1) in.append(" in island ").append(std::to_string(i));
    std::printf(
        "frequency deviation at t = %g s%s: θ̇ = %+.10f rad/s (%+.6f Hz), spread over buses %.1e\n",
        r.t_reached, in.c_str(), hi, hi / (2 * M_PI), hi - lo);
  }
  std::printf("%-10s %-24s %12s %12s %10s\n", "bus", "model", "P_e [pu]", "rating [pu]",
              "P_e/rating");
  size_t shown = 0;
  for (size_t b = 0; b < net.buses.size() && shown < 40; ++b) {
    if (net.buses[b].rating <= 0) continue;
    ++shown;
    std::printf("%-10s %-24s %12.6f %12.6f %10.6f\n", net.buses[b].id.c_str(),
                study->NodeModel(b).c_str(), r.p_e[b], net.buses[b].rating,
                r.p_e[b] / net.buses[b].rating);
  }
  std::printf(
      "solver: %ld steps, %ld Newton iterations, %ld residual and %ld Jacobian evaluations; "
      "%.3f s (steady state %.3f s, setup %.3f s), peak memory %.1f MB\n",
      r.stats.steps, r.stats.newton_iters, r.stats.residual_evals, r.stats.jacobian_evals,
      r.stats.wall_s, r.stats.steady_s, r.stats.setup_s, double(r.stats.peak_rss_kb) / 1024.0);
  std::printf("wrote %s/timeseries.csv and %s/summary.json\n", out.c_str(), out.c_str());
  return 0;
}

int Steady(const Common& c, const std::string& scenario, bool json) {
  PluginRegistry registry;
  auto study = LoadStudy(c, scenario, registry);
  const Network& net = study->network();
  const SteadyState s = SolveSteadyState(*study);
  if (json) {
    std::printf("%s\n", SteadyStateJson(*study, s).c_str());
    return 0;
  }
  PrintFrequencies(net, s.omega);
  std::printf("%s\n", DescribeFeasibility(*study, s.feasibility).c_str());
  std::printf("Newton: %d iterations, ‖F‖∞ = %.2e\n", s.newton_iterations, s.residual_norm);
  std::printf("%-10s %-26s %16s %14s\n", "bus", "model", "theta* [rad]", "P_e [pu]");
  for (size_t b = 0; b < net.buses.size(); ++b)
    std::printf("%-10s %-26s %16.10f %14.8f\n", net.buses[b].id.c_str(),
                study->NodeModel(b).c_str(), s.theta[b], s.p_e[b]);
  return 0;
}

}  // namespace kron::cli
