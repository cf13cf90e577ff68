// What each kind of axis does to a case (sweep_axes.h).
#include "sweep_axes.h"

#include <algorithm>
#include <numeric>

#include "../assembly/param_check.h"
#include "../assembly/system.h"
#include "../io/number.h"
#include "kron/engine/error.h"

namespace kron::sweep {
namespace {

// C(n, k), or more than `cap` when it exceeds it.
double Binomial(size_t n, size_t k, double cap) {
  double c = 1;
  for (size_t i = 0; i < k && c <= cap; ++i) c = c * double(n - i) / double(i + 1);
  return std::round(c);
}

// The parameter `name` of the devices of `layer` at `bus` (of `model` when given): the
// (block, parameter index) pairs.
std::vector<std::pair<size_t, size_t>> ParamsAt(const Context& c, size_t bus,
                                                const std::string& layer, const std::string& name,
                                                const std::string& model) {
  std::vector<std::pair<size_t, size_t>> out;
  for (const auto& [bi, k] : c.Devices(bus, layer)) {
    const assembly::NodeBlock& b = c.system().nodes()[bi];
    const long p = assembly::ParamIndex(*b.model, name);
    if (p >= 0 && (model.empty() || model == b.model->id))
      out.emplace_back(bi, k * b.np + size_t(p));
  }
  return out;
}

// The same on the links of `layer` ("electrical": the lines) with both ends in `selected`
// (a flag per bus): (edge block, parameter index) pairs.
std::vector<std::pair<size_t, size_t>> EdgeParams(const Context& c,
                                                  const std::vector<uint8_t>& selected,
                                                  const std::string& layer, const std::string& name,
                                                  const std::string& model) {
  std::vector<std::pair<size_t, size_t>> out;
  const std::vector<assembly::EdgeBlock>& edges = c.system().edges();
  for (size_t bi = 0; bi < edges.size(); ++bi) {
    const assembly::EdgeBlock& e = edges[bi];
    const long p = assembly::ParamIndex(*e.model, name);
    if (e.layer != layer || p < 0 || (!model.empty() && model != e.model->id)) continue;
    for (size_t k = 0; k < e.count; ++k)
      if (selected[e.from_bus[k]] && selected[e.to_bus[k]])
        out.emplace_back(bi, k * e.np + size_t(p));
  }
  return out;
}

std::vector<uint8_t> Flags(size_t n, const std::vector<size_t>& buses) {
  std::vector<uint8_t> f(n, 0);
  for (size_t b : buses) f[b] = 1;
  return f;
}

bool IsLoad(const assembly::NodeBlock& b) {
  return b.role_param[size_t(Role::kPowerSetpoint)] >= 0 && b.role_param[size_t(Role::kDroop)] < 0;
}

}  // namespace

ResolvedAxis::ResolvedAxis(const Axis& axis, size_t index, uint64_t seed, const Study& base)
    : axis_(axis), index_(index), seed_(seed) {
  using Kind = Axis::Kind;
  const Network& net = base.network();
  const Context& c = base.initial();
  const double t_end = base.scenario().solver.t_end;
  const std::string& at = axis_.where;
  size_ = axis_.random ? axis_.draws : axis_.values.size();
  switch (axis_.kind) {
    case Kind::kParam: {
      size_t found = 0;
      std::string models;
      const std::vector<size_t> buses = SelectBuses(net, axis_.select, at);
      for (size_t b : buses)
        for (const std::string& layer : axis_.layers) {
          found += ParamsAt(c, b, layer, axis_.param, axis_.model).size();
          if (models.empty() && c.HasNode(b, layer)) models = c.NodeModel(b, layer);
        }
      for (const std::string& layer : axis_.layers)
        links_ +=
            EdgeParams(c, Flags(net.buses.size(), buses), layer, axis_.param, axis_.model).size();
      if (found > 0 && links_ > 0)
        throw Error(at + ": parameter '" + axis_.param +
                    "' belongs to both nodes and links of "
                    "the layers named: name one layer, or one model");
      if (links_ > 0 && axis_.per_bus)
        throw Error(at + ": per_bus draws are for node parameters; '" + axis_.param +
                    "' is a link's");
      if (found + links_ == 0)
        throw Error(at + ": unknown parameter '" + axis_.param + "': no device on layer " +
                    axis_.layers[0] + (axis_.layers.size() > 1 ? " (or the others listed)" : "") +
                    " at the buses '" + axis_.select.text + "' has it, nor does a link" +
                    (axis_.model.empty() ? "" : " in model " + axis_.model) +
                    (models.empty() ? "" : " (" + models + " there)"));
      break;
    }
    case Kind::kLoad: {
      bool any = false;
      for (const assembly::NodeBlock& b : c.system().nodes()) any = any || IsLoad(b);
      if (!any)
        throw Error(at +
                    ": the base scenario has no load (a device with a power setpoint and "
                    "no droop) to scale");
      break;
    }
    case Kind::kPlace: {
      buses_ = SelectBuses(net, axis_.among, at);
      if (axis_.units > buses_.size())
        throw Error(at + ": a placement of " + std::to_string(axis_.units) + " units among " +
                    std::to_string(buses_.size()) + " candidate buses ('" + axis_.among.text +
                    "')");
      bool used = false;
      for (const NodeBlock& nb : base.scenario().nodes)
        used = used || nb.select.text == axis_.replace;
      for (const LayerBlock& lb : base.scenario().layers)
        used = used || lb.select.text == axis_.replace;
      if (!used)
        throw Error(at + ": no [[node]] or [[layer]] block of the base scenario selects '" +
                    axis_.replace + "' for the placement to replace");
      if (axis_.combinations) {
        const double n = Binomial(buses_.size(), axis_.units, 1e6);
        if (n > 1e6)
          throw Error(at + ": every placement of " + std::to_string(axis_.units) + " among " +
                      std::to_string(buses_.size()) +
                      " buses is more than 10^6 cases: draw some instead (draws = N)");
        size_ = size_t(n);
      } else {
        size_ = axis_.draws;
      }
      break;
    }
    case Kind::kEventTime: {
      const size_t n_events = base.scenario().events.size();
      if (axis_.event > n_events)
        throw Error(at + ": the base scenario has " + std::to_string(n_events) +
                    " [[event]] blocks, not " + std::to_string(axis_.event));
      for (double v : axis_.values)
        if (!(v >= 0 && v <= t_end))
          throw Error(at + ": event time " + io::Num(v) +
                      " is outside [0, t_end = " + io::Num(t_end) + "]");
      break;
    }
    case Kind::kContingency: {
      if (axis_.t > t_end || axis_.restore > t_end)
        throw Error(at + ": the contingency's times must be within [0, t_end = " + io::Num(t_end) +
                    "]");
      if (axis_.element == "unit") {
        for (size_t b : SelectBuses(net, axis_.among, at))
          if (c.HasNode(b)) buses_.push_back(b);
        size_ = buses_.size();
      } else if (axis_.element == "line") {
        if (axis_.among_pairs.empty()) {
          for (const Line& l : net.lines)
            ends_.emplace_back(net.buses[l.from].id, net.buses[l.to].id);
        } else {
          for (const auto& [a, b] : axis_.among_pairs) {
            const size_t i = net.BusIndex(a, at), j = net.BusIndex(b, at);
            bool found = false;
            for (const Line& l : net.lines)
              found = found || (l.from == i && l.to == j) || (l.from == j && l.to == i);
            if (!found) throw Error(at + ": the network has no line between " + a + " and " + b);
            ends_.emplace_back(a, b);
          }
        }
        size_ = ends_.size();
      } else {
        size_t block = 0, k = 0;
        if (axis_.among_pairs.empty()) {
          // In the layer's order of its links (its file's, or as generated), not as laid out.
          for (const assembly::EdgeBlock& eb : c.system().edges()) {
            if (eb.layer != axis_.layer) continue;
            ends_.resize(eb.count);
            for (size_t e = 0; e < eb.count; ++e)
              ends_[eb.line[e]] = {net.buses[eb.from_bus[e]].id, net.buses[eb.to_bus[e]].id};
          }
          if (ends_.empty()) throw Error(at + ": layer '" + axis_.layer + "' has no link");
        } else {
          for (const auto& [a, b] : axis_.among_pairs) {
            if (!c.system().FindEdge(axis_.layer, net.BusIndex(a, at), net.BusIndex(b, at), &block,
                                     &k))
              throw Error(at + ": layer '" + axis_.layer + "' has no link between " + a + " and " +
                          b);
            ends_.emplace_back(a, b);
          }
        }
        size_ = ends_.size();
      }
      break;
    }
  }
  for (size_t b : buses_) ids_.push_back(net.buses[b].id);
  if (size_ == 0) throw Error(at + ": this axis is empty (no element to vary over)");
}

double ResolvedAxis::Value(size_t k, size_t bus_plus_one) const {
  if (!axis_.random) return axis_.values[k];
  return Draw(axis_.distribution, seed_, (uint64_t(index_) << 40) + bus_plus_one, k, axis_.where);
}

std::string ResolvedAxis::Label(size_t k) const {
  using Kind = Axis::Kind;
  switch (axis_.kind) {
    case Kind::kParam:
    case Kind::kLoad:
    case Kind::kEventTime: {
      if (axis_.per_bus) return "draw " + std::to_string(k);
      return io::Exact(Value(k, 0));
    }
    case Kind::kPlace: {
      std::string ids;
      for (size_t i : Positions(k)) ids += (ids.empty() ? "" : " ") + ids_[i];
      return ids;
    }
    case Kind::kContingency:
      return axis_.element == "unit" ? ids_[k] : ends_[k].first + "–" + ends_[k].second;
  }
  return "";
}

std::vector<size_t> ResolvedAxis::Positions(size_t k) const {
  const size_t n = buses_.size(), K = axis_.units;
  std::vector<size_t> pick;
  if (axis_.combinations) {
    // The k-th K-subset of n in lexicographic order.
    size_t next = 0;
    double rank = double(k);
    for (size_t slot = 0; slot < K; ++slot)
      for (size_t i = next; i < n; ++i) {
        const double with_i = Binomial(n - i - 1, K - slot - 1, 1e18);
        if (rank < with_i) {
          pick.push_back(i), next = i + 1;
          break;
        }
        rank -= with_i;
      }
  } else {
    // A partial Fisher–Yates shuffle on the counter (seed, axis, draw k).
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    for (size_t j = 0; j < K; ++j) {
      const size_t r = j + size_t(Uniform(seed_, uint64_t(index_) << 40, k, j) * double(n - j));
      std::swap(order[j], order[std::min(r, n - 1)]);
    }
    pick.assign(order.begin(), order.begin() + long(K));
    std::sort(pick.begin(), pick.end());
  }
  return pick;
}

std::vector<size_t> ResolvedAxis::Placement(size_t k) const {
  std::vector<size_t> buses;
  for (size_t i : Positions(k)) buses.push_back(buses_[i]);
  return buses;
}

void ResolvedAxis::Place(size_t k, Scenario* sc) const {
  Selector s;
  s.kind = Selector::Kind::kIds;
  for (size_t i : Positions(k)) s.ids.push_back(ids_[i]);
  s.text = "[placement " + std::to_string(k) + " of " + axis_.where + "]";
  for (NodeBlock& nb : sc->nodes)
    if (nb.select.text == axis_.replace) nb.select = s;
  for (LayerBlock& lb : sc->layers)
    if (lb.select.text == axis_.replace) lb.select = s;
}

void ResolvedAxis::Apply(size_t k, Context* context, double* last_event) const {
  using Kind = Axis::Kind;
  const Network& net = context->network();
  assembly::System& sys = context->system();
  switch (axis_.kind) {
    case Kind::kParam: {
      size_t set = 0;
      const std::vector<size_t> buses = SelectBuses(net, axis_.select, axis_.where);
      if (links_ > 0) {  // one value for every link (a link has no bus of its own)
        const double v = Value(k, 0);
        for (const std::string& layer : axis_.layers)
          for (const auto& [bi, p] : EdgeParams(*context, Flags(net.buses.size(), buses), layer,
                                                axis_.param, axis_.model)) {
            assembly::EdgeBlock& e = sys.edges()[bi];
            const double next = axis_.scale ? e.params[p] * v : v;
            assembly::CheckParam(e.model->params[p % e.np], next,
                                 [&] { return axis_.where + ": a link of layer " + layer; });
            e.params.mut()[p] = next, ++set;  // this context's own copy from now on
          }
      }
      for (size_t b : links_ > 0 ? std::vector<size_t>() : buses) {
        const double v = Value(k, axis_.per_bus ? b + 1 : 0);
        for (const std::string& layer : axis_.layers)
          for (const auto& [bi, p] : ParamsAt(*context, b, layer, axis_.param, axis_.model)) {
            assembly::NodeBlock& blk = sys.nodes()[bi];
            const double next = axis_.scale ? blk.params[p] * v : v;
            assembly::CheckParam(blk.model->params[p % blk.np], next,
                                 [&] { return axis_.where + ": bus " + net.buses[b].id; });
            blk.params.mut()[p] = next, ++set;
          }
      }
      if (set == 0)
        throw Error(axis_.where + ": no device of this case has parameter '" + axis_.param +
                    "' at the buses '" + axis_.select.text + "'");
      break;
    }
    case Kind::kLoad: {
      const double scale = Value(k, 0);
      for (assembly::NodeBlock& b : sys.nodes()) {
        if (!IsLoad(b)) continue;
        const size_t p = size_t(b.role_param[size_t(Role::kPowerSetpoint)]);
        std::vector<double>& params = b.params.mut();
        for (size_t i = 0; i < b.count; ++i) params[i * b.np + p] *= scale;
      }
      break;
    }
    case Kind::kPlace:
      break;  // the study itself (Place)
    case Kind::kEventTime: {
      const double t = Value(k, 0);
      context->events()[axis_.event - 1].t = t;
      *last_event = std::max(*last_event, t);
      break;
    }
    case Kind::kContingency: {
      EventSpec out, back;
      out.where = back.where = axis_.where;
      out.t = axis_.t, back.t = axis_.restore;
      if (axis_.element == "unit") {
        out.kind = EventSpec::Kind::kUnplug, out.action = "unplug";
        back.kind = EventSpec::Kind::kReplug, back.action = "replug", back.ramp = axis_.ramp;
        out.select.kind = Selector::Kind::kIds;
        out.select.ids = {ids_[k]};
        out.select.text = "[" + out.select.ids[0] + "]";
        back.select = out.select;
      } else {
        const bool line = axis_.element == "line";
        out.kind = line ? EventSpec::Kind::kTrip : EventSpec::Kind::kLinkDown;
        back.kind = line ? EventSpec::Kind::kReclose : EventSpec::Kind::kLinkUp;
        out.action = line ? "trip" : "link_down", back.action = line ? "reclose" : "link_up";
        out.layer = back.layer = line ? "electrical" : axis_.layer;
        out.ends = back.ends = {ends_[k].first, ends_[k].second};
      }
      context->events().push_back(out);
      *last_event = std::max(*last_event, out.t);
      if (axis_.restore >= 0) {
        context->events().push_back(back);
        *last_event = std::max(*last_event, back.t);
      }
      break;
    }
  }
}

}  // namespace kron::sweep
