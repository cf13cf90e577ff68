/// @file
/// The C++ SDK: write a model as an ordinary C++ struct, get the C ABI tables for free.
///
/// A node model is a struct with static members
///
///   kId, kVersion, kDoc                      strings
///   kParams   std::array<sdk::Param, P>      parameter schema (units, defaults, bounds, roles)
///   kVars     std::array<sdk::Var, V>        variables; row i belongs to variable i
///   kInputs   std::array<sdk::Input, I>      inputs wired to other nodes' outputs
///   kOutputs  std::array<sdk::Output, O>     published outputs
///   kLayer    const char*                    the layer of its port ("electrical")
///   kPort     std::array<sdk::PortQuantity, Q>
///   template <class T>
///   static void Residual(double t, const double* p, const T* y, const T* yp, const T* in,
///                        T* r);
///
/// (the residual may leave out t: Residual(p, y, yp, in, r)), each declared by name, with
/// an index enum for every array it indexes:
///
///   enum ParamIndex { kD, kPStar };
///   static constexpr std::array<sdk::Param, 2> kParams{{
///       sdk::Required("D", "pu*s/rad", "droop coefficient", 0.0, sdk::kInf,
///                     KRON_PARAM_MIN_EXCLUSIVE).As(sdk::kRoleDroop),
///       sdk::Required("P_star", "pu", "setpoint").As(sdk::kRolePowerSetpoint)}};
///   enum VarIndex { kTheta };
///   static constexpr std::array<sdk::Var, 1> kVars{{
///       sdk::Differential("theta", "rad", sdk::kAngle)}};
///   enum InputIndex { kU };
///   static constexpr std::array<sdk::Input, 1> kInputs{{
///       sdk::Subscribe("u", "pu", "secondary input")}};
///   static constexpr std::array<sdk::Output, 1> kOutputs{{
///       sdk::Publish("omega", "rad/s", sdk::RateOf(kTheta))}};
///   static constexpr std::array<sdk::PortQuantity, 1> kPort{{sdk::Port("theta", kTheta)}};
///
/// A parameter's role (.As) tells the engine's analyses what it means, whatever its name
/// (extension kron.roles/1); a model that declares no role is read by the ABI 1.2 names
/// (D, P_star, rating, alpha, E_star). `static constexpr uint32_t kLayerNeeds` declares
/// what the model needs of its layer (KRON_NEED_CONNECTED_LAYER for a consensus).
///
/// Optionally  static const char* Validate(const double* p)  (nullptr when valid), and
/// for a relation across instances (one ratio for every line, say)
///   static std::string ValidateAll(const double* params, size_t count, size_t* bad)
/// ("" when valid; else the message, with *bad the offending instance).
///
/// A node may also take discrete steps (extension kron.events/1; a supervisor such as
/// tertiary control):
///   kTargets      std::array<sdk::Target, T>  what it sets in the other nodes at its bus,
///                                             by role (sdk::SetsRole) or by name (sdk::Sets)
///   kPeriodParam  int                         index of its parameter holding the period (s)
///   static const char* Event(const double* p, const double* y, const double* yp,
///                            const double* in, double t, double* targets)
/// called per instance at t = 0 and every period; it overwrites the targets it sets and
/// returns nullptr, or an error message.
///
/// An edge model has kId, kVersion, kDoc, kParams, kLayer, kQuantities
/// (std::array<const char*, Q>: the potentials it reads at each end) and
///
///   template <class T>
///   static void Flows(const double* p, const T* from, const T* to,
///                     T* flow_from, T* flow_to);
///
/// Residual and Flows are written once; the SDK evaluates them with double for the
/// residual and with Dual<N> for the Jacobian blocks. Export the models with
///
///   KRON_SDK_PLUGIN("my_plugin", MyModelA, MyModelB)
///
/// which defines the one entry symbol and stamps the ABI note. sdk::Log(warning) reports
/// through the engine's host table (kron_host::log) from any callback.
#ifndef KRON_SDK_MODEL_H_
#define KRON_SDK_MODEL_H_

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "kron/abi/kron_plugin.h"
#include "kron/sdk/dual.h"

