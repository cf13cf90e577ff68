// Steady-state Newton on the shifted system, with the sparse LU (see steady_state.h).
#include "kron/engine/steady_state.h"

#include <algorithm>
#include <boost/pending/disjoint_sets.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string_view>

#include "../assembly/sparse_pattern.h"
#include "../assembly/system.h"
#include "../io/number.h"
#include "kron/engine/error.h"
#include "norm.h"
#include "reference_angles.h"
#include "sparse_lu.h"
#include "tree_ordering.h"

namespace kron {
namespace {

using io::Num;
using solver::NormInf;

// The smallest pivot the eliminations take here, relative to the largest entry below it
// (or, row-scaled, as KLU tests it): Newton's iteration corrects what a small pivot loses,
// as iterative refinement does after static pivoting, and hands the matrix to KLU when it
// does not converge (Newton, below). A consensus layer's Laplacian, grounded, is positive
// definite, and its last pivots are the conductances left between its last potentials
// through the chains already eliminated: at 10⁶ buses with a DAPI ring, about twenty of
// them per factorization fall to 3 · 10⁻⁵ of their scaled column, and none below.
constexpr double kPivotThreshold = 1e-8;

// The shifted system: unknowns x = [y (n), ω (one per island)]; rows = the DAE rows
// with y' = ω for angle variables and 0 otherwise, then one reference row per island.
//
// Its Newton matrix is factored in one of two ways. Shared: the simulation's LU, the
// static-pivot elimination of the DAE's own pattern, planned with this system's border
// (the reference angles and the layers' grounds, Border()) at its end, factors ∂F/∂y in
// that pattern with the frequencies appended (their columns Σ ∂F/∂θ̇ over each island's
// angles, their rows the reference rows): no pattern or plan of its own is held between
// the checks after a run's events. Own: its pattern of ∂F/∂y, the ω columns and the
// reference rows, and a sparse LU of its own (alone, or where the simulation's LU is not
// the elimination, or refuses a pivot: then KLU).
class ShiftedSystem {
 public:
  ShiftedSystem(Context& context, solver::SparseLu* shared)
      : context_(context), sys_(context.system()) {
    const Topology& topo = context.topology();
    n_ = sys_.size();
    k_ = topo.n_islands;
    const auto& bus = sys_.bus_of_variable();
    island_of_var_.resize(n_);
    for (size_t v = 0; v < n_; ++v) island_of_var_[v] = topo.island[bus[v]];
    ref_var_ = solver::IslandReferenceAngles(context);
    RequireDroop();
    if (shared) {  // shared where its border holds this system's
      const std::vector<int64_t> has = shared->StaticBorder();
      const std::vector<long> needs = Border(context, ref_var_);
      shared_ = std::all_of(needs.begin(), needs.end(), [&](long v) {
                  return std::find(has.begin(), has.end(), int64_t(v)) != has.end();
                })
                    ? shared
                    : nullptr;
    }
    if (shared_) {  // the frequencies' rows, the reference rows: θ_ref of island i = 0
      appended_.count = k_;
      for (size_t i = 0; i < k_; ++i) appended_.rows.push_back({i, int64_t(ref_var_[i]), 1.0});
    } else {
      Own(context.scenario().solver.linear_solver);
    }
  }

