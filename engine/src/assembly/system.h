// The assembled DAE  F(t, y, y') = 0  of a study.
//
// Coupling between nodes at one bus: each input of a node is wired to the output with the
// same name of another node at that bus (a controller's "omega" to its device's
// frequency, the device's "u" to the controller's output); an input nothing offers stays
// at its unconnected value.
//
// Several devices at a bus: every device at a bus that declares a port quantity (the
// potential θ with its flow P, say) shares one potential variable and one balance row,
// those of the bus's *primary* device: the *owner* of the potential if there is one (a
// device whose potential has a differential equation of a row of its own, θ' = ω of a
// machine, τ E' = ... of a voltage droop; at most one per bus, else the potential would
// be over-determined), else the first whose potential is differential (a droop inverter),
// else the first. Each other device keeps its variables and rows, but reads the primary's
// potential (and its derivative) in place of its own, and its flow row is added to the
// balance row, scaled by the ratio of the flow coefficients; its own potential becomes an
// alias, with the row y_alias − y_primary = 0 in the place of the flow row. So a droop
// inverter and a load at one bus give  D θ' = P* − P_load − P_e,  two inverters
// (D1 + D2) θ' = P1 + P2 − P_e, and a PQ load beside a voltage-droop inverter
// q_inverter + q_load = Q_e with q_load = Q*.
//
// In and out of service: a node instance out of service holds every variable at the value
// it had when it left (row: y_v − hold_v), except that a row receiving electrical flows
// keeps only them, so its bus becomes a junction (Σ flows = 0) and the port potential is
// the variable it determines. An edge instance out of service carries no flow; a link of
// a communication layer carries none either while a node at one of its ends is out of
// service. Both change values only, never the Jacobian pattern.
//
// Layout: the variables of all instances of one node model type are contiguous
// (instance-major), so a batched plugin callback reads y, y' and writes its rows in
// place, with no copy. Row i of the DAE belongs to variable i.
//
// Residual:  F = [node rows from the batched node callbacks]
//              + Σ_edges flow_coef · flow   scattered into the port rows,
// where the edge potentials are gathered from the bus potential variables.
//
// Jacobian:  dF/dy + cj dF/dy' is assembled from "contributions": one per entry of
// every instance's dense local blocks (node: nv×nv for y and y', nv×ni for inputs;
// edge: 2nq×2nq). Their (row, column) lists are fixed when the study is bound; the
// sparse pattern and the map from contribution to nonzero are built once from them
// (sparse_pattern.h) and reused by every evaluation and by the KLU symbolic analysis.
#ifndef KRON_ENGINE_SRC_ASSEMBLY_SYSTEM_H_
#define KRON_ENGINE_SRC_ASSEMBLY_SYSTEM_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "channel.h"
#include "finite_difference.h"
#include "kron/abi/kron_plugin.h"
#include "kron/engine/network.h"
#include "kron/engine/scenario.h"
#include "schedule.h"

namespace kron::assembly {

/// A vector shared by the copies of a System, the study's and every context's: the
/// structure fixed when the study is bound (the wiring, the Jacobian's contributions),
/// which a context has no reason to copy. Reads are const; mut() copies first if the
/// vector is shared (copy on write), and is called while the study is being bound (and
/// by a sweep's case on the edges' parameters, which it changes in its context only).
template <class T>
class Shared {
 public:
  Shared() : v_(std::make_shared<std::vector<T>>()) {}
  const T& operator[](size_t i) const { return (*v_)[i]; }
  size_t size() const { return v_->size(); }
  bool empty() const { return v_->empty(); }
  const T* data() const { return v_->data(); }
  typename std::vector<T>::const_iterator begin() const { return v_->begin(); }
  typename std::vector<T>::const_iterator end() const { return v_->end(); }
  const std::vector<T>& get() const { return *v_; }
  std::vector<T>& mut() {
    if (v_.use_count() > 1) v_ = std::make_shared<std::vector<T>>(*v_);
    return *v_;
  }
  void assign(size_t n, const T& value) { mut().assign(n, value); }
  void push_back(const T& value) { mut().push_back(value); }
  Shared& operator=(std::vector<T> v) {
    v_ = std::make_shared<std::vector<T>>(std::move(v));
    return *this;
  }

