// Refused when its plugin loads: it offers kron.roles/9, a version this engine does not
// read.
#include "../plugins_bad/edited_model.h"
#include "inverter_droop/droop_inverter.h"

namespace {

struct FutureDroop : kron::plugins::DroopInverter {
  static constexpr const char* kId = "test.future_droop";
};

const char* const kIds[] = {"kron.roles/9", nullptr};

}  // namespace

KRON_PLUGIN_ABI_NOTE;

extern "C" KRON_PLUGIN_EXPORT const kron_plugin* kron_plugin_entry(uint32_t major) {
  return kron::test::PluginWithEditedModel<FutureDroop, [](kron_model& m) {
    m.extensions = kIds;
  }>(major, "extension_v9");
}
