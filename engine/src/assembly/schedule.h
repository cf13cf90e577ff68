// Node parameters and inputs that follow functions of time during a run: the profiles of
// a scenario ([[profile]], docs/formats.md) and the soft start of a replugged unit (its
// setpoints and controller inputs ramped from 0).
//
// A target (a parameter, or the factor on one input of one instance) has a base value,
// what the scenario and the events set, and drivers, each a column of a time series: a
// "set" driver replaces the base by the series' value, a "scale" driver multiplies it,
//
//     value(t) = (set driver ? s(t) : base) · Π_scale f_k(t).
//
// While a run integrates the schedule is active: every residual and Jacobian evaluation
// at a new t writes value(t) into the parameters, so the plugins, the analyses and the
// re-initializations all see the parameters of time t. Events change the base: the run
// pauses the schedule (the bases back in place), applies them, and resumes (the bases
// read anew). The integrator is stopped at every sample time (NextBreakpoint), so that no
// step straddles a kink; where a series steps, the run re-initializes as at an event.
#ifndef KRON_ENGINE_SRC_ASSEMBLY_SCHEDULE_H_
#define KRON_ENGINE_SRC_ASSEMBLY_SCHEDULE_H_

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "time_series.h"

namespace kron::assembly {

struct NodeBlock;

class Schedule {
 public:
  // Node block `block`'s params[index], or (input) its input_scale[index].
  struct Target {
    size_t block = 0, index = 0;
    bool input = false;
  };
  // Drive `target` by column `column` of `series`. A transient driver (a replug's ramp)
  // lasts until the run stops.
  void Drive(std::vector<NodeBlock>& nodes, Target target,
             const std::shared_ptr<const TimeSeries>& series, size_t column, bool scale,
             bool transient);
  bool empty() const { return slots_.empty(); }
  bool active() const { return active_; }
  // Whether a "set" driver replaces this target (an event on it would have no effect).
  bool Replaced(const Target& target) const;
  // The value the schedule gives `target` at t, from its base as the target holds it now
  // (paused: the base), or the target's own value when nothing drives it.
  double ValueAt(std::vector<NodeBlock>& nodes, const Target& target, double t) const;

  // The run starts at t: bases read from the targets, values written; active (arrived).
  void Start(std::vector<NodeBlock>& nodes, double t);
  // Values at t (nothing to do when t is the time last applied).
  void Apply(std::vector<NodeBlock>& nodes, double t) {
    if (active_ && !paused_ && (t != applied_t_ || dirty_)) Write(nodes, t);
  }
  // Around events: the bases back in the targets (and left alone by Apply), then read
  // anew and the values at t.
  void Pause(std::vector<NodeBlock>& nodes);
  void Resume(std::vector<NodeBlock>& nodes, double t);
  // The run is over: the bases back, the transient drivers gone; inactive.
  void Stop(std::vector<NodeBlock>& nodes);

  // The integrator is at t, about to go on to the next sample or event. Until the next
  // arrival, a stepping series is read in the middle of (t, next sample), where it is
  // constant: IDA ends its step onto a stop time a few round-offs short of it, and the
  // stop time, computed with the offset and the period, need not be the file's sample to
  // the last bit, so reading a step at the evaluation's own t could see the next value
  // too early or the last one too late.
  void Arrive(double t);
  // The first sample time after t of any series (+inf: none); *jump: a series steps there.
  double NextBreakpoint(double t, bool* jump) const;

 private:
  struct Driver {
    size_t series, column;
    bool scale;
  };
  struct Slot {
    Target target;
    double base = 0;
    std::vector<Driver> drivers;
  };
  static double& Value(std::vector<NodeBlock>& nodes, const Target& t);
  // The slot of `target`, or slots_.size().
  size_t Find(const Target& target) const;
  // (set driver ? its value : base) · Π scale drivers, with x(driver) a driver's value.
  template <class X>
  static double Combine(const Slot& sl, double base, const X& x) {
    double v = base, f = 1.0;
    for (const Driver& d : sl.drivers) {
      if (d.scale)
        f *= x(d);
      else
        v = x(d);
    }
    return v * f;
  }
  void Write(std::vector<NodeBlock>& nodes, double t);

  std::vector<Slot> slots_;
  std::vector<std::shared_ptr<const TimeSeries>> series_;
  std::vector<uint8_t> transient_;     // per series
  std::vector<TimeSeries::Point> at_;  // per series, scratch of Write
  bool active_ = false, paused_ = false, dirty_ = true;
  double applied_t_ = 0;
  double step_at_ = 0;  // where stepping series are read (Arrive)
};

}  // namespace kron::assembly

#endif  // KRON_ENGINE_SRC_ASSEMBLY_SCHEDULE_H_
