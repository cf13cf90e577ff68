// The economic dispatch problems (9) and (31) as Ipopt TNLPs (see dispatch.h).
#include "kron/engine/dispatch.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <mutex>

#include "../assembly/system.h"
#include "../io/number.h"
#include "../io/param_rule.h"
#include "kron/engine/error.h"
#include "reference_angles.h"

namespace kron {
namespace {

using io::Num;
using Ipopt::Index;
using Ipopt::Number;

constexpr double kInf = 1e20;  // Ipopt's "no bound" beyond ±1e19

// The data of one dispatch problem, gathered from the context as it is now.
struct Problem {
  size_t n = 0;                // buses
  std::vector<size_t> units;   // bus of each unit
  std::vector<double> alpha;   // per unit
  std::vector<long> unit_of;   // per bus: unit index or −1
  std::vector<double> p_star;  // per bus (0 when out of service): every device's
  std::vector<double> p_unit;  // per bus: the unit's own (devices with a droop coefficient)
  std::vector<double> u_lo, u_hi;
  std::vector<size_t> lines;  // in service
  std::vector<size_t> from, to;
  std::vector<double> a;      // slope a_ij per line in `lines`
  std::vector<double> limit;  // per line in `lines`: on |θ_i − θ_j| (AC), |δ_i − δ_j| (DC)
  std::vector<bool> reference;  // per bus: fixed angle 0
  bool ac = false;
};

// The power setpoint of the unit at bus b: of its devices with a droop coefficient, so
// that a load beside the unit counts as demand, not as the unit's generation.
double UnitSetpoint(const Context& context, size_t b) {
  double p = 0;
  for (const auto& [bi, k] : context.Devices(b, "electrical")) {
    const assembly::NodeBlock& blk = context.system().nodes()[bi];
    const long d = blk.role_param[size_t(Role::kDroop)];
    const long s = blk.role_param[size_t(Role::kPowerSetpoint)];
    if (d >= 0 && s >= 0) p += blk.params[k * blk.np + size_t(s)];
  }
  return p;
}

// The rating P̄ of the unit at bus b: its devices' (role rating) when they give one,
// else the bus's.
double UnitRating(const Context& context, size_t b) {
  double r = 0;
  return context.BusRole(b, Role::kRating, &r) && r > 0 ? r : context.network().buses[b].rating;
}

Problem Gather(const Context& context, bool ac) {
  const Network& net = context.network();
  const assembly::System& sys = context.system();
  const Topology& topo = context.topology();
  const DispatchSpec& spec = context.scenario().dispatch;
  Problem p;
  p.ac = ac;
  p.n = net.buses.size();
  p.unit_of.assign(p.n, -1);
  for (const auto& [b, alpha] : DispatchCosts(context)) {
    p.unit_of[b] = long(p.units.size());
    p.units.push_back(b);
    p.alpha.push_back(alpha);
  }
  p.p_star.assign(p.n, 0.0);
  p.p_unit.assign(p.n, 0.0);
  for (size_t b = 0; b < p.n; ++b) {
    double v = 0;
    if (!sys.BusInService(b)) continue;
    if (context.BusRole(b, Role::kPowerSetpoint, &v)) p.p_star[b] = v;
    if (p.unit_of[b] >= 0) p.p_unit[b] = UnitSetpoint(context, b);
  }
  // Each island must be able to balance: 0 ≤ Σ P_e over its units ≤ Σ P̄ (limits), and
  // it needs a unit at all.
  std::vector<double> demand(topo.n_islands, 0.0), capacity(topo.n_islands, 0.0);
  std::vector<int> n_units(topo.n_islands, 0);
  std::vector<std::string> example(topo.n_islands);
  for (size_t b = 0; b < p.n; ++b) {
    const int i = topo.island[b];
    if (example[i].empty()) example[i] = net.buses[b].id;
    demand[i] -= p.p_star[b] - p.p_unit[b];  // what the other devices inject
    if (p.unit_of[b] >= 0) capacity[i] += UnitRating(context, b), ++n_units[i];
  }
  for (size_t i = 0; i < topo.n_islands; ++i) {
    const std::string island = "the island of bus " + example[i];
    if (n_units[i] == 0 && std::abs(demand[i]) > 0)
      throw Error("dispatch: " + island + " has load " + Num(demand[i]) +
                  " pu but no dispatchable unit");
    if (spec.generation_limits && (demand[i] < 0 || demand[i] > capacity[i]))
      throw Error("dispatch is infeasible: " + island + " must supply " + Num(demand[i]) +
                  " pu, outside [0, " + Num(capacity[i]) +
                  "] (its units' ratings P̄), so no dispatch meets 0 ≤ P_e,i ≤ P̄_i");
  }
  for (size_t k = 0; k < p.units.size(); ++k) {
    const size_t b = p.units[k];
    if (spec.generation_limits && !(UnitRating(context, b) > 0))
      throw Error(spec.where + ": [dispatch] bus " + net.buses[b].id +
                  " has rating 0, so 0 ≤ P_e ≤ P̄ leaves it nothing to dispatch; give the bus a "
                  "rating or set generation_limits = false");
    // 0 ≤ P*_unit + u ≤ P̄: the unit's generation, whatever else its bus carries.
    p.u_lo.push_back(spec.generation_limits ? -p.p_unit[b] : -kInf);
    p.u_hi.push_back(spec.generation_limits ? UnitRating(context, b) - p.p_unit[b] : kInf);
  }
  if (ac && context.scenario().lines.model != "kron.line.inductive")
    throw Error(
        "dispatch: the AC problem (9) is that of lossless lines with fixed voltages "
        "(kron.line.inductive); the scenario's lines are " +
        context.scenario().lines.model + " (the DC problem (31) takes any line model)");
  // A line's own angle limit (its attribute gamma, rad) overrides the [dispatch] one.
  const std::vector<double> slope = sys.LineSlopes();
  for (size_t l = 0; l < net.lines.size(); ++l) {
    if (!sys.LineInService(l)) continue;
    double gamma = spec.gamma;
    if (FindAttribute(net.lines[l], "gamma", &gamma) && !(gamma > 0 && gamma < M_PI / 2))
      throw Error(net.source + ": line " + net.LineName(l) + ": angle limit gamma = " + Num(gamma) +
                  " must be in (0, π/2)");
    p.lines.push_back(l);
    p.from.push_back(net.lines[l].from);
    p.to.push_back(net.lines[l].to);
    p.a.push_back(slope[l]);
    p.limit.push_back(ac ? gamma : std::sin(gamma));
  }
  p.reference.assign(p.n, false);
  for (size_t b : solver::IslandReferenceBuses(topo)) p.reference[b] = true;
  return p;
}

// x = [θ (n buses), u (units)]; g = [balance per bus, angle difference per line].
class DispatchNlp : public Ipopt::TNLP {
 public:
  DispatchNlp(const Problem& p, DispatchResult* out) : p_(p), out_(out) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = Index(p_.n + p_.units.size());
    m = Index(p_.n + p_.lines.size());
    nnz_jac = Index(4 * p_.lines.size() + p_.units.size() + 2 * p_.lines.size());
    nnz_h = Index(p_.units.size() + (p_.ac ? 3 * p_.lines.size() : 0));
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    for (size_t b = 0; b < p_.n; ++b) {
      x_l[b] = p_.reference[b] ? 0.0 : -kInf;
      x_u[b] = p_.reference[b] ? 0.0 : kInf;
      g_l[b] = g_u[b] = p_.p_star[b];
    }
    for (size_t k = 0; k < p_.units.size(); ++k)
      x_l[p_.n + k] = p_.u_lo[k], x_u[p_.n + k] = p_.u_hi[k];
    for (size_t l = 0; l < p_.lines.size(); ++l)
      g_l[p_.n + l] = -p_.limit[l], g_u[p_.n + l] = p_.limit[l];
    return true;
  }

  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    std::fill(x, x + p_.n + p_.units.size(), 0.0);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = 0;
    for (size_t k = 0; k < p_.units.size(); ++k) f += 0.5 * p_.alpha[k] * x[p_.n + k] * x[p_.n + k];
    return true;
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    std::fill(g, g + p_.n, 0.0);
    for (size_t k = 0; k < p_.units.size(); ++k) g[p_.n + k] = p_.alpha[k] * x[p_.n + k];
    return true;
  }

