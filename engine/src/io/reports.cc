#include "kron/engine/reports.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "../solver/recording.h"
#include "kron/engine/simulation.h"
#include "kron/engine/study.h"

namespace kron {
namespace {

using Json = nlohmann::ordered_json;

Json DispatchProblemJson(const Network& net, const DispatchResult& r) {
  Json j;
  j["cost"] = r.cost;
  j["iterations"] = r.iterations;
  const auto [lo, hi] = MarginalCostRange(r);
  j["marginal_cost_min"] = lo;
  j["marginal_cost_max"] = hi;
  Json units = Json::array();
  for (size_t k = 0; k < r.units.size(); ++k)
    units.push_back({{"bus", net.buses[r.units[k]].id},
                     {"alpha", r.alpha[k]},
                     {"u", r.u[k]},
                     {"p_e", r.p_e[r.units[k]]},
                     {"marginal_cost", r.alpha[k] * r.u[k]}});
  j["units"] = units;
  std::vector<std::string> at_limit, lines;
  for (size_t k : r.units_at_limit) at_limit.push_back(net.buses[r.units[k]].id);
  for (size_t l : r.lines_at_limit) lines.push_back(net.LineName(l));
  j["units_at_limit"] = at_limit;
  j["lines_at_limit"] = lines;
  Json buses = Json::array(), flows = Json::array();
  for (size_t b = 0; b < net.buses.size(); ++b)
    buses.push_back({{"bus", net.buses[b].id},
                     {r.ac ? "theta" : "delta", r.angle[b]},
                     {"p_e", r.p_e[b]},
                     {"price", r.price[b]}});
  for (size_t l = 0; l < net.lines.size(); ++l)
    flows.push_back({{"line", net.LineName(l)}, {"flow", r.flow[l]}});
  j["buses"] = buses;
  j["flows"] = flows;
  return j;
}

// With [record] variables: {bus: {layer: {variable: value}}} over the recorded buses.
void AddVariables(const Study& study, const std::vector<size_t>& buses,
                  const std::vector<double>& y, Json* j) {
  if (study.scenario().record.variables.empty() || y.empty()) return;
  Json all = Json::object();
  for (size_t b : buses) {
    Json at = Json::object();
    for (const auto& [layer, vars] : solver::NodeVariables(study.initial(), b, y)) {
      Json v = Json::object();
      for (const auto& [name, value] : vars) v[name] = value;
      at[layer] = v;
    }
    all[study.network().buses[b].id] = at;
  }
  (*j)["variables"] = all;
}

}  // namespace

std::string SteadyStateJson(const Study& study, const SteadyState& s) {
  const Network& net = study.network();
  Json j, theta, p_e;
  j["omega_sync"] = s.omega;
  j["gamma"] = s.feasibility.gamma;
  j["binding_line"] =
      s.feasibility.binding_line >= 0 ? net.LineName(s.feasibility.binding_line) : "";
  j["gamma_exact"] = s.feasibility.exact;
  for (size_t b = 0; b < net.buses.size(); ++b) {
    theta[net.buses[b].id] = s.theta[b];
    p_e[net.buses[b].id] = s.p_e[b];
  }
  j["theta"] = theta;
  j["P_e"] = p_e;
  j["newton_iterations"] = s.newton_iterations;
  j["residual_norm"] = s.residual_norm;
  AddVariables(study, solver::RecordedBuses(study), s.y, &j);
  return j.dump(2);
}

std::string AnalysisJson(const Network& net, const Analysis& a) {
  const SteadyState& s = a.steady;
  Json j;
  j["omega_sync"] = s.omega;
  j["gamma"] = s.feasibility.gamma;
  j["gamma_exact"] = s.feasibility.exact;
  j["binding_line"] =
      s.feasibility.binding_line >= 0 ? net.LineName(s.feasibility.binding_line) : "";
  j["loading_margin"] = a.margin.scale;
  j["loading_margin_line"] = a.margin.binding_line >= 0 ? net.LineName(a.margin.binding_line) : "";
  j["share_min"] = a.share_min;
  j["share_max"] = a.share_max;
  j["outside_limits"] = a.outside_limits;
  Json ls = Json::array();
  for (const LayerSummary& l : a.layers)
    ls.push_back(
        {{"name", l.name},
         {"algebraic_connectivity",
          std::isnan(l.algebraic_connectivity) ? Json() : Json(l.algebraic_connectivity)}});
  j["layers"] = ls;
  // Arrays, not objects: an ordered object's insertion is linear in its size.
  Json injections = Json::array(), flows = Json::array();
  for (size_t b = 0; b < net.buses.size(); ++b)
    injections.push_back({{"bus", net.buses[b].id}, {"p", a.dc.injections[b]}});
  for (size_t l = 0; l < net.lines.size(); ++l)
    flows.push_back({{"line", net.LineName(l)},
                     {"xi", a.dc.flows[l]},
                     {"a", a.dc.capacities[l]},
                     {"theta_difference", s.theta[net.lines[l].from] - s.theta[net.lines[l].to]}});
  j["shifted_injections"] = injections;
  j["branch_flows"] = flows;
  Json rightmost = Json::array();
  for (size_t i = a.rotation_zeros; i < std::min(a.eigenvalues.size(), a.rotation_zeros + 5); ++i)
    rightmost.push_back({a.eigenvalues[i].real(), a.eigenvalues[i].imag()});
  j["eigenvalues_rightmost"] = rightmost;
  if (!a.eigenvalues.empty()) j["small_signal_stable"] = a.small_signal_stable;
  if (!a.eigenvalues.empty()) j["eigenvalues_complete"] = a.eigenvalues_complete;
  if (!a.eigenvalues_note.empty()) j["eigenvalues_note"] = a.eigenvalues_note;
  return j.dump(2);
}

std::string DispatchJson(const Network& net, const DispatchReport& r, const std::string& written) {
  Json j;
  j["unconstrained_lambda"] = r.unconstrained_lambda;
  if (r.has_dc) j["dc"] = DispatchProblemJson(net, r.dc);
  if (r.has_ac) j["ac"] = DispatchProblemJson(net, r.ac);
  if (r.has_dc && r.has_ac) {
    j["radial"] = r.radial;
    j["max_u_difference"] = r.max_u_difference;
    j["max_flow_difference"] = r.max_flow_difference;
  }
  if (!written.empty()) j["written"] = written;
  return j.dump(2);
}

std::string SummaryJson(const Study& study, const SimulationResult& r) {
  const std::vector<size_t>& buses = r.recorded_buses;
  const Network& net = study.network();
  Json j;
  j["status"] = r.ok ? "completed" : r.interrupted ? "interrupted" : "failed";
  if (!r.ok) j["error"] = r.error;
  j["scenario"] = study.scenario().path;
  j["t_end"] = study.scenario().solver.t_end;
  j["t_reached"] = r.t_reached;
  j["omega_sync_initial"] = r.omega_sync;
  j["gamma_initial"] = r.feasibility.gamma;  // null when not defined, with the reason:
  if (!r.feasibility.undefined.empty()) j["gamma_undefined"] = r.feasibility.undefined;
  j["warnings"] = r.warnings;
  auto layers = [](const std::vector<LayerSummary>& ls, bool with_lambda2) {
    Json a = Json::array();
    for (const LayerSummary& l : ls) {
      Json o = {
          {"name", l.name}, {"nodes", l.nodes}, {"links", l.links}, {"components", l.components}};
      if (with_lambda2)
        o["algebraic_connectivity"] =
            std::isnan(l.algebraic_connectivity) ? Json() : Json(l.algebraic_connectivity);
      a.push_back(o);
    }
    return a;
  };
  j["layers"] = layers(r.layers, true);
  j["layers_final"] = layers(r.layers_final, false);
  Json omega, p_e, theta;
  if (!r.theta.empty()) {
    for (size_t b : buses) {
      omega[net.buses[b].id] = r.omega[b];
      p_e[net.buses[b].id] = r.p_e[b];
      theta[net.buses[b].id] = r.theta[b];
    }
  }
  j["final"] = {{"omega", omega}, {"P_e", p_e}, {"theta", theta}};
  AddVariables(study, buses, r.y, &j["final"]);
  j["solver"] = {{"steps", r.stats.steps},
                 {"newton_iters", r.stats.newton_iters},
                 {"residual_evals", r.stats.residual_evals},
                 {"jacobian_evals", r.stats.jacobian_evals},
                 {"error_test_failures", r.stats.error_test_failures},
                 {"convergence_failures", r.stats.convergence_failures},
                 {"unknowns", r.stats.unknowns},
                 {"jacobian_nonzeros", r.stats.jacobian_nonzeros},
                 {"factor_nonzeros", r.stats.factor_nonzeros},
                 {"linear_solver", r.stats.linear_solver},
                 {"wall_s", r.stats.wall_s},
                 {"steady_s", r.stats.steady_s},
                 {"setup_s", r.stats.setup_s},
                 {"residual_s", r.stats.residual_s},
                 {"jacobian_s", r.stats.jacobian_s},
                 {"factor_s", r.stats.factor_s},
                 {"solve_s", r.stats.solve_s},
                 {"peak_rss_mb", double(r.stats.peak_rss_kb) / 1024.0}};
  // With sampled links: how many samples changed what a link end holds.
  if (r.stats.channel_updates) j["solver"]["channel_updates"] = r.stats.channel_updates;
  return j.dump(2);
}

}  // namespace kron
