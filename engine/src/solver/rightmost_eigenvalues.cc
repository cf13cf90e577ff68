// The rightmost small-signal eigenvalues of large networks: shift-invert Arnoldi
// (Spectra) on the sparse DAE pencil, with KLU (see steady_state.h).
#include <Spectra/GenEigsSolver.h>

#include <algorithm>
#include <string>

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
    sys.AddJacobian(pattern_.slot, sigma, values.data());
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
    for (size_t q = 0; q < sys_.dyp().size(); ++q)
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

std::vector<std::complex<double>> RightmostEigenvalues(Context& context, const SteadyState& s,
                                                       size_t count, double sigma) {
  assembly::System& sys = context.system();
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

}  // namespace kron