 private:
  std::shared_ptr<std::vector<T>> v_;
};

/// The buses' ids, for the system's messages: a view of the network's buses, which the
/// study holds as long as any of its systems lives.
class BusIds {
 public:
  BusIds() = default;
  explicit BusIds(const std::vector<Bus>& buses) : buses_(&buses) {}
  size_t size() const { return buses_ ? buses_->size() : 0; }
  const std::string& operator[](size_t b) const { return (*buses_)[b].id; }

 private:
  const std::vector<Bus>* buses_ = nullptr;
};

/// All instances of one node model type.
struct NodeBlock {
  const kron_model* model = nullptr;
  std::string layer;
  kron_layout layout{};
  size_t nv = 0, ni = 0, np = 0, count = 0;
  Shared<uint32_t> bus;  // bus of each instance (fewer than 2³² buses: IdIndex)
  // count × np; a context copies them when it first changes one (an event, a profile, a
  // sweep's case), so that the blocks it never changes stay the study's.
  Shared<double> params;
  size_t var0 = 0;            // first global variable
  Shared<int32_t> input_src;  // count × ni: global variable, or -1 if unconnected
  Shared<uint8_t> input_dot;  // count × ni: 1 when the input is that variable's y'
  Shared<double> input_gain;  // count × ni: the output's constant gain
  // count × ni: the output's parameter factor, as (node block, index into its params);
  // block −1: none. Indices, not pointers, so that a copy of the System is self-contained.
  Shared<std::pair<long, size_t>> input_gain_param;
  std::vector<double> input_scale;  // count × ni factors on the inputs (a ramp); empty: 1
  std::vector<double> inputs;       // count × ni, gathered before each call
  std::vector<double> d_in;         // count × nv × ni, Jacobian scratch
  size_t contrib0 = 0;              // first contribution: count × nv × nv local, then inputs
  std::vector<uint8_t> in_service;  // per instance
  std::vector<double> hold;  // count × nv: the values held while out of service (from the first)
  Shared<int> held_var;     // per row: the variable it holds out of service, −1: flows only
  std::vector<size_t> out;  // instances out of service
  std::string where;        // the scenario block that placed it, for messages
  // Per kron_role: the index of the parameter with that role, or −1 (kron.roles/1, or
  // the ABI 1.2 names); and what the model needs of its layer (kron_layer_need).
  std::array<long, KRON_ROLE_COUNT> role_param{};
  uint32_t layer_needs = 0;
  // Instances sharing a bus with a primary device (see above): local variable `var` of
  // instance k reads global variable `owner`; local row `flow` is added, times `scale`,
  // to the balance row `row`, and holds the alias row instead.
  struct Alias {
    size_t k;
    size_t var, flow;
    long owner, row;
    double scale;
  };
  Shared<Alias> aliases;
  std::vector<double> y_local, yp_local;  // count × nv, with the owners' values (scratch)
  std::vector<double> alias_res;          // per alias: the row moved to the balance row
};

/// All instances of one edge model type.
struct EdgeBlock {
  const kron_model* model = nullptr;
  std::string layer;  // "electrical": the network's lines; else a communication layer
  kron_layout layout{};
  size_t nq = 0, np = 0, count = 0;
  Shared<uint32_t> line;  // network line of each instance (32-bit, as Finalize checks)
  Shared<uint32_t> from_bus, to_bus;
  Shared<double> params;  // count × np; a context copies them only to change one (a sweep)
  Shared<int32_t> pot;                 // count × 2nq: global potential variables
  // count × 2nq: the global rows receiving the flows and their coefficients; empty when
  // every flow enters its own potential's row with coefficient 1 (sdk::Port's default),
  // so that the residual's scatter reads nothing but the potentials' map.
  Shared<int32_t> row;
  Shared<double> coef;
  const int32_t* rows() const { return row.empty() ? pot.data() : row.data(); }
  std::vector<double> pots, flows;     // scratch of the communication layers' views
  size_t contrib0 = 0;                 // count × 2nq × 2nq contributions
  std::vector<uint8_t> in_service;     // switched in (a closed line, a link that is up)
  std::vector<size_t> out;             // instances carrying no flow
  // A communication layer's links as its network carries them (channel.h): per link, its
  // channel (empty: all ideal); while a run has them active, each end's view of the
  // link's potentials (count × 2 ends × 2nq) and whether it has heard the other end.
  Shared<LinkChannel> channel;
  std::vector<double> view;
  std::vector<uint8_t> heard;
  std::vector<double> pots_to, flows_to, d_to;  // scratch: the to ends' views evaluated
};

class System {
 public:
  size_t size() const { return n_; }

