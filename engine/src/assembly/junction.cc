#include "junction.h"

#include <algorithm>

namespace kron::assembly {

Junction::Junction(std::vector<std::string> quantities, std::vector<uint32_t> flags,
                   std::vector<double> nominal)
    : names_(std::move(quantities)) {
  const size_t n = names_.size();
  for (size_t q = 0; q < n; ++q) {
    vars_.push_back({sizeof(kron_var_spec), names_[q].c_str(), "", KRON_VAR_ALGEBRAIC, flags[q]});
    quantities_.push_back(
        {sizeof(kron_port_quantity), names_[q].c_str(), int32_t(q), int32_t(q), 1.0, nominal[q]});
  }
  port_ = {sizeof(kron_port_spec), "electrical", uint32_t(n), quantities_.data()};
  model_.struct_size = sizeof(kron_model);
  model_.id = kId;
  model_.version = "1.0.0";
  model_.doc = "Passive junction: 0 = the sum of the flows of the lines at the bus.";
  model_.kind = KRON_MODEL_NODE;
  model_.model_data = this;
  model_.bind = &Bind;
  model_.residual = &Residual;
  model_.jacobian = &Jacobian;
}

int Junction::Bind(void* self, kron_layout* layout, char*, size_t) {
  const Junction& j = *static_cast<const Junction*>(self);
  layout->n_vars = uint32_t(j.vars_.size());
  layout->vars = j.vars_.data();
  layout->n_ports = 1;
  layout->ports = &j.port_;
  return 0;
}

int Junction::Residual(void* self, const kron_batch* batch, double, double* res) {
  std::fill_n(res, batch->count * static_cast<const Junction*>(self)->vars_.size(), 0.0);
  return 0;
}

int Junction::Jacobian(void* self, const kron_batch* batch, double, double* d_y, double* d_yp,
                       double*) {
  const size_t nv = static_cast<const Junction*>(self)->vars_.size();
  std::fill_n(d_y, batch->count * nv * nv, 0.0);
  std::fill_n(d_yp, batch->count * nv * nv, 0.0);
  return 0;
}

}  // namespace kron::assembly
