// test.droop_no_jacobian: the droop inverter without a Jacobian callback, so that the
// engine's finite-difference default is used.
#include "inverter_droop/droop_inverter.h"

namespace {
struct DroopNoJacobian : kron::plugins::DroopInverter {
  static constexpr const char* kId = "test.droop_no_jacobian";
};
}  // namespace

KRON_PLUGIN_ABI_NOTE;

extern "C" KRON_PLUGIN_EXPORT const kron_plugin* kron_plugin_entry(uint32_t major) {
  static const kron_model model = [] {
    kron_model m = kron::sdk::detail::MakeModel<DroopNoJacobian>();
    m.jacobian = nullptr;
    return m;
  }();
  static const kron_plugin plugin{sizeof(kron_plugin), KRON_ABI_MAJOR, KRON_ABI_MINOR,
                                  "no_jacobian", 1, &model};
  return major == KRON_ABI_MAJOR ? &plugin : nullptr;
}
