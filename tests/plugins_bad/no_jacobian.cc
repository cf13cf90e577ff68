// test.droop_no_jacobian: the droop inverter without a Jacobian callback, so that the
// engine's finite-difference default is used.
#include "edited_model.h"
#include "inverter_droop/droop_inverter.h"

namespace {
struct DroopNoJacobian : kron::plugins::DroopInverter {
  static constexpr const char* kId = "test.droop_no_jacobian";
};
}  // namespace

KRON_PLUGIN_ABI_NOTE;

extern "C" KRON_PLUGIN_EXPORT const kron_plugin* kron_plugin_entry(uint32_t major) {
  return kron::test::PluginWithEditedModel<DroopNoJacobian, [](kron_model& m) {
    m.jacobian = nullptr;
  }>(major, "no_jacobian");
}
