// The reference of each island: its first bus in breadth-first order (the root of its
// spanning tree). The steady state fixes that bus's angle at 0, the dispatch problems
// fix it too, and the integrator's error control measures the island's other angles
// from it.
#ifndef KRON_ENGINE_SRC_SOLVER_REFERENCE_ANGLES_H_
#define KRON_ENGINE_SRC_SOLVER_REFERENCE_ANGLES_H_

#include <vector>

#include "kron/engine/context.h"

namespace kron::solver {

/// Per island of `topo`: its reference bus.
std::vector<size_t> IslandReferenceBuses(const Topology& topo);

/// Per island (as the context's topology is now): the index of its reference bus's potential.
std::vector<long> IslandReferenceAngles(const Context& context);

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_REFERENCE_ANGLES_H_
