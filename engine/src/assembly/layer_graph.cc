#include "layer_graph.h"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/connected_components.hpp>
#include <cmath>
#include <map>

namespace kron::assembly {

std::vector<LayerFacts> DescribeLayers(const System& sys) {
  std::map<std::string, LayerFacts> facts;
  std::map<std::string, std::map<size_t, size_t>> vertex;  // layer -> bus -> vertex
  for (const NodeBlock& b : sys.nodes()) {
    if (b.layer == "electrical" || b.layout.n_ports == 0) continue;
    auto& v = vertex[b.layer];
    facts[b.layer].layer = b.layer;
    for (size_t k = 0; k < b.count; ++k)
      if (b.in_service[k]) v.emplace(b.bus[k], v.size());
  }
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
  std::map<std::string, Graph> graphs;
  std::map<std::string, Eigen::MatrixXd> laplacian;
  for (auto& [layer, v] : vertex) {
    graphs.emplace(layer, Graph(v.size()));
    if (v.size() <= LayerFacts::kMaxDenseNodes)
      laplacian[layer] = Eigen::MatrixXd::Zero(long(v.size()), long(v.size()));
  }
  for (const EdgeBlock& e : sys.edges()) {
    if (e.layer == "electrical" || !vertex.count(e.layer)) continue;
    const auto& v = vertex[e.layer];
    std::vector<uint8_t> out(e.count, 0);
    for (size_t k : e.out) out[k] = 1;
    const size_t w = 2 * e.nq;
    for (size_t k = 0; k < e.count; ++k) {
      if (out[k]) continue;
      const long a = long(v.at(e.from_bus[k])), b = long(v.at(e.to_bus[k]));
      boost::add_edge(size_t(a), size_t(b), graphs[e.layer]);
      ++facts[e.layer].links;
      auto it = laplacian.find(e.layer);
      if (it == laplacian.end()) continue;
      // A consensus link: flow_from = w (z_from − z_to) with w > 0.
      const double wij = e.d0[(k * w) * w], cross = e.d0[(k * w) * w + e.nq];
      if (!(wij > 0) || cross != -wij) {
        facts[e.layer].note = "not a consensus layer";
        laplacian.erase(it);
        continue;
      }
      it->second(a, a) += wij, it->second(b, b) += wij;
      it->second(a, b) -= wij, it->second(b, a) -= wij;
    }
  }
  std::vector<LayerFacts> out;
  for (auto& [layer, f] : facts) {
    const auto& v = vertex[layer];
    f.nodes = v.size();
    std::vector<int> comp(v.size(), 0);
    const int n_comp = v.empty() ? 0 : boost::connected_components(graphs[layer], comp.data());
    f.components.assign(size_t(n_comp), {});
    for (const auto& [bus, i] : v) f.components[size_t(comp[i])].push_back(bus);
    auto it = laplacian.find(layer);
    if (it == laplacian.end()) {
      f.algebraic_connectivity = std::nan("");
      if (f.note.empty())
        f.note = "more than " + std::to_string(LayerFacts::kMaxDenseNodes) + " nodes";
    } else if (v.size() >= 2) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(it->second, Eigen::EigenvaluesOnly);
      f.algebraic_connectivity = std::max(0.0, eig.eigenvalues()(1));
      if (n_comp > 1) f.algebraic_connectivity = 0.0;
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace kron::assembly
