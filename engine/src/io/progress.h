// Progress of a long run on stderr: simulated time, steps and an ETA, shown only on a
// terminal and only once the run has taken more than a second.
#ifndef KRON_ENGINE_SRC_IO_PROGRESS_H_
#define KRON_ENGINE_SRC_IO_PROGRESS_H_

#include <chrono>

namespace kron::io {

class Progress {
 public:
  Progress(bool enabled, double t_end);
  ~Progress();
  void Update(double t, long steps);
  double Elapsed() const;

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_, shown_ = false;
  double t_end_;
  Clock::time_point start_, last_;
};

}  // namespace kron::io

#endif  // KRON_ENGINE_SRC_IO_PROGRESS_H_
