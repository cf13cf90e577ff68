// kron dispatch: the economic dispatch (9)/(31), Theorem 5.1 on trees, and the droop
// coefficients that reach the optimum (Theorem 5.2) or a setpoint (Theorem 3.4).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "commands.h"
#include "kron/engine/dispatch.h"
#include "kron/engine/error.h"
#include "kron/engine/plugin_registry.h"
#include "kron/engine/reports.h"
#include "kron/engine/scenario.h"
#include "kron/engine/study.h"

namespace kron::cli {
namespace {

void Print(const Network& net, const char* name, const DispatchResult& r) {
  const auto [lo, hi] = MarginalCostRange(r);
  std::printf("%s: cost %.10g, %d Ipopt iterations; marginal costs α_i u_i %.8g … %.8g%s\n", name,
              r.cost, r.iterations, lo, hi, hi - lo < 1e-8 ? " (equal)" : "");
  std::printf("  %-12s %12s %14s %14s %14s\n", "unit", "alpha", "u", "P_e", "alpha*u");
  const size_t shown = std::min<size_t>(r.units.size(), 40);
  const std::vector<bool> at = UnitsAtLimit(r);
  for (size_t k = 0; k < shown; ++k) {
    const bool limit = at[k];
    std::printf("  %-12s %12.6g %+14.8f %+14.8f %+14.8f%s\n", net.buses[r.units[k]].id.c_str(),
                r.alpha[k], r.u[k], r.p_e[r.units[k]], r.alpha[k] * r.u[k],
                limit ? "  at its limit" : "");
  }
  if (shown < r.units.size())
    std::printf("  … %zu more units (--json lists them all), %zu of all at their limits\n",
                r.units.size() - shown, r.units_at_limit.size());
  for (size_t i = 0; i < std::min<size_t>(r.lines_at_limit.size(), 40); ++i)
    std::printf("  line %s at its angle limit\n", net.LineName(r.lines_at_limit[i]).c_str());
  if (r.lines_at_limit.size() > 40)
    std::printf("  … %zu lines at their angle limits in all\n", r.lines_at_limit.size());
}

}  // namespace

int Dispatch(const Common& c, const DispatchOptions& o) {
  if (!o.setpoint.empty() && o.write.empty())
    throw Error("dispatch --setpoint: give --write OUT.toml for the designed scenario");
  PluginRegistry registry;
  auto study = LoadStudy(c, o.scenario, registry);
  const Network& net = study->network();
  Context context(*study);
  const DispatchReport report = SolveDispatchProblems(context, o.problem);
  std::vector<std::pair<size_t, double>> droop;
  std::string how;
  if (!o.setpoint.empty()) {
    droop = SetpointDroop(context, ReadSetpoint(o.setpoint, net));
    how = "D_i = β (P*_i − P_set,i) for the setpoint in " + o.setpoint + " (Theorem 3.4)";
  } else if (!o.write.empty()) {
    droop = EconomicDroop(context, o.beta);
    const DispatchResult& solved = report.has_dc ? report.dc : report.ac;  // its units, in order
    how = "D_i = β / α_i (Theorem 5.2), β = " + std::to_string(droop[0].second * solved.alpha[0]);
    // Theorem 5.2 holds when every droop unit is a dispatchable one.
    std::vector<bool> unit(net.buses.size(), false);
    for (const auto& [b, d] : droop) unit[b] = true;
    double d = 0;
    for (size_t b = 0; b < net.buses.size(); ++b)
      if (!unit[b] && study->initial().BusRole(b, Role::kDroop, &d) && d != 0)
        std::fprintf(stderr,
                     "kron: warning: bus %s has droop (D = %g) but no cost in [dispatch]: it "
                     "shares the load too, so the written scenario's steady state is not the "
                     "dispatch optimum\n",
                     net.buses[b].id.c_str(), d);
  }
  if (!o.write.empty()) {
    WriteScenarioWithDroop(*study, droop, o.write,
                           "written by kron dispatch from " + o.scenario + ":\n" + how);
  }

  if (o.json) {
    std::printf("%s\n", DispatchJson(net, report, o.write).c_str());
    return 0;
  }
  std::printf("closed form without binding limits (Theorem 5.2): λ = %.10g, u*_i = −λ/α_i\n",
              report.unconstrained_lambda);
  if (report.has_dc) Print(net, "DC dispatch (31)", report.dc);
  if (report.has_ac) Print(net, "AC dispatch (9)", report.ac);
  if (o.problem != "dc" && !report.has_ac)
    std::printf("AC dispatch (9): not solved (it is the lossless problem; the lines are %s)\n",
                study->scenario().lines.model.c_str());
  if (report.has_dc && report.has_ac)
    std::printf("%s: max |u_DC − u_AC| = %.3g pu, max |a Δδ − a sin Δθ| = %.3g pu\n",
                report.radial ? "Theorem 5.1 (tree: the two agree)"
                              : "meshed network (Theorem 5.1 does not apply)",
                report.max_u_difference, report.max_flow_difference);
  if (!o.write.empty()) std::printf("wrote %s: %s\n", o.write.c_str(), how.c_str());
  return 0;
}

}  // namespace kron::cli
