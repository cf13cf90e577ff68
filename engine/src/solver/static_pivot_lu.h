// Direct LU of a sparse matrix in a fixed elimination order with static pivots: the
// symbolic factorization once, then every refactorization a pass of precomputed updates.
//
// A communication layer closes cycles through the feeder (a ring of the inverters in
// depth-first order closes one between each two consecutive inverters: tree_ordering.h),
// so no order is fill-free and the tree elimination does not apply. The fill of a good
// order stays small: cutting the line above a subtree leaves the ring two links into it,
// and AMD's minimum-degree order (SuiteSparse) keeps each unknown's remaining neighbours
// at about three. With the order and the fill fixed, Gaussian elimination on the
// structurally symmetric pattern of A + Aᵀ is, for each unknown k in turn,
//
//   d_k = a_kk,   l_ik = a_ik / d_k,   u_ki = a_ki            (i ∈ R_k, the neighbours
//   a_ij −= l_ik u_kj                  (i, j ∈ R_k)             k has left at its turn)
//
// where every a_ij updated is an entry of the factors (the fill of R_k is a clique), so
// the slot of each update is computed once by the plan. A factorization is then |R_k|²
// multiply-adds per unknown with no search, no pivot choice and no allocation, and a
// solve one pass down L and one up U, as KLU's refactorization and solve do with its
// pivot sequence frozen, without their column-by-column bookkeeping.
//
// Like the tree elimination it exchanges no rows. A pivot is taken where KLU, with its
// default row scaling, would take it too, or where partial pivoting without scaling
// would: |d_k| ≥ τ times the largest entry below it, in the matrix as it is or with each
// row divided by its largest entry in the pattern (τ = 10⁻³, KLU's threshold, unless the
// caller corrects the solves otherwise: sparse_lu.h). A pivot below both, zero or not
// finite makes Factor return false, and the caller hands the matrix to KLU (sparse_lu.h)
// or, sharing the plan for another matrix, factors that its own way.
// An order whose fill would cost more than kMaxUpdates updates per unknown (a dense or
// strongly meshed matrix: the precomputed slots would outweigh the factors) is not
// planned, and KLU factors it.
//
// A border of at most kMaxBorder unknowns, ordered last, is left to a dense LU with
// partial pivoting: the elimination updates their block like any other entries of the
// factors, and the block, the Schur complement of the rest, is factored at the end. The
// steady state's shifted system needs one (steady_state.cc): its synchronous frequencies
// have no diagonal, and a consensus layer's potentials, with ż = 0, form a Laplacian whose
// last pivot in each component is zero until the frequency's column enters. Of the
// border, a detached unknown, whose row has entries in the border only (a frequency's
// reference row), is left out of the elimination's graph: its column c, which would join
// the fill of every unknown it touches, enters S by one pass down L (c̃ = L⁻¹ c, whose
// border entries are its column of S), and a solve subtracts the rest of c̃ times the
// unknown's value before its pass up U. Unknowns appended by the caller (Appended) are
// treated the same way.
#ifndef KRON_ENGINE_SRC_SOLVER_STATIC_PIVOT_LU_H_
#define KRON_ENGINE_SRC_SOLVER_STATIC_PIVOT_LU_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "../assembly/sparse_pattern.h"
#include "elimination.h"

namespace kron::solver {

class StaticPivotLu {
 public:
  static constexpr int64_t kMaxUpdates = 64;  // per unknown, on average
  static constexpr size_t kMaxBorder = 64;

  /// The elimination of `pattern` (which must outlive it) in the given order, or AMD's
  /// order of A + Aᵀ ending with the border's unknowns; null when the fill is beyond
  /// kMaxUpdates per unknown, the order is no permutation, the border is beyond
  /// kMaxBorder or the pattern has 2³¹ − 1 unknowns or factor entries.
  static std::unique_ptr<StaticPivotLu> Plan(const assembly::SparsePattern& pattern,
                                             const Elimination& elimination = {});
  ~StaticPivotLu();

  /// Factor the matrix with these values (in pattern order). False, with the factors
  /// left unusable, on a pivot neither test takes at `threshold` (τ above) or a singular
  /// border.
  bool Factor(const double* values, double threshold);

  /// Unknowns n, n + 1, ... appended to the matrix, each as a detached one is treated
  /// (above): the steady state's synchronous frequencies on the integrator's plan, whose
  /// border holds the reference angles. Row j's entries must lie in the border or the
  /// appended unknowns. (The row scaling of the pivot test reads the pattern's values
  /// only, not the appended columns.)
  struct Appended {
    size_t count = 0;
    const double* columns = nullptr;  ///< count × n: column j at columns + j · n
    struct Entry {
      size_t row;   ///< the appended unknown's index j
      int64_t col;  ///< an unknown of the border, or n + i for appended unknown i
      double value;
    };
    std::vector<Entry> rows;
  };
  /// Factor with the matrix extended by `appended`: false as Factor, or when an entry of
  /// an appended row lies outside the border and the appended unknowns. Solve then takes
  /// n + appended.count values; the next Factor without them replaces these factors.
  bool Factor(const double* values, double threshold, const Appended& appended);
  /// Overwrite b with A⁻¹ b, or with −A⁻¹ b when `negated` (the solve of −b). False
  /// when an entry of the answer is not finite (from such a b, or a singular matrix).
  bool Solve(double* b, bool negated = false) const;
  /// The border's unknowns, in order.
  std::vector<int64_t> Border() const;
  /// Entries of L and U, each with its diagonal, as KLU counts them (fill included).
  long FactorNonzeros() const { return 2 * long(var_.size() + later_.size()); }
  /// Frees the factors' values, keeping the plan (the next Factor allocates them again).
  void Release();
  /// Frees what the last Factor with unknowns appended holds for them, keeping the
  /// factors (their solve is then the caller's no more).
  void ReleaseAppended();
  /// The elimination order (for KLU, should it take over).
  std::vector<int64_t> Order() const { return {var_.begin(), var_.end()}; }

 private:
  StaticPivotLu() = default;

  // Unknown k's neighbours left at its turn are later_[first_[k], first_[k + 1]) (their
  // variables); the factors are held in one array of slots, factor_ = [1/d (n) | L (m) |
  // U (m) | one slot nothing reads, for the detached unknowns' entries], m =
  // later_.size(): L(R_k[j], k) and U(k, R_k[j]) at n + first_[k] + j and
  // n + m + first_[k] + j. The border's slots hold its block of S before its dense LU.
  std::vector<int32_t> var_;     // var_[k]: the unknown eliminated k-th
  std::vector<int32_t> first_;   // n + 1
  std::vector<int32_t> later_;   // m
  std::vector<int32_t> value_;   // per pattern entry: its slot in factor_
  // Σ |R_k|² over the unknowns before the border: the slot each a_ij −= l_ik u_kj updates
  std::vector<int32_t> update_;
  std::vector<double> factor_;
  const assembly::SparsePattern* pattern_ = nullptr;  // its rows, for the scaled test
  struct Tail;  // the border's block: its slots, the detached unknowns, the dense LU
  std::unique_ptr<Tail> border_;
  bool FactorWith(const double* values, double threshold, const Appended* appended);
  // b ← L⁻¹ b over the unknowns before the border (their rows of the border updated).
  void DownL(double* b) const;
  // Solve's, the values it writes into b negated when kNegated (and read so).
  template <bool kNegated>
  bool SolveAs(double* b) const;
  size_t appended_ = 0;  // unknowns appended at the last Factor
};

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_STATIC_PIVOT_LU_H_
