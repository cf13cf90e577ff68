// test.droop_wrong_jacobian: the droop inverter with a hand Jacobian that has the sign of
// dF/dθ̇ wrong, so that the Jacobian check must fail.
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
  static const kron_model model = [] {
    kron_model m = kron::sdk::detail::MakeModel<DroopWrongJacobian>();
    m.jacobian = &WrongJacobian;
    return m;
  }();
  static const kron_plugin plugin{sizeof(kron_plugin), KRON_ABI_MAJOR, KRON_ABI_MINOR,
                                  "wrong_jacobian", 1, &model};
  return major == KRON_ABI_MAJOR ? &plugin : nullptr;
}
