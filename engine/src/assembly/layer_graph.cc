#include "layer_graph.h"

#include <Spectra/SymEigsSolver.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/connected_components.hpp>
#include <cmath>
#include <map>
#include <tuple>

namespace kron::assembly {
namespace {

// y = L⁺ x for the Laplacian L of a connected graph: x projected onto 1⊥, L y = x solved
// with the last node grounded (sparse LDLᵀ), y projected onto 1⊥. Its largest eigenvalue
// is 1/λ2, which Lanczos (Spectra) finds in a few dozen solves.
class LaplacianPseudoInverse {
 public:
  using Scalar = double;
  explicit LaplacianPseudoInverse(const Eigen::SparseMatrix<double>& L)
      : n_(L.rows()), ldlt_(L.topLeftCorner(n_ - 1, n_ - 1)), x_(n_ - 1) {}
  bool ok() const { return ldlt_.info() == Eigen::Success; }
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }
  void perform_op(const double* in, double* out) const {
    Eigen::Map<const Eigen::VectorXd> x(in, n_);
    Eigen::Map<Eigen::VectorXd> y(out, n_);
    const double mean = x.mean();
    x_ = (x.head(n_ - 1).array() - mean).matrix();
    y.head(n_ - 1) = ldlt_.solve(x_);
    y(n_ - 1) = 0.0;
    y.array() -= y.mean();
  }

 private:
  Eigen::Index n_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  mutable Eigen::VectorXd x_;
};

// λ2 of a connected graph's Laplacian from its triplets; NaN when Lanczos fails.
double SparseAlgebraicConnectivity(size_t n, const std::vector<Eigen::Triplet<double>>& t) {
  Eigen::SparseMatrix<double> L{long(n), long(n)};
  L.setFromTriplets(t.begin(), t.end());
  LaplacianPseudoInverse op(L);
  if (!op.ok()) return std::nan("");
  Spectra::SymEigsSolver<LaplacianPseudoInverse> eigs(op, 1, std::min<long>(long(n), 20));
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestAlge, 1000, 1e-12);
  if (eigs.info() != Spectra::CompInfo::Successful) return std::nan("");
  return 1.0 / eigs.eigenvalues()(0);
}

}  // namespace

std::vector<LayerFacts> DescribeLayers(const System& sys, bool algebraic_connectivity) {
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
  std::map<std::string, std::vector<Eigen::Triplet<double>>> laplacian;
  for (auto& [layer, v] : vertex) {
    graphs.emplace(layer, Graph(v.size()));
    if (algebraic_connectivity) laplacian[layer];  // the weights only when λ2 is asked for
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
      for (auto [i, j, x] : {std::tuple{a, a, wij}, {b, b, wij}, {a, b, -wij}, {b, a, -wij}})
        it->second.emplace_back(i, j, x);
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
    } else if (n_comp > 1) {
      f.algebraic_connectivity = 0.0;
    } else if (v.size() <= LayerFacts::kMaxDenseNodes) {
      Eigen::MatrixXd L = Eigen::MatrixXd::Zero(long(v.size()), long(v.size()));
      for (const Eigen::Triplet<double>& t : it->second) L(t.row(), t.col()) += t.value();
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(L, Eigen::EigenvaluesOnly);
      f.algebraic_connectivity = v.size() >= 2 ? std::max(0.0, eig.eigenvalues()(1)) : 0.0;
    } else {
      f.algebraic_connectivity = SparseAlgebraicConnectivity(v.size(), it->second);
      if (std::isnan(f.algebraic_connectivity))
        f.note = "the eigenvalue iteration did not converge";
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace kron::assembly
