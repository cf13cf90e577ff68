// Arrays of ABI structs as a plugin laid them out. Within ABI major 1 a struct grows by
// appending fields, and a plugin lays out its arrays with its own struct size: element k
// starts k × struct_size bytes in, which is not the engine's sizeof when the plugin was
// built for another minor. The engine copies such arrays into its own layout, the fields
// the plugin does not know zeroed and struct_size kept (it says which fields are set).
#ifndef KRON_ENGINE_SRC_PLUGINS_ABI_ARRAYS_H_
#define KRON_ENGINE_SRC_PLUGINS_ABI_ARRAYS_H_

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <vector>

#include "kron/abi/kron_plugin.h"

namespace kron::plugins {

/// The ABI 1.0 size of each array element type: the smallest struct_size accepted.
template <class T>
constexpr size_t MinimumAbiSize() {
  if constexpr (std::is_same_v<T, kron_output_spec>) return offsetof(kron_output_spec, gain);
  if constexpr (std::is_same_v<T, kron_port_quantity>) return offsetof(kron_port_quantity, nominal);
  if constexpr (std::is_same_v<T, kron_target_spec>) return offsetof(kron_target_spec, role);
  if constexpr (std::is_same_v<T, kron_model>) return offsetof(kron_model, extensions);
  return sizeof(T);
}

/// Copy `count` elements laid out with the stride of the first one's struct_size. False
/// when the array is missing or its struct_size is below the ABI 1.0 size.
template <class T>
bool CopyAbiArray(const T* array, size_t count, std::vector<T>* out) {
  out->assign(count, T{});
  if (count == 0) return true;
  if (array == nullptr || array->struct_size < MinimumAbiSize<T>()) return false;
  const size_t stride = array->struct_size;
  const char* base = reinterpret_cast<const char*>(array);
  for (size_t k = 0; k < count; ++k)
    std::memcpy(&(*out)[k], base + k * stride, std::min(stride, sizeof(T)));
  return true;
}

}  // namespace kron::plugins

#endif  // KRON_ENGINE_SRC_PLUGINS_ABI_ARRAYS_H_
