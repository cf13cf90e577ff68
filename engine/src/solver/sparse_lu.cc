#include "sparse_lu.h"

#include "klu_solver.h"
#include "static_pivot_lu.h"
#include "tree_elimination.h"

namespace kron::solver {

SparseLu::SparseLu(const assembly::SparsePattern& pattern, const Elimination& elimination,
                   const std::string& method, double pivot_threshold)
    : pattern_(pattern), pivot_threshold_(pivot_threshold) {
  if (method != "klu") {
    tree_ = TreeElimination::Plan(pattern_, elimination.order, elimination.border);
    if (!tree_) static_ = StaticPivotLu::Plan(pattern_, elimination);
  }
  if (!tree_ && !static_) klu_ = std::make_unique<KluSolver>(pattern_, elimination.order);
}

SparseLu::~SparseLu() = default;

bool SparseLu::Factor(const double* values) {
  if (tree_ && tree_->Factor(values, pivot_threshold_)) return true;
  if (static_ && static_->Factor(values, pivot_threshold_)) return true;
  UseKlu();
  return klu_->Factor(values);
}

std::vector<int64_t> SparseLu::StaticBorder() const {
  return static_ ? static_->Border() : std::vector<int64_t>{};
}

bool SparseLu::FactorAppended(const double* values, double threshold,
                              const StaticPivotLu::Appended& appended) {
  return static_ && static_->Factor(values, threshold, appended);
}

void SparseLu::ReleaseAppended() {
  if (static_) static_->ReleaseAppended();
}

void SparseLu::UseKlu() {
  if (klu_) return;
  klu_ = std::make_unique<KluSolver>(pattern_, tree_ ? tree_->Order() : static_->Order());
  tree_.reset(), static_.reset();
}

bool SparseLu::Solve(double* b, bool negated) {
  if (tree_) return tree_->Solve(b, negated);
  if (static_) return static_->Solve(b, negated);
  klu_->Solve(b);
  double finite = 0.0;
  for (int64_t i = 0; i < pattern_.n; ++i) {
    if (negated) b[i] = -b[i];
    finite += b[i] - b[i];
  }
  return finite == 0.0;
}

// KLU's numeric factorization stays: a fresh one (its pivot search and fill) cost 0.6 s
// more per check after an event than a refactorization, at 10⁶ buses with DAPI.
void SparseLu::Release() {
  if (tree_) tree_->Release();
  if (static_) static_->Release();
}

long SparseLu::FactorNonzeros() const {
  return tree_ ? tree_->FactorNonzeros()
               : static_ ? static_->FactorNonzeros() : klu_->FactorNonzeros();
}

}  // namespace kron::solver