  // The flow law and its derivatives: sin (AC) or the identity (DC).
  double Flow(double d) const { return p_.ac ? std::sin(d) : d; }
  double Slope(double d) const { return p_.ac ? std::cos(d) : 1.0; }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    std::fill(g, g + p_.n, 0.0);
    for (size_t l = 0; l < p_.lines.size(); ++l) {
      const double d = x[p_.from[l]] - x[p_.to[l]];
      const double f = p_.a[l] * Flow(d);
      g[p_.from[l]] += f;
      g[p_.to[l]] -= f;
      g[p_.n + l] = d;
    }
    for (size_t k = 0; k < p_.units.size(); ++k) g[p_.units[k]] -= x[p_.n + k];
    return true;
  }

  // Entries: per line the 2×2 block of the balance rows, then −1 per unit, then the
  // line rows' two entries. Ipopt sums repeated (row, column) entries.
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* row, Index* col,
                  Number* v) override {
    size_t q = 0;
    if (!v) {
      for (size_t l = 0; l < p_.lines.size(); ++l) {
        const Index f = Index(p_.from[l]), t = Index(p_.to[l]);
        for (Index r : {f, t})
          for (Index c : {f, t}) row[q] = r, col[q] = c, ++q;
      }
      for (size_t k = 0; k < p_.units.size(); ++k)
        row[q] = Index(p_.units[k]), col[q] = Index(p_.n + k), ++q;
      for (size_t l = 0; l < p_.lines.size(); ++l) {
        const Index r = Index(p_.n + l);
        row[q] = r, col[q] = Index(p_.from[l]), ++q;
        row[q] = r, col[q] = Index(p_.to[l]), ++q;
      }
      return true;
    }
    for (size_t l = 0; l < p_.lines.size(); ++l) {
      const double s = p_.a[l] * Slope(x[p_.from[l]] - x[p_.to[l]]);
      v[q++] = s, v[q++] = -s, v[q++] = -s, v[q++] = s;
    }
    for (size_t k = 0; k < p_.units.size(); ++k) v[q++] = -1.0;
    for (size_t l = 0; l < p_.lines.size(); ++l) v[q++] = 1.0, v[q++] = -1.0;
    return true;
  }

  // Lower triangle of σ ∇²f + Σ λ_r ∇²g_r: α_k on the u diagonal; for the AC flows, per
  // line (λ_to − λ_from) a sin(d) times [[1, −1], [−1, 1]].
  bool eval_h(Index, const Number* x, bool, Number sigma, Index, const Number* lambda, bool, Index,
              Index* row, Index* col, Number* v) override {
    size_t q = 0;
    if (!v) {
      for (size_t k = 0; k < p_.units.size(); ++k) row[q] = col[q] = Index(p_.n + k), ++q;
      if (p_.ac)
        for (size_t l = 0; l < p_.lines.size(); ++l) {
          const Index f = Index(p_.from[l]), t = Index(p_.to[l]);
          row[q] = col[q] = f, ++q;
          row[q] = col[q] = t, ++q;
          row[q] = std::max(f, t), col[q] = std::min(f, t), ++q;
        }
      return true;
    }
    for (size_t k = 0; k < p_.units.size(); ++k) v[q++] = sigma * p_.alpha[k];
    if (p_.ac)
      for (size_t l = 0; l < p_.lines.size(); ++l) {
        const double h = (lambda[p_.to[l]] - lambda[p_.from[l]]) * p_.a[l] *
                         std::sin(x[p_.from[l]] - x[p_.to[l]]);
        v[q++] = h, v[q++] = h, v[q++] = -h;
      }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*,
                         Index, const Number*, const Number* lambda, Number f,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    DispatchResult& r = *out_;
    r.ac = p_.ac;
    r.units = p_.units;
    r.alpha = p_.alpha;
    r.cost = f;
    r.angle.assign(x, x + p_.n);
    r.u.assign(x + p_.n, x + p_.n + p_.units.size());
    r.price.assign(lambda, lambda + p_.n);
  }

 private:
  const Problem& p_;
  DispatchResult* out_;
};

}  // namespace

