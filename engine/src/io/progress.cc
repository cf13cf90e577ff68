#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace kron::io {

Progress::Progress(bool enabled, double t_end)
    : enabled_(enabled && isatty(STDERR_FILENO)),
      t_end_(t_end),
      start_(Clock::now()),
      last_(start_) {}

Progress::~Progress() {
  if (shown_) std::fprintf(stderr, "\n");
}

double Progress::Elapsed() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

void Progress::Update(double t, long steps) {
  if (!enabled_) return;
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < 1.0 || std::chrono::duration<double>(now - last_).count() < 0.2) return;
  last_ = now;
  shown_ = true;
  const double eta = t > 0 ? elapsed * (t_end_ - t) / t : 0.0;
  std::fprintf(stderr, "\r  t = %.3f / %.3f s   steps %ld   elapsed %.1f s   ETA %.1f s   ", t,
               t_end_, steps, elapsed, eta);
  std::fflush(stderr);
}

}  // namespace kron::io
