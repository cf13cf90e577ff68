// The ABI 1.3 extensions of a model (kron_plugin.h): checked when its plugin loads, read
// when a study binds it. A model without kron.roles/1 is read by the ABI 1.2 conventions.
#ifndef KRON_ENGINE_SRC_PLUGINS_EXTENSIONS_H_
#define KRON_ENGINE_SRC_PLUGINS_EXTENSIONS_H_

#include <array>
#include <string>

#include "kron/abi/kron_plugin.h"

namespace kron::plugins {

/// What a model's parameters mean, and what it needs of its layer.
struct ModelRoles {
  std::array<long, KRON_ROLE_COUNT> param;  ///< per kron_role: parameter index, or −1
  uint32_t layer_needs = 0;                 ///< kron_layer_need flags
  bool declared = false;                    ///< from kron.roles/1 (else by name, ABI 1.2)
  ModelRoles() { param.fill(-1); }
};

/// "" when the model's extensions are usable, else why not: an extension it lists in a
/// version this engine does not read, a listed one get_extension does not return, a
/// role out of range or declared twice, a parameter index out of range.
std::string CheckExtensions(const kron_model& m);

/// The model's roles (of a model CheckExtensions accepted).
ModelRoles RolesOf(const kron_model& m);

/// The model's kron.events/1 table, or null when it does not offer one.
const kron_events_ext* EventsOf(const kron_model& m);

/// The name of a role: "droop", "power setpoint", ...
const char* RoleName(int role);

}  // namespace kron::plugins

#endif  // KRON_ENGINE_SRC_PLUGINS_EXTENSIONS_H_
