// kron.bus.junction — the engine's own node for a bus with no device: a passive
// junction, one algebraic variable per quantity the lines carry, whose rows hold only
// the flows the engine adds:
//
//     0 = Σ_lines flow        (for the electrical layer: 0 = P_e,i, and 0 = Q_e,i on AC lines)
//
// The variables take the name, flags and nominal value of the same quantity at the
// study's devices (θ rotating at 0, E at 1 pu), so a junction is a bus of the Kron
// reduction (Section II of the paper) kept in the state.
#ifndef KRON_ENGINE_SRC_ASSEMBLY_JUNCTION_H_
#define KRON_ENGINE_SRC_ASSEMBLY_JUNCTION_H_

#include <string>
#include <vector>

#include "kron/abi/kron_plugin.h"

namespace kron::assembly {

class Junction {
 public:
  static constexpr const char* kId = "kron.bus.junction";
  /// One variable per name in `quantities`, each flagged `flags` and starting at `nominal`.
  Junction(std::vector<std::string> quantities, std::vector<uint32_t> flags,
           std::vector<double> nominal);
  Junction(const Junction&) = delete;
  Junction& operator=(const Junction&) = delete;
  const kron_model& model() const { return model_; }

 private:
  static int Bind(void* self, kron_layout* layout, char* err, size_t err_len);
  static int Residual(void* self, const kron_batch* batch, double t, double* res);
  static int Jacobian(void* self, const kron_batch* batch, double t, double* d_y, double* d_yp,
                      double* d_in);
  std::vector<std::string> names_;
  std::vector<kron_var_spec> vars_;
  std::vector<kron_port_quantity> quantities_;
  kron_port_spec port_{};
  kron_model model_{};
};

}  // namespace kron::assembly

#endif  // KRON_ENGINE_SRC_ASSEMBLY_JUNCTION_H_