  /// The unknowns an elimination of this system leaves to its dense border besides the
  /// frequencies: each island's reference angle (without its reference row an island's
  /// angles are defined only up to a rotation, and the elimination's last pivot would be
  /// zero), then one potential in each group of a communication layer (its potentials
  /// joined by its links, in service or not: the pattern has them all). With ż = 0 a
  /// consensus layer's rows are a Laplacian in its potentials, Σ_j w_ij (z_i − z_j) −
  /// D_i ω, whose Schur complement on the last potential of each group is zero: only ω,
  /// in the border, makes it regular. Grounded at one potential a group's Laplacian is
  /// positive definite. (A layer split by links out of service has more groups than
  /// grounds; its equilibria are not unique, as they are whatever the border.)
  static std::vector<long> Border(const Context& context, const std::vector<long>& refs) {
    const assembly::System& sys = context.system();
    const size_t n = sys.size();
    std::vector<long> out = refs;
    std::vector<int32_t> rank(n, 0), parent(n, -1);  // parent −1: not a layer's potential
    boost::disjoint_sets<int32_t*, int32_t*> groups(rank.data(), parent.data());
    for (const assembly::EdgeBlock& e : sys.edges()) {
      if (e.layer == "electrical") continue;
      const size_t w = 2 * e.nq;
      for (size_t k = 0; k < e.count; ++k)
        for (size_t q = 0; q < e.nq; ++q) {
          const int32_t a = e.pot[k * w + q], b = e.pot[k * w + e.nq + q];
          for (int32_t v : {a, b})
            if (v >= 0 && parent[size_t(v)] < 0) groups.make_set(v);
          if (a >= 0 && b >= 0) groups.union_set(a, b);
        }
    }
    for (size_t v = 0; v < n; ++v)
      if (parent[v] >= 0 && groups.find_set(int32_t(v)) == int32_t(v)) out.push_back(long(v));
    return out;
  }

  // Each island needs a unit in service whose angle is differential (a droop term).
  void RequireDroop() const {
    std::vector<bool> has_droop(k_, false);
    for (size_t v = 0; v < n_; ++v)
      if (sys_.angle()[v] && sys_.differential()[v]) has_droop[island_of_var_[v]] = true;
    for (size_t i = 0; i < k_; ++i) {
      if (has_droop[i]) continue;
      const long b = sys_.bus_of_variable()[ref_var_[i]];
      throw Error("the island containing bus " + context_.network().buses[b].id +
                  " has no unit with droop in service (no differential angle): its frequency is "
                  "undetermined");
    }
  }

  size_t size() const { return n_ + k_; }
  void set_time(double t) { t_ = t; }

  const std::vector<double>& Derivatives(const double* x) {
    yp_.resize(n_);
    for (size_t v = 0; v < n_; ++v) yp_[v] = sys_.angle()[v] ? x[n_ + island_of_var_[v]] : 0.0;
    return yp_;
  }

  void Residual(const double* x, double* f) {
    Derivatives(x);
    if (sys_.Residual(t_, x, yp_.data(), f) != 0)
      throw Error("a plugin residual failed in the steady-state solve");
    for (size_t i = 0; i < k_; ++i) f[n_ + i] = x[ref_var_[i]];
  }

  /// The Newton matrix at x, factored; false when singular. Shared, a pivot the
  /// elimination refuses makes this system its own (KLU's) from then on.
  bool Factor(const double* x) {
    if (shared_) {
      Jacobian(x);
      if (shared_->FactorAppended(values_.data(), kPivotThreshold, appended_)) return true;
      Own("klu");
    }
    Jacobian(x);
    return own_->Factor(values_.data());
  }
  /// b ← A⁻¹ b by the last Factor.
  void Solve(double* b) { shared_ ? shared_->Solve(b) : own_->Solve(b); }
  /// KLU factors from the next Factor on.
  void UseKlu() { shared_ ? Own("klu") : own_->UseKlu(); }
  const char* method() const { return shared_ ? "static" : own_->method(); }

  // Newton's vectors, allocated by each solve.
  struct Workspace {
    std::vector<double> f, dx, trial, ft;
  };
  Workspace& workspace() { return work_; }

  /// Frees the values and vectors of the last solve (the plan stays).
  void Release() {
    for (std::vector<double>* v :
         {&values_, &columns_, &yp_, &work_.f, &work_.dx, &work_.trial, &work_.ft})
      std::vector<double>().swap(*v);
    if (own_) own_->Release();
    if (shared_) shared_->ReleaseAppended();  // before the integrator allocates its own
  }

  std::string RowName(size_t r) const {
    return r < n_ ? sys_.VariableName(r) : "reference angle of island " + std::to_string(r - n_);
  }

