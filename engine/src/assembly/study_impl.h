// What a Study holds (immutable once built) and what a Context holds (a run's state),
// shared by study.cc and context.cc.
#ifndef KRON_ENGINE_SRC_ASSEMBLY_STUDY_IMPL_H_
#define KRON_ENGINE_SRC_ASSEMBLY_STUDY_IMPL_H_

#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "kron/engine/context.h"
#include "kron/engine/study.h"
#include "junction.h"
#include "sparse_pattern.h"
#include "supervisors.h"
#include "system.h"

namespace kron {

struct Context::State {
  assembly::System system;
  // Shared with the study until a line event changes it.
  std::shared_ptr<const Topology> topology;
  std::vector<EventSpec> events;  // the scenario's, as this context changed them
};

struct Study::Impl {
  Scenario scenario;
  Network network;
  ImportReport import_report;  // when the network came from a foreign format
  // The layers with nodes, in name order.
  std::vector<std::string> node_layers;
  // The devices (node block, instance) on a bus and layer, in scenario order (empty when
  // none): the system's list of the bus's devices (the same in every context), filtered.
  std::vector<std::pair<size_t, size_t>> Devices(size_t bus, const std::string& layer) const {
    const assembly::System& sys = initial->system();
    std::vector<std::pair<size_t, size_t>> out;
    for (auto [at, end] = sys.DevicesAt(bus); at != end; ++at)
      if (sys.nodes()[at->first].layer == layer) out.emplace_back(at->first, at->second);
    return out;
  }
  // The bound model types, which own the arrays their layouts point into.
  std::list<BoundModel> layouts;
  PluginLog plugin_log;  // what the plugins report through the host table
  std::vector<std::string> bind_warnings;  // ... of it, while the study was bound
  std::unique_ptr<assembly::Junction> junction;  // the model of the buses with no device
  std::unique_ptr<Context> initial;
  std::unique_ptr<assembly::Supervisors> supervisors;
  std::once_flag pattern_once;
  std::unique_ptr<assembly::SparsePattern> pattern;
  // The first device of `sys` on a bus and layer, and its instance (*k); null when none.
  template <class System>
  auto Find(System& sys, size_t bus, const std::string& layer, long* k) const
      -> decltype(&sys.nodes()[0]) {
    for (auto [at, end] = sys.DevicesAt(bus); at != end; ++at)
      if (sys.nodes()[at->first].layer == layer) {
        *k = long(at->second);
        return &sys.nodes()[at->first];
      }
    return nullptr;
  }
};

}  // namespace kron

#endif  // KRON_ENGINE_SRC_ASSEMBLY_STUDY_IMPL_H_
