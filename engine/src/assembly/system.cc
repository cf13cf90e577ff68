#include "system.h"

#include <algorithm>
#include <cstddef>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string_view>

#include "kron/engine/error.h"

namespace kron::assembly {

void System::Finalize(BusIds bus_ids, size_t n_lines) {
  // The structure is written here and in WireInputs only, through the writable view
  // (name_w) of each Shared vector; every copy of the System shares it after.
  auto& angle_w = angle_.mut();
  auto& nominal_w = nominal_.mut();
  auto& var_bus_w = var_bus_.mut();
  auto& var_block_w = var_block_.mut();
  auto& declared_differential_w = declared_differential_.mut();
  auto& bus_pot_w = bus_pot_.mut();
  auto& line_block_w = line_block_.mut();
  auto& line_instance_w = line_instance_.mut();
  auto& bus_line_start_w = bus_line_start_.mut();
  auto& bus_line_w = bus_line_.mut();
  bus_ids_ = bus_ids;
  const BusIds& bus_ids_w = bus_ids_;
  const size_t n_buses = bus_ids_w.size();
  if (n_lines >= size_t(std::numeric_limits<int32_t>::max()))
    throw Error("the network has " + std::to_string(n_lines) + " lines, more than the 2^31 - 1 " +
                "the system can number");

  // Variables: block after block, instance-major.
  n_ = 0;
  for (NodeBlock& b : nodes_) {
    b.var0 = n_;
    n_ += b.count * b.nv;
  }
  differential_.assign(n_, 0);
  angle_w.assign(n_, 0);
  nominal_w.assign(n_, 0.0);
  var_bus_w.assign(n_, -1);
  var_block_w.assign(n_, -1);

  // Port quantities per bus, by layer and potential name ("electrical/theta"): the
  // primary device's potential, balance row and flow coefficient (see system.h).
  struct Port {
    std::vector<long> pot, row;
    std::vector<double> coef;
    std::vector<uint8_t> rank;  // 3 owner, 2 differential potential, 1 other
    std::vector<uint8_t> carried;  // an edge at the bus reads the quantity
  };
  std::map<std::string, Port> ports;
  auto describe = [&](long g) {
    const NodeBlock& b = nodes_[var_block_w[g]];
    return std::string(b.model->id) + " (" + b.where + ")";
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t bi = 0; bi < nodes_.size(); ++bi) {
      NodeBlock& b = nodes_[bi];
      std::vector<NodeBlock::Alias> aliases;
      std::vector<Port*> port_of;  // per port quantity
      for (uint32_t q = 0; b.layout.n_ports > 0 && q < b.layout.ports[0].n_quantities; ++q)
        port_of.push_back(&ports[b.layer + "/" + b.layout.ports[0].quantities[q].potential]);
      for (size_t k = 0; k < b.count; ++k) {
        const size_t g = b.var0 + k * b.nv;
        for (size_t v = 0; pass == 0 && v < b.nv; ++v) {
          differential_[g + v] = b.layout.vars[v].kind == KRON_VAR_DIFFERENTIAL;
          angle_w[g + v] = (b.layout.vars[v].flags & KRON_VAR_ANGLE) != 0;
          var_bus_w[g + v] = int32_t(b.bus[k]);
          var_block_w[g + v] = int32_t(bi);
        }
        for (uint32_t q = 0; q < port_of.size(); ++q) {
          const kron_port_quantity& pq = b.layout.ports[0].quantities[q];
          Port& port = *port_of[q];
          const size_t bus = b.bus[k];
          const long pot = long(g) + pq.potential_var;
          if (pass == 0) {
            if (port.pot.empty()) {
              port.pot.assign(n_buses, -1);
              port.row.assign(n_buses, -1);
              port.coef.assign(n_buses, 0.0);
              port.rank.assign(n_buses, 0);
              port.carried.assign(n_buses, 0);
            }
            if (pq.flow_coef == 0 || !std::isfinite(pq.flow_coef))
              throw Error(b.where + ": " + b.model->id + ": port quantity '" + pq.potential +
                          "' has flow coefficient " + std::to_string(pq.flow_coef) +
                          " (must be finite and non-zero)");
            const bool differential = differential_[size_t(pot)];
            const uint8_t rank = differential && pq.potential_var != pq.flow_row ? 3
                                 : differential                                   ? 2
                                                                                  : 1;
            if (rank == 3 && port.rank[bus] == 3)
              throw Error("bus " + bus_ids_w[bus] + ": two devices own the potential '" +
                          pq.potential +
                          "' (each has a differential equation of its own for it, so it would "
                          "be over-determined): " +
                          describe(port.pot[bus]) + " and " + describe(pot) +
                          "; at most one owner per bus (one machine, one voltage droop)");
            if (rank > port.rank[bus]) {
              port.pot[bus] = pot;
              port.row[bus] = long(g) + pq.flow_row;
              port.coef[bus] = pq.flow_coef;
              port.rank[bus] = rank;
            }
            nominal_w[size_t(pot)] = NominalOf(pq);
          } else if (port.pot[bus] != pot) {
            aliases.push_back({k, size_t(pq.potential_var), size_t(pq.flow_row), port.pot[bus],
                               port.row[bus], port.coef[bus] / pq.flow_coef});
            if (differential_[size_t(pot)]) differential_[size_t(port.pot[bus])] = 1;
            differential_[size_t(pot)] = 0;
          }
        }
      }
      if (pass == 1) b.aliases = std::move(aliases);
    }
  }
  declared_differential_w = differential_;
  for (NodeBlock& b : nodes_) {
    b.in_service.assign(b.count, 1);
    b.out.clear();
    std::vector<int>& held_var = b.held_var.mut();
    held_var.resize(b.nv);
    for (size_t v = 0; v < b.nv; ++v) held_var[v] = int(v);
    for (uint32_t p = 0; b.layer == "electrical" && p < b.layout.n_ports; ++p)
      for (uint32_t q = 0; q < b.layout.ports[p].n_quantities; ++q) {
        const kron_port_quantity& pq = b.layout.ports[p].quantities[q];
        held_var[pq.flow_row] = -1;
        if (pq.potential_var != pq.flow_row) held_var[pq.potential_var] = pq.flow_row;
      }
  }
  if (ports.count("electrical/theta")) {
    const std::vector<long>& theta = ports["electrical/theta"].pot;
    bus_pot_w.assign(theta.begin(), theta.end());
  } else {
    bus_pot_w.assign(n_buses, -1);
  }
  WireInputs(n_buses);

