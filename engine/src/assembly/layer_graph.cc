#include "layer_graph.h"

#include <Spectra/SymEigsSolver.h>
#include <amd.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <boost/pending/disjoint_sets.hpp>
#include <cmath>
#include <map>
#include <tuple>
#include <utility>

#include "kron/engine/error.h"

namespace kron::assembly {
namespace {

// SuiteSparse's AMD as the ordering of Eigen's LDLᵀ, whose own minimum-degree ordering
// took half of the factorization (a 300 000-node ring: 0.074 s against 0.151, the same
// fill). Eigen asks for the inverse permutation P⁻¹, and eliminates P A Pᵀ: P⁻¹(k) is the
// k-th pivot, as AMD numbers them.
struct SuiteSparseAmd {
  template <typename Matrix>
  void operator()(const Matrix& a, Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>&
                                       inverse) const {
    const int n = int(a.rows());
    inverse.resize(n);
    if (amd_order(n, a.outerIndexPtr(), a.innerIndexPtr(), inverse.indices().data(), nullptr,
                  nullptr) < AMD_OK)
      inverse.setIdentity();  // a factorization as valid, with more fill
  }
};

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
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, SuiteSparseAmd> ldlt_;
  mutable Eigen::VectorXd x_;
};

// λ2 of a connected graph's Laplacian from its triplets; NaN when Lanczos fails.
double SparseAlgebraicConnectivity(size_t n, const std::vector<Eigen::Triplet<double>>& t) {
  Eigen::SparseMatrix<double> L{long(n), long(n)};
  L.setFromTriplets(t.begin(), t.end());
  LaplacianPseudoInverse op(L);
  if (!op.ok()) return std::nan("");
  // Six Lanczos vectors: the largest eigenvalue of L⁺ stands well apart from the rest (a
  // ring's 1/λ2, twice, against 1/λ4 ≈ 1/(4 λ2)), and each vector more costs a pass over
  // all n at every step (a 300 000-node ring: 0.14 s, 19 solves, with 6; 0.27 s with 20).
  Spectra::SymEigsSolver<LaplacianPseudoInverse> eigs(op, 1, std::min<long>(long(n), 6));
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestAlge, 1000, 1e-12);
  if (eigs.info() != Spectra::CompInfo::Successful) return std::nan("");
  return 1.0 / eigs.eigenvalues()(0);
}

}  // namespace

std::vector<LayerFacts> DescribeLayers(const System& sys, bool algebraic_connectivity) {
  const size_t n_buses = sys.bus_potential().size();
  struct Layer {
    LayerFacts facts;
    std::vector<int32_t> vertex;  // per bus: its vertex (in the order the nodes come), or −1
    size_t n = 0;
    std::vector<std::pair<int32_t, int32_t>> links;
  };
  std::map<std::string, Layer> layers;
  for (const NodeBlock& b : sys.nodes()) {
    if (b.layer == "electrical" || b.layout.n_ports == 0) continue;
    Layer& l = layers[b.layer];
    l.facts.layer = b.layer;
    if (l.vertex.empty()) l.vertex.assign(n_buses, -1);
    for (size_t k = 0; k < b.count; ++k)
      if (b.in_service[k] && l.vertex[b.bus[k]] < 0) l.vertex[b.bus[k]] = int32_t(l.n++);
  }
  std::map<std::string, std::vector<Eigen::Triplet<double>>> laplacian;
  if (algebraic_connectivity)  // the weights only when λ2 is asked for
    for (const auto& [layer, l] : layers) laplacian[layer];
  for (const EdgeBlock& e : sys.edges()) {
    auto layer = layers.find(e.layer);
    if (e.layer == "electrical" || layer == layers.end()) continue;
    Layer& l = layer->second;
    std::vector<uint8_t> out(e.count, 0);
    for (size_t k : e.out) out[k] = 1;
    const size_t w = 2 * e.nq;
    std::vector<double> d0;  // the links' derivatives at the nominal state, when asked
    if (laplacian.count(e.layer)) {
      d0.resize(e.count * w * w);
      if (e.count && sys.NominalLinearization(e, 0, e.count, nullptr, d0.data()) != 0)
        throw Error("layer '" + e.layer + "': " + e.model->id +
                    ": evaluation at the nominal potentials failed");
    }
    for (size_t k = 0; k < e.count; ++k) {
      if (out[k]) continue;
      const int32_t a = l.vertex[e.from_bus[k]], b = l.vertex[e.to_bus[k]];
      if (a < 0 || b < 0) throw Error("layer '" + e.layer + "': a link to a bus without its node");
      l.links.emplace_back(a, b);
      auto it = laplacian.find(e.layer);
      if (it == laplacian.end()) continue;
      // A consensus link: flow_from = w (z_from − z_to) with w > 0.
      const double wij = d0[(k * w) * w], cross = d0[(k * w) * w + e.nq];
      if (!(wij > 0) || cross != -wij) {
        l.facts.note = "not a consensus layer";
        laplacian.erase(it);
        continue;
      }
      for (auto [i, j, x] : {std::tuple{a, a, wij}, {b, b, wij}, {a, b, -wij}, {b, a, -wij}})
        it->second.emplace_back(i, j, x);
    }
  }
  std::vector<LayerFacts> out;
  for (auto& [layer, l] : layers) {
    LayerFacts& f = l.facts;
    f.nodes = l.n;
    f.links = l.links.size();
    // Components by union-find, numbered as the vertices first reach them; each lists
    // its buses in bus order.
    std::vector<size_t> rank(l.n), parent(l.n);
    boost::disjoint_sets<size_t*, size_t*> sets(rank.data(), parent.data());
    for (size_t v = 0; v < l.n; ++v) sets.make_set(v);
    for (auto [a, b] : l.links) sets.union_set(size_t(a), size_t(b));
    std::vector<int32_t> component(l.n, -1), number_of_root(l.n, -1);
    size_t n_comp = 0;
    for (size_t v = 0; v < l.n; ++v) {
      int32_t& c = number_of_root[sets.find_set(v)];
      if (c < 0) c = int32_t(n_comp++);
      component[v] = c;
    }
    f.components.assign(n_comp, {});
    for (size_t bus = 0; bus < n_buses; ++bus)
      if (l.vertex[bus] >= 0) f.components[size_t(component[size_t(l.vertex[bus])])].push_back(bus);
    const size_t nv = l.n;
    auto it = laplacian.find(layer);
    if (it == laplacian.end()) {
      f.algebraic_connectivity = std::nan("");
    } else if (n_comp > 1) {
      f.algebraic_connectivity = 0.0;
    } else if (nv <= LayerFacts::kMaxDenseNodes) {
      Eigen::MatrixXd L = Eigen::MatrixXd::Zero(long(nv), long(nv));
      for (const Eigen::Triplet<double>& t : it->second) L(t.row(), t.col()) += t.value();
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(L, Eigen::EigenvaluesOnly);
      f.algebraic_connectivity = nv >= 2 ? std::max(0.0, eig.eigenvalues()(1)) : 0.0;
    } else {
      f.algebraic_connectivity = SparseAlgebraicConnectivity(nv, it->second);
      if (std::isnan(f.algebraic_connectivity))
        f.note = "the eigenvalue iteration did not converge";
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace kron::assembly
