/// @file
/// What `kron analyze` computes, without integration: the synchronized state and its Γ
/// test (Theorem 3.2), the DC network's shifted injections and branch flows, the loading
/// margin, the sharing P_e,i / P̄_i over the sources (Theorem 3.3) and their injection
/// limits, the communication layers' λ2, and the small-signal eigenvalues.
#ifndef KRON_ENGINE_ANALYSIS_H_
#define KRON_ENGINE_ANALYSIS_H_

#include <complex>
#include <string>
#include <vector>

#include "kron/engine/context.h"
#include "kron/engine/steady_state.h"

namespace kron {

struct Analysis {
  SteadyState steady;
  SteadySolver::DcNetwork dc;  ///< P̃ and ξ of Theorem 3.2
  LoadingMargin margin;
  /// P_e,i / P̄_i over the buses with a rating (min > max: there is none), and the
  /// ids of those outside 0 ≤ P_e,i ≤ P̄_i.
  double share_min = 0, share_max = 0;
  std::vector<std::string> outside_limits;
  std::vector<LayerSummary> layers;  ///< with λ2
  /// Rightmost first: every one up to 3000 variables (complete), else the rightmost few;
  /// empty with the reason in eigenvalues_note when they could not be computed.
  std::vector<std::complex<double>> eigenvalues;
  bool eigenvalues_complete = true;
  std::string eigenvalues_note;
  size_t rotation_zeros = 0;         ///< the first ones: one per island
  bool small_signal_stable = false;  ///< the eigenvalue after the zeros is in the left half-plane
  /// Line l's loading |ξ_l| / a_l.
  double Loading(size_t l) const;
};

/// Throws Error when the state is refused (Γ ≥ 1, Newton, ...); the eigenvalues' failure
/// is reported in the result instead.
Analysis Analyze(Context& context);

}  // namespace kron

#endif  // KRON_ENGINE_ANALYSIS_H_
