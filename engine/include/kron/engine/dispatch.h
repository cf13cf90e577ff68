/// @file
/// Tertiary control: the economic dispatch of an islanded microgrid, and the droop
/// coefficients that reach it (Section V of the paper).
///
/// With quadratic costs C_i(u_i) = ½ α_i u_i² on the dispatchable units i ∈ V_I (the
/// scenario's [dispatch] block), over the buses and lines in service:
///
///   AC problem (9):   minimize Σ ½ α_i u_i²  over (θ, u)
///                     subject to  P*_i + u_i = Σ_j a_ij sin(θ_i − θ_j)   (units)
///                                 P*_i       = Σ_j a_ij sin(θ_i − θ_j)   (other buses)
///                                 |θ_i − θ_j| ≤ γ < π/2                   (lines)
///                                 0 ≤ P*_i + u_i ≤ P̄_i                    (units)
///   DC problem (31):  the same with a_ij (δ_i − δ_j) for the flows and |δ_i − δ_j| ≤ sin γ;
///                     a convex QP.
///
/// Both are solved by Ipopt (interior point, MUMPS). One reference angle per island.
///
/// Theorem 5.1: on a tree the two problems are equivalent through
/// a_ij sin(θ_i − θ_j) = a_ij (δ_i − δ_j): the same minimizer u* = v*.
/// Theorem 5.2: the minimizer is the steady state of droop control with D_i = β/α_i
/// (any β > 0); without binding limits u*_i = −λ/α_i with λ = Σ_V P*_i / Σ_{V_I} 1/α_i,
/// so every unit runs at the same marginal cost α_i u_i = −λ.
/// Theorem 3.4: droop reaches a feasible setpoint P_set with D_i = β (P*_i − P_set,i),
/// stable iff every D_i > 0 (β of the sign that makes them so).
#ifndef KRON_ENGINE_DISPATCH_H_
#define KRON_ENGINE_DISPATCH_H_

#include <string>
#include <utility>
#include <vector>

#include "kron/engine/study.h"

namespace kron {

struct DispatchResult {
  bool ac = false;                    ///< problem (9) (true) or (31)
  std::vector<size_t> units;          ///< the buses of the dispatchable units, in bus order
  std::vector<double> alpha, u;       ///< per unit: α_i and the optimal u_i, pu
  std::vector<double> angle;          ///< per bus: θ (AC) or δ (DC), rad; 0 out of service
  std::vector<double> p_e;            ///< per bus: the network injection P_e,i, pu
  std::vector<double> price;          ///< per bus: the multiplier of its balance row
  std::vector<double> flow;           ///< per line, from → to, pu; 0 out of service
  std::vector<size_t> units_at_limit; ///< indices into `units` at 0 or P̄
  std::vector<size_t> lines_at_limit; ///< lines at the angle limit
  double cost = 0.0;                  ///< Σ ½ α_i u_i²
  int iterations = 0;
};

/// Per unit of r.units: whether it is at a generation limit.
std::vector<bool> UnitsAtLimit(const DispatchResult& r);
/// The marginal costs α_i u_i of the units off their limits, least and greatest: equal
/// at the optimum.
std::pair<double, double> MarginalCostRange(const DispatchResult& r);

/// The costs α_i of the [dispatch] block, per dispatchable unit (buses in bus order).
/// Throws Error when the scenario has no [dispatch] block, a selected bus is not in
/// service or has no droop unit (no parameter D), or an α_i is not finite and > 0.
std::vector<std::pair<size_t, double>> DispatchCosts(const Context& context);

/// Solve (9) (`ac`) or (31). Throws Error when the problem is infeasible (the limits
/// cannot meet the load), the AC problem is asked for lines other than
/// kron.line.inductive, or Ipopt fails.
DispatchResult SolveDispatch(const Context& context, bool ac);

/// The closed form without binding limits (Theorem 5.2): λ and u*_i = −λ/α_i.
struct UnconstrainedDispatch {
  double lambda = 0.0;
  std::vector<double> u;  ///< per unit of DispatchCosts
};
UnconstrainedDispatch SolveUnconstrainedDispatch(const Context& context);

/// What `kron dispatch` solves: the closed form, the DC problem (31), the AC problem (9),
/// and with both Theorem 5.1's comparison (on a tree the minimizers coincide).
struct DispatchReport {
  double unconstrained_lambda = 0;  ///< λ of the closed form without binding limits
  bool has_dc = false, has_ac = false;
  DispatchResult dc, ac;
  bool radial = false;               ///< with both: the network is a tree
  double max_u_difference = 0;       ///< with both: max |u_DC − u_AC|, pu
  double max_flow_difference = 0;    ///< with both: max |a Δδ − a sin Δθ|, pu
};
/// `problem` is "dc", "ac" or "both". The AC problem is the lossless one: "ac" is refused
/// on other line models, and "both" leaves it out there.
DispatchReport SolveDispatchProblems(const Context& context, const std::string& problem);

/// D_i = β / α_i for every unit (Theorem 5.2). β ≤ 0 picks the β that keeps Σ D_i (and
/// so ω_sync under primary droop) as it is.
std::vector<std::pair<size_t, double>> EconomicDroop(const Context& context, double beta);

/// D_i = β (P*_i − P_set,i) for every unit (Theorem 3.4) with β chosen so that Σ D_i is
/// kept. `setpoint` gives P_set for every unit (bus index, pu). Refused with the reason
/// when the setpoint breaks the power balance (Σ_units P_set ≠ Σ_units P*), is not
/// γ-feasible (its DC flows give Γ ≥ 1), or the D_i do not all have one sign.
std::vector<std::pair<size_t, double>> SetpointDroop(
    Context& context, const std::vector<std::pair<size_t, double>>& setpoint);

/// Read a setpoint file: CSV with the header "bus,P_set" and one unit per line (P_set in
/// pu). Throws Error naming the file and line on malformed lines and unknown buses.
std::vector<std::pair<size_t, double>> ReadSetpoint(const std::string& path, const Network& net);

/// Write the scenario anew to `out` with the droop of each given bus set to the given
/// value (on every layer: the inverter and its DAPI controller carry the same D_i; the
/// droop coefficients of several devices at a bus share it, Context::SetBusRole), as
/// per-bus tables of each model's droop parameter; `header` becomes the file's first comment lines. The
/// network path is rewritten relative to `out`.
void WriteScenarioWithDroop(const Study& study, const std::vector<std::pair<size_t, double>>& d,
                            const std::string& out, const std::string& header);

}  // namespace kron

#endif  // KRON_ENGINE_DISPATCH_H_
