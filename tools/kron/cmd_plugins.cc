// kron plugins list, kron plugins check.
#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "kron/engine/error.h"
#include "kron/engine/plugin_registry.h"
#include "kron/sdk/testkit.h"

namespace kron::cli {

int PluginsList(const Common& c) {
  PluginRegistry registry;
  const std::vector<LoadFailure> named = LoadPlugins(registry, c);
  for (const ModelInfo& info : registry.models()) {
    const kron_model& m = *info.model;
    std::printf("%s %s  (%s)\n  %s\n  from %s\n", m.id, m.version,
                m.kind == KRON_MODEL_NODE ? "node" : "edge", m.doc, info.library.c_str());
    const ModelRoleSummary roles = DescribeRoles(m);
    if (m.kind == KRON_MODEL_NODE)
      std::printf("    roles %s%s\n",
                  roles.declared ? "declared (kron.roles/1)" : "by name (ABI 1.2)",
                  roles.needs_connected_layer ? "; needs a connected layer" : "");
    for (uint32_t k = 0; k < m.n_params; ++k) {
      const kron_param_spec& p = m.params[k];
      const int role = m.kind == KRON_MODEL_NODE ? roles.param_role[k] : KRON_ROLE_NONE;
      std::printf("    %-10s %-10s ", p.name, p.unit);
      if (p.flags & KRON_PARAM_REQUIRED)
        std::printf("%-16s", "required");
      else
        std::printf("default %-8g", p.default_value);
      const bool lo_open = (p.flags & KRON_PARAM_MIN_EXCLUSIVE) || std::isinf(p.min_value);
      const bool hi_open = (p.flags & KRON_PARAM_MAX_EXCLUSIVE) || std::isinf(p.max_value);
      std::printf(" bounds %s%g, %g%s  %s%s%s%s\n", lo_open ? "(" : "[", p.min_value, p.max_value,
                  hi_open ? ")" : "]", p.doc, role ? " [role: " : "", role ? RoleName(role) : "",
                  role ? "]" : "");
    }
    // What it declares when bound: variables, inputs, outputs.
    std::unique_ptr<BoundModel> bound;
    try {
      bound = std::make_unique<BoundModel>(m, "bind");
    } catch (const Error& e) {
      std::printf("    (%s)\n", e.what());
      continue;
    }
    const kron_layout& l = bound->layout();
    for (uint32_t k = 0; k < l.n_vars; ++k)
      std::printf("    variable %s [%s], %s%s\n", l.vars[k].name, l.vars[k].unit,
                  l.vars[k].kind == KRON_VAR_DIFFERENTIAL ? "differential" : "algebraic",
                  (l.vars[k].flags & KRON_VAR_ANGLE) ? ", angle" : "");
    for (uint32_t k = 0; k < l.n_inputs; ++k)
      std::printf("    input    %s [%s]: %s\n", l.inputs[k].name, l.inputs[k].unit,
                  l.inputs[k].doc);
    for (uint32_t k = 0; k < l.n_outputs; ++k)
      std::printf("    output   %s [%s] = %s\n", l.outputs[k].name, l.outputs[k].unit,
                  OutputFormula(m, l, l.outputs[k]).c_str());
    for (uint32_t k = 0; l.event && k < l.n_targets; ++k)
      std::printf("    sets     %s%s of the other nodes at its bus: %s\n",
                  l.targets[k].role > 0 ? "the " : "",
                  l.targets[k].role > 0 ? RoleName(l.targets[k].role) : l.targets[k].param,
                  l.targets[k].doc);
    if (l.event)
      std::printf("    discrete step at t = 0 and every '%s'\n",
                  l.period_param >= 0 && uint32_t(l.period_param) < m.n_params
                      ? m.params[l.period_param].name
                      : "?");
  }
  for (const LoadFailure& f : registry.failures())
    std::printf("not loaded: %s: %s\n", f.path.c_str(), f.reason.c_str());
  if (registry.models().empty()) {
    std::fprintf(stderr,
                 "kron: error: no plugin model found (set KRON_PLUGIN_PATH or use --plugin)\n");
    return 1;
  }
  std::fflush(stdout);  // the list first, then the error
  for (const LoadFailure& f : named)
    std::fprintf(stderr, "kron: error: --plugin %s: cannot load the plugin: %s\n", f.path.c_str(),
                 f.reason.c_str());
  return named.empty() ? 0 : 1;
}

int PluginsCheck(const Common& c, const std::string& id, int points, uint64_t seed, double tol) {
  PluginRegistry registry;
  RequirePlugins(registry, c);
  const kron_model& m = registry.Require(id, "kron plugins check");
  testkit::JacobianCheckOptions opt;
  opt.points = points;
  opt.seed = seed;
  opt.tolerance = tol;
  const testkit::JacobianCheckReport r = testkit::CheckJacobian(m, opt);
  if (!r.error.empty()) throw Error(id + ": " + r.error);
  if (r.no_jacobian) {
    std::printf(
        "%s: no Jacobian callback; the engine differentiates its residual by central "
        "finite differences\n",
        id.c_str());
    return 0;
  }
  std::printf(
      "%s: Jacobian vs central finite differences at %d seeded points: worst entry error "
      "%.3e (%s), tolerance %.1e: %s\n",
      id.c_str(), points, r.worst_error, r.where.c_str(), tol, r.ok ? "ok" : "MISMATCH");
  return r.ok ? 0 : 1;
}

}  // namespace kron::cli
