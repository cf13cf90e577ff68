#include "consistent_start.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "../io/number.h"
#include "kron/engine/error.h"
#include "norm.h"

namespace kron::solver {
ConsistentStart::ConsistentStart(assembly::System& sys, const assembly::SparsePattern& pattern,
                                 SparseLu& lu, double* values)
    : sys_(sys), pattern_(pattern), lu_(lu), values_(values) {}

int ConsistentStart::Solve(double t, double* y, double* yp) {
  const size_t n = sys_.size();
  const std::vector<uint8_t>& differential = sys_.differential();
  f_.assign(n, 0.0);
  auto residual = [&](const double* yy, const double* yyp, std::vector<double>& out) {
    std::fill(out.begin(), out.end(), 0.0);
    if (sys_.Residual(t, yy, yyp, out.data()) != 0) return HUGE_VAL;
    const double norm = NormInf(out);
    return std::isfinite(norm) ? norm : HUGE_VAL;
  };
  double norm = residual(y, yp, f_);
  // Newton down to 1e-10, or to the residual's round-off where that is larger, then on
  // while it still gains (to round-off, where IDA starts best), at most 50 steps. The
  // round-off of a row is about ε Σ_j |∂F_i/∂y_j| |y_j| (and the same for y'): on a long
  // run the angles grow as ω_sync t, and a line's a_ij sin(θ_i − θ_j) cannot be evaluated
  // closer than ε a_ij |θ| (measured: ‖F‖∞ stalled at 1.7e-10 at t = 210 s on a 10⁵-bus
  // feeder, tools/bench/long_run.py).
  double converged = 1e-10;
  int it = 0;
  for (; it < 50 && norm > 0; ++it) {
    // The unknowns: y of the algebraic variables, y' of the differential ones.
    if (sys_.Jacobian(t, y, yp) != 0) break;
    std::fill_n(values_, size_t(pattern_.nnz()), 0.0);
    const std::vector<int32_t>& row = sys_.contrib_row();
    const std::vector<int32_t>& col = sys_.contrib_col();
    const std::vector<double>& dy = sys_.dy();
    terms_.assign(n, 0.0);
    for (size_t q = 0; q < dy.size(); ++q) {
      if (pattern_.slot[q] < 0) continue;
      const double dyp = sys_.dyp_at(q);
      values_[pattern_.slot[q]] += differential[col[q]] ? dyp : dy[q];
      terms_[size_t(row[q])] += std::abs(dy[q] * y[col[q]]) + std::abs(dyp * yp[col[q]]);
    }
    converged = std::max(converged, 64 * DBL_EPSILON * NormInf(terms_));
    if (!lu_.Factor(values_)) break;
    dx_ = f_;
    lu_.Solve(dx_.data());
    // Damped: the step halved until the residual decreases.
    double lambda = 1.0, trial = HUGE_VAL;
    trial_y_.assign(y, y + n);
    trial_yp_.assign(yp, yp + n);
    ft_.assign(n, 0.0);
    for (int half = 0; half < 30; ++half, lambda *= 0.5) {
      for (size_t i = 0; i < n; ++i) {
        trial_y_[i] = differential[i] ? y[i] : y[i] - lambda * dx_[i];
        trial_yp_[i] = differential[i] ? yp[i] - lambda * dx_[i] : yp[i];
      }
      trial = residual(trial_y_.data(), trial_yp_.data(), ft_);
      if (trial < norm) break;
    }
    if (!(trial < norm)) break;  // no progress: converged to round-off, or stuck
    std::copy(trial_y_.begin(), trial_y_.end(), y);
    std::copy(trial_yp_.begin(), trial_yp_.end(), yp);
    f_.swap(ft_);
    const double gain = norm / trial;
    norm = trial;
    if (norm <= converged && gain < 10) break;  // converged, and no longer gaining much
  }
  if (norm > converged) {
    size_t at = 0;
    NormInf(f_, &at);
    throw Error(
        "no consistent state after it: Newton on the algebraic variables stopped at "
        "‖F‖∞ = " +
        io::Num(norm) + " after " + std::to_string(it) + " steps, worst in the row of " +
        sys_.VariableName(at) +
        " (no operating point: the network cannot carry what the event asks)");
  }
  return it;
}

}  // namespace kron::solver
