/// @file
/// A study: a scenario bound to its network and to plugin model types, assembled into
/// one DAE F(t, y, y') = 0 with a fixed sparse Jacobian pattern.
#ifndef KRON_ENGINE_STUDY_H_
#define KRON_ENGINE_STUDY_H_

#include <memory>
#include <string>
#include <vector>

#include "kron/engine/network.h"
#include "kron/engine/plugin_registry.h"
#include "kron/engine/scenario.h"

namespace kron {

namespace assembly {
class System;
class Supervisors;
}

/// A communication layer as it is now (nodes and links in service).
struct LayerSummary {
  std::string name;
  size_t nodes = 0, links = 0;
  /// Connected components; DAPI equalizes p_i/D_i only within each (Theorem 4.3).
  size_t components = 0;
  /// A bus of each component, for messages.
  std::vector<std::string> component_buses;
  /// λ2 of the layer's weighted Laplacian L^c (0 when disconnected); NaN when not
  /// computed, with the reason in `note` (above 2000 nodes; not a consensus layer).
  double algebraic_connectivity = 0.0;
  std::string note;
};

class Study {
 public:
  /// Read the network, place the models, evaluate parameter rules, check bounds and
  /// bind everything. Throws Error naming the file and element on any problem.
  static std::unique_ptr<Study> Build(const Scenario& scenario, const PluginRegistry& registry);
  ~Study();

  const Scenario& scenario() const;
  const Network& network() const;
  /// What the importer simplified, when the scenario names a foreign network file.
  const ImportReport& import_report() const;
  const Topology& topology() const;

  /// Whether a bus has a node on `layer`.
  bool HasNode(size_t bus, const std::string& layer = "electrical") const;
  /// Model id of the node on a bus and layer ("" when there is none).
  std::string NodeModel(size_t bus, const std::string& layer = "electrical") const;
  /// A parameter of the node on a bus and layer; false when there is no such node or
  /// its model has no such parameter.
  bool NodeParam(size_t bus, const std::string& name, double* value,
                 const std::string& layer = "electrical") const;
  /// Set a parameter of the node on a bus and layer (checked against the model's bounds).
  void SetNodeParam(size_t bus, const std::string& name, double value,
                    const std::string& layer = "electrical");
  /// The first node at `bus` with parameter `name`, over the layers in name order and
  /// leaving out `except_layer`: its value; false when no node there has it.
  bool BusParam(size_t bus, const std::string& name, double* value,
                const std::string& except_layer = "") const;
  /// Set parameter `name` of every node at `bus` that has one, on every layer but
  /// `except_layer` (each checked against its model's bounds); returns how many were set.
  size_t SetBusParam(size_t bus, const std::string& name, double value,
                     const std::string& except_layer = "");
  /// Index in the DAE state of variable `var` of the node on a bus and layer; throws
  /// Error naming `context`, the bus and the model's variables when there is none.
  size_t VariableIndex(size_t bus, const std::string& var, const std::string& layer,
                       const std::string& context) const;
  /// Open (false) or close a line of the network; the topology (islands) follows.
  void SetLineInService(size_t line, bool on);
  /// The communication layers, as their nodes and links are now; λ2 only on request
  /// (NaN otherwise: it costs an eigenvalue iteration on large layers).
  std::vector<LayerSummary> Layers(bool algebraic_connectivity = false) const;
  /// Number of DAE variables.
  size_t size() const;

  assembly::System& system();
  const assembly::System& system() const;
  /// The supervisor nodes (ABI 1.2 discrete steps); their t = 0 step ran in Build.
  assembly::Supervisors& supervisors();

 private:
  Study();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The buses a selector picks (kRest is not allowed here). Throws Error naming
/// `context` when an id is unknown or nothing matches.
std::vector<size_t> SelectBuses(const Network& net, const Selector& s, const std::string& context);

}  // namespace kron

#endif  // KRON_ENGINE_STUDY_H_
