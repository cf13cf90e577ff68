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
  // The residuals and the step are held only during the solve (it runs at events, far
  // apart).
  struct Releasing {
    ConsistentStart& s;
    ~Releasing() {
      for (std::vector<double>* v : {&s.f_, &s.ft_, &s.step_, &s.before_})
        std::vector<double>().swap(*v);
    }
  } releasing{*this};
  f_.assign(n, 0.0);
  step_.resize(n), before_.resize(n);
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
  const std::vector<int32_t>& row = sys_.contrib_row();
  const std::vector<int32_t>& col = sys_.contrib_col();
  // The unknowns u: y of the algebraic variables, y' of the differential ones, changed in
  // place in y and y' (u0 holds them at the start of each step, for the damping).
  auto unknown = [&](size_t i) -> double& { return differential[i] ? yp[i] : y[i]; };
  int it = 0;
  for (; it < 50 && norm > 0; ++it) {
    std::fill_n(values_, size_t(pattern_.nnz()), 0.0);
    // ft_ serves first as each row's round-off scale Σ |∂F/∂y| |y| + |∂F/∂y'| |y'|.
    ft_.assign(n, 0.0);
    auto add = [&](size_t q0, size_t m, const double* dy, const double* dyp) {
      for (size_t i = 0; i < m; ++i) {
        const size_t q = q0 + i;
        if (pattern_.slot[q] < 0) continue;
        const size_t c = size_t(col[q]);
        if (dyp) {
          values_[pattern_.slot[q]] += differential[c] ? dyp[i] : dy[i];
          ft_[size_t(row[q])] += std::abs(dy[i] * y[c]) + std::abs(dyp[i] * yp[c]);
        } else {  // the edges' and the aliases': no y' part
          values_[pattern_.slot[q]] += differential[c] ? 0.0 : dy[i];
          ft_[size_t(row[q])] += std::abs(dy[i] * y[c]);
        }
      }
    };
    if (sys_.Jacobian(t, y, yp, add) != 0) break;
    converged = std::max(converged, 64 * DBL_EPSILON * NormInf(ft_));
    if (!lu_.Factor(values_)) break;
    double* dx = step_.data();
    std::copy(f_.begin(), f_.end(), dx);
    lu_.Solve(dx);
    // Damped: the step halved until the residual decreases; once converged, the full step
    // only, for what it still gains: at round-off a shorter one does not do better, and
    // the 30 halvings cost 31 residuals (0.3 s at 10⁶ buses, each step that gained
    // nothing: the first event of feeders.py's runs).
    double* u0 = before_.data();
    for (size_t i = 0; i < n; ++i) u0[i] = unknown(i);
    double lambda = 1.0, trial = HUGE_VAL;
    const int halvings = norm <= converged ? 1 : 30;
    for (int half = 0; half < halvings; ++half, lambda *= 0.5) {
      for (size_t i = 0; i < n; ++i) unknown(i) = u0[i] - lambda * dx[i];
      trial = residual(y, yp, ft_);
      if (trial < norm) break;
    }
    if (!(trial < norm)) {  // no progress: converged to round-off, or stuck
      for (size_t i = 0; i < n; ++i) unknown(i) = u0[i];
      break;
    }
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
