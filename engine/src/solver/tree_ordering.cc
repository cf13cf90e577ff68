#include "tree_ordering.h"

#include <algorithm>

#include "../assembly/system.h"
#include "kron/engine/error.h"

namespace kron::solver {

std::vector<int64_t> EliminationOrder(const Study& study, size_t extra) {
  const assembly::System& sys = study.system();
  const SolverOptions& opt = study.scenario().solver;
  if (opt.ordering == "amd") return {};
  if (!study.topology().radial) {
    if (opt.ordering == "tree") {
      const size_t c = study.topology().n_cycles;
      throw Error(study.scenario().path +
                  ": [solver] ordering = \"tree\" needs a radial network, and this one has " +
                  (c == 1 ? std::string("a cycle") : std::to_string(c) + " independent cycles") +
                  " (use \"auto\" or \"amd\")");
    }
    return {};
  }
  if (opt.ordering == "auto")
    for (const assembly::EdgeBlock& e : sys.edges())
      if (e.layer != "electrical") return {};
  const std::vector<size_t>& post = study.topology().dfs_finish;
  const std::vector<long>& bus = sys.bus_of_variable();
  const size_t n = sys.size();
  std::vector<int64_t> order(n + extra);
  for (size_t k = 0; k < n + extra; ++k) order[k] = int64_t(k);
  std::stable_sort(order.begin(), order.begin() + long(n),
                   [&](int64_t a, int64_t b) { return post[bus[a]] < post[bus[b]]; });
  return order;
}

}  // namespace kron::solver
