/// @file
/// A study: a scenario bound to its network and to plugin model types, assembled into
/// one DAE F(t, y, y') = 0 with a fixed sparse Jacobian pattern. Immutable once built:
/// what a run changes lives in a Context (context.h), many of which may run at once.
#ifndef KRON_ENGINE_STUDY_H_
#define KRON_ENGINE_STUDY_H_

#include <memory>
#include <string>
#include <vector>

#include "kron/engine/context.h"
#include "kron/engine/network.h"
#include "kron/engine/plugin_registry.h"
#include "kron/engine/scenario.h"

namespace kron {

namespace assembly {
class System;
class Supervisors;
struct SparsePattern;
}  // namespace assembly  // namespace assembly

class Study {
 public:
  /// Read the network, place the models, evaluate parameter rules, check bounds and
  /// bind everything. Throws Error naming the file and element on any problem.
  static std::unique_ptr<Study> Build(const Scenario& scenario, const PluginRegistry& registry);
  /// The same on a network read before or made in code (checked by CheckNetwork); the
  /// scenario's network key, if any, is not read.
  static std::unique_ptr<Study> Build(Network network, const Scenario& scenario,
                                      const PluginRegistry& registry);
  ~Study();

  const Scenario& scenario() const;
  const Network& network() const;
  /// What the importer simplified, when the scenario names a foreign network file.
  const ImportReport& import_report() const;
  /// What the plugins reported through the host table (kron_host::log) so far: when the
  /// study was bound, and in every run of it.
  const PluginLog& plugin_log() const;
  /// The warnings the plugins logged while the study was bound.
  const std::vector<std::string>& bind_warnings() const;
  /// The state every new Context starts from (parameters as bound, everything in
  /// service), and read-outs of it; a run changes its own Context, never the study.
  const Context& initial() const;
  const Topology& topology() const;
  bool HasNode(size_t bus, const std::string& layer = "electrical") const;
  std::string NodeModel(size_t bus, const std::string& layer = "electrical") const;
  bool NodeParam(size_t bus, const std::string& name, double* value,
                 const std::string& layer = "electrical") const;
  size_t VariableIndex(size_t bus, const std::string& var, const std::string& layer,
                       const std::string& context) const;
  std::vector<LayerSummary> Layers(bool algebraic_connectivity = false) const;
  size_t size() const;
  /// What variable k of the DAE state is: "theta of kron.inverter.droop at bus 712".
  std::string VariableName(size_t k) const;
  /// Whether variable k is a phase angle (defined up to a rotation of its island).
  bool IsAngle(size_t k) const;
  const assembly::System& system() const;
  /// The supervisor nodes (ABI 1.2 discrete steps); their t = 0 step ran in Build.
  const assembly::Supervisors& supervisors() const;
  /// The sparse pattern of the DAE's Jacobian, built on the first run and shared by every
  /// run after (thread-safe; engine use).
  const assembly::SparsePattern& pattern() const;

 private:
  friend class Context;
  Study();
  // Build on a checked network.
  static std::unique_ptr<Study> BindNetwork(Network network, const Scenario& scenario,
                                     const PluginRegistry& registry);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The buses a selector picks (kRest is not allowed here). Throws Error naming
/// `context` when an id is unknown or nothing matches.
std::vector<size_t> SelectBuses(const Network& net, const Selector& s, const std::string& context);

}  // namespace kron

#endif  // KRON_ENGINE_STUDY_H_