  // Edges: gather potentials from, and scatter flows into, the node ports.
  std::map<std::string, std::vector<uint8_t>> touched;  // per layer: buses with an edge
  line_block_w.assign(n_lines, -1);
  line_instance_w.assign(n_lines, -1);
  for (size_t ei = 0; ei < edges_.size(); ++ei) {
    EdgeBlock& e = edges_[ei];
    const size_t w = 2 * e.nq;
    std::vector<int32_t>& pot = e.pot.mut();
    std::vector<int32_t>& row = e.row.mut();
    std::vector<double>& coef = e.coef.mut();
    pot.assign(e.count * w, -1);
    row.assign(e.count * w, -1);
    coef.assign(e.count * w, 0.0);
    std::vector<Port*> port_of(e.nq, nullptr);  // per quantity; null: no device has it
    for (size_t q = 0; q < e.nq; ++q) {
      const auto it = ports.find(e.layer + "/" + e.layout.ports[0].quantities[q].potential);
      if (it != ports.end()) port_of[q] = &it->second;
    }
    std::vector<uint8_t>& touched_here = touched.try_emplace(e.layer, n_buses, 0).first->second;
    for (size_t k = 0; k < e.count; ++k) {
      if (e.layer == "electrical") {
        line_block_w[e.line[k]] = int32_t(ei);
        line_instance_w[e.line[k]] = int32_t(k);
      }
      for (size_t q = 0; q < e.nq; ++q) {
        Port* port = port_of[q];
        for (int end = 0; end < 2; ++end) {
          const size_t bus = end == 0 ? e.from_bus[k] : e.to_bus[k];
          if (port == nullptr || port->pot[bus] < 0)
            throw Error(std::string(e.model->id) + " on line " + bus_ids_w[e.from_bus[k]] + "–" +
                        bus_ids_w[e.to_bus[k]] + ": no device at bus " + bus_ids_w[bus] +
                        " has the port quantity '" +
                        e.layout.ports[0].quantities[q].potential + "'");
          port->carried[bus] = 1;
          touched_here[bus] = 1;
          pot[k * w + end * e.nq + q] = int32_t(port->pot[bus]);
          row[k * w + end * e.nq + q] = int32_t(port->row[bus]);
          coef[k * w + end * e.nq + q] = port->coef[bus];
        }
      }
    }
    if (row == pot) std::vector<int32_t>().swap(row);
    if (std::all_of(coef.begin(), coef.end(), [](double c) { return c == 1.0; }))
      std::vector<double>().swap(coef);
    e.in_service.assign(e.count, 1);
    e.out.clear();
  }
  // The DC network linearizes every edge at the nominal potentials: a model that cannot
  // be evaluated there is refused now, not at the first solve.
  std::vector<double> flow0;
  for (const EdgeBlock& e : edges_)
    ForNominalChunks(e, &flow0, [](size_t, size_t, const double*) {});

  // A device's port quantity must be one the edges at its bus carry (a voltage port on
  // a bus of inductive lines would receive no flow).
  for (const NodeBlock& b : nodes_) {
    auto it = touched.find(b.layer);
    if (it == touched.end() || b.layout.n_ports == 0) continue;
    std::vector<const Port*> port_of;  // per port quantity
    for (uint32_t q = 0; q < b.layout.ports[0].n_quantities; ++q)
      port_of.push_back(&ports[b.layer + "/" + b.layout.ports[0].quantities[q].potential]);
    for (size_t k = 0; k < b.count; ++k) {
      if (!it->second[b.bus[k]]) continue;  // no edge there: nothing to carry
      for (uint32_t q = 0; q < port_of.size(); ++q)
        if (!port_of[q]->carried[b.bus[k]])
          throw Error(b.where + ": bus " + bus_ids_w[b.bus[k]] + ": the port of " + b.model->id +
                      " names the quantity '" + b.layout.ports[0].quantities[q].potential +
                      "', which the edges of layer '" + b.layer + "' at this bus do not carry");
    }
  }

  // The lines at each bus, for injections at a few buses.
  bus_line_start_w.assign(n_buses + 1, 0);
  for (const EdgeBlock& e : edges_)
    for (size_t k = 0; e.layer == "electrical" && k < e.count; ++k)
      ++bus_line_start_w[e.from_bus[k] + 1], ++bus_line_start_w[e.to_bus[k] + 1];
  for (size_t b = 0; b < n_buses; ++b) bus_line_start_w[b + 1] += bus_line_start_w[b];
  bus_line_w.assign(bus_line_start_w[n_buses], 0);
  std::vector<uint32_t> fill(bus_line_start_w.begin(), bus_line_start_w.end() - 1);
  for (const EdgeBlock& e : edges_)
    for (size_t k = 0; e.layer == "electrical" && k < e.count; ++k)
      bus_line_w[fill[e.from_bus[k]]++] = bus_line_w[fill[e.to_bus[k]]++] = uint32_t(e.line[k]);

