// Binds a scenario to its network and plugins: places node models by selector,
// evaluates parameter rules per bus, checks every value against the model's schema,
// and hands the filled blocks to System::Finalize.
#include "kron/engine/study.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <list>
#include <map>
#include <set>

#include "../io/expression.h"
#include "../io/number.h"
#include "../io/param_rule.h"
#include "../plugins/extensions.h"
#include "kron/engine/error.h"
#include "junction.h"
#include "layer_links.h"
#include "profiles.h"
#include "param_check.h"
#include "study_impl.h"

namespace kron {

namespace {

using assembly::CheckParam;
using assembly::KnownParams;
using io::Num;

// Every rule must name a parameter of the model.
void CheckRuleNames(const kron_model& m, const std::vector<ParamRule>& rules) {
  for (const ParamRule& r : rules) {
    if (assembly::ParamIndex(m, r.name) < 0)
      throw Error(r.where + ": " + m.id + " has no parameter '" + r.name +
                  "' (parameters: " + KnownParams(m) + ")");
  }
}

const ParamRule* FindRule(const std::vector<ParamRule>& rules, const std::string& name) {
  for (const ParamRule& r : rules)
    if (r.name == name) return &r;
  return nullptr;
}

// Bind a model type; `store` keeps the bound arrays the layout points into.
kron_layout Bind(const kron_model& m, const std::string& where, std::list<BoundModel>* store,
                 PluginLog* log = nullptr) {
  return store->emplace_back(m, where, log).layout();
}

// A node on the electrical layer has exactly one port, on that layer; a node on another
// layer (a controller) has at most one, which binds to the layer the scenario places it
// on (the layer name a plugin declares for it is only a default).
void CheckNodeLayout(const kron_model& m, const kron_layout& l, const std::string& layer,
                     const std::string& where) {
  const std::string head = where + ": " + m.id + ": ";
  if (l.n_vars == 0) throw Error(head + "a node model must declare at least one variable");
  if (layer == "electrical" && (l.n_ports != 1 || std::string(l.ports[0].layer) != "electrical"))
    throw Error(head +
                "a node on the electrical layer needs exactly one port on layer 'electrical'");
  if (l.n_ports > 1) throw Error(head + "a node model has at most one port");
  if (layer != "electrical" && l.n_ports == 1 && std::string(l.ports[0].layer) == "electrical")
    throw Error(head + "has an electrical port and cannot be placed on layer '" + layer + "'");
  for (uint32_t q = 0; l.n_ports == 1 && q < l.ports[0].n_quantities; ++q) {
    const kron_port_quantity& pq = l.ports[0].quantities[q];
    if (pq.potential_var < 0 || pq.potential_var >= int32_t(l.n_vars) || pq.flow_row < 0 ||
        pq.flow_row >= int32_t(l.n_vars))
      throw Error(head + "port quantity '" + pq.potential + "' names a variable out of range");
  }
  for (uint32_t o = 0; o < l.n_outputs; ++o)
    if (l.outputs[o].var < 0 || l.outputs[o].var >= int32_t(l.n_vars))
      throw Error(head + "output '" + l.outputs[o].name + "' names a variable out of range");
}

void Validate(const kron_model& m, const std::vector<double>& params, size_t count,
              const std::function<std::string(size_t)>& name) {
  if (!m.validate) return;
  size_t bad = 0;
  char err[512] = {0};
  if (m.validate(m.model_data, params.data(), count, &bad, err, sizeof err) != 0)
    throw Error(name(bad) + ": " + m.id + " refused its parameters: " + err);
}

// The order of `count` instances sorted by `key(instance)`, ties in instance (file)
// order, and rows of `np` values (instance-major) permuted into that order. Distinct keys
// of a range not much wider than the count (a node block's buses: one device of a model
// per bus; a tree's lines by their later end) are placed by one pass through a table;
// others are sorted as packed (key, instance) pairs, without a key gathered at every
// comparison.
template <class Key>
std::vector<size_t> SortedOrder(size_t count, const Key& key) {
  std::vector<size_t> order(count);
  size_t max_key = 0;
  for (size_t k = 0; k < count; ++k) max_key = std::max(max_key, size_t(key(k)));
  if (count > 0 && count < size_t(INT32_MAX) && max_key < 4 * count) {
    std::vector<int32_t> at(max_key + 1, -1);
    bool distinct = true;
    for (size_t k = 0; k < count && distinct; ++k) {
      int32_t& a = at[size_t(key(k))];
      distinct = a < 0;
      a = int32_t(k);
    }
    if (distinct) {
      size_t i = 0;
      for (int32_t a : at)
        if (a >= 0) order[i++] = size_t(a);
      return order;
    }
  }
  if (count > UINT32_MAX || max_key > UINT32_MAX)
    throw Error("more than 2^32 - 1 instances of one model to lay out");
  std::vector<uint64_t> keyed(count);  // key in the high half, instance in the low
  for (size_t k = 0; k < count; ++k) keyed[k] = uint64_t(key(k)) << 32 | k;
  std::sort(keyed.begin(), keyed.end());
  for (size_t k = 0; k < count; ++k) order[k] = size_t(keyed[k] & UINT32_MAX);
  return order;
}

std::vector<double> Permuted(const std::vector<double>& rows, size_t np,
                             const std::vector<size_t>& order) {
  std::vector<double> out(rows.size());
  for (size_t k = 0; k < order.size(); ++k)
    std::copy_n(rows.begin() + long(order[k] * np), np, out.begin() + long(k * np));
  return out;
}

// One edge block: `model` on every element of `lines` (the network's lines, or the links
// of a communication layer). A parameter comes from a rule, else the element's own
// attribute of that name, else (for X_from / X_to) bus attribute X at that end, else
// the default. `element` prefixes messages ("net.json: line ").
assembly::EdgeBlock BuildEdges(const PluginRegistry& registry, const std::string& model,
                               const std::vector<ParamRule>& rules, const std::string& where,
                               const std::string& layer, const std::vector<Line>& lines,
                               const Network& net, const std::string& element,
                               const std::vector<uint32_t>& dfs, std::list<BoundModel>* store,
                               PluginLog* log) {
  const kron_model& m = registry.Require(model, where);
  if (m.kind != KRON_MODEL_EDGE) throw Error(where + ": " + model + " is not an edge model");
  CheckRuleNames(m, rules);
  assembly::EdgeBlock e;
  e.model = &m;
  e.layer = layer;
  e.layout = Bind(m, where, store, log);
  // An edge model on the electrical layer must say so; one for a communication layer
  // binds to the layer it is placed on.
  if (e.layout.n_ports != 1 ||
      (std::string(e.layout.ports[0].layer) == "electrical") != (layer == "electrical"))
    throw Error(where + ": " + model + " cannot connect the '" + layer + "' layer");
  e.nq = e.layout.ports[0].n_quantities;
  if (e.nq == 0 || e.nq > 32)
    throw Error(where + ": " + model + " must declare 1 to 32 port quantities");
  e.np = m.n_params;
  e.count = lines.size();
  std::vector<double> params(e.count * e.np);
  struct Source {
    long rule = -1;
    std::string bus_key;  // non-empty: a bus attribute
    int end = 0;          // 0 from, 1 to
  };
  std::vector<io::Expression> exprs;
  std::vector<Source> source(e.np);
  for (uint32_t p = 0; p < m.n_params; ++p) {
    const std::string name = m.params[p].name;
    for (const ParamRule& r : rules)
      if (r.name == name) {
        source[p].rule = long(exprs.size());
        exprs.emplace_back(r.expression, r.where);
      }
    for (int end = 0; end < 2; ++end) {
      const std::string suffix = end == 0 ? "_from" : "_to";
      if (name.size() > suffix.size() &&
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        source[p].bus_key = name.substr(0, name.size() - suffix.size()), source[p].end = end;
    }
  }
  auto name_of = [&](size_t k) {
    return element + net.buses[lines[k].from].id + "–" + net.buses[lines[k].to].id;
  };
  const Line* line = nullptr;  // the element whose rules are being evaluated
  const std::function<bool(const std::string&, double*)> lookup =
      [&](const std::string& name, double* v) { return FindAttribute(*line, name, v); };
  for (size_t k = 0; k < e.count; ++k) {
    line = &lines[k];
    auto ctx = [&] { return name_of(k) + " (" + model + ")"; };
    for (uint32_t p = 0; p < m.n_params; ++p) {
      const kron_param_spec& ps = m.params[p];
      const Source& src = source[p];
      double v = ps.default_value;
      bool given = src.rule >= 0;
      if (given) v = exprs[src.rule].Evaluate(lookup);
      if (!given) given = FindAttribute(*line, ps.name, &v);
      if (!given && !src.bus_key.empty())
        given = FindAttribute(net.buses[src.end == 0 ? line->from : line->to], src.bus_key, &v);
      if (!given && (ps.flags & KRON_PARAM_REQUIRED))
        throw Error(ctx() + ": needs parameter '" + ps.name +
                    "' (not given by a rule or the element)");
      CheckParam(ps, v, ctx);
      params[k * e.np + p] = v;
    }
  }
  Validate(m, params, e.count, name_of);
  // Laid out in depth-first order of their later end, the nodes' order: on a tree each
  // line at the bus it leads to, so that the edges' pass reads and writes the buses in
  // the nodes' order and their parents a little behind (by their earlier end, a bus's
  // lines to its later children would be read with the bus, far from those children).
  // On a tree the flows into a bus are summed from its line toward the root first, then
  // from its other lines in file order (the order the search takes its children in).
  const std::vector<size_t> order = SortedOrder(
      e.count, [&](size_t l) { return std::max(dfs[lines[l].from], dfs[lines[l].to]); });
  for (size_t k : order) {
    e.line.push_back(k);
    e.from_bus.push_back(lines[k].from);
    e.to_bus.push_back(lines[k].to);
  }
  e.params = Permuted(params, e.np, order);
  return e;
}

// How the layer's links carry values: the layer's channel, or per link the link file's
// columns period, delay, loss, burst. Refused naming the link: an impossible channel.
void SetChannels(const LayerBlock& lb, const std::vector<Line>& links, const Network& net,
                 const std::string& element, assembly::EdgeBlock* e) {
  std::vector<LinkChannel> channels(e->count, lb.channel);
  bool any = !lb.channel.ideal();
  for (size_t k = 0; k < e->count; ++k) {
    const Line& l = links[e->line[k]];
    LinkChannel& c = channels[k];
    FindAttribute(l, "period", &c.period);
    FindAttribute(l, "delay", &c.delay);
    FindAttribute(l, "loss", &c.loss);
    FindAttribute(l, "burst", &c.burst);
    if (const std::string why = assembly::ChannelProblem(c); !why.empty())
      throw Error(element + net.buses[l.from].id + "–" + net.buses[l.to].id + ": " + why);
    any |= !c.ideal();
  }
  if (any) e->channel = std::move(channels);
}

// The passive junctions (junction.h) on `buses`: one variable per quantity the lines
// carry, flagged and started like that quantity at the study's devices.
assembly::NodeBlock JunctionBlock(const assembly::System& system, const std::vector<size_t>& buses,
                                  const std::vector<uint32_t>& dfs,
                                  std::unique_ptr<assembly::Junction>* junction,
                                  std::list<BoundModel>* layouts) {
  const kron_port_spec& line_port = system.edges().front().layout.ports[0];
  std::vector<std::string> names;
  std::vector<uint32_t> flags;
  std::vector<double> nominal;
  for (uint32_t q = 0; q < line_port.n_quantities; ++q) {
    names.emplace_back(line_port.quantities[q].potential);
    flags.push_back(names.back() == "theta" ? uint32_t{KRON_VAR_ANGLE} : 0u);
    nominal.push_back(0.0);
    for (const assembly::NodeBlock& b : system.nodes()) {
      if (b.layer != "electrical" || b.layout.n_ports == 0) continue;
      const kron_port_spec& ps = b.layout.ports[0];
      for (uint32_t i = 0; i < ps.n_quantities; ++i)
        if (names.back() == ps.quantities[i].potential) {
          flags.back() = b.layout.vars[ps.quantities[i].potential_var].flags;
          nominal.back() = ps.quantities[i].struct_size >=
                                   offsetof(kron_port_quantity, nominal) + sizeof(double)
                               ? ps.quantities[i].nominal
                               : 0.0;
        }
    }
  }
  *junction = std::make_unique<assembly::Junction>(names, flags, nominal);
  const kron_model& m = (*junction)->model();
  assembly::NodeBlock blk;
  blk.model = &m;
  blk.layer = "electrical";
  blk.where = "the buses with no device";
  blk.layout = Bind(m, blk.where, layouts);
  blk.nv = blk.layout.n_vars;
  blk.count = buses.size();
  blk.role_param.fill(-1);
  const std::vector<size_t> order =
      SortedOrder(blk.count, [&](size_t k) { return dfs[buses[k]]; });
  std::vector<uint32_t> sorted(blk.count);
  for (size_t k = 0; k < blk.count; ++k) sorted[k] = uint32_t(buses[order[k]]);
  blk.bus = std::move(sorted);
  return blk;
}

}  // namespace

std::vector<size_t> SelectBuses(const Network& net, const Selector& s, const std::string& context) {
  std::vector<size_t> out;
  switch (s.kind) {
    case Selector::Kind::kIds: {
      std::set<size_t> seen;
      for (const std::string& id : s.ids) {
        const size_t b = net.BusIndex(id, context);
        if (!seen.insert(b).second) throw Error(context + ": bus '" + id + "' is listed twice");
        out.push_back(b);
      }
      break;
    }
    case Selector::Kind::kAll:
      for (size_t b = 0; b < net.buses.size(); ++b) out.push_back(b);
      break;
    case Selector::Kind::kSources:
      for (size_t b = 0; b < net.buses.size(); ++b)
        if (net.buses[b].rating > 0) out.push_back(b);
      break;
    case Selector::Kind::kLoaded:
      for (size_t b = 0; b < net.buses.size(); ++b)
        if (net.buses[b].p_load != 0) out.push_back(b);
      break;
    case Selector::Kind::kMostLoaded: {
      for (size_t b = 0; b < net.buses.size(); ++b) out.push_back(b);
      std::stable_sort(out.begin(), out.end(), [&](size_t a, size_t b) {
        return net.buses[a].p_load > net.buses[b].p_load;
      });
      if (s.count > out.size())
        throw Error(context + ": " + s.text + " asks for more buses than the network's " +
                    std::to_string(out.size()));
      out.resize(s.count);
      std::sort(out.begin(), out.end());
      break;
    }
    default:
      throw Error(context + ": selector \"" + s.text + "\" cannot be used here");
  }
  if (out.empty()) throw Error(context + ": selector \"" + s.text + "\" matches no bus");
  return out;
}

Study::Study() : impl_(std::make_unique<Impl>()) {}
Study::~Study() = default;

std::unique_ptr<Study> Study::Build(const Scenario& sc, const PluginRegistry& registry) {
  if (sc.network_path.empty())
    throw Error(sc.path + ": missing 'network' (path of the network file)");
  ImportReport report;
  Network net = ReadAnyNetwork(sc.network_path, &report);  // checked
  std::unique_ptr<Study> study = BindNetwork(std::move(net), sc, registry);
  study->impl_->import_report = std::move(report);
  return study;
}

std::unique_ptr<Study> Study::Build(Network network, const Scenario& sc,
                                    const PluginRegistry& registry) {
  CheckNetwork(network);
  return BindNetwork(std::move(network), sc, registry);
}

std::unique_ptr<Study> Study::BindNetwork(Network network, const Scenario& sc,
                                   const PluginRegistry& registry) {
  std::unique_ptr<Study> study(new Study());
  Impl& s = *study->impl_;
  s.scenario = sc;
  s.network = std::move(network);
  auto state = std::make_unique<Context::State>();
  state->events = sc.events;
  assembly::System& system = state->system;
  state->topology = std::make_shared<const Topology>(AnalyzeTopology(s.network));
  const Network& net = s.network;
  const size_t n_buses = net.buses.size();
  const io::BusNames names(net);  // what node parameter rules may name

  // Node placement: each [[node]] block puts a device on every bus it selects, and
  // several devices may share a bus (system.h); "rest" takes, on its layer, the buses no
  // other block selects.
  std::map<std::string, std::vector<uint8_t>> claimed;  // per layer: buses with a device
  std::vector<std::vector<size_t>> chosen(sc.nodes.size());
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < sc.nodes.size(); ++i) {
      const NodeBlock& nb = sc.nodes[i];
      const bool rest = nb.select.kind == Selector::Kind::kRest;
      if (rest != (pass == 1)) continue;
      std::vector<uint8_t>& own = claimed.try_emplace(nb.layer, n_buses, 0).first->second;
      if (rest) {
        for (size_t b = 0; b < n_buses; ++b)
          if (!own[b]) chosen[i].push_back(b);
        if (chosen[i].empty()) throw Error(nb.where + ": selector \"rest\" matches no bus");
      } else {
        chosen[i] = SelectBuses(net, nb.select, nb.where);
      }
      for (size_t b : chosen[i]) own[b] = 1;
    }
  }
  const std::vector<uint8_t>& electrical = claimed.try_emplace("electrical", n_buses, 0).first->second;
  std::vector<size_t> junctions;  // buses with no device: passive junctions
  for (size_t b = 0; b < n_buses; ++b)
    if (!electrical[b]) junctions.push_back(b);
  if (!junctions.empty() && net.lines.empty())
    throw Error(sc.path + ": bus '" + net.buses[junctions[0]].id +
                "' has no device and no line; add a [[node]] block that selects it");
  const std::vector<uint32_t>& dfs = state->topology->dfs_position;

