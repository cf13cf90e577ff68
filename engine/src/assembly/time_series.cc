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
  // A time on a period's boundary to round-off folds into the period it begins.
  *base = std::floor((tau - s.t[0]) / s.period + 1e-12) * s.period;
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
  // A sample within round-off of `time` is the one the integrator stopped on: the next.
  double from = time;
  for (int tries = 0; tries < 3; ++tries) {
    double base = 0;
    const double tau = Phase(*this, from, &base);
    const double eps =
        1e-12 * std::max({1.0, std::abs(from), std::abs(tau), std::abs(base), std::abs(offset)});
    const auto it = std::upper_bound(t.begin(), t.end(), tau + eps);
    double next = HUGE_VAL;
    if (it != t.end())
      next = base + *it - offset;
    else if (period > 0)
      next = base + period + t[0] - offset;  // the first sample of the next period
    if (!(next < HUGE_VAL)) return HUGE_VAL;
    if (next > time + eps) return next;
    from = next + eps;
  }
  return HUGE_VAL;
}

}  // namespace kron::assembly
