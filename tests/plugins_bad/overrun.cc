// test.overrun_load: a constant-power load (eq. 2) whose residual writes one row more than
// it declares (res[count], past the batch): `kron plugins check` and
// testkit::CheckJacobian must report it.
#include "edited_model.h"
#include "load_constant_power/constant_power_load.h"

namespace {

struct OverrunLoad : kron::plugins::ConstantPowerLoad {
  static constexpr const char* kId = "test.overrun_load";
};

int OverrunResidual(void*, const kron_batch* b, double, double* res) {
  for (size_t k = 0; k <= b->count; ++k) res[k] = -b->params[0];  // one too many
  return 0;
}

}  // namespace

KRON_PLUGIN_ABI_NOTE;

extern "C" KRON_PLUGIN_EXPORT const kron_plugin* kron_plugin_entry(uint32_t major) {
  return kron::test::PluginWithEditedModel<OverrunLoad, [](kron_model& m) {
    m.residual = &OverrunResidual;
  }>(major, "overrun");
}
