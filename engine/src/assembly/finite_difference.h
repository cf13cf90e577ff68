// The engine default for a model without a Jacobian callback: central finite
// differences of its batched residual. Instances are independent, so one batched call
// perturbs the same local quantity of every instance at once: 2 (2 nv + ni) residual
// calls per node model type, 2 (2 nq) per edge model type, whatever the instance count.
#ifndef KRON_ENGINE_SRC_ASSEMBLY_FINITE_DIFFERENCE_H_
#define KRON_ENGINE_SRC_ASSEMBLY_FINITE_DIFFERENCE_H_

#include <vector>

#include "kron/abi/kron_plugin.h"

namespace kron::assembly {

/// Scratch space, sized on first use.
struct FiniteDifferenceScratch {
  std::vector<double> y, yp, in, res_plus, res_minus, step;
};

/// Node model: fills d_y, d_yp (count × nv × nv) and d_in (count × nv × ni).
int NodeJacobianByDifferences(const kron_model& m, const kron_batch& b, size_t nv, size_t ni,
                              double t, double* d_y, double* d_yp, double* d_in,
                              FiniteDifferenceScratch& s);

/// Edge model with nq port quantities: fills d (count × 2nq × 2nq).
int EdgeJacobianByDifferences(const kron_model& m, const kron_batch& b, size_t nq, double t,
                              double* d, FiniteDifferenceScratch& s);

}  // namespace kron::assembly

#endif  // KRON_ENGINE_SRC_ASSEMBLY_FINITE_DIFFERENCE_H_
