// test.ramping_load: a constant-power load whose demand ramps up without bound after
// t = 0.5 s (P*(t) = P* (1 + 10 (t − 0.5))), so that the network loses its
// synchronized solution and the solver must fail, with a useful report.
#include <algorithm>

#include "edited_model.h"
#include "load_constant_power/constant_power_load.h"

namespace {

struct RampingLoad : kron::plugins::ConstantPowerLoad {
  static constexpr const char* kId = "test.ramping_load";
};

int RampingResidual(void*, const kron_batch* b, double t, double* res) {
  const double scale = 1.0 + 10.0 * std::max(0.0, t - 0.5);
  for (size_t k = 0; k < b->count; ++k) res[k] = -b->params[k] * scale;
  return 0;
}

}  // namespace

KRON_PLUGIN_ABI_NOTE;

extern "C" KRON_PLUGIN_EXPORT const kron_plugin* kron_plugin_entry(uint32_t major) {
  return kron::test::PluginWithEditedModel<RampingLoad, [](kron_model& m) {
    m.residual = &RampingResidual;
  }>(major, "ramping_load");
}
