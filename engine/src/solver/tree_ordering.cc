#include "tree_ordering.h"

#include <algorithm>

#include "../assembly/system.h"

namespace kron::solver {

std::vector<int64_t> TreeEliminationOrder(const Study& study, size_t extra) {
  const assembly::System& sys = study.system();
  if (!study.topology().radial) return {};
  for (const assembly::EdgeBlock& e : sys.edges())
    if (e.layer != "electrical") return {};
  const std::vector<size_t>& dfs = study.topology().dfs_position;
  const std::vector<long>& bus = sys.bus_of_variable();
  const size_t n = sys.size();
  std::vector<int64_t> order(n + extra);
  for (size_t k = 0; k < n + extra; ++k) order[k] = int64_t(k);
  std::stable_sort(order.begin(), order.begin() + long(n),
                   [&](int64_t a, int64_t b) { return dfs[bus[a]] > dfs[bus[b]]; });
  return order;
}

}  // namespace kron::solver
