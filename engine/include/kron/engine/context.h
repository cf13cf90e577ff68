/// @file
/// A context: everything one run of a study changes. Its parameters, which units,
/// lines and links are in service, the islands that follow, and the scratch of every
/// evaluation. The study itself (bound models, layout, Jacobian pattern) never
/// changes, so any number of contexts of one study can run at once, one per thread, each
/// with results identical bit for bit to a run on its own.
///
/// A new context starts from the study's initial state: the parameters as the scenario's
/// rules gave them (and the supervisors' first step set them), everything in service.
/// Copying a context copies its state, for example to run variants of a changed one.
#ifndef KRON_ENGINE_CONTEXT_H_
#define KRON_ENGINE_CONTEXT_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "kron/engine/network.h"
#include "kron/engine/scenario.h"

namespace kron {

namespace assembly {
class System;
}
class Study;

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

/// What a parameter means, whatever a model calls it (kron_role, extension kron.roles/1).
enum class Role : int {
  kDroop = 1,          ///< D_i of D_i θ̇ = P*_i − P_e,i + u_i
  kPowerSetpoint = 2,  ///< P*_i, the active injection at ω* (< 0 consumes)
  kRating = 3,         ///< P̄_i
  kCost = 4,           ///< α_i of ½ α_i u_i²
  kVoltageSetpoint = 5 ///< E*_i
};

class Context {
 public:
  /// A context in the study's initial state. The study must outlive it.
  explicit Context(const Study& study);
  Context(const Context& other);
  Context& operator=(const Context& other);
  Context(Context&& other) noexcept;
  Context& operator=(Context&& other) noexcept;
  ~Context();

  const Study& study() const { return *study_; }
  const Scenario& scenario() const;
  const Network& network() const;
  /// Islands and radiality as the lines in service make them.
  const Topology& topology() const;

  // A bus may carry several devices on a layer (a load and an inverter): "the node on a
  // bus and layer" below means its devices, in scenario order.

  /// Whether a bus has a node on `layer`.
  bool HasNode(size_t bus, const std::string& layer = "electrical") const;
  /// Model id of the node on a bus and layer, "a + b" for several devices ("" when none).
  std::string NodeModel(size_t bus, const std::string& layer = "electrical") const;
  /// A parameter of the first device on a bus and layer that has it; false when none has.
  bool NodeParam(size_t bus, const std::string& name, double* value,
                 const std::string& layer = "electrical") const;
  /// The layers with a node at `bus`: "electrical" first, then the others by name.
  std::vector<std::string> NodeLayers(size_t bus) const;
  /// The node block (in system().nodes()) and instance of the first device on a bus and
  /// layer; false when there is none (engine use).
  bool NodeAt(size_t bus, const std::string& layer, size_t* block, size_t* instance) const;
  /// Every device on a bus and layer, as (node block, instance) (engine use).
  std::vector<std::pair<size_t, size_t>> Devices(size_t bus, const std::string& layer) const;
  /// Set a parameter of every device on a bus and layer that has it (checked against the
  /// model's bounds). Throws Error when none has it.
  void SetNodeParam(size_t bus, const std::string& name, double value,
                    const std::string& layer = "electrical");
  /// The same, or (scale) multiply each device's own value by `value`, on the devices of
  /// model `model` only when it is not empty; returns how many were changed.
  size_t AdjustNodeParam(size_t bus, const std::string& name, bool scale, double value,
                         const std::string& layer = "electrical", const std::string& model = "");
  /// The first node at `bus` with parameter `name`, over the layers in name order and
  /// leaving out `except_layer`: its value; false when no node there has it.
  bool BusParam(size_t bus, const std::string& name, double* value,
                const std::string& except_layer = "") const;
  /// Set parameter `name` of every node at `bus` that has one, on every layer but
  /// `except_layer` (each checked against its model's bounds); returns how many were set.
  size_t SetBusParam(size_t bus, const std::string& name, double value,
                     const std::string& except_layer = "");
  /// The bus's value of a role: the sum over its devices on `layer` of their parameters
  /// of that role (a load's and an inverter's P* at one bus: the net setpoint); false when
  /// no device there has the role.
  bool BusRole(size_t bus, Role role, double* value, const std::string& layer = "electrical") const;
  /// Set the bus's value of a role on `layer`: its devices with the role share `value` in
  /// the ratio they have now (equally when their sum is 0). Throws Error when none has it
  /// or a value leaves a parameter's bounds.
  void SetBusRole(size_t bus, Role role, double value, const std::string& layer = "electrical");
  /// SetBusRole on every layer of the bus with a device of that role but `except_layer`;
  /// returns how many layers were set.
  size_t SetBusRoleAllLayers(size_t bus, Role role, double value,
                             const std::string& except_layer = "");
  /// Index in the DAE state of variable `var` of the first device on a bus and layer that
  /// has one (the bus potential for a shared potential); throws
  /// Error naming `context`, the bus and the model's variables when there is none.
  size_t VariableIndex(size_t bus, const std::string& var, const std::string& layer,
                       const std::string& context) const;
  /// Whether the nodes at a bus are in service (false after an unplug).
  bool BusInService(size_t bus) const;
  /// Open (false) or close a line of the network; the topology (islands) follows.
  void SetLineInService(size_t line, bool on);
  /// The communication layers, as their nodes and links are now; λ2 only on request
  /// (NaN otherwise: it costs an eigenvalue iteration on large layers).
  std::vector<LayerSummary> Layers(bool algebraic_connectivity = false) const;
  /// Number of DAE variables.
  size_t size() const;
  /// The events a run of this context applies: the scenario's [[event]] list to start
  /// with. A changed time or an added event (a sweep's contingency) acts on this context's
  /// runs only; Simulate checks them as it checks the scenario's (the line in `where`).
  std::vector<EventSpec>& events();
  const std::vector<EventSpec>& events() const;
  /// The supervisors' first step (t = 0, on the nominal state) on this context's
  /// parameters, so that what they set (a tertiary's droop from its costs) follows a
  /// changed parameter. The study's initial state had it; Simulate takes it at its start.
  void StartSupervisors();

  /// The assembled DAE with this context's parameters and service flags (engine use).
  assembly::System& system();
  const assembly::System& system() const;

 private:
  friend class Study;
  struct State;
  Context(const Study* study, std::unique_ptr<State> state);
  const Study* study_;
  std::unique_ptr<State> state_;
};

}  // namespace kron

#endif  // KRON_ENGINE_CONTEXT_H_