  // Contributions: node local blocks and input blocks, then edge blocks, then the alias
  // rows. An alias's row lands in the balance row, its column on the owner's.
  if (n_ >= size_t(std::numeric_limits<int32_t>::max()))
    throw Error("the study has " + std::to_string(n_) + " variables, more than the 2^31 - 1 " +
                "its Jacobian can number");
  std::vector<int32_t> contrib_row, contrib_col;
  size_t contributions = 0;  // reserved at once: no copy while the lists grow
  for (const NodeBlock& b : nodes_)
    contributions += b.count * b.nv * (b.nv + b.ni) + 2 * b.aliases.size();
  for (const EdgeBlock& e : edges_) contributions += e.count * 4 * e.nq * e.nq;
  contrib_row.reserve(contributions);
  contrib_col.reserve(contributions);
  for (NodeBlock& b : nodes_) {
    b.contrib0 = contrib_row.size();
    std::vector<long> row(b.count * b.nv), col(b.count * b.nv);
    for (size_t g = 0; g < row.size(); ++g) row[g] = col[g] = long(b.var0 + g);
    for (const NodeBlock::Alias& a : b.aliases)
      row[a.k * b.nv + a.flow] = a.row, col[a.k * b.nv + a.var] = a.owner;
    for (size_t k = 0; k < b.count; ++k)
      for (size_t i = 0; i < b.nv; ++i)
        for (size_t j = 0; j < b.nv; ++j) {
          contrib_row.push_back(int32_t(row[k * b.nv + i]));
          contrib_col.push_back(int32_t(col[k * b.nv + j]));
        }
    for (size_t k = 0; k < b.count; ++k)
      for (size_t i = 0; i < b.nv; ++i)
        for (size_t j = 0; j < b.ni; ++j) {
          contrib_row.push_back(int32_t(row[k * b.nv + i]));
          contrib_col.push_back(int32_t(b.input_src[k * b.ni + j]));  // -1: not in the pattern
        }
  }
  edge_contrib0_ = contrib_row.size();
  for (EdgeBlock& e : edges_) {
    e.contrib0 = contrib_row.size();
    const size_t w = 2 * e.nq;
    for (size_t k = 0; k < e.count; ++k)
      for (size_t i = 0; i < w; ++i)
        for (size_t j = 0; j < w; ++j) {
          contrib_row.push_back(e.rows()[k * w + i]);
          contrib_col.push_back(int32_t(e.pot[k * w + j]));
        }
  }
  alias_contrib0_ = contrib_row.size();
  for (const NodeBlock& b : nodes_)
    for (const NodeBlock::Alias& a : b.aliases) {
      const auto g = int32_t(b.var0 + a.k * b.nv);
      contrib_row.insert(contrib_row.end(), {int32_t(g + a.flow), int32_t(g + a.flow)});
      contrib_col.insert(contrib_col.end(), {int32_t(g + a.var), int32_t(a.owner)});
    }
  contrib_row_ = std::move(contrib_row);
  contrib_col_ = std::move(contrib_col);
  channels_.Bind(edges_);
}

int System::NodeJacobian(const NodeBlock& b, const kron_batch& batch, double t, double* d_y,
                         double* d_yp, double* d_in) {
  if (b.model->jacobian) return b.model->jacobian(b.model->model_data, &batch, t, d_y, d_yp, d_in);
  return NodeJacobianByDifferences(*b.model, batch, b.nv, b.ni, t, d_y, d_yp, d_in, fd_);
}

int System::EdgeJacobian(const EdgeBlock& e, const kron_batch& batch, double t, double* d,
                         FiniteDifferenceScratch& fd) {
  if (e.model->jacobian)
    return e.model->jacobian(e.model->model_data, &batch, t, d, nullptr, nullptr);
  return EdgeJacobianByDifferences(*e.model, batch, e.nq, t, d, fd);
}

template <class F>
void System::ForNominalChunks(const EdgeBlock& e, std::vector<double>* flow0, F&& f) const {
  const size_t w = 2 * e.nq;
  std::vector<double> d0(kChunk * w * w);
  if (flow0) flow0->resize(kChunk * w);
  for (size_t k0 = 0; k0 < e.count; k0 += kChunk) {
    const size_t k1 = std::min(e.count, k0 + kChunk);
    if (NominalLinearization(e, k0, k1, flow0 ? flow0->data() : nullptr, d0.data()) != 0)
      throw Error(std::string(e.model->id) + ": evaluation at the nominal potentials failed");
    f(k0, k1, d0.data());
  }
}

