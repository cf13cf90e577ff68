#include "linear_solver.h"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <cstring>

namespace kron::solver {
namespace {

SparseLu* Lu(SUNLinearSolver s) { return static_cast<SparseLu*>(s->content); }

SUNLinearSolver_Type GetType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID GetId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int Setup(SUNLinearSolver s, SUNMatrix a) {
  return Lu(s)->Factor(SUNSparseMatrix_Data(a)) ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
}

int Solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  const sunindextype n = N_VGetLength(b);
  double* xd = N_VGetArrayPointer(x);
  std::memcpy(xd, N_VGetArrayPointer(b), sizeof(double) * size_t(n));
  Lu(s)->Solve(xd);
  return SUNLS_SUCCESS;
}

int Free(SUNLinearSolver s) {
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver MakeLinearSolver(SparseLu* lu, SUNContext ctx) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (!s) return nullptr;
  s->content = lu;
  s->ops->gettype = &GetType;
  s->ops->getid = &GetId;
  s->ops->setup = &Setup;
  s->ops->solve = &Solve;
  s->ops->free = &Free;
  return s;
}

}  // namespace kron::solver
