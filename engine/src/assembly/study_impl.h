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
#include "sparse_pattern.h"
#include "supervisors.h"
#include "system.h"

namespace kron {

struct Context::State {
  assembly::System system;
  // Shared with the study until a line event changes it.
  std::shared_ptr<const Topology> topology;
};

struct Study::Impl {
  Scenario scenario;
  Network network;
  ImportReport import_report;  // when the network came from a foreign format
  // Per layer: the node block and instance on each bus (−1: none).
  struct Placement {
    std::vector<long> block, instance;
  };
  std::map<std::string, Placement> placement;
  // The bound model types, which own the arrays their layouts point into.
  std::list<BoundModel> layouts;
  std::unique_ptr<Context> initial;
  std::unique_ptr<assembly::Supervisors> supervisors;
  std::once_flag pattern_once;
  std::unique_ptr<assembly::SparsePattern> pattern;
  // The node block of `sys` on a bus and layer, and the instance there (*k); null when none.
  template <class System>
  auto Find(System& sys, size_t bus, const std::string& layer, long* k) const
      -> decltype(&sys.nodes()[0]) {
    auto it = placement.find(layer);
    if (it == placement.end() || it->second.block[bus] < 0) return nullptr;
    *k = it->second.instance[bus];
    return &sys.nodes()[size_t(it->second.block[bus])];
  }
};

}  // namespace kron

#endif  // KRON_ENGINE_SRC_ASSEMBLY_STUDY_IMPL_H_