  // Node blocks: one per [[node]] entry, in scenario order.
  auto& blocks = system.nodes();
  for (size_t i = 0; i < sc.nodes.size(); ++i) {
    const NodeBlock& nb = sc.nodes[i];
    const kron_model& m = registry.Require(nb.model, nb.where);
    if (m.kind != KRON_MODEL_NODE) throw Error(nb.where + ": " + nb.model + " is not a node model");
    CheckRuleNames(m, nb.params);
    assembly::NodeBlock blk;
    blk.model = &m;
    blk.layout = Bind(m, nb.where, &s.layouts, &s.plugin_log);
    CheckNodeLayout(m, blk.layout, nb.layer, nb.where);
    blk.nv = blk.layout.n_vars;
    blk.ni = blk.layout.n_inputs;
    blk.np = m.n_params;
    blk.count = chosen[i].size();
    blk.bus = std::vector<uint32_t>(chosen[i].begin(), chosen[i].end());
    std::vector<double> params(blk.count * blk.np);  // in file order
    std::vector<io::RuleValue> rules;
    std::vector<std::string> ids;  // the block's buses, listed for a rule given as a table
    std::vector<long> rule_of(blk.np, -1);
    for (uint32_t p = 0; p < m.n_params; ++p) {
      if (const ParamRule* r = FindRule(nb.params, m.params[p].name)) {
        rule_of[p] = static_cast<long>(rules.size());
        const io::RuleValue& rule = rules.emplace_back(*r);
        if (rule.table() && ids.empty())
          for (size_t b : blk.bus) ids.push_back(net.buses[b].id);
        rule.RequireWithin(ids, "the block");
      } else if (m.params[p].flags & KRON_PARAM_REQUIRED) {
        throw Error(nb.where + ": " + nb.model + " needs parameter '" + m.params[p].name + "' (" +
                    m.params[p].unit + ", " + m.params[p].doc + ")");
      }
    }
    const Bus* bus = nullptr;  // the bus whose rules are being evaluated
    const std::function<bool(const std::string&, double*)> lookup =
        [&](const std::string& name, double* v) { return names.Find(*bus, name, v); };
    for (size_t k = 0; k < blk.count; ++k) {
      bus = &net.buses[blk.bus[k]];
      for (uint32_t p = 0; p < m.n_params; ++p) {
        const double v =
            rule_of[p] >= 0 ? rules[rule_of[p]].At(bus->id, lookup) : m.params[p].default_value;
        CheckParam(m.params[p], v,
                   [&] { return nb.where + ": bus " + bus->id + " (" + nb.model + ")"; });
        params[k * blk.np + p] = v;
      }
    }
    Validate(m, params, blk.count,
             [&](size_t k) { return nb.where + ": bus " + net.buses[blk.bus[k]].id; });
    // Checked in file order (so the first bad bus reported is the first in the file);
    // laid out in depth-first order: neighbours in the feeder are neighbours in memory.
    const std::vector<size_t> order =
        SortedOrder(blk.count, [&](size_t k) { return dfs[blk.bus[k]]; });
    std::vector<uint32_t> buses(blk.count);
    for (size_t k = 0; k < blk.count; ++k) buses[k] = blk.bus[order[k]];
    blk.bus = std::move(buses);
    blk.params = Permuted(params, blk.np, order);
    blk.layer = nb.layer;
    blk.where = nb.where;
    const plugins::ModelRoles roles = plugins::RolesOf(m);
    blk.role_param = roles.param;
    blk.layer_needs = roles.layer_needs;
    blocks.push_back(std::move(blk));
  }

