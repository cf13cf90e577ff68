// For the test plugins that break one rule on purpose: the plugin table of an SDK model
// with one callback replaced.
#ifndef KRON_TESTS_PLUGINS_BAD_EDITED_MODEL_H_
#define KRON_TESTS_PLUGINS_BAD_EDITED_MODEL_H_

#include "kron/sdk/model.h"

namespace kron::test {

/// The table of model M after `Edit(kron_model&)`, or nullptr for another ABI major.
template <class M, auto Edit>
const kron_plugin* PluginWithEditedModel(uint32_t host_abi_major, const char* name) {
  static const kron_model model = [] {
    kron_model m = sdk::detail::MakeModel<M>();
    Edit(m);
    return m;
  }();
  static const kron_plugin plugin{
      sizeof(kron_plugin), KRON_ABI_MAJOR, KRON_ABI_MINOR, name, 1, &model};
  return host_abi_major == KRON_ABI_MAJOR ? &plugin : nullptr;
}

}  // namespace kron::test

#endif  // KRON_TESTS_PLUGINS_BAD_EDITED_MODEL_H_
