#include "extensions.h"

#include <cstddef>
#include <cstring>

namespace kron::plugins {
namespace {

// The extensions this engine reads, with their versions.
constexpr const char* kKnown[] = {KRON_EXT_ROLES, KRON_EXT_EVENTS};

bool HasExtensionFields(const kron_model& m) {
  return m.struct_size >= offsetof(kron_model, get_extension) + sizeof(m.get_extension);
}

bool Offers(const kron_model& m, const char* id) {
  if (!HasExtensionFields(m) || !m.extensions) return false;
  for (const char* const* e = m.extensions; *e; ++e)
    if (std::strcmp(*e, id) == 0) return true;
  return false;
}

template <class T>
const T* Table(const kron_model& m, const char* id) {
  if (!Offers(m, id) || !m.get_extension) return nullptr;
  return static_cast<const T*>(m.get_extension(m.model_data, id));
}

}  // namespace

const char* RoleName(int role) {
  switch (role) {
    case KRON_ROLE_DROOP:
      return "droop";
    case KRON_ROLE_POWER_SETPOINT:
      return "power setpoint";
    case KRON_ROLE_RATING:
      return "rating";
    case KRON_ROLE_COST:
      return "cost";
    case KRON_ROLE_VOLTAGE_SETPOINT:
      return "voltage setpoint";
    default:
      return "none";
  }
}

std::string CheckExtensions(const kron_model& m) {
  if (!HasExtensionFields(m) || !m.extensions) return "";
  for (const char* const* e = m.extensions; *e; ++e) {
    const std::string id = *e;
    const std::string name = id.substr(0, id.find('/'));
    bool known = false, other_version = false;
    for (const char* k : kKnown) {
      const std::string kid = k;
      known |= id == kid;
      other_version |= name == kid.substr(0, kid.find('/')) && id != kid;
    }
    if (other_version) {
      std::string read;
      for (const char* k : kKnown)
        if (std::string(k).rfind(name + "/", 0) == 0) read = k;
      return "offers extension " + id + ", a version this engine does not read (it reads " + read +
             ")";
    }
    if (known && (!m.get_extension || !m.get_extension(m.model_data, id.c_str())))
      return "lists extension " + id + " but get_extension returns no table for it";
  }
  if (const auto* r = Table<kron_roles_ext>(m, KRON_EXT_ROLES)) {
    if (r->struct_size < sizeof(kron_roles_ext)) return "kron.roles/1 table too short";
    if (r->n_params > 0 && r->params == nullptr) return "kron.roles/1 has no parameter table";
    int seen[KRON_ROLE_COUNT] = {0};
    for (uint32_t i = 0; i < r->n_params; ++i) {
      const kron_param_role& pr = r->params[i];
      if (pr.param < 0 || uint32_t(pr.param) >= m.n_params)
        return "kron.roles/1 names parameter " + std::to_string(pr.param) + ", out of range";
      if (pr.role <= KRON_ROLE_NONE || pr.role >= KRON_ROLE_COUNT)
        return "kron.roles/1 gives parameter '" + std::string(m.params[pr.param].name) +
               "' the unknown role " + std::to_string(pr.role);
      if (seen[pr.role]++)
        return "kron.roles/1 declares the role '" + std::string(RoleName(pr.role)) +
               "' twice (parameter '" + m.params[pr.param].name + "' and an earlier one)";
    }
  }
  if (const auto* ev = Table<kron_events_ext>(m, KRON_EXT_EVENTS)) {
    if (ev->struct_size < sizeof(kron_events_ext) || !ev->event)
      return "kron.events/1 table too short or without its callback";
    if (ev->n_targets > 0 && ev->targets == nullptr) return "kron.events/1 has no target table";
    if (ev->period_param >= int32_t(m.n_params))
      return "kron.events/1 names period parameter " + std::to_string(ev->period_param) +
             ", out of range";
  }
  return "";
}

ModelRoles RolesOf(const kron_model& m) {
  ModelRoles out;
  if (const auto* r = Table<kron_roles_ext>(m, KRON_EXT_ROLES)) {
    out.declared = true;
    out.layer_needs = r->layer_needs;
    for (uint32_t i = 0; i < r->n_params; ++i) out.param[r->params[i].role] = r->params[i].param;
    return out;
  }
  // ABI 1.2: the names the engine's analyses used, and every layer held to be connected.
  static constexpr std::pair<const char*, int> kByName[] = {{"D", KRON_ROLE_DROOP},
                                                            {"P_star", KRON_ROLE_POWER_SETPOINT},
                                                            {"rating", KRON_ROLE_RATING},
                                                            {"alpha", KRON_ROLE_COST},
                                                            {"E_star", KRON_ROLE_VOLTAGE_SETPOINT}};
  for (uint32_t p = 0; p < m.n_params; ++p)
    for (const auto& [name, role] : kByName)
      if (std::strcmp(m.params[p].name, name) == 0) out.param[role] = p;
  out.layer_needs = KRON_NEED_CONNECTED_LAYER;
  return out;
}

const kron_events_ext* EventsOf(const kron_model& m) {
  return Table<kron_events_ext>(m, KRON_EXT_EVENTS);
}

}  // namespace kron::plugins