  // The lines: one edge model for every line of the network.
  if (!net.lines.empty()) {
    const LineBlock& lb = sc.lines;
    const std::string where = lb.where.empty() ? sc.path + ": [lines]" : lb.where;
    system.edges().push_back(BuildEdges(registry, lb.model, lb.params, where, "electrical",
                                        net.lines, net, net.source + ": line ", dfs, &s.layouts,
                                        &s.plugin_log));
  }
  // Communication layers: generated over their participants, or read from a file.
  for (const LayerBlock& lb : sc.layers) {
    const std::vector<Line> links = assembly::LayerLinks(lb, net, *state->topology);
    const std::string element = (lb.graph == "file" ? lb.file : lb.where) + ": link ";
    system.edges().push_back(BuildEdges(registry, lb.model, lb.params, lb.where, lb.name, links,
                                        net, element, dfs, &s.layouts, &s.plugin_log));
    SetChannels(lb, links, net, element, &system.edges().back());
  }

  if (!junctions.empty()) blocks.push_back(JunctionBlock(system, junctions, dfs, &s.junction, &s.layouts));

  for (const assembly::NodeBlock& b : blocks) s.node_layers.push_back(b.layer);
  std::sort(s.node_layers.begin(), s.node_layers.end());
  s.node_layers.erase(std::unique(s.node_layers.begin(), s.node_layers.end()),
                      s.node_layers.end());

