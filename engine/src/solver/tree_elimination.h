// Direct LU of a matrix whose graph is a forest plus a few separator unknowns, in a
// fill-free elimination order.
//
// On a radial network without communication layers each unknown of the Newton matrix
// J = ∂F/∂y + c_j ∂F/∂y' is coupled to its own bus and to the buses next to it in the
// feeder. Eliminated leaves first (tree_ordering.h), an unknown j has, when
// its turn comes, at most one neighbour left: its parent p. Gaussian elimination is then
//
//   d_j = a_jj − Σ_children c  l_c u_c          (the pivot, once j's children are out)
//   l_j = a_pj / d_j,   u_j = a_jp              (L unit lower, U with d on its diagonal)
//
// and the solve of J x = b is one pass up the tree (y_p −= l_j y_j) and one down
// (x_j = (y_j − u_j x_p) / d_j): O(n) each, no symbolic analysis, no pivot search, no
// fill, 48 bytes per unknown, the factors rewritten in place at every refactorization.
//
// A border of at most 64 unknowns, ordered last, may be coupled to anything: the buses
// that break the cycles of a meshed network, the synchronous frequency of each island in
// the steady-state system. Each tree unknown then also carries the entries of its
// column and row in the border rows and columns (those of its subtree: the fill of the
// elimination climbs from a coupled bus to its root), each elimination updates the
// border block S by the outer product of them, and S, the Schur complement, is factored
// densely with partial pivoting at the end. Without a border none of this costs anything.
//
// Without row exchanges in the tree the elimination is only as stable as its pivots: a
// pivot below the caller's threshold τ (|d_j| < τ times the largest entry below it; with
// KLU's 10⁻³, where KLU would exchange rows), zero or not finite makes Factor return
// false, and the caller (sparse_lu.h) hands the matrix to KLU from then on.
#ifndef KRON_ENGINE_SRC_SOLVER_TREE_ELIMINATION_H_
#define KRON_ENGINE_SRC_SOLVER_TREE_ELIMINATION_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "../assembly/sparse_pattern.h"

namespace kron::solver {

class TreeElimination {
 public:
  static constexpr size_t kMaxBorder = 64;
  static constexpr int kFronts = 4;

  /// The elimination of `pattern` in `order` (order[k]: the unknown eliminated k-th),
  /// the last `border` of them (at most kMaxBorder) the dense border; null when a tree
  /// unknown has more than one tree neighbour left at its turn (the pattern is no forest
  /// in this order: a cycle outside the border, an order with a bus before a descendant), the
  /// border is too large, or the order is empty. Without a border the tree unknowns are
  /// then taken from kFronts stretches of the order at once (Interleaved in the .cc):
  /// the same factors and solves, to the bit.
  static std::unique_ptr<TreeElimination> Plan(const assembly::SparsePattern& pattern,
                                               const std::vector<int64_t>& order,
                                               size_t border = 0);
  ~TreeElimination();

  /// Factor the matrix with these values (in pattern order). False, with the factors
  /// left unusable, on a pivot below `threshold` (τ above) or a singular border.
  bool Factor(const double* values, double threshold);
  /// Overwrite b with A⁻¹ b, or with −A⁻¹ b when `negated` (the solve of −b). False
  /// when an entry of the answer is not finite (from such a b, or a singular matrix).
  bool Solve(double* b, bool negated = false) const;
  /// Entries of L and U, each with its diagonal, as KLU counts them (fill included).
  long FactorNonzeros() const { return factor_nonzeros_; }
  /// Frees the factors' values, keeping the plan (the next Factor allocates them again).
  void Release();
  /// The elimination order it was planned with (the tree's unknowns, then the border's).
  std::vector<int64_t> Order() const;

 private:
  // Plan's, in `order` as it is.
  static std::unique_ptr<TreeElimination> PlanInOrder(const assembly::SparsePattern& pattern,
                                                      const std::vector<int64_t>& order,
                                                      size_t border);
  // Solve's, the values it writes into b negated when kNegated (and read so).
  template <bool kNegated>
  bool SolveAs(double* b) const;
  TreeElimination() = default;
  // What the solve reads, in elimination order, one array each (the pass up the tree
  // reads l and the unknowns, the pass down u, 1/d and the unknowns: 40 bytes per
  // unknown and solve, not the 64 of one record read twice).
  struct Pivots {
    std::vector<double> l, u, inv_d;
    std::vector<double> border_l, border_u;  // per border entry: L(B_i, j) and U(j, B_i)
    std::vector<int32_t> var, parent_var;    // the unknown and its parent's (−1: a root)
  };
  struct Slots {          // where the factorization reads its values (−1: structurally zero)
    int32_t parent = -1;  // the parent's elimination position
    int32_t diag = -1, lower = -1, upper = -1;  // a_jj, a_pj, a_jp
  };
  struct BorderEntry {               // a tree unknown's entry in border row and column `index`
    int32_t lower = -1, upper = -1;  // the slots of a(B_i, j) and a(j, B_i); −1: fill
    int32_t in_parent = -1;          // the same border index's entry of the parent
    uint8_t index = 0;
  };
  struct Border;  // the dense block and its LU

  Pivots pivots_;
  std::vector<Slots> slots_;
  // With a border: tree position k's entries are entries_[first_[k], first_[k + 1]).
  std::vector<int32_t> first_;
  std::vector<BorderEntry> entries_;
  std::unique_ptr<Border> border_;
  long factor_nonzeros_ = 0;
};

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_TREE_ELIMINATION_H_