std::vector<std::pair<size_t, double>> DispatchCosts(const Context& context) {
  const DispatchSpec& spec = context.scenario().dispatch;
  const Network& net = context.network();
  if (!spec.given)
    throw Error(context.scenario().path +
                ": no [dispatch] block (the units and their costs: select, alpha)");
  const std::vector<size_t> buses = SelectBuses(net, spec.select, spec.where);
  std::vector<std::string> ids;
  for (size_t b : buses) ids.push_back(net.buses[b].id);
  const io::RuleValue alpha(spec.alpha);
  const io::BusNames names(net);  // as for node parameter rules
  alpha.RequireWithin(ids, "[dispatch] select");
  std::vector<std::pair<size_t, double>> out;
  for (size_t b : buses) {
    const Bus& bus = net.buses[b];
    const std::string at = spec.where + ": [dispatch] bus " + bus.id;
    double d = 0;
    if (!context.BusRole(b, Role::kDroop, &d))
      throw Error(at + " has no droop unit (its model " + context.NodeModel(b) +
                  " has no droop coefficient)");
    if (!context.system().BusInService(b)) continue;  // unplugged: not dispatchable now
    const double v = alpha.At(
        bus.id, [&](const std::string& name, double* x) { return names.Find(bus, name, x); });
    if (!(v > 0) || !std::isfinite(v))
      throw Error(at + ": cost coefficient alpha = " + Num(v) + " must be finite and > 0");
    out.emplace_back(b, v);
  }
  if (out.empty()) throw Error(spec.where + ": [dispatch] selects no unit in service");
  return out;
}

