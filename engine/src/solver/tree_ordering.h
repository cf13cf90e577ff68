// The elimination order the sparse LU factors the Jacobian in, from [solver] ordering.
//
// On a tree, eliminating every bus after all of its descendants creates no fill: when a
// bus is eliminated its only remaining neighbour is its parent. On a radial network kron
// uses the reverse of the depth-first preorder the variables are laid out in (each
// subtree follows its root there), so that the elimination runs through memory in order
// (10^6 buses: the tree factorization 17 % faster than in postorder, docs/performance.md);
// on a meshed one, the depth-first postorder of its spanning forest. The tree elimination
// (tree_elimination.h) factors in this order directly, and KLU, given it, saves its AMD
// ordering and keeps the feeder's locality.
//
// A meshed network with few cycles keeps most of this: one end of each line outside the
// spanning forest (the breadth-first one of the topology) is cut out and ordered last,
// with its variables in the border, and what is left is a forest again. With more
// border variables than the tree elimination takes, "auto" leaves the order to AMD.
//
// A communication layer adds cycles of another kind: a ring or path over the inverters
// in depth-first order, added to the tree, closes a cycle through the feeder between each
// two consecutive inverters, and no order is fill-free any more. There the tree order
// fills 1.4x what AMD does (10^5 buses: 0.99 against 0.87 million factor entries), so
// "auto" keeps AMD for studies with a layer.
#ifndef KRON_ENGINE_SRC_SOLVER_TREE_ORDERING_H_
#define KRON_ENGINE_SRC_SOLVER_TREE_ORDERING_H_

#include <cstdint>
#include <vector>

#include "elimination.h"
#include "kron/engine/study.h"

namespace kron::solver {

/// The variables of `study` bus by bus, every bus after all of its descendants in the
/// spanning forest (the variables of a bus together, in their own order), then in the border those
/// of the buses cut out of the cycles, the variables `last` and `extra` trailing unknowns
/// (n, n+1, ...), when the scenario's [solver] ordering asks for it ("tree", or "auto" on
/// a network without communication layers whose border fits the tree elimination); else
/// AMD's order, with the variables `last` and the trailing unknowns as its border. Throws
/// for "tree" on a network whose cycles need more than TreeElimination::kMaxBorder border
/// variables.
Elimination EliminationOrder(const Study& study, size_t extra = 0,
                             const std::vector<long>& last = {});

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_TREE_ORDERING_H_
