// IDA (SUNDIALS) with kron's sparse LU (the tree elimination or KLU) on the study's fixed
// pattern, through kron's linear-solver adapter.
#include "kron/engine/simulation.h"

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <string_view>

#include "../assembly/param_check.h"
#include "../assembly/sparse_pattern.h"
#include "../assembly/supervisors.h"
#include "../assembly/system.h"
#include "../io/expression.h"
#include "../io/number.h"
#include "consistent_start.h"
#include "fast_vector_ops.h"
#include "kron/engine/error.h"
#include "linear_solver.h"
#include "recording.h"
#include "reference_angles.h"
#include "scoped_timer.h"
#include "tree_ordering.h"

namespace kron {
namespace {

using io::Num;

struct Integration {
  assembly::System* sys;
  const assembly::SparsePattern& pattern;  // the study's
  std::string last_ida_message = {};
  std::string failure = {};  // why a residual, Jacobian or Newton step stopped the run
  double rtol = 0.0, atol = 0.0;
  std::vector<int32_t> angle_ref = {};  // per variable: its island's reference angle, or −1
  double residual_s = 0.0, jacobian_s = 0.0;  // in the callbacks below
  solver::LuTimes lu_times = {};              // in the linear solver's
  // IDACalcIC runs (the flat start): its Newton keeps the first residual in IDA's saved
  // one and reads it back to try again, so that vector is declared unread only after.
  bool calc_ic = false;
  // The last residual's arguments: its Newton step, solved next, is checked finite.
  double residual_t = 0.0;
  const double* residual_y = nullptr;
  const double* residual_yp = nullptr;
};

// The reference angle of each angle variable: its island's (as in the steady state).
// Recomputed when a line event changes the islands.
std::vector<int32_t> AngleReferences(const Context& context) {
  const assembly::System& sys = context.system();
  const Topology& topo = context.topology();
  const std::vector<long> ref_of_island = solver::IslandReferenceAngles(context);
  std::vector<int32_t> out(sys.size(), -1);
  for (size_t v = 0; v < sys.size(); ++v)
    if (sys.angle()[v]) out[v] = int32_t(ref_of_island[topo.island[sys.bus_of_variable()[v]]]);
  return out;
}

// IDA's error weights w_i = 1 / (rtol |y_i| + atol), but for an angle with |θ_i − θ_ref|,
// its island's reference angle taken out. Angles are defined up to a rotation common to
// the island, which under droop grows as ω_sync t: weighing |θ_i| would loosen the control
// of every angle as the frame drifts (measured: a load step at t = 900 s on a 10⁴-bus
// feeder at ω_sync = −0.5 rad/s came out with frequency errors of 3e-3 rad/s against the
// same step at t = 1 s, for rtol = 1e-6). With the reference out, the weights do not
// depend on the frame.
// Component i of v, an angle taken relative to its island's reference.
double Relative(const Integration& c, const double* v, size_t i) {
  const long r = c.angle_ref[i];
  return r < 0 ? v[i] : v[i] - v[r];
}

// The weight of a value r relative to its reference.
double WeightOf(double rtol, double atol, double r) { return 1.0 / (rtol * std::abs(r) + atol); }

double Weight(const Integration& c, const double* y, size_t i) {
  return WeightOf(c.rtol, c.atol, Relative(c, y, i));
}

// Weight's over the entries [i0, i1) of a chunk, in two loops: the relative values (a
// gather where an angle has a reference), then the division, which vectorizes (one per
// entry and step: 3 % of a 10⁶-bus run when it did not), over the chunk just written.
// Compiled twice, as the vector operations are, for four lanes where AVX2 is (IEEE
// division, the same to the bit at every width).
__attribute__((target_clones("avx2", "default"))) void ErrorWeightsOver(
    const void* data, const double* v, sunindextype i0, sunindextype i1, double* w) {
  const auto* c = static_cast<const Integration*>(data);
  const double rtol = c->rtol, atol = c->atol;
  for (sunindextype i = i0; i < i1; ++i) w[i] = Relative(*c, v, size_t(i));
  for (sunindextype i = i0; i < i1; ++i) w[i] = WeightOf(rtol, atol, w[i]);
}

// Waiting with IDA's vector operations: IDA asks for the weighted norm of y next, which
// then reads y once for both.
int ErrorWeights(N_Vector y, N_Vector ewt, void* data) {
  solver::EnqueueKernel(y, ewt, &ErrorWeightsOver, data);
  return 0;
}

// The first step after a (re)start: IDA's rule, h = min(0.001 (tout − t), 0.5 / ‖ẏ‖) in
// the weighted RMS norm of the differential variables, with each angle's rate taken
// relative to its island's reference, as in the weights above. A rotation of the whole
// island (ω_sync under droop) moves no weighted angle, so it must not shrink the first
// step: with |θ̇_i| IDA started the synchronized IEEE 37 droop study with h = 3.9e-7 s,
// and the 10⁵-bus benchmark took 10 more steps (190 against 180) to grow out of it.
double FirstStep(const Integration& c, const std::vector<uint8_t>& differential, const double* y,
                 const double* yp, double tdist) {
  const size_t n = c.angle_ref.size();
  double sum = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!differential[i]) continue;
    const double rate = Relative(c, yp, i) * Weight(c, y, i);
    sum += rate * rate;
  }
  const double norm = n > 0 ? std::sqrt(sum / double(n)) : 0.0;
  const double h = 0.001 * tdist;
  return norm * h > 0.5 ? 0.5 / norm : h;
}

// The index of the first value of v[0, n) that is NaN or infinite, or n. One pass that
// vectorizes (x − x is NaN exactly for those), then a search only when there is one.
size_t FirstNonFinite(const double* v, size_t n) {
  double acc = 0;
  for (size_t i = 0; i < n; ++i) acc += v[i] - v[i];
  if (acc == 0) return n;
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return i;
  return n;
}