DispatchResult SolveDispatch(const Context& context, bool ac) {
  const Problem p = Gather(context, ac);
  DispatchResult r;
  // Debian's Ipopt (3.11) drives MUMPS, which is not thread-safe, nor is Ipopt's own
  // start-up: dispatch problems of contexts in several threads are solved one at a time,
  // each from the application's creation to its destruction (which ends its MUMPS
  // instance) under the lock.
  static std::mutex ipopt_mutex;
  Ipopt::ApplicationReturnStatus status;
  {
    std::lock_guard<std::mutex> lock(ipopt_mutex);
    Ipopt::SmartPtr<Ipopt::TNLP> nlp = new DispatchNlp(p, &r);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetNumericValue("tol", 1e-12);
    app->Options()->SetNumericValue("constr_viol_tol", 1e-12);
    app->Options()->SetNumericValue("bound_relax_factor", 0.0);  // limits exactly as given
    // MUMPS with METIS's nested dissection (Debian's MUMPS has it): 8.0 → 5.8 s for the
    // 10⁵-bus DC problem, against MUMPS's automatic choice (docs/performance.md).
    app->Options()->SetIntegerValue("mumps_pivot_order", 5);
    app->Options()->SetIntegerValue("max_iter", 500);
    if (!ac) {
      app->Options()->SetStringValue("jac_c_constant", "yes");
      app->Options()->SetStringValue("jac_d_constant", "yes");
      app->Options()->SetStringValue("hessian_constant", "yes");
    }
    if (app->Initialize() != Ipopt::Solve_Succeeded)
      throw Error("dispatch: Ipopt could not be initialized");
    status = app->OptimizeTNLP(nlp);
    if (Ipopt::IsValid(app->Statistics())) r.iterations = app->Statistics()->IterationCount();
  }
  const char* problem = ac ? "AC dispatch (9)" : "DC dispatch (31)";
  if (status == Ipopt::Infeasible_Problem_Detected)
    throw Error(std::string(problem) + " is infeasible: the line angle limits (γ = " +
                Num(context.scenario().dispatch.gamma) +
                " rad, or a line's own gamma) cannot carry the load within the generation limits");
  if (status != Ipopt::Solve_Succeeded && status != Ipopt::Solved_To_Acceptable_Level)
    throw Error(std::string(problem) + ": Ipopt failed (status " + std::to_string(int(status)) +
                ")");
  // Derived quantities.
  const Network& net = context.network();
  r.flow.assign(net.lines.size(), 0.0);
  r.p_e.assign(p.n, 0.0);
  const double tol = 1e-7;
  for (size_t l = 0; l < p.lines.size(); ++l) {
    const double d = r.angle[p.from[l]] - r.angle[p.to[l]];
    const double f = p.a[l] * (ac ? std::sin(d) : d);
    r.flow[p.lines[l]] = f;
    r.p_e[p.from[l]] += f;
    r.p_e[p.to[l]] -= f;
    if (std::abs(d) > p.limit[l] * (1 - tol)) r.lines_at_limit.push_back(p.lines[l]);
  }
  for (size_t k = 0; k < p.units.size(); ++k)
    if (context.scenario().dispatch.generation_limits &&
        (r.u[k] < p.u_lo[k] + tol || r.u[k] > p.u_hi[k] - tol))
      r.units_at_limit.push_back(k);
  return r;
}

