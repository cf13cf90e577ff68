// The outside author's own test, through the C ABI and kron's test kit: the residual at
// a known equilibrium, and the Jacobian against central finite differences.
#include <cmath>
#include <cstdio>

#include "kron/sdk/testkit.h"

extern "C" const kron_plugin* kron_plugin_entry(uint32_t host_abi_major);

int main() {
  const kron_plugin* plugin = kron_plugin_entry(KRON_ABI_MAJOR);
  if (plugin == nullptr || plugin->n_models != 1) return std::puts("no model"), 1;
  const kron_model& m = plugin->models[0];

  // 0 = P* (1 + k_f θ̇) − P_e: with P* = −0.5, k_f = 0.1, θ̇ = −0.2 the load draws
  // 0.5 · 0.98 = 0.49 pu, so P_e = −0.49 balances the row.
  const double params[2] = {-0.5, 0.1}, y = 0.3, yp = -0.2, p_e = -0.49;
  double r = 0;
  const kron_batch b{sizeof b, 1, params, &y, &yp, nullptr};
  m.residual(m.model_data, &b, 0.0, &r);
  if (std::abs(r + p_e) > 1e-15) return std::printf("residual %g at the equilibrium\n", r + p_e), 1;

  const kron::testkit::JacobianCheckReport rep = kron::testkit::CheckJacobian(m);
  std::printf("%s: worst Jacobian entry error %.2e (%s)\n", m.id, rep.worst_error,
              rep.ok ? "ok" : "MISMATCH");
  return rep.ok ? 0 : 1;
}
