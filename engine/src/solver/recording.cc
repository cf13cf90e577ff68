#include "recording.h"

#include <cstddef>

#include "../assembly/system.h"
#include "kron/engine/error.h"
#include "kron/engine/study.h"

namespace kron::solver {
namespace {

// Where `name` (a variable, else an output) of the devices on (bus, layer) is, of model
// `model` only when it is not empty; false when none has it. The devices at a bus share
// their potentials, so two with the same quantity (the bus angle) are one column; two
// with different quantities of one name are refused, naming both.
template <class Column>
bool Resolve(const Context& context, size_t bus, const std::string& layer, const std::string& name,
             const std::string& model, Column* c, const std::string& where) {
  const assembly::System& sys = context.system();
  std::string found;  // the model it was found in
  for (const auto& [bi, k] : context.Devices(bus, layer)) {
    const assembly::NodeBlock& b = sys.nodes()[bi];
    if (!model.empty() && model != b.model->id) continue;
    const size_t base = b.var0 + k * b.nv;
    Column here;
    bool has = false;
    for (size_t v = 0; v < b.nv && !has; ++v)
      if (name == b.layout.vars[v].name) here.index = long(sys.Canonical(base + v)), has = true;
    for (uint32_t o = 0; o < b.layout.n_outputs && !has; ++o) {
      const kron_output_spec& out = b.layout.outputs[o];
      if (name != out.name) continue;
      has = true;
      here.index = long(sys.Canonical(base + size_t(out.var)));
      here.derivative = out.derivative != 0;
      if (out.struct_size >= offsetof(kron_output_spec, gain_param) + sizeof(int32_t)) {
        here.gain = out.gain;
        if (out.gain_param >= 0)
          here.gain_block = long(bi), here.gain_param = k * b.np + size_t(out.gain_param);
      }
    }
    if (!has) continue;
    if (!found.empty()) {
      if (here.index == c->index && here.derivative == c->derivative && here.gain == c->gain &&
          here.gain_block < 0 && c->gain_block < 0)
        continue;  // the same quantity (a shared potential)
      throw Error(where + "'" + name + "' names different quantities of two devices at bus " +
                  context.network().buses[bus].id + " (" + found + " and " + b.model->id +
                  "); write '" + found + "." + name + "' or '" + b.model->id + "." + name + "'");
    }
    found = b.model->id;
    *c = here;
  }
  return !found.empty();
}

// The model id at `bus` that `name` starts with ("kron.load.pq" of "kron.load.pq.q"), or "".
std::string ModelPrefix(const Context& context, size_t bus, const std::string& name) {
  for (const std::string& layer : context.NodeLayers(bus))
    for (const auto& [bi, k] : context.Devices(bus, layer)) {
      const std::string id = context.system().nodes()[bi].model->id;
      if (name.size() > id.size() + 1 && name.compare(0, id.size(), id) == 0 &&
          name[id.size()] == '.')
        return id;
    }
  return "";
}

// The index of port quantity `potential` of the electrical lines, or −1.
long LineQuantity(const assembly::System& sys, const std::string& potential) {
  for (const assembly::EdgeBlock& e : sys.edges()) {
    if (e.layer != "electrical") continue;
    for (size_t q = 0; q < e.nq; ++q)
      if (potential == e.layout.ports[0].quantities[q].potential) return long(q);
  }
  return -1;
}

}  // namespace

Recording::Recording(const Context& context, const std::vector<size_t>& buses) : buses_(buses) {
  const Network& net = context.network();
  const assembly::System& sys = context.system();
  for (size_t b : buses) columns_.push_back("omega:" + net.buses[b].id);
  for (size_t b : buses) columns_.push_back("P_e:" + net.buses[b].id);
  const RecordOptions& rec = context.scenario().record;
  const std::string where = rec.variables_where + ": [record] variables: ";
  for (const std::string& name : rec.variables) {
    if (name == "Q_e") {
      const long q = LineQuantity(sys, "E");
      if (q < 0)
        throw Error(where +
                    "Q_e needs lines with the voltage magnitude E (kron.line.ac); the "
                    "lines are " +
                    context.scenario().lines.model);
      for (size_t b : buses) {
        Column c;
        c.kind = Column::Kind::kInjection, c.bus = b, c.quantity = size_t(q);
        spec_.push_back(c);
        columns_.push_back("Q_e:" + net.buses[b].id);
      }
      continue;
    }
    const size_t dot = name.find('.');
    size_t found = 0;
    for (size_t b : buses) {
      Column c;
      std::string at;  // the layer it was found on
      const std::string model = ModelPrefix(context, b, name);
      if (!model.empty()) {  // "kron.load.pq.q": that device's, on any layer
        const std::string var = name.substr(model.size() + 1);
        for (const std::string& layer : context.NodeLayers(b))
          if (at.empty() && Resolve(context, b, layer, var, model, &c, where)) at = layer;
        if (at.empty()) continue;
      } else if (dot != std::string::npos) {
        if (!Resolve(context, b, name.substr(0, dot), name.substr(dot + 1), "", &c, where))
          continue;
      } else {
        for (const std::string& layer : context.NodeLayers(b)) {
          Column here;
          if (!Resolve(context, b, layer, name, "", &here, where)) continue;
          if (!at.empty())
            throw Error(where + "'" + name + "' names a variable of the nodes on both layer '" +
                        at + "' and layer '" + layer + "' at bus " + net.buses[b].id + "; write '" +
                        layer + "." + name + "' or '" + at + "." + name + "'");
          at = layer, c = here;
        }
        if (at.empty()) continue;
      }
      spec_.push_back(c);
      columns_.push_back(name + ":" + net.buses[b].id);
      ++found;
    }
    if (found == 0)
      throw Error(where +
                  "no node at the recorded buses ([record] buses) has a variable or an "
                  "output '" +
                  name + "'");
  }
}

void Recording::Row(const Context& context, const double* y, const double* yp,
                    std::vector<double>* row) const {
  const assembly::System& sys = context.system();
  const size_t n = buses_.size();
  row->resize(columns_.size());
  double* out = row->data();
  sys.BusInjections(y, buses_, out + n);
  for (size_t i = 0; i < n; ++i) out[i] = yp[sys.bus_potential()[buses_[i]]];
  for (size_t j = 0; j < spec_.size(); ++j) {
    const Column& c = spec_[j];
    double& v = out[2 * n + j];
    if (c.kind == Column::Kind::kInjection) {
      sys.BusInjections(y, {c.bus}, &v, c.quantity);
      continue;
    }
    v = c.gain * (c.derivative ? yp : y)[c.index];
    if (c.gain_block >= 0) v *= sys.nodes()[size_t(c.gain_block)].params[c.gain_param];
  }
}

std::vector<size_t> RecordedBuses(const Study& study) {
  const Scenario& sc = study.scenario();
  const Selector& s = sc.record.buses;
  if (s.kind == Selector::Kind::kIds && s.ids.empty()) return {};
  return SelectBuses(study.network(), s, sc.path + ": [record] buses");
}

std::vector<std::pair<std::string, std::vector<std::pair<std::string, double>>>> NodeVariables(
    const Context& context, size_t bus, const std::vector<double>& y) {
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, double>>>> out;
  for (const std::string& layer : context.NodeLayers(bus)) {
    const auto devices = context.Devices(bus, layer);
    auto& vars = out.emplace_back(layer, std::vector<std::pair<std::string, double>>{}).second;
    for (const auto& [bi, k] : devices) {
      const assembly::NodeBlock& b = context.system().nodes()[bi];
      // Several devices: each variable under "<model>.<name>", as [record] names it.
      const std::string prefix = devices.size() > 1 ? std::string(b.model->id) + "." : "";
      for (size_t v = 0; v < b.nv; ++v)
        vars.emplace_back(prefix + b.layout.vars[v].name,
                          y[context.system().Canonical(b.var0 + k * b.nv + v)]);
    }
  }
  return out;
}

}  // namespace kron::solver
