// Small-signal eigenvalues at a synchronized state (see steady_state.h): all of them by
// dense Kron reduction (the rightmost few of large networks: rightmost_eigenvalues.cc).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "../assembly/system.h"
#include "kron/engine/error.h"
#include "kron/engine/steady_state.h"

namespace kron {
std::vector<std::complex<double>> SmallSignalEigenvalues(Context& context, const SteadyState& s,
                                                         size_t max_size) {
  assembly::System& sys = context.system();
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
    const double dy = sys.dy()[q], dyp = sys.dyp_at(q);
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

Spectrum SmallSignalSpectrum(Context& context, const SteadyState& s, size_t max_dense,
                             size_t count) {
  if (context.size() <= max_dense) return {SmallSignalEigenvalues(context, s, max_dense), true};
  return {RightmostEigenvalues(context, s, count), false};
}

}  // namespace kron