  /// F(t, y, y'). Returns 0, or the first non-zero plugin return code (failure() says
  /// whose).
  int Residual(double t, const double* y, const double* yp, double* res);
  /// The parameters and inputs that follow time (schedule.h); Residual and Jacobian at t
  /// write their values of t while it is active.
  Schedule& schedule() { return schedule_; }
  const Schedule& schedule() const { return schedule_; }
  /// The sampled, delayed, lossy links (channel.h); bound with Finalize.
  Channels& channels() { return channels_; }
  /// Which model returned the last non-zero code, and the code.
  const std::string& failure() const { return failure_; }

  /// A run of Jacobian contributions [q0, q0 + n): their ∂F/∂y in dy, their ∂F/∂y' in
  /// dyp (null: none, as for the edges' and the aliases').
  using JacobianSink =
      std::function<void(size_t q0, size_t n, const double* dy, const double* dyp)>;
  /// Evaluate every Jacobian contribution at (t, y, y'), handed to `sink` a chunk of
  /// instances at a time, in increasing order of q and covering them all: no array of
  /// every contribution is held. Returns 0, or the first non-zero plugin return code.
  int Jacobian(double t, const double* y, const double* yp, const JacobianSink& sink);
  /// The same into dy() and dyp(), which are held from the first call on.
  int Jacobian(double t, const double* y, const double* yp);

  /// Replace every line by its linearization at the nominal potentials (θ = 0, and for
  /// example E = 1 pu: the "DC" network);
  /// used for the feasibility test of Theorem 3.2 and the steady-state start.
  void set_linear_edges(bool on) { linear_edges_ = on; }

  /// Flow into the network at each bus, P_e,i = Σ_lines flow (first port quantity).
  void BusInjections(const double* y, double* p_e);
  /// The same for a few buses only: evaluates just the lines at those buses. `quantity`
  /// picks the port quantity (0: P_e; 1 on AC lines: Q_e); lines with fewer give 0.
  void BusInjections(const double* y, const std::vector<size_t>& buses, double* p_e,
                     size_t quantity = 0) const;
  /// Flow leaving the from end of each line.
  void LineFlows(const double* y, double* flow);
  /// Slope of each line's from-end flow with respect to its angle difference, at the
  /// nominal potentials (a_ij for kron.line.inductive).
  std::vector<double> LineSlopes() const;
  /// Edge block e's linearization at the nominal potentials, for instances [k0, k1): the
  /// flows into flow0 ((k1 − k0) × 2nq values) and their derivatives by the potentials
  /// into d0 ((k1 − k0) × (2nq)²), either may be null. Evaluated when asked (the DC
  /// network, the line slopes, the layers' weights), not held: 48 bytes per line.
  int NominalLinearization(const EdgeBlock& e, size_t k0, size_t k1, double* flow0,
                           double* d0) const;

  /// Take every node at `bus` (all layers) out of service, holding its variables at their
  /// values in `y`, or put it back. Links at the bus follow (see above).
  void SetBusInService(size_t bus, bool on, const double* y);
  bool BusInService(size_t bus) const;
  /// Switch edge instance `k` of edge block `block` in or out.
  void SetEdgeInService(size_t block, size_t k, bool on);
  /// The edge block and instance joining buses a and b on `layer`; false when none.
  bool FindEdge(const std::string& layer, size_t a, size_t b, size_t* block, size_t* k) const;
  /// Switch line `l` of the network in or out.
  void SetLineInService(size_t l, bool on);
  /// Whether line `l` of the network is switched in.
  bool LineInService(size_t l) const;

