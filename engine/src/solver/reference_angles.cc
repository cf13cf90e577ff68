#include "reference_angles.h"

#include "../assembly/system.h"

namespace kron::solver {

std::vector<long> IslandReferenceAngles(const Study& study) {
  const Topology& topo = study.topology();
  const std::vector<long>& potential = study.system().bus_potential();
  std::vector<long> ref(topo.n_islands, -1);
  for (size_t b : topo.bfs_order)
    if (ref[topo.island[b]] < 0) ref[topo.island[b]] = potential[b];
  return ref;
}

}  // namespace kron::solver
