#include "time_series.h"

#include <algorithm>
#include <cmath>

namespace kron::assembly {

namespace {

// A time on the series' own axis: shifted by the offset and, when it repeats, folded
// into [t_0, t_0 + period).
double Phase(const TimeSeries& s, double time, double* base) {
  const double tau = time + s.offset;
  *base = 0;
  if (s.period <= 0) return tau;
  *base = std::floor((tau - s.t[0]) / s.period) * s.period;
  return tau - *base;
}

}  // namespace

TimeSeries::Point TimeSeries::Locate(double time) const {
  double base = 0;
  const double tau = Phase(*this, time, &base);
  const size_t last = t.size() - 1;
  if (tau <= t[0]) return {0, 0, 0};
  if (tau >= t[last]) {
    // Repeating: from the last sample back to the first, one period on.
    const double wrap = t[0] + period - t[last];
    if (period <= 0 || step || wrap <= 0) return {last, last, 0};
    return {last, 0, (tau - t[last]) / wrap};
  }
  const size_t j = size_t(std::upper_bound(t.begin(), t.end(), tau) - t.begin());
  if (step) return {j - 1, j - 1, 0};
  return {j - 1, j, (tau - t[j - 1]) / (t[j] - t[j - 1])};
}

double TimeSeries::NextBreakpoint(double time) const {
  double base = 0;
  const double tau = Phase(*this, time, &base);
  // Strictly after, by more than the round-off of shifting and folding the time (so that
  // the integrator, stopped exactly on a sample, is sent on to the next one).
  const double eps =
      1e-12 * std::max({1.0, std::abs(time), std::abs(tau), std::abs(base), std::abs(offset)});
  const auto it = std::upper_bound(t.begin(), t.end(), tau + eps);
  double next = HUGE_VAL;
  if (it != t.end())
    next = base + *it - offset;
  else if (period > 0)
    next = base + period + t[0] - offset;  // the first sample of the next period
  return next > time ? next : HUGE_VAL;
}

}  // namespace kron::assembly
