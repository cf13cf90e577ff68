// The sparse LU every Newton iteration of kron factors with: the tree elimination
// (tree_elimination.h) where the pattern is a forest in the given elimination order, the
// static-pivot elimination (static_pivot_lu.h, in the given order or AMD's) where its fill
// stays small, KLU otherwise. The pattern and the order are fixed for the solver's life;
// the values change at each Factor.
//
// When either elimination meets a pivot KLU would not take, KLU (analyzed for the same
// order, with its partial pivoting) takes over the matrix for the rest of the solver's
// life, so a run never depends on an unpivoted factorization it could not trust. A
// caller that checks every solve's effect (a Newton iteration to a residual norm, as the
// steady state's) may take smaller pivots, as static pivoting with iterative refinement
// does, and hand the matrix to KLU itself when the iteration does not converge.
#ifndef KRON_ENGINE_SRC_SOLVER_SPARSE_LU_H_
#define KRON_ENGINE_SRC_SOLVER_SPARSE_LU_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "../assembly/sparse_pattern.h"
#include "elimination.h"
#include "static_pivot_lu.h"

namespace kron::solver {

class KluSolver;
class TreeElimination;

class SparseLu {
 public:
  static constexpr double kKluThreshold = 1e-3;  // KLU's partial-pivoting tolerance

  /// `elimination`: the order (rows and columns alike; empty: AMD's) and its border.
  /// `method`: "auto" (an elimination where one applies) or "klu" ([solver]
  /// linear_solver; KLU's border is no different from the rest of its order).
  /// `pivot_threshold`: the smallest pivot the eliminations take, relative to the
  /// largest entry below it (tree_elimination.h, static_pivot_lu.h).
  SparseLu(const assembly::SparsePattern& pattern, const Elimination& elimination,
           const std::string& method = "auto", double pivot_threshold = kKluThreshold);
  ~SparseLu();
  SparseLu(const SparseLu&) = delete;
  SparseLu& operator=(const SparseLu&) = delete;

  /// Factor the matrix with these values (in pattern order). False when singular.
  bool Factor(const double* values);
  /// Overwrite b with A⁻¹ b, by the last successful Factor (or FactorAppended: then b
  /// holds the appended unknowns' values too); with −A⁻¹ b when `negated`, the solve of −b
  /// without a pass to negate it. False when an entry of the answer is not finite (NaN or
  /// infinite: from such a b, or a singular matrix), found in the solve's last pass.
  bool Solve(double* b, bool negated = false);
  /// Entries of L and U, each with its diagonal (KLU's: 0 before its first Factor).
  long FactorNonzeros() const;
  /// Frees the eliminations' factor values, keeping the plan (KLU keeps its numeric
  /// factorization, to refactor): memory not held between solves far apart (the steady
  /// state's checks after events). The next Factor allocates again.
  void Release();
  /// KLU factors from the next Factor on, in the elimination's order.
  void UseKlu();
  /// The static-pivot elimination's border (empty when another method factors).
  std::vector<int64_t> StaticBorder() const;
  /// Factor by the static-pivot elimination at `threshold` with unknowns appended
  /// (static_pivot_lu.h); Solve then takes n + appended.count values. False, keeping the
  /// method, when it refuses or another method factors (the factors then unusable): the
  /// caller, sharing the integrator's solver for another matrix (the steady state's),
  /// falls back on its own, and the integrator factors anew before its next solve.
  bool FactorAppended(const double* values, double threshold,
                      const StaticPivotLu::Appended& appended);
  /// Frees what FactorAppended holds for the appended unknowns (their columns through L).
  void ReleaseAppended();
  /// "tree", "static" or "klu": which one factors now.
  const char* method() const { return tree_ ? "tree" : static_ ? "static" : "klu"; }

 private:
  const assembly::SparsePattern& pattern_;
  double pivot_threshold_;
  std::unique_ptr<TreeElimination> tree_;
  std::unique_ptr<StaticPivotLu> static_;
  std::unique_ptr<KluSolver> klu_;
};

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_SPARSE_LU_H_
