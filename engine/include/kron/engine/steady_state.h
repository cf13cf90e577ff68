/// @file
/// The synchronized steady state, without time integration.
///
/// In a synchronized state every angle grows at its island's frequency ω_sync and every
/// other variable is constant:  y(t) = y* + ω_sync t · e_angles.  Substituting gives the
/// shifted system  F(y*, ω_sync e_angles) = 0  with one reference angle fixed per island;
/// it is solved by Newton's method, factored by the tree or the static-pivot elimination
/// with the frequencies in a dense border, or by KLU (solver/sparse_lu.h).
///
/// Order of work (Theorem 3.2):
///  1. the DC network (every line linearized at zero angle difference) gives ω_sync and
///     the branch flows ξ; Γ = max_ij |ξ_ij| / a_ij, where a_ij is the line's slope;
///  2. Γ ≥ 1 is refused, naming Γ and the binding line;
///  3. on a tree the angles follow in closed form, sin(θ_i − θ_j) = ξ_ij / a_ij, and
///     Newton on the full network only polishes them; on a meshed network Newton starts
///     from the DC angles and Γ is reported as the DC approximation it is.
#ifndef KRON_ENGINE_STEADY_STATE_H_
#define KRON_ENGINE_STEADY_STATE_H_

#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "kron/engine/error.h"
#include "kron/engine/study.h"

namespace kron {
namespace solver {
class SparseLu;
}

/// The shifted system is singular: the synchronized state is not unique (a family of
/// equilibria, as under decentralized integral control without leak, Lemma 4.1), so
/// neither the state nor Γ is determined.
class NonUniqueSteadyState : public Error {
 public:
  using Error::Error;
};

struct Feasibility {
  double gamma = 0.0;      ///< Γ = ‖A⁻¹ξ‖∞
  long binding_line = -1;  ///< line attaining Γ
  double flow = 0.0;       ///< ξ on that line, pu (from → to)
  double capacity = 0.0;   ///< a_ij of that line, pu
  bool exact = true;       ///< false on meshed networks (DC approximation)
  /// Why Γ is not defined (gamma NaN): a flat start whose equilibria are not unique.
  std::string undefined;
};

struct SteadyState {
  std::vector<double> omega;  ///< ω_sync of each island, rad/s
  Feasibility feasibility;
  std::vector<double> theta;  ///< per bus, rad; 0 at each island's first bus
  std::vector<double> p_e;    ///< network injection per bus, pu
  std::vector<double> y, yp;  ///< full DAE state, consistent
  int newton_iterations = 0;
  double residual_norm = 0.0;  ///< ‖F‖∞ at the solution
  /// Which LU factored the last Newton step: "tree", "static" or "klu".
  std::string linear_solver;
};

/// The loading margin: the largest factor s by which every load (an electrical node with
/// P_star < 0) can be scaled with Γ < 1, and the line that binds there.
struct LoadingMargin {
  double scale = 0.0;
  long binding_line = -1;
};

/// The steady-state solver of one context, reusable: the shifted system's sparse pattern
/// and its LU's plan (an elimination's, or KLU's symbolic analysis) are built once, or
/// not at all where it shares the simulation's LU, so a check after each event costs one
/// numeric factorization. It evaluates the
/// context's parameters as they are at each call (the context must outlive it).
class SteadySolver {
 public:
  explicit SteadySolver(Context& context) : SteadySolver(context, nullptr) {}
  /// Engine use: factoring with `shared`, the simulation's LU, where it is the static-pivot
  /// elimination planned with this system's border (steady_state.cc); the solver holds
  /// no pattern or plan of its own then, and overwrites the shared LU's factors (its
  /// owner factors anew before its next solve). `shared` must outlive it.
  SteadySolver(Context& context, solver::SparseLu* shared);
  /// Engine use: the unknowns a shared LU's plan must end with (its border), besides the
  /// frequencies: each island's reference angle, one potential per group of each
  /// communication layer.
  static std::vector<long> Border(const Context& context);
  ~SteadySolver();
  /// Steps 1 and 2 (the DC network): Γ and its binding line. Throws Error when Γ ≥ 1.
  Feasibility Check(double t = 0.0);
  /// All steps. Throws Error when Γ ≥ 1, an island has no unit with droop, or Newton
  /// does not converge (naming the worst residual component).
  SteadyState Solve(double t = 0.0);
  /// Step 1 only, whatever Γ: the DC network of Theorem 3.2.
  struct DcNetwork {
    std::vector<double> injections;  ///< P̃ per bus: P*_i − D_i ω_sync at droop units, P*_i else
    std::vector<double> flows;       ///< ξ per line, pu, from → to (B ξ = P̃)
    std::vector<double> capacities;  ///< a_ij per line, pu (the slope at zero)
  };
  DcNetwork Dc(double t = 0.0);
  /// The loading margin at t = 0. The DC flows are affine in the load scale, so two DC
  /// solves give it in closed form; the context's parameters are left as they were. Throws
  /// Error when there is no load to scale.
  LoadingMargin Margin();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Solve for the synchronized state of `context`, or of the study's initial state.
/// Throws Error when Γ ≥ 1, an island has no unit with droop, or Newton does not
/// converge (naming the worst residual component).
SteadyState SolveSteadyState(Context& context, double t = 0.0);
SteadyState SolveSteadyState(const Study& study, double t = 0.0);

/// Eigenvalues of the linearization at the synchronized state `s`: the algebraic
/// variables (load angles among them) eliminated by the Schur complement (Kron
/// reduction), then the eigenvalues of −E_dd⁻¹ J_red, rightmost first. The rotation of all
/// angles gives one zero per island. Dense (cubic in the algebraic variables too):
/// refused above `max_size` variables in all.
std::vector<std::complex<double>> SmallSignalEigenvalues(Context& context, const SteadyState& s,
                                                         size_t max_size = 3000);

/// The `count` eigenvalues of the same linearization nearest the shift σ > 0, rightmost
/// first, for networks too large for the dense solver: shift-invert Arnoldi (Spectra) on
/// the sparse DAE pencil F_y + λ F_y', with F_y + σ F_y' factored once by KLU. Near σ
/// (just right of the imaginary axis) are the rotation zeros and the slowest modes.
std::vector<std::complex<double>> RightmostEigenvalues(Context& context, const SteadyState& s,
                                                       size_t count = 6, double sigma = 0.1);

/// What `kron analyze` reports: every eigenvalue (dense) up to `max_dense` variables in
/// all, else the `count` rightmost (RightmostEigenvalues).
struct Spectrum {
  std::vector<std::complex<double>> eigenvalues;  ///< rightmost first
  bool complete = true;                           ///< false: the rightmost few only
};
Spectrum SmallSignalSpectrum(Context& context, const SteadyState& s, size_t max_dense = 3000,
                             size_t count = 8);

/// Human-readable feasibility line: "Γ = 0.123 (binding line 701–702, ξ = ..., a = ...)".
std::string DescribeFeasibility(const Study& study, const Feasibility& f);

}  // namespace kron

#endif  // KRON_ENGINE_STEADY_STATE_H_
