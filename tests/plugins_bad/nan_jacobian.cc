// test.nan_jacobian_load: a constant-power load (eq. 2) with a sound residual and a
// Jacobian that is NaN from t = 0.5 s: the run must stop naming the entry's row and column.
#include <cmath>

#include "edited_model.h"
#include "load_constant_power/constant_power_load.h"

namespace {

struct NanJacobianLoad : kron::plugins::ConstantPowerLoad {
  static constexpr const char* kId = "test.nan_jacobian_load";
};

int NanJacobian(void*, const kron_batch* b, double t, double* d_y, double* d_yp, double*) {
  for (size_t k = 0; k < b->count; ++k) d_y[k] = t >= 0.5 ? std::nan("") : 0.0, d_yp[k] = 0.0;
  return 0;
}

}  // namespace

KRON_PLUGIN_ABI_NOTE;

extern "C" KRON_PLUGIN_EXPORT const kron_plugin* kron_plugin_entry(uint32_t major) {
  return kron::test::PluginWithEditedModel<NanJacobianLoad, [](kron_model& m) {
    m.jacobian = &NanJacobian;
  }>(major, "nan_jacobian");
}
