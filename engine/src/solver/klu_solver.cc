#include "klu_solver.h"

#include <klu.h>

#include "kron/engine/error.h"

namespace kron::solver {

struct KluSolver::Impl {
  const assembly::SparsePattern& p;
  klu_common common;
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;
  explicit Impl(const assembly::SparsePattern& pattern) : p(pattern) {}
};

KluSolver::KluSolver(const assembly::SparsePattern& pattern, std::vector<int64_t> order)
    : impl_(new Impl(pattern)) {
  klu_defaults(&impl_->common);
  // KLU's int interface: the pattern's indices as they are (a SparsePattern numbers at
  // most 2³¹ − 1 of anything).
  auto* ap = const_cast<int32_t*>(pattern.colptr.data());
  auto* ai = const_cast<int32_t*>(pattern.rowind.data());
  std::vector<int32_t> given(order.begin(), order.end());
  const int n = int(pattern.n);
  impl_->symbolic = given.empty() ? klu_analyze(n, ap, ai, &impl_->common)
                                  : klu_analyze_given(n, ap, ai, given.data(), given.data(),
                                                      &impl_->common);
  if (!impl_->symbolic) {
    const int status = impl_->common.status;
    delete impl_;
    throw Error("KLU symbolic analysis failed (status " + std::to_string(status) + ")");
  }
}

KluSolver::~KluSolver() {
  if (impl_->numeric) klu_free_numeric(&impl_->numeric, &impl_->common);
  klu_free_symbolic(&impl_->symbolic, &impl_->common);
  delete impl_;
}

bool KluSolver::Factor(const double* values) {
  auto* ap = const_cast<int32_t*>(impl_->p.colptr.data());
  auto* ai = const_cast<int32_t*>(impl_->p.rowind.data());
  auto* ax = const_cast<double*>(values);
  if (impl_->numeric) {
    // Same pivots as before; redo the full factorization if they went bad.
    if (klu_refactor(ap, ai, ax, impl_->symbolic, impl_->numeric, &impl_->common) &&
        klu_rcond(impl_->symbolic, impl_->numeric, &impl_->common) && impl_->common.rcond > 1e-14)
      return true;
    klu_free_numeric(&impl_->numeric, &impl_->common);
  }
  impl_->numeric = klu_factor(ap, ai, ax, impl_->symbolic, &impl_->common);
  return impl_->numeric != nullptr && impl_->common.status == KLU_OK;
}

void KluSolver::Solve(double* b) {
  klu_solve(impl_->symbolic, impl_->numeric, int(impl_->p.n), 1, b, &impl_->common);
}

long KluSolver::FactorNonzeros() const {
  return impl_->numeric ? long(impl_->numeric->lnz + impl_->numeric->unz) : 0;
}

}  // namespace kron::solver
