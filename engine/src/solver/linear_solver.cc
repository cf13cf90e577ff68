#include "linear_solver.h"

#include <nvector/nvector_serial.h>

#include <utility>
#include <vector>

#include "fast_vector_ops.h"
#include "scoped_timer.h"

namespace kron::solver {
namespace {

struct Content {
  SparseLu* lu;
  LuTimes* times;
  NotFinite not_finite;
};
Content& Of(SUNLinearSolver s) { return *static_cast<Content*>(s->content); }

SUNLinearSolver_Type GetType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID GetId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int Setup(SUNLinearSolver s, SUNMatrix a) {
  const ScopedTimer timer(&Of(s).times->factor_s);
  return Of(s).lu->Factor(NewtonMatrixValues(a)) ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
}

// Solved in place in b, where IDA copies x next: neither x's zeros nor the copies into
// and out of it are written, and the Newton iteration's sign of b (−F) is the solve's
// (three passes over the unknowns a Newton iteration). A right-hand side that is not
// finite (a model's residual) shows in the answer, which the solve's last pass checks:
// the residual needs no pass of its own.
int Solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  const bool negated = TakeNegation(b);
  double* const values = N_VGetArrayPointer(b);  // IDA's other waiting operations run first
  bool finite;
  {
    const ScopedTimer timer(&Of(s).times->solve_s);
    finite = Of(s).lu->Solve(values, negated);
  }
  SolvedInPlace(x, b);
  if (finite) return SUNLS_SUCCESS;
  Of(s).not_finite(values);
  return SUNLS_PACKAGE_FAIL_UNREC;
}

int Free(SUNLinearSolver s) {
  delete &Of(s);
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

std::vector<double>* Values(SUNMatrix a) { return static_cast<std::vector<double>*>(a->content); }
SUNMatrix_ID MatrixId(SUNMatrix) { return SUNMATRIX_CUSTOM; }
int Zero(SUNMatrix) { return 0; }
void Destroy(SUNMatrix a) {
  delete Values(a);
  SUNMatFreeEmpty(a);
}
int Space(SUNMatrix a, long* real, long* integer) {
  *real = long(Values(a)->size()), *integer = 0;
  return 0;
}

}  // namespace

SUNMatrix MakeNewtonMatrix(size_t nnz, SUNContext ctx) {
  SUNMatrix a = SUNMatNewEmpty(ctx);
  if (!a) return nullptr;
  a->content = new std::vector<double>(nnz, 0.0);
  a->ops->getid = &MatrixId;
  a->ops->zero = &Zero;
  a->ops->destroy = &Destroy;
  a->ops->space = &Space;
  return a;
}

double* NewtonMatrixValues(SUNMatrix a) { return Values(a)->data(); }

SUNLinearSolver MakeLinearSolver(SparseLu* lu, LuTimes* times, SUNContext ctx,
                                 NotFinite not_finite) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (!s) return nullptr;
  s->content = new Content{lu, times, std::move(not_finite)};
  s->ops->gettype = &GetType;
  s->ops->getid = &GetId;
  s->ops->setup = &Setup;
  s->ops->solve = &Solve;
  s->ops->free = &Free;
  return s;
}

}  // namespace kron::solver