 private:
  // This system's own pattern and LU, by `method` ("auto": the scenario's choice).
  void Own(const std::string& method) {
    shared_ = nullptr;
    // Pattern: dF/dy at (row, col); dF/dy' of angle columns at (row, n + island); refs.
    const auto& rows = sys_.contrib_row();
    const auto& cols = sys_.contrib_col();
    const size_t m = rows.size(), mp = sys_.node_contributions();  // those with a y' part
    std::vector<int32_t> r, c;
    r.reserve(m + mp + k_);
    c.reserve(m + mp + k_);
    r.assign(rows.begin(), rows.end());
    c.assign(cols.begin(), cols.end());
    for (size_t q = 0; q < mp; ++q) {
      const bool shifted = cols[q] >= 0 && sys_.angle()[size_t(cols[q])];
      r.push_back(shifted ? rows[q] : -1);
      c.push_back(shifted ? int32_t(n_ + size_t(island_of_var_[size_t(cols[q])])) : -1);
    }
    for (size_t i = 0; i < k_; ++i) {
      r.push_back(int32_t(n_ + i));
      c.push_back(int32_t(ref_var_[i]));
    }
    pattern_ = assembly::BuildPattern(long(n_ + k_), r, c);
    own_ = std::make_unique<solver::SparseLu>(
        pattern_,
        solver::EliminationOrder(context_.study(), k_, Border(context_, ref_var_)), method,
        kPivotThreshold);
  }

  // The Newton matrix's values: in the shared pattern with the frequencies' columns and
  // rows appended, or in the own pattern.
  void Jacobian(const double* x) {
    Derivatives(x);
    const size_t m = sys_.contrib_row().size(), mp = sys_.node_contributions();
    const auto& cols = sys_.contrib_col();
    const auto& rows = sys_.contrib_row();
    const assembly::SparsePattern& p = shared_ ? context_.study().pattern() : pattern_;
    const auto& slot = p.slot;
    values_.assign(size_t(p.nnz()), 0.0);
    if (shared_) columns_.assign(k_ * n_, 0.0);
    // The contributions' y′ parts (of the node contributions, the first mp) go to the ω
    // columns, the y parts never: each slot sums its entries in the order of q.
    auto add = [&](size_t q0, size_t n, const double* dy, const double* dyp) {
      for (size_t i = 0; i < n; ++i)
        if (slot[q0 + i] >= 0) values_[slot[q0 + i]] += dy[i];
      if (!dyp) return;
      if (shared_) {
        for (size_t i = 0; i < n; ++i)
          if (const int32_t col = cols[q0 + i]; col >= 0 && sys_.angle()[size_t(col)])
            columns_[size_t(island_of_var_[size_t(col)]) * n_ + size_t(rows[q0 + i])] += dyp[i];
      } else {
        for (size_t i = 0; i < n; ++i)
          if (slot[m + q0 + i] >= 0) values_[slot[m + q0 + i]] += dyp[i];
      }
    };
    if (sys_.Jacobian(t_, x, yp_.data(), add) != 0)
      throw Error("a plugin Jacobian failed in the steady-state solve");
    if (shared_)
      appended_.columns = columns_.data();
    else
      for (size_t i = 0; i < k_; ++i) values_[slot[m + mp + i]] += 1.0;
  }