void System::WireInputs(size_t n_buses) {
  auto& bus_node_start_w = bus_node_start_.mut();
  auto& bus_node_w = bus_node_.mut();
  const BusIds& bus_ids_w = bus_ids_;
  // The nodes at each bus (one per layer).
  bus_node_start_w.assign(n_buses + 1, 0);
  for (const NodeBlock& b : nodes_)
    for (size_t k = 0; k < b.count; ++k) ++bus_node_start_w[b.bus[k] + 1];
  for (size_t i = 0; i < n_buses; ++i) bus_node_start_w[i + 1] += bus_node_start_w[i];
  bus_node_w.assign(bus_node_start_w[n_buses], {0, 0});
  std::vector<uint32_t> fill(bus_node_start_w.begin(), bus_node_start_w.end() - 1);
  for (size_t bi = 0; bi < nodes_.size(); ++bi)
    for (size_t k = 0; k < nodes_[bi].count; ++k)
      bus_node_w[fill[nodes_[bi].bus[k]]++] = {uint32_t(bi), uint32_t(k)};
  auto at = [&](size_t bus) {
    return std::vector<std::pair<size_t, size_t>>(
        bus_node_w.begin() + long(bus_node_start_w[bus]),
        bus_node_w.begin() + long(bus_node_start_w[bus + 1]));
  };
  std::vector<std::vector<uint8_t>> consumed(nodes_.size());  // per block: instance × output
  for (size_t bi = 0; bi < nodes_.size(); ++bi)
    consumed[bi].assign(nodes_[bi].count * nodes_[bi].layout.n_outputs, 0);
  for (size_t bi = 0; bi < nodes_.size(); ++bi) {
    NodeBlock& b = nodes_[bi];
    std::vector<int32_t>& input_src = b.input_src.mut();
    std::vector<uint8_t>& input_dot = b.input_dot.mut();
    std::vector<double>& input_gain = b.input_gain.mut();
    std::vector<std::pair<long, size_t>>& input_gain_param = b.input_gain_param.mut();
    input_src.assign(b.count * b.ni, -1);
    input_dot.assign(b.count * b.ni, 0);
    input_gain.assign(b.count * b.ni, 1.0);
    input_gain_param.assign(b.count * b.ni, {-1, 0});
    for (size_t k = 0; k < b.count; ++k) {
      for (size_t j = 0; j < b.ni; ++j) {
        const std::string_view name = b.layout.inputs[j].name;
        const NodeBlock* found = nullptr;  // the node already wired to this input
        for (const auto& [oi, ok] : at(b.bus[k])) {
          if (oi == bi && ok == k) continue;
          const NodeBlock& o = nodes_[oi];
          for (uint32_t q = 0; q < o.layout.n_outputs; ++q) {
            const kron_output_spec& out = o.layout.outputs[q];
            if (name != out.name) continue;
            // Through aliases, the devices at a bus may offer the same quantity (the
            // frequency θ' of the bus): one source, not two.
            const int32_t src = int32_t(Canonical(o.var0 + ok * o.nv + size_t(out.var)));
            const bool same = found != nullptr && src == input_src[k * b.ni + j] &&
                              out.derivative == input_dot[k * b.ni + j] &&
                              (out.struct_size < offsetof(kron_output_spec, gain_param) +
                                                     sizeof(int32_t) ||
                               (out.gain == 1.0 && out.gain_param < 0)) &&
                              input_gain[k * b.ni + j] == 1.0 &&
                              input_gain_param[k * b.ni + j].first < 0;
            if (same) {
              consumed[oi][ok * o.layout.n_outputs + q] = 1;
              continue;
            }
            if (found != nullptr) {
              auto describe = [](const NodeBlock& d) {
                return std::string(d.model->id) + " on layer '" + d.layer + "'";
              };
              throw Error("bus " + bus_ids_w[b.bus[k]] + ": input '" + std::string(name) +
                          "' of " + b.model->id + " matches the outputs of both " +
                          describe(*found) + " and " + describe(o));
            }
            found = &o;
            input_src[k * b.ni + j] = src;
            input_dot[k * b.ni + j] = out.derivative != 0;
            // ABI 1.1 gains; the parameter is read at each evaluation (events change it).
            if (out.struct_size >= offsetof(kron_output_spec, gain_param) + sizeof(int32_t)) {
              input_gain[k * b.ni + j] = out.gain;
              if (out.gain_param >= 0)
                input_gain_param[k * b.ni + j] = {long(oi), ok * o.np + size_t(out.gain_param)};
            }
            consumed[oi][ok * o.layout.n_outputs + q] = 1;
          }
        }
      }
    }
    // Gains of 1 with no parameter (the usual wiring) are not held (InputGain).
    const bool unit = std::all_of(input_gain.begin(), input_gain.end(),
                                  [](double g) { return g == 1.0; }) &&
                      std::all_of(input_gain_param.begin(), input_gain_param.end(),
                                  [](const auto& gp) { return gp.first < 0; });
    if (unit) {
      b.input_gain = std::vector<double>();
      b.input_gain_param = std::vector<std::pair<long, size_t>>();
    }
  }
  // A controller (a node off the electrical layer) whose outputs reach nothing is placed
  // where it has nothing to control.
  for (size_t bi = 0; bi < nodes_.size(); ++bi) {
    const NodeBlock& b = nodes_[bi];
    if (b.layer == "electrical") continue;
    for (size_t k = 0; k < b.count; ++k)
      for (uint32_t q = 0; q < b.layout.n_outputs; ++q)
        if (!consumed[bi][k * b.layout.n_outputs + q])
          throw Error("bus " + bus_ids_w[b.bus[k]] + ": the output '" + b.layout.outputs[q].name +
                      "' of " + b.model->id + " (layer '" + b.layer +
                      "') reaches nothing: no other node at this bus has an input '" +
                      b.layout.outputs[q].name + "'");
  }
}

void System::EnsureScratch() {
  if (scratch_ready_) return;
  for (NodeBlock& b : nodes_) {
    b.inputs.assign(b.count * b.ni, 0.0);
    b.d_in.assign(b.count * b.nv * b.ni, 0.0);
  }
  size_t chunk = 0;  // the widest edge block's chunk of potentials
  for (const EdgeBlock& e : edges_) chunk = std::max(chunk, kChunk * 2 * e.nq);
  chunk_pots_.assign(chunk, 0.0);
  chunk_flows_.assign(chunk, 0.0);
  size_t jac = kChunk;  // the widest chunk of contributions (the aliases': kChunk)
  for (const NodeBlock& b : nodes_) jac = std::max(jac, kChunk * b.nv * std::max(b.nv, b.ni));
  for (const EdgeBlock& e : edges_) jac = std::max(jac, kChunk * 4 * e.nq * e.nq);
  chunk_dy_.assign(jac, 0.0);
  chunk_dyp_.assign(jac, 0.0);
  for (NodeBlock& b : nodes_) {
    if (b.aliases.empty()) continue;
    b.y_local.assign(b.count * b.nv, 0.0);
    b.yp_local.assign(b.count * b.nv, 0.0);
    b.alias_res.assign(b.aliases.size(), 0.0);
  }
  scratch_ready_ = true;
}

