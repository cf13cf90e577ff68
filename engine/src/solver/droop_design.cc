// Droop coefficients from costs (Theorem 5.2) and for a setpoint (Theorem 3.4).
#include <Eigen/Dense>
#include <cmath>

#include "../assembly/system.h"
#include "../io/number.h"
#include "kron/engine/dispatch.h"
#include "kron/engine/error.h"
#include "kron/engine/steady_state.h"

namespace kron {
namespace {

using io::Num;

// Set the droop of each given bus, in every node there with a droop coefficient (the
// unit or units, and their controllers).
void ApplyDroop(Context& context, const std::vector<std::pair<size_t, double>>& d) {
  for (const auto& [b, v] : d) context.SetBusRoleAllLayers(b, Role::kDroop, v);
}

std::vector<std::pair<size_t, double>> CurrentDroop(const Context& context,
                                                    const std::vector<size_t>& buses) {
  std::vector<std::pair<size_t, double>> d;
  double v = 0;
  for (size_t b : buses) d.emplace_back(b, context.BusRole(b, Role::kDroop, &v) ? v : 0.0);
  return d;
}

// The rightmost eigenvalue of the droop linearization D δθ̇ = −L_red δθ at the setpoint
// (Theorem 3.4), for a design with D_i of both signs: on a tree the setpoint's flows are
// subtree sums and a_ij cos(θ_i − θ_j) = √(a_ij² − ξ_ij²); L is Kron-reduced onto the
// units. NaN when it does not apply (meshed, not γ-feasible, or too large).
double RightmostDesignEigenvalue(const Context& context, const std::vector<double>& injection,
                                 const std::vector<std::pair<size_t, double>>& d) {
  const Network& net = context.network();
  const Topology& topo = context.topology();
  const size_t n = net.buses.size();
  if (!topo.radial || topo.n_islands != 1 || d.size() > 3000) return std::nan("");
  const std::vector<double> a = context.system().LineSlopes();
  std::vector<double> subtree = injection;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(long(n), long(n));
  for (auto it = topo.bfs_order.rbegin(); it != topo.bfs_order.rend(); ++it) {
    const long l = topo.parent_line[*it];
    if (l < 0) continue;
    const Line& line = net.lines[size_t(l)];
    const size_t parent = line.from == *it ? line.to : line.from;
    subtree[parent] += subtree[*it];
    const double xi = subtree[*it], cap = a[size_t(l)];
    if (!(std::abs(xi) < cap)) return std::nan("");
    const double w = std::sqrt(cap * cap - xi * xi);
    const long i = long(*it), j = long(parent);
    L(i, i) += w, L(j, j) += w, L(i, j) -= w, L(j, i) -= w;
  }
  std::vector<long> unit_index(n, -1), units, rest;
  for (const auto& [b, v] : d) unit_index[b] = long(units.size()), units.push_back(long(b));
  for (size_t b = 0; b < n; ++b)
    if (unit_index[b] < 0) rest.push_back(long(b));
  auto block = [&](const std::vector<long>& r, const std::vector<long>& c) {
    Eigen::MatrixXd m(long(r.size()), long(c.size()));
    for (size_t i = 0; i < r.size(); ++i)
      for (size_t j = 0; j < c.size(); ++j) m(long(i), long(j)) = L(r[i], c[j]);
    return m;
  };
  Eigen::MatrixXd red = block(units, units);
  if (!rest.empty()) red -= block(units, rest) * block(rest, rest).ldlt().solve(block(rest, units));
  for (size_t i = 0; i < d.size(); ++i) red.row(long(i)) /= -d[i].second;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(red, false).eigenvalues();
  double right = -HUGE_VAL;
  for (long i = 0; i < ev.size(); ++i) right = std::max(right, ev(i).real());
  return right;
}

}  // namespace

std::vector<std::pair<size_t, double>> EconomicDroop(const Context& context, double beta) {
  const auto costs = DispatchCosts(context);
  if (!(beta > 0)) {
    double sum_d = 0, sum_inv = 0, d = 0;
    for (const auto& [b, alpha] : costs) {
      context.BusRole(b, Role::kDroop, &d);
      sum_d += d, sum_inv += 1 / alpha;
    }
    beta = sum_d / sum_inv;
  }
  std::vector<std::pair<size_t, double>> out;
  for (const auto& [b, alpha] : costs) out.emplace_back(b, beta / alpha);
  return out;
}

std::vector<std::pair<size_t, double>> SetpointDroop(
    Context& context, const std::vector<std::pair<size_t, double>>& setpoint) {
  const Network& net = context.network();
  const assembly::System& sys = context.system();
  std::vector<bool> has_setpoint(net.buses.size(), false);
  double sum_d = 0, sum_gap = 0, load = 0, sum_set = 0, v = 0;
  for (const auto& [b, p_set] : setpoint) {
    const std::string at = "setpoint of bus " + net.buses[b].id;
    if (has_setpoint[b]) throw Error(at + ": given twice");
    has_setpoint[b] = true;
    double d = 0;
    if (!context.BusRole(b, Role::kDroop, &d))
      throw Error(at + ": its model " + context.NodeModel(b) + " has no droop coefficient");
    if (!sys.BusInService(b)) throw Error(at + ": the unit is unplugged");
    if (!std::isfinite(p_set)) throw Error(at + ": P_set must be finite");
    context.BusRole(b, Role::kPowerSetpoint, &v);
    sum_d += d, sum_gap += v - p_set, sum_set += p_set;
  }
  // Every other droop unit would share the load too and move the steady state.
  for (size_t b = 0; b < net.buses.size(); ++b) {
    if (has_setpoint[b] || !sys.BusInService(b)) continue;
    if (context.BusRole(b, Role::kDroop, &v) && v != 0)
      throw Error("bus " + net.buses[b].id + " has droop (D = " + Num(v) +
                  ") but no setpoint: give P_set for every droop unit");
    if (context.BusRole(b, Role::kPowerSetpoint, &v)) load += v;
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
  std::vector<double> injection(net.buses.size(), 0.0);
  long bad = -1;
  for (const auto& [b, p_set] : setpoint) {
    context.BusRole(b, Role::kPowerSetpoint, &v);
    const double d = beta * (v - p_set);
    if (!(d > 0) && bad < 0) bad = long(out.size());
    out.emplace_back(b, d);
    injection[b] = p_set;
  }
  if (bad >= 0) {
    const size_t b = out[size_t(bad)].first;
    context.BusRole(b, Role::kPowerSetpoint, &v);
    for (size_t k = 0; k < net.buses.size(); ++k)
      if (!has_setpoint[k] && sys.BusInService(k) && context.BusRole(k, Role::kPowerSetpoint, &v)) injection[k] = v;
    const double right = RightmostDesignEigenvalue(context, injection, out);
    context.BusRole(b, Role::kPowerSetpoint, &v);
    throw Error("the setpoint is sign-indefinite: at bus " + net.buses[b].id + " P* − P_set = " +
                Num(v - setpoint[size_t(bad)].second) + " pu has the opposite sign (or is 0) to the sum " +
                Num(sum_gap) + " pu, so D_i = β (P*_i − P_set,i) = " + Num(out[size_t(bad)].second) +
                " there" +
                (std::isnan(right) ? std::string()
                                   : std::string(right > 0 ? ": unstable" : "") +
                                         ", the rightmost eigenvalue of the droop linearization "
                                         "at the setpoint is " + Num(right) + " /s") +
                " (Theorem 3.4: stable iff every D_i > 0)");
  }
  // γ-feasibility: with these D the droop steady state injects P_set; its Γ must be < 1.
  std::vector<size_t> buses;
  for (const auto& [b, d] : out) buses.push_back(b);
  const auto before = CurrentDroop(context, buses);
  ApplyDroop(context, out);
  try {
    SteadySolver(context).Check();
  } catch (const Error& e) {
    ApplyDroop(context, before);
    throw Error(std::string("the setpoint is not feasible: ") + e.what());
  }
  ApplyDroop(context, before);
  return out;
}

}  // namespace kron
