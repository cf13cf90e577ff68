// test.droop_wrong_jacobian: the droop inverter with a hand Jacobian that has the sign of
// dF/dθ̇ wrong, so that the Jacobian check must fail.
#include "edited_model.h"
#include "inverter_droop/droop_inverter.h"

namespace {

struct DroopWrongJacobian : kron::plugins::DroopInverter {
  static constexpr const char* kId = "test.droop_wrong_jacobian";
};

// F = D θ̇ − P* − u: dF/dθ = 0, dF/dθ̇ = D (here wrongly −D), dF/du = −1.
int WrongJacobian(void*, const kron_batch* b, double, double* d_y, double* d_yp, double* d_in) {
  for (size_t k = 0; k < b->count; ++k) {
    d_y[k] = 0.0;
    d_yp[k] = -b->params[k * 3 + DroopWrongJacobian::kD];
    d_in[k] = -1.0;
  }
  return 0;
}

}  // namespace

KRON_PLUGIN_ABI_NOTE;

extern "C" KRON_PLUGIN_EXPORT const kron_plugin* kron_plugin_entry(uint32_t major) {
  return kron::test::PluginWithEditedModel<DroopWrongJacobian, [](kron_model& m) {
    m.jacobian = &WrongJacobian;
  }>(major, "wrong_jacobian");
}