namespace kron::sdk {

inline constexpr double kInf = HUGE_VAL;

/// Roles of parameters (kron_role): what the engine's analyses look for.
inline constexpr int32_t kRoleDroop = KRON_ROLE_DROOP;
inline constexpr int32_t kRolePowerSetpoint = KRON_ROLE_POWER_SETPOINT;
inline constexpr int32_t kRoleRating = KRON_ROLE_RATING;
inline constexpr int32_t kRoleCost = KRON_ROLE_COST;
inline constexpr int32_t kRoleVoltageSetpoint = KRON_ROLE_VOLTAGE_SETPOINT;

/// A parameter of a model type; see kron_param_spec.
struct Param {
  const char* name;
  const char* unit;
  const char* doc;
  double default_value;
  double min_value;
  double max_value;
  uint32_t flags;
  int32_t role = KRON_ROLE_NONE;  ///< kron_role (extension kron.roles/1)
  /// The same parameter with a role: Required("D", ...).As(sdk::kRoleDroop).
  constexpr Param As(int32_t r) const {
    Param p = *this;
    p.role = r;
    return p;
  }
};

/// A required parameter (no default).
constexpr Param Required(const char* name, const char* unit, const char* doc,
                         double min_value = -kInf, double max_value = kInf, uint32_t flags = 0) {
  return {name, unit, doc, 0.0, min_value, max_value, flags | KRON_PARAM_REQUIRED};
}
/// An optional parameter with a default.
constexpr Param Optional(const char* name, const char* unit, const char* doc, double default_value,
                         double min_value = -kInf, double max_value = kInf, uint32_t flags = 0) {
  return {name, unit, doc, default_value, min_value, max_value, flags};
}

/// Variable flag: a phase angle (KRON_VAR_ANGLE).
inline constexpr uint32_t kAngle = KRON_VAR_ANGLE;

/// A variable; see kron_var_spec. Declare with Differential or Algebraic.
struct Var {
  const char* name;
  const char* unit;
  int32_t kind;
  uint32_t flags;
};
/// A variable whose derivative appears in the residual.
constexpr Var Differential(const char* name, const char* unit, uint32_t flags = 0) {
  return {name, unit, KRON_VAR_DIFFERENTIAL, flags};
}
/// A variable whose derivative does not appear.
constexpr Var Algebraic(const char* name, const char* unit, uint32_t flags = 0) {
  return {name, unit, KRON_VAR_ALGEBRAIC, flags};
}

/// An input; see kron_input_spec. Declare with Subscribe.
struct Input {
  const char* name;
  const char* unit;
  const char* doc;
  double unconnected_value;
};
/// An input wired to the output of this name of another node at the bus; it reads
/// `unconnected` when none has one.
constexpr Input Subscribe(const char* name, const char* unit, const char* doc,
                          double unconnected = 0.0) {
  return {name, unit, doc, unconnected};
}

/// What an output publishes: a variable or its rate, times a gain and a parameter.
struct Source {
  int32_t var;
  int32_t derivative;
  double gain = 1.0;
  int32_t gain_param = -1;
  constexpr Source Times(double g) const { return {var, derivative, gain * g, gain_param}; }
  constexpr Source TimesParam(int32_t p) const { return {var, derivative, gain, p}; }
};
/// Variable `var` itself.
constexpr Source ValueOf(int32_t var) { return {var, 0}; }
/// The time derivative of variable `var` (a frequency θ̇).
constexpr Source RateOf(int32_t var) { return {var, 1}; }

/// An output; see kron_output_spec. Declare with Publish.
struct Output {
  const char* name;
  const char* unit;
  int32_t var;
  int32_t derivative;
  double gain = 1.0;        ///< see kron_output_spec::gain
  int32_t gain_param = -1;  ///< see kron_output_spec::gain_param
};
/// Publish `source` as output `name`: Publish("u", "pu", ValueOf(kZ).Times(-1).TimesParam(kD)).
constexpr Output Publish(const char* name, const char* unit, Source source) {
  return {name, unit, source.var, source.derivative, source.gain, source.gain_param};
}

/// What a node's discrete step sets; see kron_target_spec. Declare with Sets or SetsRole.
struct Target {
  const char* param;
  const char* doc;
  int32_t role = KRON_ROLE_NONE;
};
/// The parameter of this name in the other nodes at the bus.
constexpr Target Sets(const char* param, const char* doc) { return {param, doc, KRON_ROLE_NONE}; }
/// The parameter of this role in the other nodes at the bus (on each layer, the bus's
/// total, shared by its devices as they share it now).
constexpr Target SetsRole(int32_t role, const char* doc) { return {"", doc, role}; }

/// A port quantity of a node; see kron_port_quantity. Declare with Port.
struct PortQuantity {
  const char* potential;
  int32_t potential_var;
  int32_t flow_row;
  double flow_coef;
  double nominal = 0.0;  ///< see kron_port_quantity::nominal
  /// The flow enters the row of variable `row` instead (a machine's swing row).
  constexpr PortQuantity FlowInto(int32_t row) const {
    return {potential, potential_var, row, flow_coef, nominal};
  }
  /// The flow enters with coefficient c (F[row] += c · flow) instead of +1.
  constexpr PortQuantity Coefficient(double c) const {
    return {potential, potential_var, flow_row, c, nominal};
  }
  /// The potential's nominal value (1 pu for a voltage magnitude).
  constexpr PortQuantity Nominal(double v) const {
    return {potential, potential_var, flow_row, flow_coef, v};
  }
};
/// Quantity `potential` of the node's port is variable `var`; the edges' flow enters the
/// row of that variable with coefficient +1.
constexpr PortQuantity Port(const char* potential, int32_t var) {
  return {potential, var, var, +1.0, 0.0};
}

namespace detail {

template <std::size_t N>
std::array<kron_param_spec, N> ToAbi(const std::array<Param, N>& in) {
  std::array<kron_param_spec, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    const Param& p = in[i];
    out[i] = {sizeof(kron_param_spec), p.name,      p.unit,      p.doc,
              p.default_value,         p.min_value, p.max_value, p.flags};
  }
  return out;
}
template <std::size_t N>
std::array<kron_var_spec, N> ToAbi(const std::array<Var, N>& in) {
  std::array<kron_var_spec, N> out{};
  for (std::size_t i = 0; i < N; ++i)
    out[i] = {sizeof(kron_var_spec), in[i].name, in[i].unit, in[i].kind, in[i].flags};
  return out;
}
template <std::size_t N>
std::array<kron_input_spec, N> ToAbi(const std::array<Input, N>& in) {
  std::array<kron_input_spec, N> out{};
  for (std::size_t i = 0; i < N; ++i)
    out[i] = {sizeof(kron_input_spec), in[i].name, in[i].unit, in[i].doc, in[i].unconnected_value};
  return out;
}
template <std::size_t N>
std::array<kron_output_spec, N> ToAbi(const std::array<Output, N>& in) {
  std::array<kron_output_spec, N> out{};
  for (std::size_t i = 0; i < N; ++i)
    out[i] = {sizeof(kron_output_spec), in[i].name, in[i].unit,      in[i].var,
              in[i].derivative,         in[i].gain, in[i].gain_param};
  return out;
}
template <std::size_t N>
std::array<kron_port_quantity, N> ToAbi(const std::array<PortQuantity, N>& in) {
  std::array<kron_port_quantity, N> out{};
  for (std::size_t i = 0; i < N; ++i)
    out[i] = {sizeof(kron_port_quantity),
              in[i].potential,
              in[i].potential_var,
              in[i].flow_row,
              in[i].flow_coef,
              in[i].nominal};
  return out;
}
template <std::size_t N>
std::array<kron_port_quantity, N> ToAbi(const std::array<const char*, N>& in) {
  std::array<kron_port_quantity, N> out{};
  for (std::size_t i = 0; i < N; ++i)
    out[i] = {sizeof(kron_port_quantity), in[i], -1, -1, 0.0, 0.0};
  return out;
}

template <std::size_t N>
std::array<kron_target_spec, N> ToAbi(const std::array<Target, N>& in) {
  std::array<kron_target_spec, N> out{};
  for (std::size_t i = 0; i < N; ++i)
    out[i] = {sizeof(kron_target_spec), in[i].param, in[i].doc, in[i].role};
  return out;
}

inline void CopyMessage(const char* msg, char* err, size_t err_len) {
  if (err != nullptr && err_len > 0) std::snprintf(err, err_len, "%s", msg);
}

template <class M>
concept HasValidate = requires(const double* p) {
  { M::Validate(p) } -> std::same_as<const char*>;
};

template <class M>
concept HasValidateAll = requires(const double* p, size_t n, size_t* bad) {
  { M::ValidateAll(p, n, bad) } -> std::same_as<std::string>;
};

template <class M>
int Validate(void*, const double* params, size_t count, size_t* bad, char* err, size_t err_len) {
  if constexpr (HasValidate<M>) {
    constexpr std::size_t np = M::kParams.size();
    for (size_t k = 0; k < count; ++k) {
      if (const char* msg = M::Validate(params + k * np)) {
        *bad = k;
        CopyMessage(msg, err, err_len);
        return 1;
      }
    }
  }
  if constexpr (HasValidateAll<M>) {
    const std::string msg = M::ValidateAll(params, count, bad);
    if (!msg.empty()) {
      CopyMessage(msg.c_str(), err, err_len);
      return 1;
    }
  }
  return 0;
}

// The host table of the callback running on this thread (kron_host), for sdk::Log: set
// from the batch (or the layout, at bind) for the duration of each SDK callback.
inline thread_local const kron_host* current_host = nullptr;

class HostScope {
 public:
  explicit HostScope(const kron_batch* b)
      : saved_(current_host) {
    if (b->struct_size >= offsetof(kron_batch, host) + sizeof(b->host)) current_host = b->host;
  }
  explicit HostScope(const kron_layout* l) : saved_(current_host) {
    if (l->struct_size >= offsetof(kron_layout, host) + sizeof(l->host)) current_host = l->host;
  }
  ~HostScope() { current_host = saved_; }
  HostScope(const HostScope&) = delete;
  HostScope& operator=(const HostScope&) = delete;