void System::GatherInputs(NodeBlock& b, const double* y, const double* yp) {
  EnsureScratch();
  for (size_t k = 0; k < b.count; ++k)
    for (size_t j = 0; j < b.ni; ++j) {
      const long src = b.input_src[k * b.ni + j];
      b.inputs[k * b.ni + j] =
          src < 0 ? b.layout.inputs[j].unconnected_value
                  : InputGain(b, k * b.ni + j) * (b.input_dot[k * b.ni + j] ? yp[src] : y[src]);
    }
}

int System::EvaluateViews(EdgeBlock& e, double t, const double* y, double* d) {
  const size_t w = 2 * e.nq, nq = e.nq;
  const bool jacobian = d != nullptr;
  // The from ends' views into pots, the to ends' after them: one call each.
  e.pots.resize(e.count * w);
  std::vector<double>& to = e.pots_to;
  to.resize(e.count * w);
  for (size_t k = 0; k < e.count; ++k) {
    const bool ideal = e.channel[k].ideal(), own_live = !e.channel[k].own_sent || ideal;
    for (size_t j = 0; j < w; ++j) {
      const double live = y[e.pot[k * w + j]];
      const bool from_own = j < nq;
      e.pots[k * w + j] = ideal || (from_own && own_live) ? live : e.view[(k * 2) * w + j];
      to[k * w + j] = ideal || (!from_own && own_live) ? live : e.view[(k * 2 + 1) * w + j];
    }
  }
  kron_batch a{sizeof(kron_batch), e.count, e.params.data(), e.pots.data(), nullptr, nullptr,
               e.layout.host};
  kron_batch b = a;
  b.y = to.data();
  if (jacobian) {
    e.d_to.resize(e.count * w * w);
    if (int rc = EdgeJacobian(e, a, t, d, fd_)) return rc;
    if (int rc = EdgeJacobian(e, b, t, e.d_to.data(), fd_)) return rc;
  } else {
    e.flows.resize(e.count * w);
    if (int rc = e.model->residual(e.model->model_data, &a, t, e.flows.data())) return rc;
    e.flows_to.resize(e.count * w);
    if (int rc = e.model->residual(e.model->model_data, &b, t, e.flows_to.data())) return rc;
    for (size_t k = 0; k < e.count; ++k)
      std::copy_n(e.flows_to.begin() + long(k * w + nq), nq, e.flows.begin() + long(k * w + nq));
  }
  // Each end keeps the flow into itself, with the derivatives by its live potentials only;
  // an end that has heard nothing carries no flow.
  for (size_t k = 0; k < e.count; ++k) {
    const bool ideal = e.channel[k].ideal(), own_live = !e.channel[k].own_sent || ideal;
    for (size_t end = 0; end < 2; ++end) {
      const bool heard = ideal || e.heard[k * 2 + end];
      for (size_t i = end * nq; i < (end + 1) * nq; ++i) {
        if (!jacobian) {
          if (!heard) e.flows[k * w + i] = 0.0;
          continue;
        }
        for (size_t j = 0; j < w; ++j) {
          const size_t at = (k * w + i) * w + j;
          const bool live = ideal || ((j < nq) == (end == 0) && own_live);
          const double v = end == 0 ? d[at] : e.d_to[at];
          d[at] = heard && live ? v : 0.0;
        }
      }
    }
  }
  return 0;
}

template <class Sink>
int System::EvaluateEdges(EdgeBlock& e, double t, const double* y, bool jacobian, Sink&& sink) {
  const size_t w = 2 * e.nq;
  if (channels_.active() && !e.channel.empty() && !linear_edges_) {
    // The ends' views of a communication layer: the whole block at once.
    std::vector<double> d(jacobian ? e.count * w * w : 0);
    if (int rc = EvaluateViews(e, t, y, jacobian ? d.data() : nullptr)) return rc;
    double* values = jacobian ? d.data() : e.flows.data();
    const size_t per = jacobian ? w * w : w;  // values per instance
    for (size_t k : e.out) std::fill_n(values + k * per, per, 0.0);
    sink(size_t(0), e.count, values);
    return 0;
  }
  // Chunk by chunk: its potentials and flows stay in the first-level caches between the
  // gather, the plugin's batch and the scatter.
  auto out = e.out.begin();  // in increasing order
  for (size_t k0 = 0; k0 < e.count; k0 += kChunk) {
    const size_t k1 = std::min(e.count, k0 + kChunk), m = (k1 - k0) * w;
    double* pots = chunk_pots_.data();
    double* flows = chunk_flows_.data();
    double* dk = jacobian ? chunk_dy_.data() : nullptr;
    const int32_t* pot = e.pot.data() + k0 * w;
    for (size_t j = 0; j < m; ++j) pots[j] = y[pot[j]];
    if (dk) std::fill_n(dk, m * w, 0.0);
    if (linear_edges_ && e.layer == "electrical") {
      // flow = flow0 + d0 · (potentials − nominal)
      if (dk) {
        if (int rc = NominalLinearization(e, k0, k1, nullptr, dk)) return rc;
      } else {
        chunk_flow0_.resize(m), chunk_d0_.resize(m * w);
        const double* d0 = chunk_d0_.data();
        if (int rc = NominalLinearization(e, k0, k1, chunk_flow0_.data(), chunk_d0_.data()))
          return rc;
        const double* nominal = nominal_.get().data();
        for (size_t i = 0; i < m; ++i) {
          double f = chunk_flow0_[i];
          const size_t k = i / w;
          for (size_t j = 0; j < w; ++j)
            f += d0[i * w + j] * (pots[k * w + j] - nominal[pot[k * w + j]]);
          flows[i] = f;
        }
      }
    } else {
      kron_batch batch{sizeof(kron_batch), k1 - k0, e.params.data() + k0 * e.np, pots,
                       nullptr,            nullptr, e.layout.host};
      const int rc = dk ? EdgeJacobian(e, batch, t, dk, fd_)
                        : e.model->residual(e.model->model_data, &batch, t, flows);
      if (rc) return rc;
    }
    for (; out != e.out.end() && *out < k1; ++out)
      std::fill_n(dk ? dk + (*out - k0) * w * w : flows + (*out - k0) * w, dk ? w * w : w, 0.0);
    sink(k0, k1, dk ? dk : flows);
  }
  return 0;
}

