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
  // Per layer: the devices (node block, instance) on each bus, in scenario order (CSR).
  struct Placement {
    std::vector<size_t> start;                     // n_buses + 1
    std::vector<std::pair<size_t, size_t>> at;     // (block, instance)
    size_t count(size_t bus) const { return start[bus + 1] - start[bus]; }
  };
  std::map<std::string, Placement> placement;
  // The devices on a bus and layer (empty when none).
  std::vector<std::pair<size_t, size_t>> Devices(size_t bus, const std::string& layer) const {
    auto it = placement.find(layer);
    if (it == placement.end()) return {};
    const Placement& p = it->second;
    return {p.at.begin() + long(p.start[bus]), p.at.begin() + long(p.start[bus + 1])};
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
    auto it = placement.find(layer);
    if (it == placement.end() || it->second.count(bus) == 0) return nullptr;
    const auto [block, instance] = it->second.at[it->second.start[bus]];
    *k = long(instance);
    return &sys.nodes()[block];
  }
};

}  // namespace kron

#endif  // KRON_ENGINE_SRC_ASSEMBLY_STUDY_IMPL_H_