 private:
  const kron_host* saved_;
};

// Extensions (kron.roles/1, kron.events/1) ---------------------------------------

template <class M>
concept HasLayerNeeds = requires {
  { M::kLayerNeeds } -> std::convertible_to<uint32_t>;
};

template <class M>
constexpr uint32_t LayerNeeds() {
  if constexpr (HasLayerNeeds<M>) return M::kLayerNeeds;
  return 0;
}

template <class M>
constexpr std::size_t RoleCount() {
  std::size_t n = 0;
  for (const Param& p : M::kParams) n += p.role != KRON_ROLE_NONE;
  return n;
}

// A model offers kron.roles/1 when it declares a role or kLayerNeeds (0: needs nothing);
// else the engine
// reads it by the ABI 1.2 names.
template <class M>
constexpr bool OffersRoles() {
  return RoleCount<M>() > 0 || HasLayerNeeds<M>;
}

template <class M>
struct RoleTables {
  std::array<kron_param_role, RoleCount<M>()> params{};
  kron_roles_ext ext{};
  RoleTables() {
    std::size_t n = 0;
    for (std::size_t i = 0; i < M::kParams.size(); ++i)
      if (M::kParams[i].role != KRON_ROLE_NONE)
        params[n++] = {sizeof(kron_param_role), static_cast<int32_t>(i), M::kParams[i].role};
    ext = {sizeof(kron_roles_ext), static_cast<uint32_t>(n), params.data(), LayerNeeds<M>()};
  }
  static const RoleTables& Get() {
    static const RoleTables tables;
    return tables;
  }
};

// Node models --------------------------------------------------------------------

template <class M>
concept HasEvent = requires(const double* p, double t, double* targets) {
  M::kTargets;
  M::kPeriodParam;
  { M::Event(p, p, p, p, t, targets) } -> std::same_as<const char*>;
};

template <class M>
struct TargetTables {
  static constexpr std::array<kron_target_spec, 0> Make() { return {}; }
};
template <HasEvent M>
struct TargetTables<M> {
  static constexpr auto Make() { return ToAbi(M::kTargets); }
};

template <class M>
struct NodeTables {
  static constexpr std::size_t nv = M::kVars.size();
  static constexpr std::size_t ni = M::kInputs.size();
  static constexpr std::size_t np = M::kParams.size();
  std::array<kron_param_spec, np> params = ToAbi(M::kParams);
  std::array<kron_var_spec, nv> vars = ToAbi(M::kVars);
  std::array<kron_input_spec, ni> inputs = ToAbi(M::kInputs);
  std::array<kron_output_spec, M::kOutputs.size()> outputs = ToAbi(M::kOutputs);
  std::array<kron_port_quantity, M::kPort.size()> quantities = ToAbi(M::kPort);
  kron_port_spec port{sizeof(kron_port_spec), M::kLayer, static_cast<uint32_t>(M::kPort.size()),
                      quantities.data()};
  decltype(TargetTables<M>::Make()) targets = TargetTables<M>::Make();