kron_batch System::Batch(NodeBlock& b, const double* y, const double* yp) {
  GatherInputs(b, y, yp);
  kron_batch batch{sizeof(kron_batch), b.count,     b.params.data(), y + b.var0,
                   yp + b.var0,        b.inputs.data(), b.layout.host};
  if (b.aliases.empty()) return batch;
  std::copy_n(y + b.var0, b.count * b.nv, b.y_local.begin());
  std::copy_n(yp + b.var0, b.count * b.nv, b.yp_local.begin());
  for (const NodeBlock::Alias& a : b.aliases) {
    b.y_local[a.k * b.nv + a.var] = y[a.owner];
    b.yp_local[a.k * b.nv + a.var] = yp[a.owner];
  }
  batch.y = b.y_local.data();
  batch.yp = b.yp_local.data();
  return batch;
}

void System::HeldResidual(const NodeBlock& b, const double* y, double* res) const {
  for (size_t k : b.out) {
    const size_t g = b.var0 + k * b.nv;
    for (size_t r = 0; r < b.nv; ++r) {
      const int v = b.held_var[r];
      res[g + r] = v < 0 ? 0.0 : y[g + v] - b.hold[k * b.nv + v];
    }
  }
}

double System::NominalOf(const kron_port_quantity& pq) {
  const size_t need = offsetof(kron_port_quantity, nominal) + sizeof(double);
  return pq.struct_size >= need ? pq.nominal : 0.0;
}

void System::SetBusInService(size_t bus, bool on, const double* y) {
  for (size_t q = bus_node_start_[bus]; q < bus_node_start_[bus + 1]; ++q) {
    NodeBlock& b = nodes_[bus_node_[q].first];
    const size_t k = bus_node_[q].second;
    b.in_service[k] = on;
    if (on) continue;
    if (b.hold.empty()) b.hold.assign(b.count * b.nv, 0.0);
    std::copy_n(y + b.var0 + k * b.nv, b.nv, b.hold.begin() + long(k * b.nv));
  }
  UpdateService();
}

bool System::BusInService(size_t bus) const {
  for (size_t q = bus_node_start_[bus]; q < bus_node_start_[bus + 1]; ++q)
    if (!nodes_[bus_node_[q].first].in_service[bus_node_[q].second]) return false;
  return true;
}

void System::SetEdgeInService(size_t block, size_t k, bool on) {
  edges_[block].in_service[k] = on;
  UpdateService();
}

bool System::FindEdge(const std::string& layer, size_t a, size_t b, size_t* block,
                      size_t* k) const {
  for (size_t ei = 0; ei < edges_.size(); ++ei) {
    const EdgeBlock& e = edges_[ei];
    if (e.layer != layer) continue;
    for (size_t i = 0; i < e.count; ++i)
      if ((e.from_bus[i] == a && e.to_bus[i] == b) || (e.from_bus[i] == b && e.to_bus[i] == a))
        return *block = ei, *k = i, true;
  }
  return false;
}

void System::SetLineInService(size_t l, bool on) {
  if (line_block_[l] >= 0) SetEdgeInService(size_t(line_block_[l]), size_t(line_instance_[l]), on);
}

bool System::LineInService(size_t l) const {
  return line_block_[l] < 0 || edges_[line_block_[l]].in_service[line_instance_[l]];
}

void System::UpdateService() {
  differential_ = declared_differential_.get();
  for (NodeBlock& b : nodes_) {
    b.out.clear();
    for (size_t k = 0; k < b.count; ++k) {
      if (b.in_service[k]) continue;
      b.out.push_back(k);
      std::fill_n(differential_.begin() + long(b.var0 + k * b.nv), b.nv, 0);
    }
  }
  // A link of a communication layer is down while the node at either end is out.
  for (EdgeBlock& e : edges_) {
    e.out.clear();
    for (size_t k = 0; k < e.count; ++k) {
      bool on = e.in_service[k];
      if (e.layer != "electrical")
        on = on && BusInService(e.from_bus[k]) && BusInService(e.to_bus[k]);
      if (!on) e.out.push_back(k);
    }
  }
}

int System::Residual(double t, const double* y, const double* yp, double* res) {
  EnsureScratch();
  schedule_.Apply(nodes_, t);
  channels_.Apply(edges_, t);
  for (NodeBlock& b : nodes_) {
    const kron_batch batch = Batch(b, y, yp);
    if (int rc = b.model->residual(b.model->model_data, &batch, t, res + b.var0))
      return Failed(*b.model, b.where, "residual", rc);
    HeldResidual(b, y, res);
    for (size_t i = 0; i < b.aliases.size(); ++i) {
      const NodeBlock::Alias& a = b.aliases[i];
      const size_t g = b.var0 + a.k * b.nv;
      b.alias_res[i] = b.in_service[a.k] ? res[g + a.flow] : 0.0;  // out: it adds nothing
      res[g + a.flow] = y[g + a.var] - y[a.owner];
    }
  }
  // The aliases' rows join their balance rows once every block has written its own.
  for (const NodeBlock& b : nodes_)
    for (size_t i = 0; i < b.aliases.size(); ++i)
      res[b.aliases[i].row] += b.aliases[i].scale * b.alias_res[i];
  for (EdgeBlock& e : edges_) {
    const size_t w = 2 * e.nq;
    auto scatter = [&](size_t k0, size_t k1, const double* flows) {
      const size_t m = (k1 - k0) * w;
      const int32_t* row = e.rows() + k0 * w;
      if (e.coef.empty()) {
        for (size_t j = 0; j < m; ++j) res[row[j]] += flows[j];
      } else {
        const double* coef = e.coef.data() + k0 * w;
        for (size_t j = 0; j < m; ++j) res[row[j]] += coef[j] * flows[j];
      }
    };
    if (int rc = EvaluateEdges(e, t, y, false, scatter))
      return Failed(*e.model, e.layer, "flows", rc);
  }
  return 0;
}

