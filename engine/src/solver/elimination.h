// The order a sparse LU eliminates its unknowns in, and the border: the unknowns it
// leaves to the end, where their Schur complement is factored densely with partial
// pivoting (tree_elimination.h, static_pivot_lu.h).
#ifndef KRON_ENGINE_SRC_SOLVER_ELIMINATION_H_
#define KRON_ENGINE_SRC_SOLVER_ELIMINATION_H_

#include <cstddef>
#include <cstdint>
#include <vector>

namespace kron::solver {

struct Elimination {
  std::vector<int64_t> order = {};  ///< order[k]: the unknown eliminated k-th; empty: AMD's
  size_t border = 0;                ///< the last `border` unknowns of the order are the border
  /// With AMD's order (`order` empty): the border's unknowns, moved to its end in this
  /// order (`border` counts them).
  std::vector<int64_t> border_unknowns = {};
};

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_ELIMINATION_H_
