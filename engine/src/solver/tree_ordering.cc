#include "tree_ordering.h"

#include <algorithm>

#include "../assembly/system.h"
#include "kron/engine/error.h"
#include "tree_elimination.h"

namespace kron::solver {
namespace {

// Each bus's rank in the depth-first postorder of the topology's breadth-first spanning
// forest, children taken in depth-first discovery order.
std::vector<size_t> ForestPostorder(const Network& net, const Topology& topo) {
  const size_t nb = net.buses.size();
  auto parent = [&](size_t v) -> long {
    const long e = topo.parent_line[v];
    if (e < 0) return -1;
    const Line& l = net.lines[size_t(e)];
    return long(l.from == v ? l.to : l.from);
  };
  std::vector<size_t> by_discovery(nb);
  for (size_t v = 0; v < nb; ++v) by_discovery[topo.dfs_position[v]] = v;
  std::vector<size_t> first(nb + 1, 0), children(nb);
  for (size_t v = 0; v < nb; ++v)
    if (parent(v) >= 0) ++first[size_t(parent(v)) + 1];
  for (size_t v = 0; v < nb; ++v) first[v + 1] += first[v];
  std::vector<size_t> fill(first.begin(), first.end() - 1);
  for (size_t v : by_discovery)
    if (parent(v) >= 0) children[fill[size_t(parent(v))]++] = v;
  std::vector<size_t> rank(nb), stack, next(first.begin(), first.end() - 1);
  size_t done = 0;
  for (size_t root = 0; root < nb; ++root) {
    if (parent(root) >= 0) continue;
    stack.push_back(root);
    while (!stack.empty()) {
      const size_t v = stack.back();
      if (next[v] < first[v + 1]) {
        stack.push_back(children[next[v]++]);
      } else {
        rank[v] = done++;
        stack.pop_back();
      }
    }
  }
  return rank;
}

}  // namespace

Elimination EliminationOrder(const Study& study, size_t extra, const std::vector<long>& last) {
  const assembly::System& sys = study.system();
  const SolverOptions& opt = study.scenario().solver;
  const size_t n = sys.size();
  auto amd = [&] {
    Elimination out;
    out.border_unknowns.assign(last.begin(), last.end());
    for (size_t k = n; k < n + extra; ++k) out.border_unknowns.push_back(int64_t(k));
    out.border = out.border_unknowns.size();
    return out;
  };
  if (opt.ordering == "amd") return amd();
  if (opt.ordering == "auto")
    for (const assembly::EdgeBlock& e : sys.edges())
      if (e.layer != "electrical") return amd();
  const Network& net = study.network();
  const Topology& topo = study.topology();
  // One end of every line outside the spanning forest (in service or not: the pattern
  // has them all) is cut out of the tree.
  std::vector<uint8_t> cut(net.buses.size(), 0);
  for (size_t e = 0; e < net.lines.size(); ++e) {
    const Line& l = net.lines[e];
    if (topo.parent_line[l.from] == long(e) || topo.parent_line[l.to] == long(e)) continue;
    if (!cut[l.from] && !cut[l.to]) cut[l.to] = 1;
  }
  const std::vector<int32_t>& bus = sys.bus_of_variable();
  std::vector<uint8_t> in_border(n, 0);
  for (size_t v = 0; v < n; ++v) in_border[v] = cut[size_t(bus[v])];
  const size_t cut_variables = size_t(std::count(in_border.begin(), in_border.end(), 1));
  for (long v : last) in_border[size_t(v)] = 1;
  const size_t border =
      size_t(std::count(in_border.begin(), in_border.end(), 1)) + extra;
  if (cut_variables > 0 && border > TreeElimination::kMaxBorder) {
    if (opt.ordering == "auto") return amd();
    throw Error(study.scenario().path + ": [solver] ordering = \"tree\" cuts the " +
                std::to_string(topo.n_cycles) + " independent cycles of this network at " +
                std::to_string(cut_variables) + " variables, more than the " +
                std::to_string(TreeElimination::kMaxBorder) +
                " the tree elimination takes (use \"auto\" or \"amd\")");
  }
  // The tree's variables bus by bus, each bus's in their own order (a counting sort on
  // the bus's rank), then the border's. A radial network's rank is the reverse of the
  // depth-first preorder the variables are laid out in, so that both passes of the
  // solve run through memory in order; a meshed one's, the forest's postorder.
  std::vector<size_t> rank;
  if (topo.radial) {
    rank.resize(net.buses.size());
    for (size_t b = 0; b < rank.size(); ++b) rank[b] = rank.size() - 1 - topo.dfs_position[b];
  } else {
    rank = ForestPostorder(net, topo);
  }
  std::vector<size_t> first(net.buses.size() + 1, 0);
  for (size_t v = 0; v < n; ++v)
    if (!in_border[v]) ++first[rank[size_t(bus[v])] + 1];
  for (size_t r = 0; r < net.buses.size(); ++r) first[r + 1] += first[r];
  Elimination out;
  out.border = border;
  out.order.resize(n + extra);
  size_t tail = first.back();
  for (size_t v = 0; v < n; ++v)
    out.order[in_border[v] ? tail++ : first[rank[size_t(bus[v])]]++] = int64_t(v);
  for (size_t k = n; k < n + extra; ++k) out.order[k] = int64_t(k);
  return out;
}

}  // namespace kron::solver
