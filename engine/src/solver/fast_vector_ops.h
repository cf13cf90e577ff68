// Faster kernels for the vector operations IDA spends most of its own time in, installed
// into the operation table of a serial N_Vector (SUNDIALS supports replacing any of
// them). Measured on Debian's SUNDIALS 6.4 build (docs/performance.md): its weighted
// RMS norm runs one long chain of dependent additions, 7 ns per entry; its linear sum and
// scale are about twice as slow as a plain loop, and without its fused operations a
// linear combination of k vectors (IDA's predictor, every step) is a scale and k − 1
// linear sums, each reading and writing the result again; the linear sums of a vector
// array (its history's update, every step) are as many passes over memory. The
// replacements compute the same quantities (the norms with four partial sums instead of
// one, so the last bits of rounding differ; the linear combination and the array's sums
// in the fallback's own order, to the bit) and are deterministic.
#ifndef KRON_ENGINE_SRC_SOLVER_FAST_VECTOR_OPS_H_
#define KRON_ENGINE_SRC_SOLVER_FAST_VECTOR_OPS_H_

#include <sundials/sundials_nvector.h>

namespace kron::solver {

/// Install the kernels into `v` (and so into every vector IDA clones from it).
void UseFastVectorOps(N_Vector v);

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_FAST_VECTOR_OPS_H_