  /// The state with every port potential at its nominal value and all else 0: the
  /// flat start.
  const std::vector<double>& nominal_state() const { return nominal_.get(); }

  /// "theta of kron.inverter.droop at bus 712".
  std::string VariableName(size_t k) const;
  /// The variable that `g` stands for: the primary's potential when g is an alias (see
  /// above), else g.
  size_t Canonical(size_t g) const;

  // Fixed structure.
  /// Each Jacobian contribution's row and column (−1: not in the pattern); 32-bit, as the
  /// variables are fewer than 2³¹ (Finalize refuses more).
  const std::vector<int32_t>& contrib_row() const { return contrib_row_.get(); }
  const std::vector<int32_t>& contrib_col() const { return contrib_col_.get(); }
  /// ∂F/∂y by contribution; ∂F/∂y' for the first dyp().size() of them (the nodes'),
  /// none after them (an edge's flows depend on potentials only): use dyp_at.
  const std::vector<double>& dy() const { return dy_; }
  const std::vector<double>& dyp() const { return dyp_; }
  double dyp_at(size_t q) const { return q < dyp_.size() ? dyp_[q] : 0.0; }
  /// The contributions that may have a y' part come first: [0, node_contributions()).
  size_t node_contributions() const { return edge_contrib0_; }
  /// values[slot[q]] += ∂F/∂y + c ∂F/∂y' of every contribution q with a slot (≥ 0): the
  /// matrix F_y + c F_y' in the numbering of a pattern of these contributions.
  void AddJacobian(const std::vector<int32_t>& slot, double c, double* values) const;
  const std::vector<uint8_t>& differential() const { return differential_; }
  const std::vector<uint8_t>& angle() const { return angle_.get(); }
  const std::vector<int32_t>& bus_of_variable() const { return var_bus_.get(); }
  const std::vector<int32_t>& block_of_variable() const { return var_block_.get(); }
  const std::vector<int32_t>& bus_potential() const { return bus_pot_.get(); }

  /// The devices at a bus, of every layer, in block order: (block, instance) pairs.
  std::pair<const std::pair<uint32_t, uint32_t>*, const std::pair<uint32_t, uint32_t>*>
  DevicesAt(size_t bus) const {
    const auto* at = bus_node_.data();
    return {at + bus_node_start_[bus], at + bus_node_start_[bus + 1]};
  }
  std::vector<NodeBlock>& nodes() { return nodes_; }
  const std::vector<NodeBlock>& nodes() const { return nodes_; }
  std::vector<EdgeBlock>& edges() { return edges_; }
  const std::vector<EdgeBlock>& edges() const { return edges_; }

  /// Called once by the study builder after the blocks are filled: lays out the
  /// variables, wires edges to the node ports, builds the contribution lists and the
  /// edge linearizations. Throws Error when an edge end has no matching port.
  void Finalize(BusIds bus_ids, size_t n_lines);

  /// Fill b.inputs from the outputs wired to them.
  void GatherInputs(NodeBlock& b, const double* y, const double* yp);
  /// The batch of node block b at (y, y'): its inputs gathered, its state read in place,
  /// or from a local copy with the owners' values at its aliases (see above).
  kron_batch Batch(NodeBlock& b, const double* y, const double* yp);

