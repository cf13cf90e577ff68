// The reference angle of each island: the bus potential of its first bus in
// breadth-first order. The steady state fixes it at 0; the integrator's error control
// measures the island's other angles from it.
#ifndef KRON_ENGINE_SRC_SOLVER_REFERENCE_ANGLES_H_
#define KRON_ENGINE_SRC_SOLVER_REFERENCE_ANGLES_H_

#include <vector>

#include "kron/engine/study.h"

namespace kron::solver {

/// Per island (as the study's topology is now): the index of its reference variable.
std::vector<long> IslandReferenceAngles(const Study& study);

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_REFERENCE_ANGLES_H_