UnconstrainedDispatch SolveUnconstrainedDispatch(const Context& context) {
  const auto costs = DispatchCosts(context);
  const assembly::System& sys = context.system();
  double total = 0, inv = 0, v = 0;
  for (size_t b = 0; b < context.network().buses.size(); ++b)
    if (sys.BusInService(b) && context.BusRole(b, Role::kPowerSetpoint, &v)) total += v;
  for (const auto& [b, alpha] : costs) inv += 1 / alpha;
  UnconstrainedDispatch out;
  out.lambda = total / inv;
  for (const auto& [b, alpha] : costs) out.u.push_back(-out.lambda / alpha);
  return out;
}

std::vector<bool> UnitsAtLimit(const DispatchResult& r) {
  std::vector<bool> at(r.units.size(), false);
  for (size_t k : r.units_at_limit) at[k] = true;
  return at;
}

std::pair<double, double> MarginalCostRange(const DispatchResult& r) {
  const std::vector<bool> at = UnitsAtLimit(r);
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (size_t k = 0; k < r.units.size(); ++k)
    if (!at[k]) lo = std::min(lo, r.alpha[k] * r.u[k]), hi = std::max(hi, r.alpha[k] * r.u[k]);
  return {lo, hi};
}

DispatchReport SolveDispatchProblems(const Context& context, const std::string& problem) {
  if (problem != "dc" && problem != "ac" && problem != "both")
    throw Error("dispatch: the problem must be dc, ac or both, not '" + problem + "'");
  const std::string& lines = context.scenario().lines.model;
  const bool lossless = lines == "kron.line.inductive";
  if (problem == "ac" && !lossless)
    throw Error(
        "dispatch --problem ac: the AC problem (9) needs kron.line.inductive lines, the "
        "scenario has " +
        lines);
  DispatchReport r;
  r.has_dc = problem != "ac";
  r.has_ac = problem != "dc" && lossless;
  if (r.has_dc) r.dc = SolveDispatch(context, false);
  if (r.has_ac) r.ac = SolveDispatch(context, true);
  // Theorem 5.1: on a tree the two minimizers coincide and a sin(Δθ) = a Δδ.
  if (r.has_dc && r.has_ac) {
    r.radial = context.topology().radial;
    for (size_t k = 0; k < r.dc.u.size(); ++k)
      r.max_u_difference = std::max(r.max_u_difference, std::abs(r.dc.u[k] - r.ac.u[k]));
    for (size_t l = 0; l < r.dc.flow.size(); ++l)
      r.max_flow_difference =
          std::max(r.max_flow_difference, std::abs(r.dc.flow[l] - r.ac.flow[l]));
  }
  r.unconstrained_lambda = SolveUnconstrainedDispatch(context).lambda;
  return r;
}

}  // namespace kron
