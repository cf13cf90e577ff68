/// @file
/// Progress of a long run on stderr (simulated time, steps and an ETA), an observer shown
/// only when stderr is a terminal and only once the run has taken more than a second.
#ifndef KRON_ENGINE_PROGRESS_H_
#define KRON_ENGINE_PROGRESS_H_

#include <chrono>

#include "kron/engine/observer.h"

namespace kron {

class TerminalProgress : public Observer {
 public:
  TerminalProgress();
  ~TerminalProgress() override;
  void Start(const Study& study, const RecordLayout& layout) override;
  void Step(const StepReport& step) override;

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_, shown_ = false;
  double t_end_ = 0;
  Clock::time_point start_, last_;
};

}  // namespace kron

#endif  // KRON_ENGINE_PROGRESS_H_
