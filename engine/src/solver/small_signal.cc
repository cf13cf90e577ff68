// Small-signal eigenvalues at a synchronized state (see steady_state.h): all of them by
// dense Kron reduction, or the rightmost few by shift-invert Arnoldi on the sparse pencil.
#include <Spectra/GenEigsSolver.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "../assembly/sparse_pattern.h"
#include "../assembly/system.h"
#include "klu_solver.h"
#include "kron/engine/error.h"
#include "kron/engine/steady_state.h"

namespace kron {
namespace {

// The shift-invert operator of the DAE pencil F_y + λ F_y' at the shift σ:
//   x ↦ (F_y + σ F_y')⁻¹ F_y' x,  with eigenvalues μ = −1/(λ − σ)
// (the algebraic directions, infinite λ, map to μ = 0). F_y + σ F_y' is the integrator's
// own Jacobian at cj = σ, factored once by KLU.
class ShiftInvert {
 public:
  using Scalar = double;
  ShiftInvert(const assembly::System& sys, double sigma)
      : sys_(sys),
        pattern_(assembly::BuildPattern(long(sys.size()), sys.contrib_row(), sys.contrib_col())),
        klu_(pattern_),
        tmp_(sys.size()) {
    std::vector<double> values(pattern_.nnz(), 0.0);
    for (size_t q = 0; q < sys.dy().size(); ++q)
      if (pattern_.slot[q] >= 0) values[pattern_.slot[q]] += sys.dy()[q] + sigma * sys.dyp()[q];
    if (!klu_.Factor(values.data()))
      throw Error("small-signal analysis: F_y + σ F_y' is singular at the shift σ = " +
                  std::to_string(sigma) + " (an eigenvalue there)");
  }
  Eigen::Index rows() const { return Eigen::Index(sys_.size()); }
  Eigen::Index cols() const { return Eigen::Index(sys_.size()); }
  void perform_op(const double* x, double* y) const {
    std::fill(tmp_.begin(), tmp_.end(), 0.0);
    const auto& row = sys_.contrib_row();
    const auto& col = sys_.contrib_col();
    for (size_t q = 0; q < row.size(); ++q)
      if (row[q] >= 0 && col[q] >= 0) tmp_[row[q]] += sys_.dyp()[q] * x[col[q]];
    klu_.Solve(tmp_.data());
    std::copy(tmp_.begin(), tmp_.end(), y);
  }

 private:
  const assembly::System& sys_;
  assembly::SparsePattern pattern_;
  mutable solver::KluSolver klu_;
  mutable std::vector<double> tmp_;
};

}  // namespace

std::vector<std::complex<double>> RightmostEigenvalues(Study& study, const SteadyState& s,
                                                       size_t count, double sigma) {
  assembly::System& sys = study.system();
  const size_t n = sys.size();
  if (sys.Jacobian(0.0, s.y.data(), s.yp.data()) != 0)
    throw Error("a plugin Jacobian failed at the steady state");
  size_t nd = 0;
  for (size_t v = 0; v < n; ++v) nd += sys.differential()[v] ? 1 : 0;
  count = std::min(count, nd > 2 ? nd - 2 : 0);
  if (count == 0) throw Error("small-signal analysis: too few differential variables");
  ShiftInvert op(sys, sigma);
  const long ncv = long(std::min(n, std::max<size_t>(2 * count + 1, 20)));
  Spectra::GenEigsSolver<ShiftInvert> eigs(op, long(count), ncv);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw Error("small-signal analysis: the Arnoldi iteration did not converge");
  std::vector<std::complex<double>> out;
  for (long i = 0; i < eigs.eigenvalues().size(); ++i)
    out.push_back(sigma - 1.0 / eigs.eigenvalues()(i));
  std::sort(out.begin(), out.end(), [](auto a, auto b) { return a.real() > b.real(); });
  return out;
}

std::vector<std::complex<double>> SmallSignalEigenvalues(Study& study, const SteadyState& s,
                                                         size_t max_size) {
  assembly::System& sys = study.system();
  const size_t n = sys.size();
  if (sys.Jacobian(0.0, s.y.data(), s.yp.data()) != 0)
    throw Error("a plugin Jacobian failed at the steady state");
  // Dense J = dF/dy and E = dF/dy' from the contributions.
  std::vector<long> dof(n, -1), alg(n, -1);
  size_t nd = 0, na = 0;
  for (size_t v = 0; v < n; ++v)
    (sys.differential()[v] ? dof[v] = long(nd++) : alg[v] = long(na++));
  if (n > max_size)
    throw Error("small-signal analysis: " + std::to_string(n) + " variables, more than " +
                std::to_string(max_size) + " for the dense eigensolver");
  Eigen::MatrixXd Jdd = Eigen::MatrixXd::Zero(long(nd), long(nd)),
                  Jda = Eigen::MatrixXd::Zero(long(nd), long(na)),
                  Jad = Eigen::MatrixXd::Zero(long(na), long(nd)),
                  Jaa = Eigen::MatrixXd::Zero(long(na), long(na)),
                  Edd = Eigen::MatrixXd::Zero(long(nd), long(nd)),
                  Ead = Eigen::MatrixXd::Zero(long(na), long(nd));
  const auto& row = sys.contrib_row();
  const auto& col = sys.contrib_col();
  for (size_t q = 0; q < row.size(); ++q) {
    if (row[q] < 0 || col[q] < 0) continue;
    const size_t r = size_t(row[q]), c = size_t(col[q]);
    const double dy = sys.dy()[q], dyp = sys.dyp()[q];
    const bool rd = dof[r] >= 0, cd = dof[c] >= 0;
    if (rd && cd) Jdd(dof[r], dof[c]) += dy, Edd(dof[r], dof[c]) += dyp;
    if (rd && !cd) Jda(dof[r], alg[c]) += dy;
    if (!rd && cd) Jad(alg[r], dof[c]) += dy, Ead(alg[r], dof[c]) += dyp;
    if (!rd && !cd) Jaa(alg[r], alg[c]) += dy;
  }
  // The algebraic rows give δy_a = −J_aa⁻¹ (J_ad δy_d + E_ad δẏ_d) (an algebraic variable
  // may read a derivative, as a controller's measured D θ̇ does); substituted into the
  // differential rows (the Schur complement: Kron reduction of the load angles):
  //   (E_dd − J_da J_aa⁻¹ E_ad) δẏ_d + (J_dd − J_da J_aa⁻¹ J_ad) δy_d = 0.
  Eigen::MatrixXd reduced = Jdd, mass = Edd;
  if (na > 0) {
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(Jaa);
    reduced -= Jda * lu.solve(Jad);
    mass -= Jda * lu.solve(Ead);
  }
  const Eigen::MatrixXd A = -mass.fullPivLu().solve(reduced);
  Eigen::EigenSolver<Eigen::MatrixXd> eig(A, false);
  std::vector<std::complex<double>> out(nd);
  for (size_t i = 0; i < nd; ++i) out[i] = eig.eigenvalues()(long(i));
  std::sort(out.begin(), out.end(), [](auto a, auto b) { return a.real() > b.real(); });
  return out;
}

Spectrum SmallSignalSpectrum(Study& study, const SteadyState& s, size_t max_dense,
                             size_t count) {
  if (study.size() <= max_dense) return {SmallSignalEigenvalues(study, s, max_dense), true};
  return {RightmostEigenvalues(study, s, count), false};
}

}  // namespace kron
