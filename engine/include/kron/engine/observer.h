/// @file
/// What a simulation reports while it runs. The integrator writes no file: it calls its
/// observers at the start, at every recorded row, after every integration step and every
/// event, and at the end. The result files of `kron simulate` (results.h) and the Python
/// module's in-memory series are observers.
///
/// An observer that throws stops the run where it is: Simulate returns ok = false with
/// the observer's message in `error`, and every observer's Finish still runs, so the rows
/// written so far stay.
#ifndef KRON_ENGINE_OBSERVER_H_
#define KRON_ENGINE_OBSERVER_H_

#include <cstddef>
#include <string>
#include <vector>

namespace kron {

class Study;
struct SimulationResult;

/// What a recorded row holds: the time, then one value per column.
struct RecordLayout {
  std::vector<size_t> buses;         ///< the recorded buses, in [record] order
  std::vector<std::string> columns;  ///< "omega:<bus>" for each, then "P_e:<bus>" for each
};

/// An integration step, as IDA took it.
struct StepReport {
  double t = 0;    ///< at its end, s
  double h = 0;    ///< its size, s
  int order = 0;   ///< BDF order
  long steps = 0;  ///< steps so far in the run
  /// The DAE state at t (Study::size() values, Context::VariableIndex), valid during the
  /// call only.
  const double* y = nullptr;
  /// With [record] steps = true: the differential variable with the largest weighted
  /// local error estimate, and that estimate (above 1 it alone would fail IDA's test);
  /// otherwise worst_error < 0 and worst_variable is empty.
  double worst_error = -1;
  std::string worst_variable;
};

/// Something the run applied at time t, before re-initializing.
struct EventReport {
  double t = 0;
  std::string action;  ///< the scenario's action ("set", "unplug", "trip", ...) or "supervisor"
  std::string where;   ///< the scenario's file:line of the event (empty for a supervisor)
};

class Observer {
 public:
  virtual ~Observer() = default;
  /// Before the first row, once the start is known to be feasible and consistent. An
  /// observer that throws here refuses the run (Simulate rethrows); the observers
  /// started before it get Finish with ok = false.
  virtual void Start(const Study& study, const RecordLayout& layout) { (void)study, (void)layout; }
  /// A recorded row: values[k] is column k of the layout.
  virtual void Row(double t, const std::vector<double>& values) { (void)t, (void)values; }
  virtual void Step(const StepReport& step) { (void)step; }
  /// Asked after every step: true stops the run there, as interrupted (SimulationResult
  /// interrupted = true; summary.json "status": "interrupted"), the rows so far kept. The
  /// kron command's answer to SIGINT and SIGTERM.
  virtual bool Interrupted() const { return false; }
  virtual void Event(const EventReport& event) { (void)event; }
  /// At the end, whether the run completed or not (see result.ok).
  virtual void Finish(const Study& study, const SimulationResult& result) {
    (void)study, (void)result;
  }
};

}  // namespace kron

#endif  // KRON_ENGINE_OBSERVER_H_
