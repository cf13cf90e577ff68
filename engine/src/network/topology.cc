// Topology with Boost.Graph: islands (connected components), the radial test and a
// breadth-first spanning forest.
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/connected_components.hpp>
#include <boost/graph/depth_first_search.hpp>

#include "kron/engine/network.h"

namespace kron {
namespace {

using Graph =
    boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                          boost::property<boost::edge_index_t, size_t>>;

// Records the tree edge that discovers each vertex, and the depth.
class TreeRecorder : public boost::default_bfs_visitor {
 public:
  TreeRecorder(std::vector<long>* parent_line, std::vector<size_t>* depth,
               std::vector<size_t>* order)
      : parent_line_(parent_line), depth_(depth), order_(order) {}
  void discover_vertex(Graph::vertex_descriptor v, const Graph&) const { order_->push_back(v); }
  void tree_edge(Graph::edge_descriptor e, const Graph& g) const {
    const auto u = boost::source(e, g), v = boost::target(e, g);
    (*parent_line_)[v] = static_cast<long>(boost::get(boost::edge_index, g, e));
    (*depth_)[v] = (*depth_)[u] + 1;
  }

 private:
  std::vector<long>* parent_line_;
  std::vector<size_t>* depth_;
  std::vector<size_t>* order_;
};

// Numbers the vertices in the order a depth-first search discovers them (preorder) and
// in the order it finishes them (postorder).
class DfsRecorder : public boost::default_dfs_visitor {
 public:
  DfsRecorder(std::vector<size_t>* preorder, std::vector<size_t>* postorder)
      : preorder_(preorder), postorder_(postorder) {}
  void discover_vertex(Graph::vertex_descriptor v, const Graph&) {
    (*preorder_)[v] = discovered_++;
  }
  void finish_vertex(Graph::vertex_descriptor v, const Graph&) { (*postorder_)[v] = finished_++; }

 private:
  std::vector<size_t>* preorder_;
  std::vector<size_t>* postorder_;
  size_t discovered_ = 0;
  size_t finished_ = 0;
};

}  // namespace

Topology AnalyzeTopology(const Network& net, const std::vector<uint8_t>& in_service) {
  const size_t n = net.buses.size();
  Graph g(n);
  size_t n_lines = 0;
  for (size_t e = 0; e < net.lines.size(); ++e)
    if (in_service.empty() || in_service[e])
      boost::add_edge(net.lines[e].from, net.lines[e].to, e, g), ++n_lines;

  Topology t;
  t.island.assign(n, 0);
  t.n_islands = boost::connected_components(g, t.island.data());
  t.island_size.assign(t.n_islands, 0);
  for (int c : t.island) ++t.island_size[c];
  t.n_cycles = n_lines + t.n_islands - n;
  t.radial = t.n_cycles == 0;

  // One BFS per island, rooted at the island's first bus in file order.
  t.parent_line.assign(n, -1);
  std::vector<size_t> depth(n, 0);
  t.bfs_order.reserve(n);
  std::vector<bool> rooted(t.n_islands, false);
  std::vector<boost::default_color_type> color(n, boost::white_color);
  auto color_map =
      boost::make_iterator_property_map(color.begin(), boost::get(boost::vertex_index, g));
  TreeRecorder rec(&t.parent_line, &depth, &t.bfs_order);
  for (size_t v = 0; v < n; ++v) {
    if (rooted[t.island[v]]) continue;
    rooted[t.island[v]] = true;
    boost::breadth_first_visit(g, v, boost::visitor(rec).color_map(color_map));
  }
  for (size_t d : depth) t.max_depth = std::max(t.max_depth, d);

  t.dfs_position.assign(n, 0);
  t.dfs_finish.assign(n, 0);
  std::fill(color.begin(), color.end(), boost::white_color);
  boost::depth_first_search(
      g, boost::visitor(DfsRecorder(&t.dfs_position, &t.dfs_finish)).color_map(color_map));
  return t;
}

}  // namespace kron