// A plugin's error code stops the run (a negative return is fatal for IDA) with the model
// named. A NaN or infinite row is found in the Newton step solved from it (the linear
// solver's check, NewtonStepNotFinite): IDA would take a NaN for a converged iterate and
// step on with it.
int ResidualFn(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* data) {
  auto* c = static_cast<Integration*>(data);
  // The values asked for before the clock starts: IDA's waiting operations (the
  // predictor's) run first.
  const double* const yv = N_VGetArrayPointer(y);
  const double* const ypv = N_VGetArrayPointer(yp);
  double* const res = N_VGetArrayPointer(r);
  const solver::ScopedTimer timer(&c->residual_s);
  const int rc = c->sys->Residual(t, yv, ypv, res);
  if (rc < 0) c->failure = c->sys->failure();
  c->residual_t = t, c->residual_y = yv, c->residual_yp = ypv;
  return rc;  // > 0: recoverable, IDA retries with a smaller step
}

// A Newton step that is not finite (the linear solver's check): the residual it was
// solved from, evaluated again, names the row that is not finite; where every row is,
// the Newton matrix is singular.
void NewtonStepNotFinite(Integration& c, const double* step) {
  const size_t n = c.sys->size();
  std::vector<double> f(n);
  const std::string at = " at t = " + Num(c.residual_t) + " s";
  if (c.sys->Residual(c.residual_t, c.residual_y, c.residual_yp, f.data()) == 0) {
    if (const size_t k = FirstNonFinite(f.data(), n); k < n) {
      c.failure = "the residual is " + Num(f[k]) + " in the row of " + c.sys->VariableName(k) + at;
      return;
    }
  }
  const size_t k = FirstNonFinite(step, n);
  c.failure = "the Newton step is " + Num(step[k < n ? k : 0]) + " in the row of " +
              c.sys->VariableName(k < n ? k : 0) + at + ": the Newton matrix is singular";
}

// J = dF/dy + cj dF/dy', from the contributions through the fixed slot map. IDA's saved
// residual `r`, which this does not read, is not written any more (a pass over the
// unknowns a Newton iteration), but while IDACalcIC, which reads it, runs.
int JacobianFn(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector r, SUNMatrix J,
               void* data, N_Vector, N_Vector, N_Vector) {
  auto* c = static_cast<Integration*>(data);
  if (!c->calc_ic) solver::DiscardWrites(r);
  const double* const yv = N_VGetArrayPointer(y);  // IDA's waiting operations run first
  const double* const ypv = N_VGetArrayPointer(yp);
  const solver::ScopedTimer timer(&c->jacobian_s);
  const auto& p = c->pattern;
  double* v = solver::NewtonMatrixValues(J);
  std::fill(v, v + p.nnz(), 0.0);
  std::string bad;  // what the first contribution that is not finite is
  auto add = [&](size_t q0, size_t n, const double* dy, const double* dyp) {
    for (const double* d : {dy, dyp}) {
      const size_t i = d && bad.empty() ? FirstNonFinite(d, n) : n;
      if (i == n) continue;
      const long row = c->sys->contrib_row()[q0 + i], col = c->sys->contrib_col()[q0 + i];
      bad = "the Jacobian (d/d" + std::string(d == dy ? "y" : "y'") + ") is " + Num(d[i]) +
            " in the row of " + c->sys->VariableName(size_t(row)) + ", column of " +
            c->sys->VariableName(size_t(col)) + ", at t = " + Num(t) + " s";
    }
    const int32_t* slot = p.slot.data() + q0;
    if (dyp) {
      for (size_t i = 0; i < n; ++i)
        if (slot[i] >= 0) v[slot[i]] += dy[i] + cj * dyp[i];
    } else {
      for (size_t i = 0; i < n; ++i)
        if (slot[i] >= 0) v[slot[i]] += dy[i];
    }
  };
  if (int rc = c->sys->Jacobian(t, yv, ypv, add)) {
    if (rc < 0) c->failure = c->sys->failure();
    return rc;
  }
  if (bad.empty()) return 0;
  c->failure = bad;
  return -1;
}

void ErrorHandler(int, const char*, const char*, char* msg, void* data) {
  static_cast<Integration*>(data)->last_ida_message = msg;
}

// Owns the SUNDIALS objects.
struct Ida {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, yp = nullptr;
  N_Vector ele = nullptr, ewt = nullptr;       // a step's local errors and weights (steps.csv)
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  ~Ida() { Release(); }
  void Release() {
    if (mem) IDAFree(&mem);
    if (ls) SUNLinSolFree(ls), ls = nullptr;
    if (A) SUNMatDestroy(A), A = nullptr;
    for (N_Vector* v : {&y, &yp, &ele, &ewt})
      if (*v) N_VDestroy(*v), *v = nullptr;
    if (ctx) SUNContext_Free(&ctx);
  }
};

// After the IDA call that returned `flag`: its vector operations carried out (the values
// are read by pointer next), and a failure thrown with IDA's message.
void Check(int flag, const char* what, const Integration& c) {
  solver::FlushVectorOps();
  if (flag < 0)
    throw Error(std::string("IDA ") + what + " failed (flag " + std::to_string(flag) +
                "): " + c.last_ida_message);
}

// Calls f on every observer; what an observer throws stops the run as an Error.
template <class F>
void Notify(const std::vector<Observer*>& observers, double t, F&& f) {
  for (Observer* o : observers) {
    try {
      f(*o);
    } catch (const std::exception& e) {
      throw Error("an observer stopped the run at t = " + Num(t) + " s: " + e.what());
    }
  }
}

long PeakRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// An event resolved against the study: the buses, line or link it acts on.
struct Event {
  double t;
  const EventSpec* spec;
  // kParam, kUnplug, kReplug: shared by the events of one selector (a load step every
  // 15 s on a 10⁵-bus feeder held 7·10⁴ indices per event), 32-bit (as IdIndex numbers them).
  std::shared_ptr<const std::vector<uint32_t>> buses;
  size_t target = 0;          // kTrip/kReclose: the line; kLinkDown/kLinkUp: the link
  size_t block = 0;           // kLinkDown/kLinkUp: its edge block
};

