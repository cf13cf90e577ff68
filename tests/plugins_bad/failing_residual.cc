// test.failing_load: a constant-power load (eq. 2) whose residual returns the fatal code
// −7 at t ≥ 0.5 s: the run must stop naming the model and the code.
#include "edited_model.h"
#include "load_constant_power/constant_power_load.h"

namespace {

struct FailingLoad : kron::plugins::ConstantPowerLoad {
  static constexpr const char* kId = "test.failing_load";
};

int FailingResidual(void*, const kron_batch* b, double t, double* res) {
  if (t >= 0.5) return -7;
  for (size_t k = 0; k < b->count; ++k) res[k] = -b->params[k];
  return 0;
}

}  // namespace

KRON_PLUGIN_ABI_NOTE;

extern "C" KRON_PLUGIN_EXPORT const kron_plugin* kron_plugin_entry(uint32_t major) {
  return kron::test::PluginWithEditedModel<FailingLoad, [](kron_model& m) {
    m.residual = &FailingResidual;
  }>(major, "failing_residual");
}
