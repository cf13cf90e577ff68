// Weighted root-mean-square norms for IDA's serial vectors, with four independent
// partial sums instead of one: the same result up to rounding, without the one long
// chain of dependent additions that makes the stock kernel latency-bound. IDA takes
// several of these norms per step over the whole state, so at 10⁶ buses they are a
// large share of an integration step (docs/performance.md).
#ifndef KRON_ENGINE_SRC_SOLVER_FAST_NORMS_H_
#define KRON_ENGINE_SRC_SOLVER_FAST_NORMS_H_

#include <sundials/sundials_nvector.h>

namespace kron::solver {

/// Replace the WRMS norm operations of `v` (and of every vector cloned from it).
void UseFastNorms(N_Vector v);

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_FAST_NORMS_H_