// Resolves every event in time order, and walks through them once so that an event that
// changes nothing (unplugging a unit twice, tripping an open line) is refused before the
// run, with the line of the event in the scenario.
std::vector<Event> ResolveEvents(const Context& context) {
  using Kind = EventSpec::Kind;
  const Scenario& sc = context.scenario();
  const Network& net = context.network();
  const assembly::System& sys = context.system();
  std::vector<Event> events;
  std::map<std::pair<int, std::string>, std::shared_ptr<const std::vector<uint32_t>>> selected;
  for (const EventSpec& e : context.events()) {
    if (!(e.t >= 0 && e.t <= sc.solver.t_end))
      throw Error(e.where + ": event time " + Num(e.t) + " is outside [0, t_end = " +
                  Num(sc.solver.t_end) + "]");
    Event ev{e.t, &e, {}, 0, 0};
    if (e.kind == Kind::kParam || e.kind == Kind::kUnplug || e.kind == Kind::kReplug) {
      std::string key = e.select.text + "|" + std::to_string(e.select.count);
      for (const std::string& id : e.select.ids) key += "|" + id;
      auto& buses = selected[{int(e.select.kind), key}];
      if (!buses) {
        const std::vector<size_t> chosen = SelectBuses(net, e.select, e.where);
        buses = std::make_shared<const std::vector<uint32_t>>(chosen.begin(), chosen.end());
      }
      ev.buses = buses;
    }
    if (e.kind == Kind::kParam) {
      for (size_t b : *ev.buses) {
        if (!context.HasNode(b, e.layer))
          throw Error(e.where + ": bus " + net.buses[b].id + " has no node on layer '" + e.layer +
                      "'");
        bool found = false;
        for (const auto& [bi, k] : context.Devices(b, e.layer)) {
          const assembly::NodeBlock& blk = sys.nodes()[bi];
          const long p = assembly::ParamIndex(*blk.model, e.param);
          if (p < 0 || (!e.model.empty() && e.model != blk.model->id)) continue;
          found = true;
          if (sys.schedule().Replaced({bi, k * blk.np + size_t(p), false}))
            throw Error(e.where + ": " + e.param + " of " + blk.model->id + " at bus " +
                        net.buses[b].id +
                        " follows a [[profile]] with mode = \"set\", which would undo the "
                        "event; scale it with mode = \"scale\" instead");
        }
        if (!found)
          throw Error(e.where + ": the node at bus " + net.buses[b].id + " (" +
                      context.NodeModel(b, e.layer) + ") has no parameter '" + e.param + "'" +
                      (e.model.empty() ? "" : " in a device of model " + e.model));
      }
    } else if (e.kind == Kind::kTrip || e.kind == Kind::kReclose) {
      const size_t a = net.BusIndex(e.ends[0], e.where), b = net.BusIndex(e.ends[1], e.where);
      bool found = false;
      for (size_t l = 0; l < net.lines.size() && !found; ++l)
        if ((net.lines[l].from == a && net.lines[l].to == b) ||
            (net.lines[l].from == b && net.lines[l].to == a))
          ev.target = l, found = true;
      if (!found)
        throw Error(e.where + ": the network has no line between buses " + e.ends[0] + " and " +
                    e.ends[1]);
    } else if (e.kind == Kind::kLinkDown || e.kind == Kind::kLinkUp) {
      const size_t a = net.BusIndex(e.ends[0], e.where), b = net.BusIndex(e.ends[1], e.where);
      if (!sys.FindEdge(e.layer, a, b, &ev.block, &ev.target)) {
        std::string at;  // the links the layer has at the first bus, as a hint
        for (const assembly::EdgeBlock& eb : sys.edges())
          for (size_t k = 0; eb.layer == e.layer && k < eb.count; ++k)
            if (eb.from_bus[k] == a || eb.to_bus[k] == a)
              at += (at.empty() ? "" : ", ") + net.buses[eb.from_bus[k]].id + "–" +
                    net.buses[eb.to_bus[k]].id;
        throw Error(e.where + ": layer '" + e.layer + "' has no link between buses " + e.ends[0] +
                    " and " + e.ends[1] + " (its links at " + e.ends[0] + ": " +
                    (at.empty() ? "none" : at) + ")");
      }
    }
    events.push_back(std::move(ev));
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.t < b.t; });
  // The switching states the events go through, from the context's own.
  std::vector<uint8_t> unit(net.buses.size()), line(net.lines.size());
  for (size_t b = 0; b < unit.size(); ++b) unit[b] = sys.BusInService(b);
  for (size_t l = 0; l < line.size(); ++l) line[l] = sys.LineInService(l);
  std::map<std::pair<size_t, size_t>, uint8_t> link;
  for (const Event& ev : events) {
    const EventSpec& e = *ev.spec;
    const bool on = e.kind == Kind::kReplug || e.kind == Kind::kReclose || e.kind == Kind::kLinkUp;
    auto refuse = [&](const std::string& what) {
      throw Error(e.where + ": " + e.action + " at t = " + Num(e.t) + " s: " + what);
    };
    switch (e.kind) {
      case Kind::kParam:
        break;
      case Kind::kUnplug:
      case Kind::kReplug:
        for (size_t b : *ev.buses) {
          if (unit[b] == on)
            refuse("the unit at bus " + net.buses[b].id + " is already " +
                   (on ? "in service" : "unplugged"));
          unit[b] = on;
        }
        break;
      case Kind::kTrip:
      case Kind::kReclose:
        if (line[ev.target] == on)
          refuse("line " + net.LineName(ev.target) + " is already " + (on ? "closed" : "open"));
        line[ev.target] = on;
        break;
      case Kind::kLinkDown:
      case Kind::kLinkUp: {
        uint8_t& state =
            link.try_emplace({ev.block, ev.target}, sys.edges()[ev.block].in_service[ev.target])
                .first->second;
        if (state == on)
          refuse("the link " + e.ends[0] + "–" + e.ends[1] + " is already " + (on ? "up" : "down"));
        state = on;
        break;
      }
    }
  }
  return events;
}

