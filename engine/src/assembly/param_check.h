// A parameter value checked against its model's schema, and the model's parameter names
// for messages (used when a study is bound and when a context changes a parameter).
#ifndef KRON_ENGINE_SRC_ASSEMBLY_PARAM_CHECK_H_
#define KRON_ENGINE_SRC_ASSEMBLY_PARAM_CHECK_H_

#include <cmath>
#include <string>

#include "../io/number.h"
#include "kron/abi/kron_plugin.h"
#include "kron/engine/error.h"

namespace kron::assembly {

// Refuses NaN and values outside the declared bounds, naming the element; `context`
// is called only to build the message.
template <class Where>
void CheckParam(const kron_param_spec& s, double v, const Where& context) {
  const bool lo_x = s.flags & KRON_PARAM_MIN_EXCLUSIVE, hi_x = s.flags & KRON_PARAM_MAX_EXCLUSIVE;
  const bool finite = std::isfinite(v);
  const bool low = lo_x ? !(v > s.min_value) : !(v >= s.min_value);
  const bool high = hi_x ? !(v < s.max_value) : !(v <= s.max_value);
  if (finite && !low && !high) return;
  const std::string head = std::string(context()) + ": parameter " + s.name + " = " + io::Num(v);
  if (!finite) throw Error(head + " is not a finite number");
  if (low)
    throw Error(head + " is out of bounds: must be " + (lo_x ? "> " : ">= ") +
                io::Num(s.min_value) + " " + s.unit);
  throw Error(head + " is out of bounds: must be " + (hi_x ? "< " : "<= ") + io::Num(s.max_value) +
              " " + s.unit);
}

/// The index of parameter `name` of a model, or −1.
inline long ParamIndex(const kron_model& m, const std::string& name) {
  for (uint32_t p = 0; p < m.n_params; ++p)
    if (name == m.params[p].name) return long(p);
  return -1;
}

inline std::string KnownParams(const kron_model& m) {
  std::string s;
  for (uint32_t k = 0; k < m.n_params; ++k) s += (k ? ", " : "") + std::string(m.params[k].name);
  return s.empty() ? "none" : s;
}

}  // namespace kron::assembly

#endif  // KRON_ENGINE_SRC_ASSEMBLY_PARAM_CHECK_H_