 private:
  // Wires each node input to the output of the same name of another node at its bus.
  void WireInputs(size_t n_buses);
  static double NominalOf(const kron_port_quantity& pq);
  // Recompute which edges carry flow and which variables are differential.
  void UpdateService();
  // Overwrite the rows of the instances out of service.
  void HeldResidual(const NodeBlock& b, const double* y, double* res) const;
  // Node block b's contributions, chunk by chunk: its instances' local blocks, then the
  // blocks by their inputs (with the rows of instances out of service held, and the
  // aliases' rows scaled).
  int NodeContributions(NodeBlock& b, double t, const double* y, const double* yp,
                        const JacobianSink& sink);
  // The factor an input sees its source with (the output's gain).
  double InputGain(const NodeBlock& b, size_t i) const {
    const double scale = b.input_scale.empty() ? 1.0 : b.input_scale[i];
    if (b.input_gain.empty()) return scale;  // every gain 1, none a parameter
    const auto [block, p] = b.input_gain_param[i];
    return b.input_gain[i] * (block >= 0 ? nodes_[size_t(block)].params[p] : 1.0) * scale;
  }
  // The model's Jacobian callback, or finite differences when it has none.
  int NodeJacobian(const NodeBlock& b, const kron_batch& batch, double t, double* d_y, double* d_yp,
                   double* d_in);
  static int EdgeJacobian(const EdgeBlock& e, const kron_batch& batch, double t, double* d,
                          FiniteDifferenceScratch& fd);
  // Edge block e's linearization at the nominal potentials, chunk by chunk: f(k0, k1, d0)
  // with the derivatives of instances [k0, k1) (and their flows in flow0, when asked).
  // Throws naming the model when it cannot be evaluated there.
  template <class F>
  void ForNominalChunks(const EdgeBlock& e, std::vector<double>* flow0, F&& f) const;
  // Edge block e's flows at y, handed chunk by chunk (instances [k0, k1)) to
  // sink(k0, k1, flows); with `jacobian`, their derivatives by the potentials instead
  // ((k1 − k0) × 2nq × 2nq). Out-of-service instances give zeros.
  template <class Sink>
  int EvaluateEdges(EdgeBlock& e, double t, const double* y, bool jacobian, Sink&& sink);
  // The same through the links' channels, the whole block at once into e.flows or d:
  // each end with its own view (channel.h).
  int EvaluateViews(EdgeBlock& e, double t, const double* y, double* d);
  // Allocates the evaluation scratch (inputs, edge potentials and flows, the Jacobian's
  // contributions) on the first evaluation: a study's own state never evaluates, so it
  // and the contexts copied from it before they run hold none.
  void EnsureScratch();
  // Note which model returned a non-zero code; returns it.
  int Failed(const kron_model& m, const std::string& where, const char* what, int rc);

  size_t n_ = 0;
  bool linear_edges_ = false;
  bool scratch_ready_ = false;
  // Edges, and nodes' Jacobians, are evaluated kChunk instances at a time (a multiple of
  // the SIMD lanes, so that the last chunk's tail is the whole block's).
  static constexpr size_t kChunk = 2048;
  std::vector<double> chunk_pots_, chunk_flows_;
  std::vector<double> chunk_dy_, chunk_dyp_;    // a chunk's Jacobian contributions
  std::vector<double> chunk_flow0_, chunk_d0_;  // the DC network's, while it is evaluated
  std::string failure_;
  std::vector<NodeBlock> nodes_;
  std::vector<EdgeBlock> edges_;
  Shared<int32_t> contrib_row_, contrib_col_;
  std::vector<double> dy_, dyp_;
  std::vector<uint8_t> differential_;
  Shared<uint8_t> angle_;
  Shared<double> nominal_;
  Shared<uint8_t> declared_differential_;       // as the models declare them
  // 32-bit: the variables, and so the instances, are fewer than 2³¹ (Finalize refuses
  // more), and the lines too.
  Shared<uint32_t> bus_node_start_;                 // nodes at each bus (CSR) ...
  Shared<std::pair<uint32_t, uint32_t>> bus_node_;  // ... as (block, instance)
  Shared<int32_t> var_bus_, var_block_;
  Shared<int32_t> bus_pot_;                      // θ variable of each bus
  size_t edge_contrib0_ = 0;   // the first edge contribution (the nodes' before it)
  size_t alias_contrib0_ = 0;  // 2 per alias, in its flow row: (alias) 1, (owner) −1
  Shared<int32_t> line_block_, line_instance_;    // edge block and instance of each line
  Shared<uint32_t> bus_line_start_, bus_line_;    // lines at each bus (CSR)
  BusIds bus_ids_;
  FiniteDifferenceScratch fd_;
  Schedule schedule_;
  Channels channels_;
};

}  // namespace kron::assembly

#endif  // KRON_ENGINE_SRC_ASSEMBLY_SYSTEM_H_
