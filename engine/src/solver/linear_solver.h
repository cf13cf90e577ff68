// A SUNDIALS linear solver (direct, matrix-based) over kron's SparseLu.
//
// SUNLinSol_KLU repeats KLU's symbolic analysis whenever IDA re-initializes (after
// every event), although the pattern never changes. This adapter keeps one SparseLu,
// planned once for the study's pattern, for the whole run: events refactor numerically
// only, and on a radial network the tree elimination replaces KLU (sparse_lu.h).
//
// Its matrix is only the values in the study's pattern order: the pattern itself is the
// study's, and SUNSparseMatrix would hold a copy of it that IDA zeroes, and the Jacobian
// would copy back, at every Jacobian evaluation.
#ifndef KRON_ENGINE_SRC_SOLVER_LINEAR_SOLVER_H_
#define KRON_ENGINE_SRC_SOLVER_LINEAR_SOLVER_H_

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <functional>

#include "sparse_lu.h"

namespace kron::solver {

/// Seconds spent in the LU's factorizations and solves (IDA's copy of the right-hand side
/// and the vector operations it has waiting are not counted).
struct LuTimes {
  double factor_s = 0.0, solve_s = 0.0;
};

/// Called with the answer of a solve that is not finite, before the solve fails (IDA then
/// stops): the caller names the cause (a residual that is not finite, or a singular
/// matrix).
using NotFinite = std::function<void(const double* answer)>;

/// A SUNLinearSolver that factors with `lu` (not owned) the values of a matrix made by
/// MakeNewtonMatrix, adding its time to `times` (not owned). Free it with SUNLinSolFree.
SUNLinearSolver MakeLinearSolver(SparseLu* lu, LuTimes* times, SUNContext ctx,
                                 NotFinite not_finite);

/// A SUNMatrix of `nnz` values in pattern order (SUNMATRIX_CUSTOM; its zero operation
/// does nothing: the Jacobian function writes every value). Free it with SUNMatDestroy.
SUNMatrix MakeNewtonMatrix(size_t nnz, SUNContext ctx);
/// The values of a matrix made by MakeNewtonMatrix.
double* NewtonMatrixValues(SUNMatrix a);

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_LINEAR_SOLVER_H_
