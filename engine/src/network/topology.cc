// Topology with Boost.Graph: islands (connected components), the radial test and a
// breadth-first spanning forest.
#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/depth_first_search.hpp>
#include <cstdint>
#include <string>
#include <utility>

#include "kron/engine/error.h"
#include "kron/engine/network.h"

namespace kron {
namespace {

// The network as a compressed sparse row graph (one allocation for all its edges, 12
// bytes per line end): each line once in each direction, its index the edge's bundle,
// each bus's lines in file order (the searches below visit them as an undirected
// adjacency list would).
using Graph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, uint32_t,
                                                 boost::no_property, uint32_t, uint32_t>;

// Records the tree edge that discovers each vertex, and the depth.
class TreeRecorder : public boost::default_bfs_visitor {
 public:
  TreeRecorder(std::vector<int32_t>* parent_line, std::vector<uint32_t>* depth,
               std::vector<uint32_t>* order)
      : parent_line_(parent_line), depth_(depth), order_(order) {}
  void discover_vertex(Graph::vertex_descriptor v, const Graph&) const { order_->push_back(v); }
  void tree_edge(Graph::edge_descriptor e, const Graph& g) const {
    const auto u = boost::source(e, g), v = boost::target(e, g);
    (*parent_line_)[v] = static_cast<int32_t>(g[e]);
    (*depth_)[v] = (*depth_)[u] + 1;
  }

 private:
  std::vector<int32_t>* parent_line_;
  std::vector<uint32_t>* depth_;
  std::vector<uint32_t>* order_;
};

// Numbers the vertices in the order a depth-first search discovers them (preorder).
class DfsRecorder : public boost::default_dfs_visitor {
 public:
  explicit DfsRecorder(std::vector<uint32_t>* preorder) : preorder_(preorder) {}
  void discover_vertex(Graph::vertex_descriptor v, const Graph&) {
    (*preorder_)[v] = discovered_++;
  }

 private:
  std::vector<uint32_t>* preorder_;
  uint32_t discovered_ = 0;
};

}  // namespace

Topology AnalyzeTopology(const Network& net, const std::vector<uint8_t>& in_service) {
  const size_t n = net.buses.size();
  if (net.lines.size() >= size_t(INT32_MAX) || n >= size_t(UINT32_MAX))
    throw Error("the network has " + std::to_string(net.buses.size()) + " buses and " +
                std::to_string(net.lines.size()) +
                " lines, more than the 2^32 - 1 and 2^31 - 1 its topology can number");
  std::vector<std::pair<uint32_t, uint32_t>> ends;
  std::vector<uint32_t> line_of;
  ends.reserve(2 * net.lines.size());
  line_of.reserve(2 * net.lines.size());
  for (size_t e = 0; e < net.lines.size(); ++e)
    if (in_service.empty() || in_service[e]) {
      const uint32_t from = uint32_t(net.lines[e].from), to = uint32_t(net.lines[e].to);
      ends.emplace_back(from, to), ends.emplace_back(to, from);
      line_of.push_back(uint32_t(e)), line_of.push_back(uint32_t(e));
    }
  const size_t n_lines = line_of.size() / 2;
  const Graph g(boost::edges_are_unsorted_multi_pass, ends.begin(), ends.end(), line_of.begin(),
                uint32_t(n));
  std::vector<std::pair<uint32_t, uint32_t>>().swap(ends);
  std::vector<uint32_t>().swap(line_of);

  Topology t;
  // One BFS per island, rooted at the island's first bus in file order: the islands
  // numbered in the order of their first buses.
  t.island.assign(n, -1);
  t.parent_line.assign(n, -1);
  std::vector<uint32_t> depth(n, 0);
  t.bfs_order.reserve(n);
  std::vector<boost::default_color_type> color(n, boost::white_color);
  auto color_map =
      boost::make_iterator_property_map(color.begin(), boost::get(boost::vertex_index, g));
  TreeRecorder rec(&t.parent_line, &depth, &t.bfs_order);
  for (size_t v = 0; v < n; ++v) {
    if (t.island[v] >= 0) continue;
    const size_t first = t.bfs_order.size();
    boost::breadth_first_visit(g, uint32_t(v), boost::visitor(rec).color_map(color_map));
    for (size_t k = first; k < t.bfs_order.size(); ++k) t.island[t.bfs_order[k]] = int(t.n_islands);
    t.island_size.push_back(t.bfs_order.size() - first);
    ++t.n_islands;
  }
  t.n_cycles = n_lines + t.n_islands - n;
  t.radial = t.n_cycles == 0;
  for (const uint32_t d : depth) t.max_depth = std::max(t.max_depth, size_t(d));

  t.dfs_position.assign(n, 0);
  std::fill(color.begin(), color.end(), boost::white_color);
  boost::depth_first_search(
      g, boost::visitor(DfsRecorder(&t.dfs_position)).color_map(color_map));
  return t;
}

}  // namespace kron