  Context& context_;
  assembly::System& sys_;
  double t_ = 0.0;
  size_t n_ = 0, k_ = 0;
  std::vector<int> island_of_var_;
  std::vector<long> ref_var_;
  solver::SparseLu* shared_ = nullptr;
  solver::StaticPivotLu::Appended appended_;
  assembly::SparsePattern pattern_;  // own
  std::unique_ptr<solver::SparseLu> own_;
  std::vector<double> values_, columns_, yp_;
  Workspace work_;
};

// Damped Newton: x ← x − λ J⁻¹F with λ halved until ‖F‖∞ decreases. The iterations it
// took, or −1 when `max_iterations` did not reach ‖F‖∞ < 1e-11 (x and the residual in
// the workspace then as the last iteration left them).
int Iterate(ShiftedSystem& s, std::vector<double>& x, int max_iterations, const char* what) {
  const size_t n = s.size();
  auto& [f, dx, trial, ft] = s.workspace();
  f.resize(n), dx.resize(n), trial.resize(n), ft.resize(n);
  s.Residual(x.data(), f.data());
  double norm = NormInf(f);
  // Near the solution (a full step to ‖F‖∞ < 1e-9) the next step reuses the last
  // factorization, as it would on a linear system: the DC network's second step only
  // refines the first's round-off (at 10⁶ buses 1.1e-11 after one step, against the
  // 1e-11 asked), and a factorization there costs five times its solve.
  bool reuse = false;
  for (int it = 0; it < max_iterations; ++it) {
    if (norm < 1e-11) return it;
    if (!reuse && !s.Factor(x.data()))
      throw NonUniqueSteadyState(std::string(what) +
                                 ": the shifted system is singular, so the synchronized state is "
                                 "not unique (a family of equilibria, as under integral control "
                                 "without leak, Lemma 4.1)");
    dx = f;
    s.Solve(dx.data());
    double lambda = 1.0, tnorm = HUGE_VAL;
    for (int half = 0; half < 30; ++half, lambda *= 0.5) {
      for (size_t i = 0; i < n; ++i) trial[i] = x[i] - lambda * dx[i];
      s.Residual(trial.data(), ft.data());
      tnorm = NormInf(ft);
      if (tnorm < norm || tnorm < 1e-11) break;
    }
    reuse = !reuse && lambda == 1.0 && tnorm < norm && tnorm < 1e-9;
    x.swap(trial);
    f.swap(ft);
    norm = tnorm;
    if (NormInf(dx) * lambda < 1e-15 && norm < 1e-9) return it + 1;
  }
  return norm < 1e-11 ? max_iterations : -1;
}

// Newton from x. Factored by an elimination (whose pivots may be small: kPivotThreshold),
// it gets kEliminatedIterations; if they do not converge, KLU with its row exchanges
// factors from then on and Newton starts again from the same x.
int Newton(ShiftedSystem& s, std::vector<double>& x, const char* what) {
  constexpr int kIterations = 50, kEliminatedIterations = 12;
  int it = -1, spent = 0;
  if (std::string_view(s.method()) != "klu") {
    const std::vector<double> x0 = x;
    it = Iterate(s, x, kEliminatedIterations, what);
    if (it >= 0) return it;
    s.UseKlu();
    x = x0;
    spent = kEliminatedIterations;
  }
  it = Iterate(s, x, kIterations, what);
  if (it >= 0) return spent + it;
  const std::vector<double>& f = s.workspace().f;
  size_t worst = 0;
  NormInf(f, &worst);
  throw Error(std::string(what) + ": Newton did not converge; worst residual " + Num(f[worst]) +
              " in the row of " + s.RowName(worst));
}

}  // namespace

std::string DescribeFeasibility(const Study& study, const Feasibility& f) {
  if (std::isnan(f.gamma))
    return "Γ is not defined at t = 0" + (f.undefined.empty() ? "" : ": " + f.undefined) +
           "; the run integrates without the test";
  std::string s = "Γ = " + Num(f.gamma);
  if (f.binding_line >= 0)
    s += " (binding line " + study.network().LineName(f.binding_line) + ": ξ = " + Num(f.flow) +
         " pu, a = " + Num(f.capacity) + " pu)";
  if (!f.exact) s += ", DC approximation on a meshed network";
  return s;
}

namespace {

// Step 1: solve the DC network from the nominal state; leaves the DC solution in x and
// the DC line flows in *flow.
void DcSolve(Context& context, ShiftedSystem& shifted, std::vector<double>& x,
             std::vector<double>* flow, int* iterations) {
  assembly::System& sys = context.system();
  const Network& net = context.network();
  shifted.RequireDroop();
  x.assign(shifted.size(), 0.0);
  std::copy(sys.nominal_state().begin(), sys.nominal_state().end(), x.begin());
  sys.set_linear_edges(true);
  try {
    *iterations += Newton(shifted, x, "steady state (DC network)");
  } catch (...) {
    sys.set_linear_edges(false);
    throw;
  }
  flow->resize(net.lines.size());
  sys.LineFlows(x.data(), flow->data());
  sys.set_linear_edges(false);
}

// Steps 1 and 2: the DC solve, then the test Γ < 1.
Feasibility DcFeasibility(Context& context, ShiftedSystem& shifted, std::vector<double>& x,
                          std::vector<double>* flow, int* iterations) {
  DcSolve(context, shifted, x, flow, iterations);
  const assembly::System& sys = context.system();

  // Γ = max |ξ_ij| / a_ij (Theorem 3.2).
  const std::vector<double> a = sys.LineSlopes();
  Feasibility fz;
  fz.exact = context.topology().radial;
  for (size_t l = 0; l < flow->size(); ++l) {
    const double g = std::abs((*flow)[l]) / a[l];
    if (g > fz.gamma || fz.binding_line < 0) {
      fz.gamma = g;
      fz.binding_line = static_cast<long>(l);
      fz.flow = (*flow)[l];
      fz.capacity = a[l];
    }
  }
  if (!(fz.gamma < 1.0))
    throw Error("infeasible operating point: " + DescribeFeasibility(context.study(), fz) +
                " ≥ 1, so no synchronized state exists (Theorem 3.2); reduce the loading by a "
                "factor of at least " +
                Num(1.0 / fz.gamma));
  return fz;
}

}  // namespace

struct SteadySolver::Impl {
  Context& context;
  ShiftedSystem shifted;
  std::vector<double> x, flow;  // a solve's unknowns and DC line flows, freed after it
  Impl(Context& s, solver::SparseLu* shared) : context(s), shifted(s, shared) {}

