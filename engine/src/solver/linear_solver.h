// A SUNDIALS linear solver (direct, matrix-based) over kron's SparseLu.
//
// SUNLinSol_KLU repeats KLU's symbolic analysis whenever IDA re-initializes (after
// every event), although the pattern never changes. This adapter keeps one SparseLu,
// planned once for the study's pattern, for the whole run: events refactor numerically
// only, and on a radial network the tree elimination replaces KLU (sparse_lu.h).
#ifndef KRON_ENGINE_SRC_SOLVER_LINEAR_SOLVER_H_
#define KRON_ENGINE_SRC_SOLVER_LINEAR_SOLVER_H_

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include "sparse_lu.h"

namespace kron::solver {

/// A SUNLinearSolver that factors with `lu` (not owned). Free it with SUNLinSolFree.
SUNLinearSolver MakeLinearSolver(SparseLu* lu, SUNContext ctx);

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_LINEAR_SOLVER_H_