// A replugged unit synchronized to its bus: the frequency state it publishes as `omega`
// (a machine's ω; not a droop inverter's θ', which is no state) starts at the network's
// frequency there, the rate of the bus angle while it was a junction. Its angle is the
// bus's already (system.h: out of service, the bus is a junction).
void SyncFrequency(Context& context, size_t bus, double* y, const double* yp) {
  const assembly::System& sys = context.system();
  const double omega = yp[sys.bus_potential()[bus]];
  for (const auto& [bi, k] : context.Devices(bus, "electrical")) {
    const assembly::NodeBlock& b = sys.nodes()[bi];
    for (uint32_t o = 0; o < b.layout.n_outputs; ++o) {
      const kron_output_spec& out = b.layout.outputs[o];
      if (std::string_view(out.name) != "omega" || out.derivative != 0 || out.gain != 1.0 ||
          out.gain_param >= 0)
        continue;
      const size_t g = b.var0 + k * b.nv + size_t(out.var);
      if (sys.differential()[g] && g != size_t(sys.bus_potential()[bus])) y[g] = omega;
    }
  }
}

// A soft start over `ramp` seconds from t: the power setpoints (kron.roles/1) of the
// units' electrical devices and the inputs they take from nodes on other layers (their
// controllers' u) go linearly to their values, the inputs from 0, the setpoints from 0
// or, synchronized, from D_i ω_net: the droop line through zero power at the frequency
// ω_net its bus had (D_i θ' = P* − P_e + u with P_e = u = 0 at the replug), so that the
// unit starts at the network's frequency (below nominal, P* starts below 0: an offset of
// the droop line, not power drawn).
void SoftStart(Context& context, const std::vector<uint32_t>& buses, double t, double ramp,
               bool sync, const double* yp) {
  assembly::System& sys = context.system();
  struct Ramp {
    assembly::Schedule::Target target;
    double from;
  };
  std::vector<Ramp> ramps;
  for (size_t bus : buses) {
    const double omega = yp[sys.bus_potential()[bus]];
    for (const auto& [bi, k] : context.Devices(bus, "electrical")) {
      const assembly::NodeBlock& b = sys.nodes()[bi];
      if (const long p = b.role_param[size_t(Role::kPowerSetpoint)]; p >= 0) {
        // The values the schedule gives the parameters at t (profiles included): the
        // events pause it, so the parameters hold their bases now.
        const long d = b.role_param[size_t(Role::kDroop)];
        const assembly::Schedule::Target setpoint{bi, k * b.np + size_t(p), false};
        const double p_star = sys.schedule().ValueAt(sys.nodes(), setpoint, t);
        const double droop =
            d >= 0 ? sys.schedule().ValueAt(sys.nodes(), {bi, k * b.np + size_t(d), false}, t)
                   : 0.0;
        // A zero setpoint has nothing to scale: it starts from 0, unsynchronized.
        const double from = d >= 0 && sync && p_star != 0 ? droop * omega / p_star : 0.0;
        ramps.push_back({setpoint, from});
      }
      for (size_t j = 0; j < b.ni; ++j) {
        const long src = b.input_src[k * b.ni + j];
        if (src >= 0 && sys.nodes()[size_t(sys.block_of_variable()[size_t(src)])].layer !=
                            "electrical")
          ramps.push_back({{bi, k * b.ni + j, true}, 0.0});
      }
    }
  }
  // One series, a column per target: from its start to 1.
  auto series = std::make_shared<assembly::TimeSeries>();
  series->t = {t, t + ramp};
  series->lines = {0, 0};
  series->values.resize(2 * ramps.size());
  for (size_t r = 0; r < ramps.size(); ++r) {
    series->columns.push_back("ramp");
    series->values[r] = ramps[r].from;
    series->values[ramps.size() + r] = 1.0;
  }
  for (size_t r = 0; r < ramps.size(); ++r)
    sys.schedule().Drive(sys.nodes(), ramps[r].target, series, r, true, true);
}

}  // namespace

// Whether glibc's allocator took the settings below: not where another allocator stands
// in for it (a sanitizer's, or one preloaded), whose heap glibc's calls must not walk.
std::atomic<bool> glibc_heap_kept{false};

// glibc's heap for a run's blocks up to 32 MB (its largest mmap threshold), fixed, and
// kept: a block freed by one phase of a run (the steady state's values after each solve,
// IDA's vectors while the check after an event runs) is reused by the next from pages
// already touched, not returned and faulted afresh. On this machine a fresh page costs
// about a millisecond per megabyte: the 10⁶-bus primary run zeroed 1.26 GB of huge pages
// for a 0.68 GB peak. Kept, it zeroes 0.88 GB and runs 10 % faster, for 17 MB more at the
// peak (docs/performance.md). The threshold is fixed, since glibc's own raises itself at
// every large block freed, and then later events' blocks came from the heap's top past
// live ones: a 10⁵-bus run with a load step every 15 s grew its peak by 16 % from 60 s to
// 600 s simulated; fixed, 0.2 % (tools/bench/long_run.py). Process-wide, set once, before
// the first run.
void KeepHeapForRuns() {
#ifdef __GLIBC__
  static std::once_flag once;
  std::call_once(once, [] {
    const bool mmap = mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1;
    const bool trim = mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1;
    glibc_heap_kept.store(mmap && trim, std::memory_order_release);
  });
#endif
}

// The pages of the heap's free blocks back to the system, once a (re)start's first step
// has allocated what the integration holds: what the phases before it freed and the
// integration did not take again (17 MB at the peak of the 10⁶-bus primary run, 699 MB
// without it, 684 MB with it). The next phases reuse what the integration frees.
void ReleaseFreedHeap() {
#ifdef __GLIBC__
  if (glibc_heap_kept.load(std::memory_order_acquire)) malloc_trim(0);
#endif
}

