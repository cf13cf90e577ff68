// KLU (SuiteSparse) on a fixed pattern: symbolic analysis once, then numeric
// factorization and cheap refactorizations with the same pivot sequence.
#ifndef KRON_ENGINE_SRC_SOLVER_KLU_SOLVER_H_
#define KRON_ENGINE_SRC_SOLVER_KLU_SOLVER_H_

#include <cstdint>
#include <vector>

#include "../assembly/sparse_pattern.h"

namespace kron::solver {

class KluSolver {
 public:
  /// Symbolic analysis of `pattern`: with KLU's own ordering (AMD), or with the given
  /// elimination order (rows and columns alike) when `order` is non-empty.
  explicit KluSolver(const assembly::SparsePattern& pattern, std::vector<int64_t> order = {});
  ~KluSolver();
  KluSolver(const KluSolver&) = delete;
  KluSolver& operator=(const KluSolver&) = delete;

  /// Factor the matrix with these values (in pattern order): the first call factors,
  /// later calls refactor with the same pivot order (and factor afresh only when the
  /// pivots have gone bad). False when singular.
  bool Factor(const double* values);
  /// Overwrite b with A⁻¹ b.
  void Solve(double* b);
  /// Entries of L and U, each with its diagonal (0 before the first Factor): on a
  /// fill-free order, the matrix's own nonzeros plus n.
  long FactorNonzeros() const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_KLU_SOLVER_H_