int System::NodeContributions(NodeBlock& b, double t, const double* y, const double* yp,
                              const JacobianSink& sink) {
  const kron_batch all = Batch(b, y, yp);
  const size_t nv = b.nv, ni = b.ni, local = nv * nv;
  double* dy = chunk_dy_.data();
  double* dyp = chunk_dyp_.data();
  // The local blocks, with those of instances out of service holding their variables.
  auto out = b.out.begin();  // in increasing order, as the aliases are
  auto alias = b.aliases.begin();
  for (size_t k0 = 0; k0 < b.count; k0 += kChunk) {
    const size_t k1 = std::min(b.count, k0 + kChunk), m = (k1 - k0) * local;
    kron_batch batch = all;
    batch.count = k1 - k0;
    batch.params += k0 * b.np, batch.y += k0 * nv, batch.yp += k0 * nv;
    if (batch.inputs) batch.inputs += k0 * ni;
    std::fill_n(dy, m, 0.0), std::fill_n(dyp, m, 0.0);
    if (int rc = NodeJacobian(b, batch, t, dy, dyp, b.d_in.data() + k0 * nv * ni))
      return Failed(*b.model, b.where, "Jacobian", rc);
    for (; out != b.out.end() && *out < k1; ++out) {
      const size_t at = (*out - k0) * local;
      std::fill_n(dy + at, local, 0.0), std::fill_n(dyp + at, local, 0.0);
      for (size_t r = 0; r < nv; ++r)
        if (b.held_var[r] >= 0) dy[at + r * nv + size_t(b.held_var[r])] = 1.0;
    }
    // An alias's row enters its balance row scaled (the ratio of flow coefficients), and
    // not at all while its device is out of service.
    for (; alias != b.aliases.end() && alias->k < k1; ++alias) {
      const double f = b.in_service[alias->k] ? alias->scale : 0.0;
      if (f == 1.0) continue;
      const size_t at = ((alias->k - k0) * nv + alias->flow) * nv;
      for (size_t j = 0; j < nv; ++j) dy[at + j] *= f, dyp[at + j] *= f;
    }
    sink(b.contrib0 + k0 * local, m, dy, dyp);
  }
  if (ni == 0) return 0;
  // The blocks by the inputs, to dy or dyp by source.
  const size_t in0 = b.contrib0 + b.count * local;
  out = b.out.begin();
  alias = b.aliases.begin();
  for (size_t k0 = 0; k0 < b.count; k0 += kChunk) {
    const size_t k1 = std::min(b.count, k0 + kChunk), m = (k1 - k0) * nv * ni;
    for (size_t k = k0; k < k1; ++k)
      for (size_t i = 0; i < nv; ++i)
        for (size_t j = 0; j < ni; ++j) {
          const size_t c = ((k - k0) * nv + i) * ni + j;
          const double d = b.d_in[(k * nv + i) * ni + j] * InputGain(b, k * ni + j);
          const bool dot = b.input_dot[k * ni + j];
          dy[c] = dot ? 0.0 : d;
          dyp[c] = dot ? d : 0.0;
        }
    for (; out != b.out.end() && *out < k1; ++out) {
      std::fill_n(dy + (*out - k0) * nv * ni, nv * ni, 0.0);
      std::fill_n(dyp + (*out - k0) * nv * ni, nv * ni, 0.0);
    }
    for (; alias != b.aliases.end() && alias->k < k1; ++alias) {
      const double f = b.in_service[alias->k] ? alias->scale : 0.0;
      if (f == 1.0) continue;
      const size_t at = ((alias->k - k0) * nv + alias->flow) * ni;
      for (size_t j = 0; j < ni; ++j) dy[at + j] *= f, dyp[at + j] *= f;
    }
    sink(in0 + k0 * nv * ni, m, dy, dyp);
  }
  return 0;
}

int System::Jacobian(double t, const double* y, const double* yp, const JacobianSink& sink) {
  EnsureScratch();
  schedule_.Apply(nodes_, t);
  channels_.Apply(edges_, t);
  for (NodeBlock& b : nodes_)
    if (int rc = NodeContributions(b, t, y, yp, sink)) return rc;
  for (EdgeBlock& e : edges_) {
    // Each row of the derivatives times its flow coefficient.
    const size_t w = 2 * e.nq;
    auto scaled = [&](size_t k0, size_t k1, double* d) {
      if (!e.coef.empty())
        for (size_t r = 0; r < (k1 - k0) * w; ++r)
          for (size_t j = 0; j < w; ++j) d[r * w + j] *= e.coef[k0 * w + r];
      sink(e.contrib0 + k0 * w * w, (k1 - k0) * w * w, d, nullptr);
    };
    if (int rc = EvaluateEdges(e, t, y, true, scaled))
      return Failed(*e.model, e.layer, "Jacobian", rc);
  }
  // Two per alias, in its flow row: (alias) 1, (owner) −1.
  const size_t end = contrib_row_.size();
  for (size_t q0 = alias_contrib0_; q0 < end; q0 += kChunk) {
    const size_t m = std::min(end - q0, kChunk);
    for (size_t i = 0; i < m; i += 2) chunk_dy_[i] = 1.0, chunk_dy_[i + 1] = -1.0;
    sink(q0, m, chunk_dy_.data(), nullptr);
  }
  return 0;
}

