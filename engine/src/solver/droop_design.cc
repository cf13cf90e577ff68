// Droop coefficients from costs (Theorem 5.2) and for a setpoint (Theorem 3.4).
#include <cmath>
#include <set>

#include "../assembly/system.h"
#include "../io/number.h"
#include "kron/engine/dispatch.h"
#include "kron/engine/error.h"
#include "kron/engine/steady_state.h"

namespace kron {
namespace {

using io::Num;

// The layers that carry nodes, from the scenario's node blocks.
std::set<std::string> NodeLayers(const Study& study) {
  std::set<std::string> layers;
  for (const NodeBlock& nb : study.scenario().nodes) layers.insert(nb.layer);
  return layers;
}

// Set parameter D of every node at each given bus, on every layer that has one.
void ApplyDroop(Study& study, const std::vector<std::pair<size_t, double>>& d) {
  const std::set<std::string> layers = NodeLayers(study);
  double old = 0;
  for (const auto& [b, v] : d)
    for (const std::string& layer : layers)
      if (study.NodeParam(b, "D", &old, layer)) study.SetNodeParam(b, "D", v, layer);
}

std::vector<std::pair<size_t, double>> CurrentDroop(const Study& study,
                                                    const std::vector<size_t>& buses) {
  std::vector<std::pair<size_t, double>> d;
  double v = 0;
  for (size_t b : buses) d.emplace_back(b, study.NodeParam(b, "D", &v) ? v : 0.0);
  return d;
}

}  // namespace

std::vector<std::pair<size_t, double>> EconomicDroop(const Study& study, double beta) {
  const auto costs = DispatchCosts(study);
  if (!(beta > 0)) {
    double sum_d = 0, sum_inv = 0, d = 0;
    for (const auto& [b, alpha] : costs) {
      study.NodeParam(b, "D", &d);
      sum_d += d, sum_inv += 1 / alpha;
    }
    beta = sum_d / sum_inv;
  }
  std::vector<std::pair<size_t, double>> out;
  for (const auto& [b, alpha] : costs) out.emplace_back(b, beta / alpha);
  return out;
}

std::vector<std::pair<size_t, double>> SetpointDroop(
    Study& study, const std::vector<std::pair<size_t, double>>& setpoint) {
  const Network& net = study.network();
  const assembly::System& sys = study.system();
  std::vector<bool> has_setpoint(net.buses.size(), false);
  double sum_d = 0, sum_gap = 0, load = 0, sum_set = 0, v = 0;
  for (const auto& [b, p_set] : setpoint) {
    const std::string at = "setpoint of bus " + net.buses[b].id;
    if (has_setpoint[b]) throw Error(at + ": given twice");
    has_setpoint[b] = true;
    double d = 0;
    if (!study.NodeParam(b, "D", &d))
      throw Error(at + ": its model " + study.NodeModel(b) + " has no droop coefficient D");
    if (!sys.BusInService(b)) throw Error(at + ": the unit is unplugged");
    if (!std::isfinite(p_set)) throw Error(at + ": P_set must be finite");
    study.NodeParam(b, "P_star", &v);
    sum_d += d, sum_gap += v - p_set, sum_set += p_set;
  }
  // Every other droop unit would share the load too and move the steady state.
  for (size_t b = 0; b < net.buses.size(); ++b) {
    if (has_setpoint[b] || !sys.BusInService(b)) continue;
    if (study.NodeParam(b, "D", &v) && v != 0)
      throw Error("bus " + net.buses[b].id + " has droop (D = " + Num(v) +
                  ") but no setpoint: give P_set for every droop unit");
    if (study.NodeParam(b, "P_star", &v)) load += v;
  }
  // Power balance: the setpoints must carry the rest of the network (Σ P_set = −Σ P*_rest).
  const double imbalance = sum_set + load;
  if (std::abs(imbalance) > 1e-9 * (1 + std::abs(load)))
    throw Error("the setpoint breaks the power balance: Σ P_set = " + Num(sum_set) +
                " pu but the other buses draw " + Num(-load) + " pu (mismatch " + Num(imbalance) +
                " pu)");
  if (sum_gap == 0) throw Error("the setpoint equals P* at every unit: no droop reaches it");
  // D_i = β (P*_i − P_set,i), β keeping Σ D_i; one sign, or no stable droop reaches it.
  const double beta = sum_d / sum_gap;
  std::vector<std::pair<size_t, double>> out;
  for (const auto& [b, p_set] : setpoint) {
    study.NodeParam(b, "P_star", &v);
    const double d = beta * (v - p_set);
    if (!(d > 0))
      throw Error("the setpoint is sign-indefinite: at bus " + net.buses[b].id + " P* − P_set = " +
                  Num(v - p_set) + " pu has the opposite sign (or is 0) to the sum " +
                  Num(sum_gap) + " pu, so D_i = β (P*_i − P_set,i) cannot be > 0 at every unit " +
                  "(Theorem 3.4)");
    out.emplace_back(b, d);
  }
  // γ-feasibility: with these D the droop steady state injects P_set; its Γ must be < 1.
  std::vector<size_t> buses;
  for (const auto& [b, d] : out) buses.push_back(b);
  const auto before = CurrentDroop(study, buses);
  ApplyDroop(study, out);
  try {
    SteadySolver(study).Check();
  } catch (const Error& e) {
    ApplyDroop(study, before);
    throw Error(std::string("the setpoint is not feasible: ") + e.what());
  }
  ApplyDroop(study, before);
  return out;
}

}  // namespace kron
