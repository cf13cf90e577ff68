// A fill-free elimination order for the Jacobian of a study on a radial network.
//
// On a tree, eliminating every bus after all of its descendants (reverse depth-first
// preorder) creates no fill: when a bus is eliminated its only remaining neighbour is
// its parent. Handing this order to KLU saves its AMD ordering, the largest part of the
// symbolic analysis on big feeders. Meshed networks keep AMD, and so do studies with a
// communication layer: a ring or path over the inverters in depth-first order, added to
// the tree, makes this order fill in every ancestor of the current bus (measured: 20x the
// nonzeros of L at 10^4 buses, against 1.6x with AMD).
#ifndef KRON_ENGINE_SRC_SOLVER_TREE_ORDERING_H_
#define KRON_ENGINE_SRC_SOLVER_TREE_ORDERING_H_

#include <cstdint>
#include <vector>

#include "kron/engine/study.h"

namespace kron::solver {

/// The variables of `study` in reverse depth-first preorder of their buses, followed by
/// `extra` trailing unknowns (n, n+1, ...). Empty when the network is not radial.
std::vector<int64_t> TreeEliminationOrder(const Study& study, size_t extra = 0);

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_TREE_ORDERING_H_
