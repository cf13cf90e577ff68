// A run's state: its own copy of the assembled system (parameters, service flags,
// scratch) and of the topology, over the study's placement of nodes.
#include "kron/engine/context.h"

#include "../io/number.h"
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
  long k = 0;
  const assembly::NodeBlock* b = study_->impl_->Find(state_->system, bus, layer, &k);
  return b ? b->model->id : "";
}

std::vector<std::string> Context::NodeLayers(size_t bus) const {
  std::vector<std::string> out;
  if (HasNode(bus, "electrical")) out.push_back("electrical");
  for (const auto& [layer, place] : study_->impl_->placement)
    if (layer != "electrical" && place.block[bus] >= 0) out.push_back(layer);
  return out;
}

bool Context::NodeAt(size_t bus, const std::string& layer, size_t* block, size_t* instance) const {
  auto it = study_->impl_->placement.find(layer);
  if (it == study_->impl_->placement.end() || it->second.block[bus] < 0) return false;
  *block = size_t(it->second.block[bus]);
  *instance = size_t(it->second.instance[bus]);
  return true;
}

bool Context::NodeParam(size_t bus, const std::string& name, double* value,
                        const std::string& layer) const {
  long k = 0;
  const assembly::NodeBlock* b = study_->impl_->Find(state_->system, bus, layer, &k);
  for (uint32_t p = 0; b && p < b->np; ++p)
    if (name == b->model->params[p].name) return *value = b->params[k * b->np + p], true;
  return false;
}

void Context::SetNodeParam(size_t bus, const std::string& name, double value,
                           const std::string& layer) {
  long k = 0;
  assembly::NodeBlock* b = study_->impl_->Find(state_->system, bus, layer, &k);
  const std::string where = "bus " + network().buses[bus].id;
  if (!b) throw Error(where + " has no node on layer '" + layer + "'");
  for (uint32_t p = 0; p < b->np; ++p) {
    if (name != b->model->params[p].name) continue;
    assembly::CheckParam(b->model->params[p], value, [&] { return where; });
    b->params[k * b->np + p] = value;
    return;
  }
  throw Error(where + ": " + b->model->id + " has no parameter '" + name +
              "' (parameters: " + assembly::KnownParams(*b->model) + ")");
}

bool Context::BusParam(size_t bus, const std::string& name, double* value,
                       const std::string& except_layer) const {
  for (const auto& [layer, place] : study_->impl_->placement)
    if (layer != except_layer && NodeParam(bus, name, value, layer)) return true;
  return false;
}

size_t Context::SetBusParam(size_t bus, const std::string& name, double value,
                            const std::string& except_layer) {
  size_t set = 0;
  double old = 0;
  for (const auto& [layer, place] : study_->impl_->placement) {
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
  long k = 0;
  const assembly::NodeBlock* b = study_->impl_->Find(state_->system, bus, layer, &k);
  const std::string where = context + ": bus " + network().buses[bus].id;
  if (!b) throw Error(where + " has no node on layer '" + layer + "'");
  std::string names;
  for (size_t v = 0; v < b->nv; ++v) {
    if (var == b->layout.vars[v].name) return b->var0 + size_t(k) * b->nv + v;
    names += (v ? ", " : "") + std::string(b->layout.vars[v].name);
  }
  throw Error(where + ": " + b->model->id + " has no variable '" + var + "' (variables: " + names +
              ")");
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