  // What a solve computes is held only during it: between the checks after a run's
  // events the solver keeps its plan (the shifted pattern, the LU's), not the values,
  // factors and vectors (at 10⁶ buses about 120 bytes per bus, while the integrator
  // holds its own).
  void Release() {
    shifted.Release();
    std::vector<double>().swap(x);
    std::vector<double>().swap(flow);
  }
  struct Releasing {
    Impl& m;
    ~Releasing() { m.Release(); }
  };
};

SteadySolver::SteadySolver(Context& context, solver::SparseLu* shared)
    : impl_(std::make_unique<Impl>(context, shared)) {}
SteadySolver::~SteadySolver() = default;

std::vector<long> SteadySolver::Border(const Context& context) {
  return ShiftedSystem::Border(context, solver::IslandReferenceAngles(context));
}

Feasibility SteadySolver::Check(double t) {
  Impl& m = *impl_;
  const Impl::Releasing releasing{m};
  m.shifted.set_time(t);
  int iterations = 0;
  return DcFeasibility(m.context, m.shifted, m.x, &m.flow, &iterations);
}

SteadySolver::DcNetwork SteadySolver::Dc(double t) {
  Impl& m = *impl_;
  const Impl::Releasing releasing{m};
  m.shifted.set_time(t);
  int iterations = 0;
  DcSolve(m.context, m.shifted, m.x, &m.flow, &iterations);
  const Network& net = m.context.network();
  DcNetwork dc;
  dc.flows = m.flow;
  dc.capacities = m.context.system().LineSlopes();
  dc.injections.assign(net.buses.size(), 0.0);
  for (size_t l = 0; l < net.lines.size(); ++l) {
    dc.injections[net.lines[l].from] += dc.flows[l];
    dc.injections[net.lines[l].to] -= dc.flows[l];
  }
  return dc;
}

LoadingMargin SteadySolver::Margin() {
  Context& context = impl_->context;
  // The loads: electrical devices whose power setpoint (role) is < 0.
  std::vector<std::pair<double*, double>> loads;
  for (assembly::NodeBlock& b : context.system().nodes()) {
    const long p = b.role_param[size_t(Role::kPowerSetpoint)];
    if (b.layer != "electrical" || p < 0) continue;
    for (size_t k = 0; k < b.count; ++k) {
      if (b.params[k * b.np + size_t(p)] >= 0) continue;
      double& v = b.params.mut()[k * b.np + size_t(p)];  // the context's own from now on
      loads.emplace_back(&v, v);
    }
  }
  if (loads.empty())
    throw Error(context.scenario().path + ": no load (no device with a power setpoint < 0) to scale");
  auto scale = [&](double s) {
    for (const auto& [v, p0] : loads) *v = s * p0;
  };
  std::vector<double> at0, at1;
  try {
    scale(0.0);
    at0 = Dc().flows;
    scale(1.0);
    at1 = Dc().flows;
  } catch (...) {
    scale(1.0);
    throw;
  }
  // The DC flows are affine in the scale s (ω_sync is): ξ(s) = ξ0 + s (ξ1 − ξ0); the
  // margin is the smallest s > 0 with |ξ_l(s)| = a_l on some line.
  const std::vector<double> a = context.system().LineSlopes();
  LoadingMargin out;
  out.scale = HUGE_VAL;
  for (size_t l = 0; l < a.size(); ++l) {
    const double d = at1[l] - at0[l];
    if (d == 0 || !(a[l] > 0)) continue;
    for (double target : {a[l], -a[l]}) {
      const double s = (target - at0[l]) / d;
      if (s > 0 && s < out.scale) out.scale = s, out.binding_line = long(l);
    }
  }
  return out;
}

SteadyState SteadySolver::Solve(double t) {
  Impl& m = *impl_;
  const Impl::Releasing releasing{m};
  Context& context = m.context;
  assembly::System& sys = context.system();
  const Network& net = context.network();
  const Topology& topo = context.topology();
  ShiftedSystem& shifted = m.shifted;
  shifted.set_time(t);
  const size_t n = sys.size();
  std::vector<double>& x = m.x;
  const std::vector<double>& flow = m.flow;
  SteadyState out;
  out.feasibility = DcFeasibility(context, shifted, x, &m.flow, &out.newton_iterations);
  const std::vector<double> a = sys.LineSlopes();

  // 3. On a tree, the angles in closed form: θ_i − θ_j = arcsin(ξ_ij / a_ij).
  const auto& pot = sys.bus_potential();
  if (topo.radial) {
    for (size_t b : topo.bfs_order) {
      const long l = topo.parent_line[b];
      if (l < 0) continue;
      const Line& line = net.lines[l];
      const double d = std::asin(flow[l] / a[l]);  // θ_from − θ_to
      x[pot[b]] = line.to == b ? x[pot[line.from]] - d : x[pot[line.to]] + d;
    }
  }
  out.newton_iterations += Newton(shifted, x, "steady state");

  // Results.
  std::vector<double> f(shifted.size());
  shifted.Residual(x.data(), f.data());
  out.residual_norm = NormInf(f);
  out.linear_solver = shifted.method();
  out.y.assign(x.begin(), x.begin() + long(n));
  out.yp = shifted.Derivatives(x.data());
  out.omega.assign(x.begin() + long(n), x.end());
  out.theta.resize(net.buses.size());
  for (size_t b = 0; b < net.buses.size(); ++b) out.theta[b] = x[pot[b]];
  out.p_e.resize(net.buses.size());
  sys.BusInjections(out.y.data(), out.p_e.data());
  return out;
}

SteadyState SolveSteadyState(Context& context, double t) { return SteadySolver(context).Solve(t); }

SteadyState SolveSteadyState(const Study& study, double t) {
  Context context(study);
  return SolveSteadyState(context, t);
}

}  // namespace kron