SimulationResult Simulate(const Study& study, Context& context,
                          const std::vector<Observer*>& observers) {
  KeepHeapForRuns();
  if (&context.study() != &study)
    throw Error("Simulate: the context was made for another study (" + context.scenario().path +
                ", not " + study.scenario().path + ")");
  const Scenario& sc = study.scenario();
  const Network& net = study.network();
  assembly::System& sys = context.system();
  const size_t n = sys.size();
  const auto start = std::chrono::steady_clock::now();
  const std::vector<size_t> log_mark = study.plugin_log().Counts();
  auto elapsed = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  SimulationResult res;
  res.layers = context.Layers(true);
  // IDA's vector operations on [solver] threads threads for this run, on one after it.
  struct VectorThreads {
    explicit VectorThreads(int threads) { solver::SetVectorOpsThreads(threads); }
    ~VectorThreads() { solver::SetVectorOpsThreads(1); }
  } vector_threads(sc.solver.threads);

  // The supervisors' first step on this context's parameters (a changed cost changes
  // what they set); on the study's own parameters it sets what they already hold.
  context.StartSupervisors();
  // The parameters that follow time take their values of t = 0, and the links their
  // channels once the start is known (below), until the run returns.
  struct TimedParts {
    assembly::System& sys;
    ~TimedParts() {
      sys.schedule().Stop(sys.nodes());
      sys.channels().Stop();
    }
  } timed_parts{sys};
  sys.schedule().Start(sys.nodes(), 0.0);
  // Refuse an infeasible start (Theorem 3.2) before writing anything; start from the
  // synchronized state, or from θ = 0 (made consistent below).
  std::vector<double> y0 = sys.nominal_state(), yp0(n, 0.0);
  // The integrator's LU, planned once per run. In AMD's order (the static-pivot
  // elimination, unless KLU is asked for) it is planned first, its plan ending with the
  // steady state's border where that fits, and the steady state factors with it
  // (steady_state.cc) instead of holding its own; else after the steady state, whose
  // memory is then free (a tree's plan and the steady state's are small). The steady
  // state overwrites its factors: the integrator factors anew after each check (IDA's
  // first step, the consistent start).
  solver::Elimination elimination = solver::EliminationOrder(study);
  std::unique_ptr<solver::SparseLu> lu;
  auto plan = [&] {
    lu = std::make_unique<solver::SparseLu>(study.pattern(), elimination,
                                            sc.solver.linear_solver);
    elimination = {};  // the plan holds its own order
  };
  if (elimination.order.empty() && sc.solver.linear_solver != "klu") {
    const solver::ScopedTimer timer(&res.stats.setup_s);
    const std::vector<long> border = SteadySolver::Border(context);
    if (border.size() <= solver::StaticPivotLu::kMaxBorder) {  // else the steady state's own
      elimination.border_unknowns.assign(border.begin(), border.end());
      elimination.border = border.size();
    }
    plan();
  }
  auto steady_solver = std::make_unique<SteadySolver>(context, lu.get());
  if (sc.solver.init == "steady") {
    const solver::ScopedTimer timer(&res.stats.steady_s);
    SteadyState steady;
    try {
      steady = steady_solver->Solve(0.0);
    } catch (const NonUniqueSteadyState& e) {
      throw Error(std::string(e.what()) + "; start from θ = 0 with init = \"flat\" instead");
    }
    res.feasibility = steady.feasibility;
    res.omega_sync = steady.omega;
    y0 = std::move(steady.y);
    yp0 = std::move(steady.yp);
  } else {
    // A family of equilibria has no single Γ: integrate without the test.
    const solver::ScopedTimer timer(&res.stats.steady_s);
    try {
      res.feasibility = steady_solver->Check(0.0);
    } catch (const NonUniqueSteadyState& e) {
      res.feasibility.gamma = std::nan("");
      res.feasibility.undefined = e.what();
    }
  }
  // Initial values for the flat start, per bus.
  for (const InitialSpec& in : sc.initial) {
    const io::Expression value(in.value.expression, in.value.where);
    for (size_t b : SelectBuses(net, in.select, in.where)) {
      const size_t g = context.VariableIndex(b, in.var, in.layer, in.where);
      y0[g] = value.Evaluate(
          [&](const std::string& name, double* v) { return FindAttribute(net.buses[b], name, v); });
    }
  }
  const double setup_start = elapsed();

  std::vector<Event> events = ResolveEvents(context);
  const std::vector<size_t> rec = solver::RecordedBuses(study);
  const solver::Recording recording(context, rec);
  RecordLayout layout;
  layout.buses = rec;
  layout.columns = recording.columns();
  res.recorded_buses = rec;

  // SUNDIALS objects.
  Integration c{.sys = &sys,
                .pattern = study.pattern(),
                .rtol = sc.solver.rtol,
                .atol = sc.solver.atol,
                .angle_ref = AngleReferences(context)};
  Ida ida;
  if (SUNContext_Create(nullptr, &ida.ctx) != 0) throw Error("SUNContext_Create failed");
  ida.y = N_VNew_Serial(long(n), ida.ctx);
  ida.yp = N_VNew_Serial(long(n), ida.ctx);
  double* y = N_VGetArrayPointer(ida.y);
  double* yp = N_VGetArrayPointer(ida.yp);
  std::copy(y0.begin(), y0.end(), y);
  std::copy(yp0.begin(), yp0.end(), yp);
  std::vector<double>().swap(y0), std::vector<double>().swap(yp0);  // IDA's y, y′ from here
  // IDA's id vector: 1 for differential variables (which change when units switch).
  // IDASetId keeps a copy of its own: ours is made for the call (8 bytes per unknown not
  // held), while IDA holds fewer vectors than in its steps.
  auto set_id = [&] {
    const N_Vector id = N_VClone(ida.y);
    if (!id) throw Error("could not allocate IDA's id vector");
    double* d = N_VGetArrayPointer(id);
    for (size_t k = 0; k < n; ++k) d[k] = sys.differential()[k] ? 1.0 : 0.0;
    const int rc = IDASetId(ida.mem, id);
    N_VDestroy(id);
    ReleaseFreedHeap();  // its pages, which nothing takes again before the first step's trim
    Check(rc, "id", c);
  };
  // IDA clones its work vectors from y, ops included; y and y′ receive IDA's
  // interpolations (IDASolve's y′, IDAGetDky's rows), linear combinations that without
  // the kernels fall back to a scale and linear sums in Debian's unoptimized serial vector.
  for (N_Vector v : {ida.y, ida.yp}) solver::UseFastVectorOps(v);
  ida.A = solver::MakeNewtonMatrix(size_t(c.pattern.nnz()), ida.ctx);
  if (!lu) plan();
  ida.ls = solver::MakeLinearSolver(lu.get(), &c.lu_times, ida.ctx,
                                    [&c](const double* step) { NewtonStepNotFinite(c, step); });
  if (!ida.A || !ida.ls) throw Error("could not create the linear solver");
  // A delayed link's value at t must come from accepted steps: steps no longer than the
  // shortest continuous delay (channel.h).
  const double max_step = std::min(sc.solver.max_step > 0 ? sc.solver.max_step : HUGE_VAL,
                                   sys.channels().MaxStep());
  // IDA from y, y′ at t0 with the run's options: at the start, and after an event whose
  // steady-state check ran with IDA's memory freed (below).
  auto start_ida = [&](double t0) {
    ida.mem = IDACreate(ida.ctx);
    if (!ida.mem) throw Error("IDACreate failed");
    IDASetErrHandlerFn(ida.mem, &ErrorHandler, &c);
    Check(IDAInit(ida.mem, &ResidualFn, t0, ida.y, ida.yp), "init", c);
    Check(IDASetUserData(ida.mem, &c), "user data", c);
    Check(IDAWFtolerances(ida.mem, &ErrorWeights), "tolerances", c);
    set_id();
    // Index 1: the algebraic variables follow the differential ones; keeping them out of
    // the local error test lets the step size follow the dynamics.
    Check(IDASetSuppressAlg(ida.mem, SUNTRUE), "suppress algebraic", c);
    Check(IDASetMaxNumSteps(ida.mem, 1000000), "max steps", c);
    if (max_step < HUGE_VAL) Check(IDASetMaxStep(ida.mem, max_step), "max step", c);
    Check(IDASetLinearSolver(ida.mem, ida.ls, ida.A), "linear solver", c);
    Check(IDASetJacFn(ida.mem, &JacobianFn), "Jacobian", c);
  };
  start_ida(0.0);

  res.stats.setup_s += elapsed() - setup_start;
  const double t_end = sc.solver.t_end;
  auto consistent_ic = [&](double t) {
    c.calc_ic = true;
    const int flag = IDACalcIC(ida.mem, IDA_YA_YDP_INIT, t + std::min(1e-3, 1e-4 * t_end));
    c.calc_ic = false;
    Check(flag, "consistent initialization", c);
    Check(IDAGetConsistentIC(ida.mem, ida.y, ida.yp), "consistent initialization", c);
  };
  if (sc.solver.init == "flat") {
    try {
      consistent_ic(0.0);
    } catch (const Error& e) {
      throw Error(sc.path + ": the flat start (θ = 0) could not be made consistent: " +
                  std::string(e.what()) +
                  "; start from the synchronized state with init = \"steady\"");
    }
  }
  // The start is known to be feasible and consistent: the observers start. One that
  // cannot (a results folder that cannot be written) refuses the run, and those started
  // before it finish with the reason.
  for (size_t k = 0; k < observers.size(); ++k) {
    try {
      observers[k]->Start(study, layout);
    } catch (const std::exception& e) {
      res.error = e.what();
      for (size_t j = 0; j < k; ++j) {
        try {
          observers[j]->Finish(study, res);
        } catch (...) {
        }
      }
      throw;
    }
  }

  std::vector<double> row;
  auto record = [&](double t, const double* y_t, const double* yp_t) {
    if (rec.empty()) return;
    recording.Row(context, y_t, yp_t, &row);
    Notify(observers, t, [&](Observer& o) { o.Row(t, row); });
  };
  if (sc.record.steps) ida.ele = N_VClone(ida.y), ida.ewt = N_VClone(ida.y);
  // The last step, and with [record] steps the differential variable IDA's error test
  // weighs most.
  auto report_step = [&](double t) {
    if (observers.empty()) return;
    StepReport step;
    step.t = t;
    step.steps = res.stats.steps;
    step.y = y;
    IDAGetLastStep(ida.mem, &step.h);
    IDAGetLastOrder(ida.mem, &step.order);
    if (sc.record.steps) {
      IDAGetEstLocalErrors(ida.mem, ida.ele);
      IDAGetErrWeights(ida.mem, ida.ewt);
      const double* e = N_VGetArrayPointer(ida.ele);
      const double* w = N_VGetArrayPointer(ida.ewt);
      size_t at = 0;
      double worst = -1;
      for (size_t k = 0; k < n; ++k)
        if (sys.differential()[k] && std::abs(e[k] * w[k]) > worst)
          worst = std::abs(e[k] * w[k]), at = k;
      step.worst_error = worst;
      if (worst >= 0) step.worst_variable = sys.VariableName(at);
    }
    Notify(observers, t, [&](Observer& o) { o.Step(step); });
  };
  // IDAReInit zeroes IDA's counters: the segments before the last re-initialization are
  // carried here.
  SolverStats carried;
  auto stats = [&]() {
    res.stats.residual_s = c.residual_s, res.stats.jacobian_s = c.jacobian_s;
    res.stats.factor_s = c.lu_times.factor_s, res.stats.solve_s = c.lu_times.solve_s;
    if (!ida.mem) return;  // freed for a check after an event, with its counts carried
    long v = 0;
    IDAGetNumSteps(ida.mem, &v), res.stats.steps = carried.steps + v;
    IDAGetNumNonlinSolvIters(ida.mem, &v), res.stats.newton_iters = carried.newton_iters + v;
    IDAGetNumResEvals(ida.mem, &v), res.stats.residual_evals = carried.residual_evals + v;
    IDAGetNumJacEvals(ida.mem, &v), res.stats.jacobian_evals = carried.jacobian_evals + v;
    IDAGetNumErrTestFails(ida.mem, &v),
        res.stats.error_test_failures = carried.error_test_failures + v;
    IDAGetNumNonlinSolvConvFails(ida.mem, &v),
        res.stats.convergence_failures = carried.convergence_failures + v;
    res.stats.unknowns = long(n);
    res.stats.jacobian_nonzeros = c.pattern.nnz();
    res.stats.factor_nonzeros = lu->FactorNonzeros();
    res.stats.linear_solver = lu->method();
  };

  // The links' channels from the start (history, what each end has heard).
  sys.channels().Start(sys.edges(), 0.0, y, yp, sys.differential());

  // Integrate segment by segment between events, writing a row every interval.
  const double dt = sc.record.interval;
  long next_row = 0;
  double t = 0.0;
  size_t next_event = 0;
  const assembly::Supervisors& supervisors = study.supervisors();  // t = 0 ran above
  double next_supervisor = supervisors.Next(0.0);
  bool restart = true;  // the next step is the first after (re)initialization
  std::unique_ptr<solver::ConsistentStart> reinit;  // after events, built at the first
  // The algebraic variables (and the differential ones' rates) anew after a change at t,
  // by Newton on the residual: not IDACalcIC, whose test on the user's weights fails at
  // round-off under tight tolerances (atol 1e-14).
  auto reinitialize = [&](const std::string& applied) {
    if (!reinit)
      reinit = std::make_unique<solver::ConsistentStart>(sys, study.pattern(), *lu,
                                                         solver::NewtonMatrixValues(ida.A));
    try {
      reinit->Solve(t, y, yp);
    } catch (const Error& e) {
      throw Error("after the event at t = " + Num(t) + " s (" + applied + "): " + e.what());
    }
    if (ida.mem) {
      Check(IDAReInit(ida.mem, t, ida.y, ida.yp), "re-initialization", c);
      set_id();
    } else {
      start_ida(t);
    }
    sys.channels().Restart(t, y, yp);  // delayed links see the state after it
    restart = true;
  };
  try {
    record(0.0, y, yp), ++next_row;
    while (t < t_end) {
      // The next sample of a profile or a ramp: IDA steps onto it, so that no step
      // straddles a kink; where a series steps, the run re-initializes there.
      bool profile_steps = false;
      const double next_sample = sys.schedule().NextBreakpoint(t, &profile_steps);
      const double t_stop =
          std::min({next_event < events.size() ? events[next_event].t : t_end, next_supervisor,
                    next_sample, sys.channels().NextEvent(t), t_end});
      if (t_stop > t) {
        Check(IDASetStopTime(ida.mem, t_stop), "stop time", c);
        while (t < t_stop) {
          // One step at a time; tout, ahead of t, gives IDA the direction.
          const double tout = std::min(double(next_row) * dt, t_stop);
          const bool first_step = restart;
          if (restart)
            Check(IDASetInitStep(ida.mem, FirstStep(c, sys.differential(), y, yp, tout - t)),
                  "initial step", c);
          restart = false;
          double tret = t;
          const int flag = IDASolve(ida.mem, tout, &tret, ida.y, ida.yp, IDA_ONE_STEP);
          solver::FlushVectorOps();
          if (first_step) ReleaseFreedHeap();
          if (flag < 0) {
            double tcur = t, h = 0;
            IDAGetCurrentTime(ida.mem, &tcur);
            IDAGetLastStep(ida.mem, &h);
            N_Vector ycur = nullptr, ypcur = nullptr;
            std::vector<double> f(n);
            std::string worst;
            if (!c.failure.empty())
              throw Error("solver stopped at t = " + Num(tcur) + " s, step size h = " + Num(h) +
                          " s: " + c.failure);
            if (IDAGetCurrentY(ida.mem, &ycur) == 0 && IDAGetCurrentYp(ida.mem, &ypcur) == 0 &&
                sys.Residual(tcur, N_VGetArrayPointer(ycur), N_VGetArrayPointer(ypcur), f.data()) ==
                    0 &&
                n > 0) {
              size_t at = 0;
              for (size_t k = 1; k < n; ++k)
                if (std::abs(f[k]) > std::abs(f[at])) at = k;
              worst = "; worst residual " + Num(f[at]) + " in the row of " + sys.VariableName(at);
            }
            throw Error("solver failed at t = " + Num(tcur) + " s, step size h = " + Num(h) +
                        " s: " + c.last_ida_message + worst);
          }
          t = tret;
          sys.channels().Accept(t, y, yp);  // the delayed links' history
          // The rows this step crossed, from IDA's interpolating polynomial, into y and y′
          // (16 bytes per unknown not held for them), which then get the step's end back:
          // y(t) is the polynomial's first column, as IDASolve returned it.
          bool interpolated = false;  // y and y′ hold a row inside the step
          auto interpolate = [&](double t_at) {
            Check(IDAGetDky(ida.mem, t_at, 0, ida.y), "interpolation", c);
            Check(IDAGetDky(ida.mem, t_at, 1, ida.yp), "interpolation", c);
            interpolated = t_at < t;
          };
          for (double t_row = double(next_row) * dt; t >= t_row * (1 - 1e-12);
               t_row = double(++next_row) * dt) {
            if (rec.empty()) continue;
            if (t_row < t || interpolated) interpolate(std::min(t_row, t));
            record(t_row, N_VGetArrayPointer(ida.y), N_VGetArrayPointer(ida.yp));
          }
          if (interpolated) {
            interpolate(t);
            solver::FlushVectorOps();
          }
          res.t_reached = t;
          stats();
          report_step(t);
          for (const Observer* o : observers)
            if (o->Interrupted()) {
              res.interrupted = true;
              throw Error("interrupted at t = " + Num(t) + " s");
            }
        }
      }
      // Apply every event due now, check feasibility, and re-initialize.
      bool changed = false, topology_changed = false;
      std::string applied;  // what changed at t, for messages: "set P_star (s.toml:40)"
      sys.schedule().Arrive(t);  // from here on, the values after t
      if (profile_steps && t >= next_sample)
        changed = true, applied = "a step of a profile";
      // Events and supervisors change the parameters as set, not the profiles' values.
      const bool due =
          (next_event < events.size() && events[next_event].t <= t) || next_supervisor <= t;
      if (due) sys.schedule().Pause(sys.nodes());
      while (next_event < events.size() && events[next_event].t <= t) {
        const Event& ev = events[next_event++];
        const EventSpec& e = *ev.spec;
        using Kind = EventSpec::Kind;
        switch (e.kind) {
          case Kind::kParam:
            for (size_t b : *ev.buses)
              context.AdjustNodeParam(b, e.param, e.scale, e.value, e.layer, e.model);
            break;
          case Kind::kUnplug:
            for (size_t b : *ev.buses) sys.SetBusInService(b, false, y);
            break;
          case Kind::kReplug:
            for (size_t b : *ev.buses) {
              sys.SetBusInService(b, true, y);
              if (e.sync) SyncFrequency(context, b, y, yp);
            }
            if (e.ramp > 0) SoftStart(context, *ev.buses, t, e.ramp, e.sync, yp);
            break;
          case Kind::kTrip:
          case Kind::kReclose:
            context.SetLineInService(ev.target, e.kind == Kind::kReclose);
            topology_changed = true;
            break;
          case Kind::kLinkDown:
          case Kind::kLinkUp:
            sys.SetEdgeInService(ev.block, ev.target, e.kind == Kind::kLinkUp);
            break;
        }
        changed = true;
        applied += (applied.empty() ? "" : ", ") + e.action +
                   (e.kind == Kind::kParam ? " " + e.param : "") + " (" + e.where + ")";
        Notify(observers, t, [&](Observer& o) { o.Event({t, e.action, e.where}); });
      }
      // Then the supervisors' discrete steps due now (tertiary after the physical events).
      if (next_supervisor <= t) {
        if (supervisors.Run(context, t, y, yp)) {
          changed = true;
          applied += std::string(applied.empty() ? "" : ", ") + "a supervisor's step";
          Notify(observers, t, [&](Observer& o) { o.Event({t, "supervisor", ""}); });
        }
        next_supervisor = supervisors.Next(t);
      }
      if (due) sys.schedule().Resume(sys.nodes(), t);
      // The links' samples and arrivals due now (channel.h). Where they enter only the rows
      // of differential variables (a DAPI controller's ż), the solution stays continuous
      // and only its slope jumps: IDA goes on, stopped on the sample so that no step
      // straddles it, and its error test takes the kink (at 10⁴ buses a re-initialization
      // at every sample cost 7.6 times as much). Where they enter an algebraic row, the
      // algebraic variables jump: the run re-initializes as at an event.
      bool algebraic = false;
      if (sys.channels().Advance(sys.edges(), t, y, &algebraic) && t < t_end) {
        ++res.stats.channel_updates;
        if (algebraic && !changed) {
          stats();
          carried = res.stats;
          reinitialize("a sample of a communication layer");
        }
      }
      if (changed && t < t_end) {
        // IDA's history ends here: its memory goes while the steady state is checked and
        // the state made consistent, so that the two solvers' are never held at once
        // (the steady state holds only its plan in between, steady_state.cc).
        stats();
        carried = res.stats;
        IDAFree(&ida.mem);
        try {
          const solver::ScopedTimer timer(&res.stats.steady_s);
          // New islands need a new shifted system; the integrator keeps its pattern.
          if (topology_changed) {
            steady_solver = std::make_unique<SteadySolver>(context, lu.get());
            c.angle_ref = AngleReferences(context);
          }
          steady_solver->Check(t);
        } catch (const NonUniqueSteadyState&) {
          // no single Γ to test (see above)
        } catch (const Error& e) {
          throw Error("after the event at t = " + Num(t) + " s (" + applied + "): " + e.what());
        }
        for (const LayerSummary& l : context.Layers())
          if (l.components > 1)
            res.warnings.push_back(
                "after the event at t = " + Num(t) + " s: layer '" + l.name + "' is split into " +
                std::to_string(l.components) + " groups (containing buses " + l.component_buses[0] +
                " and " + l.component_buses[1] + "): p_i/D_i is equalized only within each group");
        reinitialize(applied);  // IDA anew, with its id (units switched on or off)
      }
    }
    res.ok = true;
  } catch (const Error& e) {
    res.ok = false;
    res.error = e.what();
  }

  stats();
  res.stats.wall_s = elapsed();
  // The integrator, its LU, the consistent start and the steady state go before the
  // results are built in their place, IDA's y and y′ last, once copied: they would
  // otherwise be the run's peak memory, at its end.
  if (ida.mem) IDAFree(&ida.mem);
  reinit.reset();
  steady_solver.reset();
  lu.reset();
  res.y.assign(y, y + n);
  res.yp.assign(yp, yp + n);
  ida.Release();
  res.theta.resize(net.buses.size());
  res.omega.resize(net.buses.size());
  for (size_t b = 0; b < net.buses.size(); ++b) {
    res.theta[b] = res.y[sys.bus_potential()[b]];
    res.omega[b] = res.yp[sys.bus_potential()[b]];
  }
  res.p_e.resize(net.buses.size());
  sys.BusInjections(res.y.data(), res.p_e.data());
  res.layers_final = context.Layers();
  // What the plugins logged: when the study was bound, and in this run (with other runs of
  // the study at the same time, in theirs too: the log is the study's).
  for (const std::string& w : study.bind_warnings()) res.warnings.push_back(w);
  for (std::string& w : study.plugin_log().Warnings(log_mark)) res.warnings.push_back(std::move(w));
  res.island = context.topology().island;
  res.n_islands = context.topology().n_islands;
  res.stats.peak_rss_kb = PeakRssKb();  // the process's, the results built
  // Every observer finishes; the first that throws is reported after the others.
  std::exception_ptr failed;
  for (Observer* o : observers) {
    try {
      o->Finish(study, res);
    } catch (...) {
      if (!failed) failed = std::current_exception();
    }
  }
  if (failed) std::rethrow_exception(failed);
  return res;
}

SimulationResult Simulate(const Study& study, const std::vector<Observer*>& observers) {
  Context context(study);
  return Simulate(study, context, observers);
}

}  // namespace kron
