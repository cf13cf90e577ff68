// A SUNDIALS linear solver (direct, matrix-based) over kron's KluSolver.
//
// SUNLinSol_KLU repeats KLU's symbolic analysis whenever IDA re-initializes (after
// every event), although the pattern never changes. This adapter keeps one KluSolver,
// analyzed once for the study's pattern, for the whole run: events refactor
// numerically only.
#ifndef KRON_ENGINE_SRC_SOLVER_KLU_LINEAR_SOLVER_H_
#define KRON_ENGINE_SRC_SOLVER_KLU_LINEAR_SOLVER_H_

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include "klu_solver.h"

namespace kron::solver {

/// A SUNLinearSolver that factors with `klu` (not owned). Free it with SUNLinSolFree.
SUNLinearSolver MakeKluLinearSolver(KluSolver* klu, SUNContext ctx);

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_KLU_LINEAR_SOLVER_H_