  static NodeTables& Get() {
    static NodeTables tables;
    return tables;
  }
};

template <class M>
int NodeEvent(void*, const kron_batch* b, double t, double* targets, char* err, size_t err_len) {
  const HostScope host(b);
  using Tb = NodeTables<M>;
  constexpr std::size_t nv = Tb::nv, ni = Tb::ni, np = Tb::np, nt = M::kTargets.size();
  for (size_t k = 0; k < b->count; ++k)
    if (const char* msg = M::Event(b->params + k * np, b->y + k * nv, b->yp + k * nv,
                                   b->inputs + k * ni, t, targets + k * nt)) {
      CopyMessage(msg, err, err_len);
      return 1;
    }
  return 0;
}

template <class M>
struct EventTables {
  kron_events_ext ext{};
  EventTables() {
    auto& t = NodeTables<M>::Get();
    ext = {sizeof(kron_events_ext), &NodeEvent<M>, M::kPeriodParam,
           static_cast<uint32_t>(t.targets.size()), t.targets.data()};
  }
  static const EventTables& Get() {
    static const EventTables tables;
    return tables;
  }
};

// The ids model M offers, NULL-terminated.
template <class M>
const char* const* ExtensionIds() {
  static constexpr std::array<const char*, 3> ids = [] {
    std::array<const char*, 3> a{};
    std::size_t n = 0;
    if (OffersRoles<M>()) a[n++] = KRON_EXT_ROLES;
    if (HasEvent<M>) a[n++] = KRON_EXT_EVENTS;
    return a;
  }();
  return ids.data();
}

template <class M>
const void* GetExtension(void*, const char* id) {
  if (id == nullptr) return nullptr;
  if constexpr (OffersRoles<M>())
    if (std::strcmp(id, KRON_EXT_ROLES) == 0) return &RoleTables<M>::Get().ext;
  if constexpr (HasEvent<M>)
    if (std::strcmp(id, KRON_EXT_EVENTS) == 0) return &EventTables<M>::Get().ext;
  return nullptr;
}

template <class M>
int BindNode(void*, kron_layout* layout, char*, size_t) {
  auto& t = NodeTables<M>::Get();
  layout->n_vars = static_cast<uint32_t>(t.vars.size());
  layout->vars = t.vars.data();
  layout->n_inputs = static_cast<uint32_t>(t.inputs.size());
  layout->inputs = t.inputs.data();
  layout->n_outputs = static_cast<uint32_t>(t.outputs.size());
  layout->outputs = t.outputs.data();
  layout->n_ports = M::kPort.empty() ? 0u : 1u;
  layout->ports = &t.port;
  return 0;
}

template <class M>
concept HasTimedResidual = requires(double t, const double* p, double* r) {
  M::template Residual<double>(t, p, p, p, p, r);
};

// The model's residual at time t, whichever of the two signatures it has.
template <class M, class T>
void CallResidual(double t, const double* p, const T* y, const T* yp, const T* in, T* r) {
  if constexpr (HasTimedResidual<M>)
    M::template Residual<T>(t, p, y, yp, in, r);
  else
    M::template Residual<T>(p, y, yp, in, r);
}

template <class M>
int NodeResidual(void*, const kron_batch* b, double t, double* res) {
  const HostScope host(b);
  using Tb = NodeTables<M>;
  constexpr std::size_t nv = Tb::nv, ni = Tb::ni, np = Tb::np;
  for (size_t k = 0; k < b->count; ++k) {
    CallResidual<M, double>(t, b->params + k * np, b->y + k * nv, b->yp + k * nv,
                            b->inputs + k * ni, res + k * nv);
  }
  return 0;
}

template <class M>
int NodeJacobian(void*, const kron_batch* b, double t, double* d_y, double* d_yp, double* d_in) {
  const HostScope host(b);
  using Tb = NodeTables<M>;
  constexpr int nv = static_cast<int>(Tb::nv), ni = static_cast<int>(Tb::ni);
  constexpr std::size_t np = Tb::np;
  // Directions: [0, nv) the variables, [nv, 2nv) their derivatives, then the inputs.
  constexpr int N = 2 * nv + ni;
  using D = Dual<N>;
  std::array<D, nv> y{}, yp{}, r{};
  std::array<D, ni> in{};
  for (size_t k = 0; k < b->count; ++k) {
    for (int j = 0; j < nv; ++j) {
      y[j] = D::Seed(b->y[k * nv + j], j);
      yp[j] = D::Seed(b->yp[k * nv + j], nv + j);
    }
    for (int j = 0; j < ni; ++j) in[j] = D::Seed(b->inputs[k * ni + j], 2 * nv + j);
    CallResidual<M, D>(t, b->params + k * np, y.data(), yp.data(), in.data(), r.data());
    for (int i = 0; i < nv; ++i) {
      for (int j = 0; j < nv; ++j) {
        d_y[(k * nv + i) * nv + j] = r[i].d[j];
        d_yp[(k * nv + i) * nv + j] = r[i].d[nv + j];
      }
      for (int j = 0; j < ni; ++j) d_in[(k * nv + i) * ni + j] = r[i].d[2 * nv + j];
    }
  }
  return 0;
}

// Edge models --------------------------------------------------------------------

template <class M>
struct EdgeTables {
  static constexpr std::size_t nq = M::kQuantities.size();
  static constexpr std::size_t np = M::kParams.size();
  std::array<kron_param_spec, np> params = ToAbi(M::kParams);
  std::array<kron_port_quantity, nq> quantities = ToAbi(M::kQuantities);
  kron_port_spec port{sizeof(kron_port_spec), M::kLayer, static_cast<uint32_t>(nq),
                      quantities.data()};

