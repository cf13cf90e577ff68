#include "reference_angles.h"

#include <cstdint>

#include "../assembly/system.h"

namespace kron::solver {

std::vector<size_t> IslandReferenceBuses(const Topology& topo) {
  std::vector<size_t> ref(topo.n_islands, SIZE_MAX);
  for (size_t b : topo.bfs_order)
    if (ref[topo.island[b]] == SIZE_MAX) ref[topo.island[b]] = b;
  return ref;
}

std::vector<long> IslandReferenceAngles(const Context& context) {
  const std::vector<int32_t>& potential = context.system().bus_potential();
  std::vector<long> ref;
  for (size_t b : IslandReferenceBuses(context.topology())) ref.push_back(potential[b]);
  return ref;
}

}  // namespace kron::solver
