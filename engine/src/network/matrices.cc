// Incidence matrix B and weighted Laplacian L = B A Bᵀ as Eigen sparse matrices,
// written as Matrix Market files.
#include <Eigen/SparseCore>
#include <unsupported/Eigen/SparseExtra>

#include "kron/engine/error.h"
#include "kron/engine/network.h"

namespace kron {
namespace {

double BusE(const Bus& b) {
  double e = 1.0;
  FindAttribute(b, "E", &e);
  return e;
}

Eigen::SparseMatrix<double> Incidence(const Network& net) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(2 * net.lines.size());
  for (size_t e = 0; e < net.lines.size(); ++e) {
    t.emplace_back(net.lines[e].from, e, 1.0);
    t.emplace_back(net.lines[e].to, e, -1.0);
  }
  Eigen::SparseMatrix<double> B(net.buses.size(), net.lines.size());
  B.setFromTriplets(t.begin(), t.end());
  return B;
}

void Save(const Eigen::SparseMatrix<double>& m, const std::string& path) {
  if (!Eigen::saveMarket(m, path)) throw Error(path + ": cannot write Matrix Market file");
}

}  // namespace

std::vector<double> LineWeights(const Network& net) {
  std::vector<double> a(net.lines.size());
  for (size_t e = 0; e < a.size(); ++e) {
    const Line& l = net.lines[e];
    a[e] = BusE(net.buses[l.from]) * BusE(net.buses[l.to]) / l.x;
  }
  return a;
}

void ExportIncidence(const Network& net, const std::string& path) { Save(Incidence(net), path); }

void ExportLaplacian(const Network& net, const std::string& path) {
  const Eigen::SparseMatrix<double> B = Incidence(net);
  const std::vector<double> a = LineWeights(net);
  const Eigen::Map<const Eigen::VectorXd> w(a.data(), static_cast<long>(a.size()));
  const Eigen::SparseMatrix<double> L = B * w.asDiagonal() * B.transpose();
  Save(L, path);
}

}  // namespace kron