  static EdgeTables& Get() {
    static EdgeTables tables;
    return tables;
  }
};

template <class M>
int BindEdge(void*, kron_layout* layout, char*, size_t) {
  auto& t = EdgeTables<M>::Get();
  layout->n_ports = 1;
  layout->ports = &t.port;
  return 0;
}

// The edges of a batch are independent (each writes its own flows): with libmvec
// (dual.h) their loop runs in SIMD lanes, compiled for the baseline and for x86-64-v3
// (AVX2, FMA), chosen when the plugin is loaded.
#if defined(KRON_SDK_LIBMVEC)
#define KRON_SDK_LANES __attribute__((target_clones("arch=x86-64-v3", "default")))
#define KRON_SDK_SIMD_LOOP _Pragma("omp simd")
#else
#define KRON_SDK_LANES
#define KRON_SDK_SIMD_LOOP
#endif

template <class M>
KRON_SDK_LANES int EdgeResidual(void*, const kron_batch* b, double t, double* res) {
  const HostScope host(b);
  (void)t;
  constexpr std::size_t nq = EdgeTables<M>::nq, np = EdgeTables<M>::np;
  const double* const y = b->y;
  const double* const params = b->params;
  const size_t count = b->count;
  KRON_SDK_SIMD_LOOP
  for (size_t k = 0; k < count; ++k) {
    const double* pot = y + k * 2 * nq;
    double* flow = res + k * 2 * nq;
    M::template Flows<double>(params + k * np, pot, pot + nq, flow, flow + nq);
  }
  return 0;
}

template <class M>
int EdgeJacobian(void*, const kron_batch* b, double t, double* d_y, double*, double*) {
  const HostScope host(b);
  (void)t;
  constexpr int nq = static_cast<int>(EdgeTables<M>::nq);
  constexpr std::size_t np = EdgeTables<M>::np;
  constexpr int N = 2 * nq;
  using D = Dual<N>;
  std::array<D, N> pot{}, flow{};
  for (size_t k = 0; k < b->count; ++k) {
    for (int j = 0; j < N; ++j) pot[j] = D::Seed(b->y[k * N + j], j);
    M::template Flows<D>(b->params + k * np, pot.data(), pot.data() + nq, flow.data(),
                         flow.data() + nq);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) d_y[(k * N + i) * N + j] = flow[i].d[j];
  }
  return 0;
}

