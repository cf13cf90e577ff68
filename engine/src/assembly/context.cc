// A run's state: its own copy of the assembled system (parameters, service flags,
// scratch) and of the topology, over the study's placement of nodes.
#include "kron/engine/context.h"

#include "../io/number.h"
#include "../plugins/extensions.h"
#include "kron/engine/error.h"
#include "layer_graph.h"
#include "param_check.h"
#include "study_impl.h"

namespace kron {

Context::Context(const Study& study)
    : study_(&study), state_(std::make_unique<State>(*study.initial().state_)) {}
Context::Context(const Study* study, std::unique_ptr<State> state)
    : study_(study), state_(std::move(state)) {}
Context::Context(const Context& other)
    : study_(other.study_), state_(std::make_unique<State>(*other.state_)) {}
Context& Context::operator=(const Context& other) {
  if (this != &other) study_ = other.study_, state_ = std::make_unique<State>(*other.state_);
  return *this;
}
Context::Context(Context&& other) noexcept = default;
Context& Context::operator=(Context&& other) noexcept = default;
Context::~Context() = default;

const Scenario& Context::scenario() const { return study_->scenario(); }
const Network& Context::network() const { return study_->network(); }
const Topology& Context::topology() const { return *state_->topology; }
size_t Context::size() const { return state_->system.size(); }
std::vector<EventSpec>& Context::events() { return state_->events; }
const std::vector<EventSpec>& Context::events() const { return state_->events; }
assembly::System& Context::system() { return state_->system; }
const assembly::System& Context::system() const { return state_->system; }

std::vector<LayerSummary> Context::Layers(bool algebraic_connectivity) const {
  std::vector<LayerSummary> out;
  for (const assembly::LayerFacts& f :
       assembly::DescribeLayers(state_->system, algebraic_connectivity)) {
    LayerSummary l;
    l.name = f.layer;
    l.nodes = f.nodes;
    l.links = f.links;
    l.components = f.components.size();
    for (const auto& c : f.components) l.component_buses.push_back(network().buses[c.front()].id);
    l.algebraic_connectivity = f.algebraic_connectivity;
    l.note = f.note;
    out.push_back(std::move(l));
  }
  return out;
}

bool Context::HasNode(size_t bus, const std::string& layer) const {
  long k = 0;
  return study_->impl_->Find(state_->system, bus, layer, &k) != nullptr;
}

std::string Context::NodeModel(size_t bus, const std::string& layer) const {
  std::string out;
  for (const auto& [bi, k] : study_->impl_->Devices(bus, layer))
    out += (out.empty() ? "" : " + ") + std::string(state_->system.nodes()[bi].model->id);
  return out;
}

std::vector<std::string> Context::NodeLayers(size_t bus) const {
  std::vector<std::string> out;
  if (HasNode(bus, "electrical")) out.push_back("electrical");
  for (const std::string& layer : study_->impl_->node_layers)
    if (layer != "electrical" && HasNode(bus, layer)) out.push_back(layer);
  return out;
}

std::vector<std::pair<size_t, size_t>> Context::Devices(size_t bus,
                                                        const std::string& layer) const {
  return study_->impl_->Devices(bus, layer);
}

bool Context::NodeAt(size_t bus, const std::string& layer, size_t* block, size_t* instance) const {
  long k = 0;
  const assembly::NodeBlock* b = study_->impl_->Find(state_->system, bus, layer, &k);
  if (!b) return false;
  *block = size_t(b - state_->system.nodes().data());
  *instance = size_t(k);
  return true;
}

bool Context::NodeParam(size_t bus, const std::string& name, double* value,
                        const std::string& layer) const {
  for (const auto& [bi, k] : study_->impl_->Devices(bus, layer)) {
    const assembly::NodeBlock& b = state_->system.nodes()[bi];
    if (const long p = assembly::ParamIndex(*b.model, name); p >= 0)
      return *value = b.params[k * b.np + size_t(p)], true;
  }
  return false;
}

size_t Context::AdjustNodeParam(size_t bus, const std::string& name, bool scale, double value,
                                const std::string& layer, const std::string& model) {
  const std::string where = "bus " + network().buses[bus].id;
  const auto devices = study_->impl_->Devices(bus, layer);
  if (devices.empty()) throw Error(where + " has no node on layer '" + layer + "'");
  size_t set = 0;
  for (const auto& [bi, k] : devices) {
    assembly::NodeBlock& b = state_->system.nodes()[bi];
    const long p = assembly::ParamIndex(*b.model, name);
    if (p < 0 || (!model.empty() && model != b.model->id)) continue;
    double& v = b.params.mut()[k * b.np + size_t(p)];
    const double next = scale ? v * value : value;
    assembly::CheckParam(b.model->params[p], next, [&] { return where; });
    v = next;
    ++set;
  }
  if (set == 0)
    throw Error(where + ": " + NodeModel(bus, layer) + " has no parameter '" + name + "'" +
                (model.empty() ? "" : " in a device of model " + model) + " (parameters of " +
                std::string(state_->system.nodes()[devices[0].first].model->id) + ": " +
                assembly::KnownParams(*state_->system.nodes()[devices[0].first].model) + ")");
  return set;
}

bool Context::BusRole(size_t bus, Role role, double* value, const std::string& layer) const {
  bool found = false;
  double sum = 0;
  for (const auto& [bi, k] : study_->impl_->Devices(bus, layer)) {
    const assembly::NodeBlock& b = state_->system.nodes()[bi];
    const long p = b.role_param[size_t(role)];
    if (p < 0) continue;
    sum += b.params[k * b.np + size_t(p)];
    found = true;
  }
  if (found) *value = sum;
  return found;
}

void Context::SetBusRole(size_t bus, Role role, double value, const std::string& layer) {
  double sum = 0;
  const std::string where = "bus " + network().buses[bus].id;
  if (!BusRole(bus, role, &sum, layer))
    throw Error(where + ": no device on layer '" + layer + "' (" + NodeModel(bus, layer) +
                ") has a parameter of role " + plugins::RoleName(int(role)));
  std::vector<std::pair<double*, const kron_param_spec*>> params;
  for (const auto& [bi, k] : study_->impl_->Devices(bus, layer)) {
    assembly::NodeBlock& b = state_->system.nodes()[bi];
    if (const long p = b.role_param[size_t(role)]; p >= 0)
      params.emplace_back(&b.params.mut()[k * b.np + size_t(p)], &b.model->params[p]);
  }
  std::vector<double> next;
  for (const auto& [v, spec] : params) {
    next.push_back(params.size() == 1 ? value
                   : sum != 0         ? *v * (value / sum)
                                      : value / double(params.size()));
    assembly::CheckParam(*spec, next.back(), [&] { return where; });
  }
  for (size_t i = 0; i < params.size(); ++i) *params[i].first = next[i];
}

size_t Context::SetBusRoleAllLayers(size_t bus, Role role, double value,
                                    const std::string& except_layer) {
  size_t set = 0;
  double old = 0;
  for (const std::string& layer : study_->impl_->node_layers) {
    if (layer == except_layer || !BusRole(bus, role, &old, layer)) continue;
    try {
      SetBusRole(bus, role, value, layer);
    } catch (const Error& e) {
      throw Error(std::string(e.what()) + " (layer '" + layer + "')");
    }
    ++set;
  }
  return set;
}

void Context::SetNodeParam(size_t bus, const std::string& name, double value,
                           const std::string& layer) {
  AdjustNodeParam(bus, name, false, value, layer);
}

bool Context::BusParam(size_t bus, const std::string& name, double* value,
                       const std::string& except_layer) const {
  for (const std::string& layer : study_->impl_->node_layers)
    if (layer != except_layer && NodeParam(bus, name, value, layer)) return true;
  return false;
}

size_t Context::SetBusParam(size_t bus, const std::string& name, double value,
                            const std::string& except_layer) {
  size_t set = 0;
  double old = 0;
  for (const std::string& layer : study_->impl_->node_layers) {
    if (layer == except_layer || !NodeParam(bus, name, &old, layer)) continue;
    try {
      SetNodeParam(bus, name, value, layer);
    } catch (const Error& e) {
      throw Error(std::string(e.what()) + " (layer '" + layer + "')");
    }
    ++set;
  }
  return set;
}

size_t Context::VariableIndex(size_t bus, const std::string& var, const std::string& layer,
                              const std::string& context) const {
  const std::string where = context + ": bus " + network().buses[bus].id;
  const auto devices = study_->impl_->Devices(bus, layer);
  if (devices.empty()) throw Error(where + " has no node on layer '" + layer + "'");
  std::string names;
  for (const auto& [bi, k] : devices) {
    const assembly::NodeBlock& b = state_->system.nodes()[bi];
    for (size_t v = 0; v < b.nv; ++v) {
      if (var == b.layout.vars[v].name) return state_->system.Canonical(b.var0 + k * b.nv + v);
      names += (names.empty() ? "" : ", ") + std::string(b.layout.vars[v].name);
    }
  }
  throw Error(where + ": " + NodeModel(bus, layer) + " has no variable '" + var +
              "' (variables: " + names + ")");
}

void Context::StartSupervisors() {
  const assembly::Supervisors& supervisors = *study_->impl_->supervisors;
  if (supervisors.empty()) return;
  const std::vector<double> zeros(size(), 0.0);
  supervisors.Run(*this, 0.0, state_->system.nominal_state().data(), zeros.data());
}

bool Context::BusInService(size_t bus) const { return state_->system.BusInService(bus); }

void Context::SetLineInService(size_t line, bool on) {
  assembly::System& sys = state_->system;
  sys.SetLineInService(line, on);
  std::vector<uint8_t> in_service(network().lines.size());
  for (size_t i = 0; i < in_service.size(); ++i) in_service[i] = sys.LineInService(i);
  state_->topology = std::make_shared<const Topology>(AnalyzeTopology(network(), in_service));
}

}  // namespace kron
