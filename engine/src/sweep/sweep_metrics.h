// What a sweep measures in each case (SweepMetrics, sweep.h), as an observer of its run:
// the recorded frequencies row by row, the line angles at every step, the sharing of the
// secondary inputs at the end.
#ifndef KRON_ENGINE_SRC_SWEEP_SWEEP_METRICS_H_
#define KRON_ENGINE_SRC_SWEEP_SWEEP_METRICS_H_

#include <chrono>
#include <vector>

#include "kron/engine/context.h"
#include "kron/engine/observer.h"
#include "kron/engine/sweep.h"
#include "sweep_spec.h"

namespace kron::sweep {

class Metrics : public Observer {
 public:
  /// `last_event`: when the case's last event happens (the settling time counts from
  /// there); `timeout` > 0: the run stops (Interrupted) after that many seconds of wall
  /// time from now.
  Metrics(const Context& context, const MetricsSpec& spec, double last_event, double timeout);

  void Start(const Study& study, const RecordLayout& layout) override;
  void Row(double t, const std::vector<double>& values) override;
  void Step(const StepReport& step) override;
  bool Interrupted() const override;
  void Finish(const Study& study, const SimulationResult& result) override;

  bool timed_out() const { return timed_out_; }
  const SweepMetrics& result() const { return out_; }

  /// The frequency metrics of rows t[k], omega[k][i] (rad/s) alone, into `out`.
  static void FromRows(const std::vector<double>& t, const std::vector<std::vector<double>>& omega,
                       const MetricsSpec& spec, double last_event, SweepMetrics* out);

 private:
  const Context& context_;
  MetricsSpec spec_;
  double last_event_;
  std::chrono::steady_clock::time_point deadline_;
  bool has_deadline_;
  mutable bool timed_out_ = false;
  size_t n_omega_ = 0;
  std::vector<double> t_;
  std::vector<std::vector<double>> omega_;
  SweepMetrics out_;
};

}  // namespace kron::sweep

#endif  // KRON_ENGINE_SRC_SWEEP_SWEEP_METRICS_H_
