// The axes of a sweep met with its network and base study: how many elements each has,
// what element k is called in the table, and what it does to a case — to the scenario
// (a placement: another study) or to the case's Context (parameters, loads, events).
#ifndef KRON_ENGINE_SRC_SWEEP_SWEEP_AXES_H_
#define KRON_ENGINE_SRC_SWEEP_SWEEP_AXES_H_

#include <string>
#include <utility>
#include <vector>

#include "kron/engine/context.h"
#include "kron/engine/study.h"
#include "sweep_spec.h"

namespace kron::sweep {

class ResolvedAxis {
 public:
  /// Checks the axis against the base study (parameters that exist, candidates enough for
  /// the placement, elements to fail); throws Error naming the axis's line.
  ResolvedAxis(const Axis& axis, size_t index, uint64_t seed, const Study& base);

  const Axis& spec() const { return axis_; }
  size_t size() const { return size_; }
  /// Element k as the table writes it.
  std::string Label(size_t k) const;
  /// kPlace: the buses of placement k, in candidate order.
  std::vector<size_t> Placement(size_t k) const;
  /// kPlace: the scenario with placement k (the blocks selecting `replace` take its buses).
  void Place(size_t k, Scenario* sc) const;
  /// Element k on a case's context: parameters, loads, event times, outages. `last_event`
  /// rises to the latest time an event of this axis happens.
  void Apply(size_t k, Context* context, double* last_event) const;

 private:
  double Value(size_t k, size_t bus_plus_one) const;
  std::vector<size_t> Positions(size_t k) const;  // kPlace: in buses_
  Axis axis_;
  size_t index_;
  uint64_t seed_;
  size_t size_ = 0;
  size_t links_ = 0;              // kParam: of the links (an edge parameter, such as a link's w)
  std::vector<size_t> buses_;     // kPlace: the candidates; kContingency: the units
  std::vector<std::string> ids_;  // ... their ids
  std::vector<std::pair<std::string, std::string>> ends_;  // lines and links
};

}  // namespace kron::sweep

#endif  // KRON_ENGINE_SRC_SWEEP_SWEEP_AXES_H_
