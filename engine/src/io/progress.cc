#include "kron/engine/progress.h"

#include <unistd.h>

#include <cstdio>

#include "kron/engine/study.h"

namespace kron {

TerminalProgress::TerminalProgress()
    : enabled_(isatty(STDERR_FILENO)), start_(Clock::now()), last_(start_) {}

TerminalProgress::~TerminalProgress() {
  if (shown_) std::fprintf(stderr, "\n");
}

void TerminalProgress::Start(const Study& study, const RecordLayout&) {
  t_end_ = study.scenario().solver.t_end;
}

void TerminalProgress::Step(const StepReport& s) {
  if (!enabled_) return;
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < 1.0 || std::chrono::duration<double>(now - last_).count() < 0.2) return;
  last_ = now;
  shown_ = true;
  const double eta = s.t > 0 ? elapsed * (t_end_ - s.t) / s.t : 0.0;
  std::fprintf(stderr, "\r  t = %.3f / %.3f s   steps %ld   elapsed %.1f s   ETA %.1f s   ", s.t,
               t_end_, s.steps, elapsed, eta);
  std::fflush(stderr);
}

}  // namespace kron