int System::Jacobian(double t, const double* y, const double* yp) {
  dy_.resize(contrib_row_.size());
  dyp_.resize(edge_contrib0_);  // the edges' and aliases' contributions have no y' part
  return Jacobian(t, y, yp, [this](size_t q0, size_t n, const double* dy, const double* dyp) {
    std::copy_n(dy, n, dy_.begin() + long(q0));
    if (dyp) std::copy_n(dyp, n, dyp_.begin() + long(q0));
  });
}

void System::AddJacobian(const std::vector<int32_t>& slot, double c, double* values) const {
  const size_t m = dy_.size(), mp = dyp_.size();
  for (size_t q = 0; q < mp; ++q)
    if (slot[q] >= 0) values[slot[q]] += dy_[q] + c * dyp_[q];
  for (size_t q = mp; q < m; ++q)
    if (slot[q] >= 0) values[slot[q]] += dy_[q];
}

void System::LineFlows(const double* y, double* flow) {
  EnsureScratch();
  for (EdgeBlock& e : edges_) {
    if (e.layer != "electrical") continue;
    const size_t w = 2 * e.nq;
    EvaluateEdges(e, 0.0, y, false, [&](size_t k0, size_t k1, const double* flows) {
      for (size_t k = k0; k < k1; ++k) flow[e.line[k]] = flows[(k - k0) * w];
    });
  }
}

void System::BusInjections(const double* y, double* p_e) {
  EnsureScratch();
  std::fill(p_e, p_e + bus_ids_.size(), 0.0);
  for (EdgeBlock& e : edges_) {
    if (e.layer != "electrical") continue;
    const size_t w = 2 * e.nq;
    EvaluateEdges(e, 0.0, y, false, [&](size_t k0, size_t k1, const double* flows) {
      for (size_t k = k0; k < k1; ++k) {
        p_e[e.from_bus[k]] += flows[(k - k0) * w];
        p_e[e.to_bus[k]] += flows[(k - k0) * w + e.nq];
      }
    });
  }
}

void System::BusInjections(const double* y, const std::vector<size_t>& buses, double* p_e,
                           size_t quantity) const {
  double pots[64], flows[64];  // one edge: 2 nq potentials and flows
  for (size_t i = 0; i < buses.size(); ++i) {
    const size_t bus = buses[i];
    p_e[i] = 0.0;
    for (size_t q = bus_line_start_[bus]; q < bus_line_start_[bus + 1]; ++q) {
      const size_t line = bus_line_[q];
      const EdgeBlock& e = edges_[line_block_[line]];
      const size_t k = line_instance_[line], w = 2 * e.nq;
      if (!e.in_service[k] || quantity >= e.nq) continue;
      for (size_t j = 0; j < w; ++j) pots[j] = y[e.pot[k * w + j]];
      kron_batch batch{sizeof(kron_batch), 1, e.params.data() + k * e.np, pots, nullptr, nullptr,
                       e.layout.host};
      e.model->residual(e.model->model_data, &batch, 0.0, flows);
      p_e[i] += flows[(e.from_bus[k] == bus ? 0 : e.nq) + quantity];
    }
  }
}

std::vector<double> System::LineSlopes() const {
  std::vector<double> a(line_block_.size(), 0.0);
  for (const EdgeBlock& e : edges_) {
    if (e.layer != "electrical") continue;
    const size_t w = 2 * e.nq;
    ForNominalChunks(e, nullptr, [&](size_t k0, size_t k1, const double* d0) {
      // d flow_from / d theta_from: row 0, column 0 of the instance's block.
      for (size_t k = k0; k < k1; ++k) a[e.line[k]] = d0[((k - k0) * w) * w];
    });
  }
  return a;
}

int System::NominalLinearization(const EdgeBlock& e, size_t k0, size_t k1, double* flow0,
                                 double* d0) const {
  const size_t w = 2 * e.nq;
  std::vector<double> pots((k1 - k0) * w);
  const int32_t* pot = e.pot.data() + k0 * w;
  for (size_t j = 0; j < pots.size(); ++j) pots[j] = nominal_.get()[size_t(pot[j])];
  const kron_batch batch{sizeof(kron_batch), k1 - k0, e.params.data() + k0 * e.np, pots.data(),
                         nullptr,            nullptr, e.layout.host};
  if (flow0)
    if (int rc = e.model->residual(e.model->model_data, &batch, 0.0, flow0)) return rc;
  if (!d0) return 0;
  FiniteDifferenceScratch fd;  // used only by a model without a Jacobian
  return EdgeJacobian(e, batch, 0.0, d0, fd);
}

int System::Failed(const kron_model& m, const std::string& where, const char* what, int rc) {
  failure_ = std::string(m.id) + " (" + where + ") returned " + std::to_string(rc) + " from its " +
             what + (rc > 0 ? " (recoverable)" : "");
  return rc;
}

size_t System::Canonical(size_t g) const {
  if (g >= n_) return g;
  const NodeBlock& b = nodes_[var_block_[g]];
  const size_t k = (g - b.var0) / b.nv, v = (g - b.var0) % b.nv;
  for (const NodeBlock::Alias& a : b.aliases)
    if (a.k == k && a.var == v) return size_t(a.owner);
  return g;
}

std::string System::VariableName(size_t g) const {
  if (g >= n_) return "variable " + std::to_string(g);
  const NodeBlock& b = nodes_[var_block_[g]];
  const size_t local = (g - b.var0) % b.nv;
  return std::string(b.layout.vars[local].name) + " of " + b.model->id + " at bus " +
         bus_ids_[size_t(var_bus_[g])];
}

}  // namespace kron::assembly