  system.Finalize(assembly::BusIds(net.buses), net.lines.size());
  s.initial.reset(new Context(study.get(), std::move(state)));
  // DAPI's steady state is unique and shares power only over a connected layer: a layer
  // with a node whose model needs it (kron.roles/1) must be connected.
  for (const LayerSummary& l : study->Layers()) {
    if (l.components <= 1) continue;
    bool needed = false;
    for (const assembly::NodeBlock& b : blocks)
      needed |= b.layer == l.name && (b.layer_needs & KRON_NEED_CONNECTED_LAYER);
    if (!needed) continue;
    std::string where;
    for (const LayerBlock& lb : sc.layers)
      if (lb.name == l.name) where = lb.where + ": ";
    throw Error(where + "layer '" + l.name + "' is disconnected: its " + std::to_string(l.nodes) +
                " nodes form " + std::to_string(l.components) + " groups (containing buses " +
                l.component_buses[0] + " and " + l.component_buses[1] +
                "); a consensus such as DAPI (Theorem 4.3) needs one connected graph");
  }
  // Parameters that follow time: driven while a run integrates (schedule.h).
  assembly::BindProfiles(
      sc.profiles, net, [&](size_t b, const std::string& layer) { return s.Devices(b, layer); },
      s.initial->system());
  // Supervisors take their first step now (t = 0, on the nominal state), so that every
  // command (steady, analyze, dispatch, simulate) sees what they set.
  s.supervisors = std::make_unique<assembly::Supervisors>(*s.initial);
  s.initial->StartSupervisors();
  s.bind_warnings = s.plugin_log.Warnings();
  return study;
}

