// The elimination order KLU factors the Jacobian in, from [solver] ordering.
//
// On a tree, eliminating every bus after all of its descendants creates no fill: when a
// bus is eliminated its only remaining neighbour is its parent. kron uses the depth-first
// postorder, which also eliminates each subtree whole before the next sibling's, in the
// order the variables are laid out in memory. Handing this order to KLU saves its AMD
// ordering (the largest part of the symbolic analysis on big feeders), and the factors
// keep the feeder's locality.
//
// A communication layer adds cycles: a ring or path over the inverters in depth-first
// order, added to the tree, closes a cycle through the feeder between each two
// consecutive inverters, and no order is fill-free any more. There the tree order fills
// 1.4x what AMD does (10^5 buses: 0.99 against 0.87 million factor entries), so
// "auto" keeps AMD for studies with a layer and for meshed networks.
#ifndef KRON_ENGINE_SRC_SOLVER_TREE_ORDERING_H_
#define KRON_ENGINE_SRC_SOLVER_TREE_ORDERING_H_

#include <cstdint>
#include <vector>

#include "kron/engine/study.h"

namespace kron::solver {

/// The variables of `study` in depth-first postorder of their buses (the variables of a
/// bus together, in their own order), followed by `extra` trailing unknowns (n, n+1, ...),
/// when the scenario's [solver] ordering asks for it ("tree", or "auto" on a radial
/// network without communication layers); empty for KLU's AMD. Throws for "tree" on a
/// meshed network.
std::vector<int64_t> EliminationOrder(const Study& study, size_t extra = 0);

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_TREE_ORDERING_H_
