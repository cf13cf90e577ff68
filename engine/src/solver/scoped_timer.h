// The time a scope takes, added to a run's figures (summary.json's wall-time splits).
#ifndef KRON_ENGINE_SRC_SOLVER_SCOPED_TIMER_H_
#define KRON_ENGINE_SRC_SOLVER_SCOPED_TIMER_H_

#include <chrono>

namespace kron::solver {

/// Adds the seconds of its lifetime to *acc.
class ScopedTimer {
 public:
  explicit ScopedTimer(double* acc) : acc_(acc) {}
  ~ScopedTimer() { *acc_ += std::chrono::duration<double>(Clock::now() - start_).count(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  using Clock = std::chrono::steady_clock;
  double* acc_;
  Clock::time_point start_ = Clock::now();
};

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_SCOPED_TIMER_H_
