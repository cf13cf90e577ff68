#include "schedule.h"

#include <algorithm>
#include <cmath>

#include "system.h"

namespace kron::assembly {

double& Schedule::Value(std::vector<NodeBlock>& nodes, const Target& t) {
  NodeBlock& b = nodes[t.block];
  if (!t.input) return b.params[t.index];
  if (b.input_scale.empty()) b.input_scale.assign(b.count * b.ni, 1.0);
  return b.input_scale[t.index];
}

void Schedule::Drive(std::vector<NodeBlock>& nodes, Target target,
                     const std::shared_ptr<const TimeSeries>& series, size_t column, bool scale,
                     bool transient) {
  size_t s = 0;
  while (s < series_.size() && series_[s] != series) ++s;
  if (s == series_.size()) series_.push_back(series), transient_.push_back(transient);
  // A linear search: profiles are driven once per target when the study is bound, ramps
  // a few at a time.
  auto it = std::find_if(slots_.begin(), slots_.end(), [&](const Slot& sl) {
    return sl.target.block == target.block && sl.target.index == target.index &&
           sl.target.input == target.input;
  });
  if (it == slots_.end()) {
    slots_.push_back({target, Value(nodes, target), {}});
    it = slots_.end() - 1;
  }
  it->drivers.push_back({s, column, scale});
  dirty_ = true;
}

bool Schedule::Replaced(const Target& target) const {
  for (const Slot& sl : slots_)
    if (sl.target.block == target.block && sl.target.index == target.index &&
        sl.target.input == target.input)
      for (const Driver& d : sl.drivers)
        if (!d.scale) return true;
  return false;
}

void Schedule::Arrive(double t) {
  bool jump = false;
  const double next = NextBreakpoint(t, &jump);
  step_at_ = std::isfinite(next) ? t + 0.5 * (next - t) : t + 1.0;
  dirty_ = true;
}

double Schedule::ValueAt(std::vector<NodeBlock>& nodes, const Target& target, double t) const {
  for (const Slot& sl : slots_) {
    if (sl.target.block != target.block || sl.target.index != target.index ||
        sl.target.input != target.input)
      continue;
    double v = paused_ || !active_ ? Value(nodes, target) : sl.base, f = 1.0;
    for (const Driver& d : sl.drivers) {
      const TimeSeries& s = *series_[d.series];
      const double x = s.Value(d.column, s.step ? step_at_ : t);
      if (d.scale)
        f *= x;
      else
        v = x;
    }
    return v * f;
  }
  return Value(nodes, target);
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
  for (const Slot& sl : slots_) {
    double v = sl.base, f = 1.0;
    for (const Driver& d : sl.drivers) {
      const double x = series_[d.series]->At(at_[d.series], d.column);
      if (d.scale)
        f *= x;
      else
        v = x;
    }
    Value(nodes, sl.target) = v * f;
  }
  applied_t_ = t;
  dirty_ = false;
}

double Schedule::NextBreakpoint(double t, bool* jump) const {
  double next = HUGE_VAL;
  *jump = false;
  for (const auto& s : series_) {
    const double b = s->NextBreakpoint(t);
    if (b < next) next = b, *jump = s->step;
    else if (b == next) *jump = *jump || s->step;
  }
  return next;
}

}  // namespace kron::assembly
