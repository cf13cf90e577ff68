#include "schedule.h"

#include <algorithm>
#include <cmath>

#include "system.h"

namespace kron::assembly {

double& Schedule::Value(std::vector<NodeBlock>& nodes, const Target& t) {
  NodeBlock& b = nodes[t.block];
  if (!t.input) return b.params.mut()[t.index];
  if (b.input_scale.empty()) b.input_scale.assign(b.count * b.ni, 1.0);
  return b.input_scale[t.index];
}

size_t Schedule::Find(const Target& target) const {
  // A linear search: profiles drive their targets once, when the study is bound; ramps
  // and the checks of events ask a few at a time.
  size_t i = 0;
  while (i < slots_.size() &&
         !(slots_[i].target.block == target.block && slots_[i].target.index == target.index &&
           slots_[i].target.input == target.input))
    ++i;
  return i;
}

void Schedule::Drive(std::vector<NodeBlock>& nodes, Target target,
                     const std::shared_ptr<const TimeSeries>& series, size_t column, bool scale,
                     bool transient) {
  size_t s = 0;
  while (s < series_.size() && series_[s] != series) ++s;
  if (s == series_.size()) series_.push_back(series), transient_.push_back(transient);
  const size_t i = Find(target);
  if (i == slots_.size()) slots_.push_back({target, Value(nodes, target), {}});
  slots_[i].drivers.push_back({s, column, scale});
  dirty_ = true;
}

bool Schedule::Replaced(const Target& target) const {
  const size_t i = Find(target);
  return i < slots_.size() && std::any_of(slots_[i].drivers.begin(), slots_[i].drivers.end(),
                                          [](const Driver& d) { return !d.scale; });
}

void Schedule::Arrive(double t) {
  bool jump = false;
  const double next = NextBreakpoint(t, &jump);
  step_at_ = std::isfinite(next) ? t + 0.5 * (next - t) : t + 1.0;
  dirty_ = true;
}

double Schedule::ValueAt(std::vector<NodeBlock>& nodes, const Target& target, double t) const {
  const size_t i = Find(target);
  if (i == slots_.size()) return Value(nodes, target);
  return Combine(slots_[i], paused_ || !active_ ? Value(nodes, target) : slots_[i].base,
                 [&](const Driver& d) {
                   const TimeSeries& s = *series_[d.series];
                   return s.Value(d.column, s.step ? step_at_ : t);
                 });
}

void Schedule::Start(std::vector<NodeBlock>& nodes, double t) {
  active_ = true;
  Arrive(t);
  Resume(nodes, t);
}

void Schedule::Pause(std::vector<NodeBlock>& nodes) {
  for (const Slot& sl : slots_) Value(nodes, sl.target) = sl.base;
  paused_ = true;
  dirty_ = true;
}

void Schedule::Resume(std::vector<NodeBlock>& nodes, double t) {
  for (Slot& sl : slots_) sl.base = Value(nodes, sl.target);
  paused_ = false;
  dirty_ = true;
  Apply(nodes, t);
}

void Schedule::Stop(std::vector<NodeBlock>& nodes) {
  Pause(nodes);
  active_ = paused_ = false;
  // Drop the transient series and their drivers, and the slots left without one.
  std::vector<size_t> renumber(series_.size());
  size_t kept = 0;
  for (size_t s = 0; s < series_.size(); ++s) {
    renumber[s] = kept;
    if (!transient_[s]) series_[kept++] = series_[s];
  }
  for (Slot& sl : slots_) {
    std::erase_if(sl.drivers, [&](const Driver& d) { return transient_[d.series] != 0; });
    for (Driver& d : sl.drivers) d.series = renumber[d.series];
  }
  std::erase_if(slots_, [](const Slot& sl) { return sl.drivers.empty(); });
  series_.resize(kept);
  transient_.assign(kept, 0);
}

void Schedule::Write(std::vector<NodeBlock>& nodes, double t) {
  at_.resize(series_.size());
  for (size_t s = 0; s < series_.size(); ++s)
    at_[s] = series_[s]->Locate(series_[s]->step ? step_at_ : t);
  for (const Slot& sl : slots_)
    Value(nodes, sl.target) = Combine(sl, sl.base, [&](const Driver& d) {
      return series_[d.series]->At(at_[d.series], d.column);
    });
  applied_t_ = t;
  dirty_ = false;
}

double Schedule::NextBreakpoint(double t, bool* jump) const {
  double next = HUGE_VAL;
  *jump = false;
  for (const auto& s : series_) {
    const double b = s->NextBreakpoint(t);
    if (b < next)
      next = b, *jump = s->step;
    else if (b == next)
      *jump = *jump || s->step;
  }
  return next;
}

}  // namespace kron::assembly