const Scenario& Study::scenario() const { return impl_->scenario; }
const Network& Study::network() const { return impl_->network; }
const ImportReport& Study::import_report() const { return impl_->import_report; }
const PluginLog& Study::plugin_log() const { return impl_->plugin_log; }
const std::vector<std::string>& Study::bind_warnings() const { return impl_->bind_warnings; }
const Context& Study::initial() const { return *impl_->initial; }
const Topology& Study::topology() const { return initial().topology(); }
bool Study::HasNode(size_t bus, const std::string& layer) const {
  return initial().HasNode(bus, layer);
}
std::string Study::NodeModel(size_t bus, const std::string& layer) const {
  return initial().NodeModel(bus, layer);
}
bool Study::NodeParam(size_t bus, const std::string& name, double* value,
                      const std::string& layer) const {
  return initial().NodeParam(bus, name, value, layer);
}
size_t Study::VariableIndex(size_t bus, const std::string& var, const std::string& layer,
                            const std::string& context) const {
  return initial().VariableIndex(bus, var, layer, context);
}
std::vector<LayerSummary> Study::Layers(bool algebraic_connectivity) const {
  return initial().Layers(algebraic_connectivity);
}
size_t Study::size() const { return initial().size(); }
std::string Study::VariableName(size_t k) const { return system().VariableName(k); }
bool Study::IsAngle(size_t k) const { return k < size() && system().angle()[k] != 0; }
const assembly::System& Study::system() const { return initial().system(); }
const assembly::Supervisors& Study::supervisors() const { return *impl_->supervisors; }
const assembly::SparsePattern& Study::pattern() const {
  std::call_once(impl_->pattern_once, [this] {
    const assembly::System& sys = system();
    impl_->pattern = std::make_unique<assembly::SparsePattern>(
        assembly::BuildPattern(long(sys.size()), sys.contrib_row(), sys.contrib_col()));
  });
  return *impl_->pattern;
}

}  // namespace kron
