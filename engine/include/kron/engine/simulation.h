/// @file
/// Time integration of a study with SUNDIALS IDA (variable-step BDF) and KLU.
///
/// The Jacobian pattern and KLU's symbolic analysis are built once; each Newton update
/// refactors numerically. The initial state is the synchronized steady state
/// (init = "steady") or the flat start θ = 0 made consistent by IDACalcIC
/// (init = "flat"). At each event the engine stops, changes the parameters, checks
/// feasibility again and re-initializes consistently (IDAReInit + IDACalcIC) on the
/// same pattern.
#ifndef KRON_ENGINE_SIMULATION_H_
#define KRON_ENGINE_SIMULATION_H_

#include <string>
#include <vector>

#include "kron/engine/observer.h"
#include "kron/engine/steady_state.h"
#include "kron/engine/study.h"

namespace kron {

struct SolverStats {
  long steps = 0;
  long newton_iters = 0;
  long residual_evals = 0;
  long jacobian_evals = 0;
  long error_test_failures = 0;
  long convergence_failures = 0;
  long channel_updates = 0;    ///< re-initializations at the samples of communication links
  long unknowns = 0;           ///< variables of the DAE
  long jacobian_nonzeros = 0;  ///< of the Newton matrix's pattern
  long factor_nonzeros = 0;    ///< of the LU's L and U (each with its diagonal), at the end
  std::string linear_solver;   ///< which LU factored at the end: "tree", "static" or "klu"
  double wall_s = 0.0;         ///< the whole Simulate call
  double steady_s = 0.0;       ///< of which steady state and feasibility checks
  double setup_s = 0.0;        ///< of which pattern, KLU analysis and IDA setup
  /// Of the integration (wall_s − steady_s − setup_s), the time in IDA's calls of the
  /// residual and the Jacobian and in the LU's factorizations and solves; the rest is
  /// IDA's own work (its vector operations and norms) and the run's recording.
  double residual_s = 0.0, jacobian_s = 0.0, factor_s = 0.0, solve_s = 0.0;
  long peak_rss_kb = 0;
};

struct SimulationResult {
  bool ok = false;
  bool interrupted = false;                ///< an observer stopped it (Observer::Interrupted)
  std::string error;                       ///< why the run stopped early (when !ok)
  std::vector<std::string> warnings;       ///< a layer split by an event; what plugins logged
  std::vector<LayerSummary> layers;        ///< the communication layers at t = 0, with λ2
  std::vector<LayerSummary> layers_final;  ///< and as the run left them (without λ2)
  double t_reached = 0.0;
  SolverStats stats;
  Feasibility feasibility;         ///< at t = 0
  std::vector<double> omega_sync;  ///< of the initial steady state, per island (init = "steady")
  std::vector<double> y, yp;       ///< final state
  std::vector<double> theta, omega, p_e;  ///< final, per bus
  std::vector<size_t> recorded_buses;     ///< the buses [record] selects
  std::vector<int> island;                ///< final island of each bus (after line events)
  size_t n_islands = 0;
};

/// Integrate `study` from the state of `context`, which the run's events and supervisors
/// change (the study never changes), reporting to `observers` (observer.h) in their
/// order. Refused inputs (Γ ≥ 1 at t = 0, a context of another study, ...) throw Error
/// before any observer starts. A solver failure, or an observer that throws, returns
/// ok = false with the reason in `error` (for the solver: the time, step size and worst
/// residual component); every observer's Finish runs either way.
SimulationResult Simulate(const Study& study, Context& context,
                          const std::vector<Observer*>& observers = {});
/// The same from the study's initial state, in a context of its own.
SimulationResult Simulate(const Study& study, const std::vector<Observer*>& observers = {});

}  // namespace kron

#endif  // KRON_ENGINE_SIMULATION_H_