template <class M>
concept EdgeModel = requires {
  M::kQuantities;
};

template <class M>
kron_model MakeModel() {
  if constexpr (EdgeModel<M>) {
    auto& t = EdgeTables<M>::Get();
    return {sizeof(kron_model),
            M::kId,
            M::kVersion,
            M::kDoc,
            KRON_MODEL_EDGE,
            static_cast<uint32_t>(t.params.size()),
            t.params.data(),
            nullptr,
            &BindEdge<M>,
            &Validate<M>,
            &EdgeResidual<M>,
            &EdgeJacobian<M>,
            nullptr,
            nullptr};
  } else {
    auto& t = NodeTables<M>::Get();
    return {sizeof(kron_model), M::kId,
            M::kVersion,        M::kDoc,
            KRON_MODEL_NODE,    static_cast<uint32_t>(t.params.size()),
            t.params.data(),    nullptr,
            &BindNode<M>,       &Validate<M>,
            &NodeResidual<M>,   &NodeJacobian<M>,
            ExtensionIds<M>(),  &GetExtension<M>};
  }
}

}  // namespace detail

/// From inside a callback of the model (its residual, Jacobian, discrete step): report a
/// warning through the host table of the study evaluating it (kron_host::log: to stderr
/// and the run's summary.json, prefixed by the model id). Elsewhere (Validate, a thread
/// of the plugin's own) there is no host and the message is dropped.
inline void Log(const char* message, int32_t level = KRON_LOG_WARNING) {
  if (const kron_host* h = detail::current_host)
    if (h->log) h->log(h, level, message);
}

/// The plugin table for models Ms..., or nullptr when the host's ABI major differs.
template <class... Ms>
const kron_plugin* PluginTable(const char* name, uint32_t host_abi_major) {
  if (host_abi_major != KRON_ABI_MAJOR) return nullptr;
  static const std::array<kron_model, sizeof...(Ms)> models{detail::MakeModel<Ms>()...};
  static const kron_plugin plugin{sizeof(kron_plugin),
                                  KRON_ABI_MAJOR,
                                  KRON_ABI_MINOR,
                                  name,
                                  static_cast<uint32_t>(models.size()),
                                  models.data()};
  return &plugin;
}

}  // namespace kron::sdk

/// Define the plugin's entry symbol and ABI note for the listed model structs.
#define KRON_SDK_PLUGIN(plugin_name, ...)                                                       \
  KRON_PLUGIN_ABI_NOTE;                                                                         \
  extern "C" KRON_PLUGIN_EXPORT const kron_plugin* kron_plugin_entry(uint32_t host_abi_major) { \
    return ::kron::sdk::PluginTable<__VA_ARGS__>(plugin_name, host_abi_major);                  \
  }

#endif  // KRON_SDK_MODEL_H_
