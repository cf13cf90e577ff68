// A parameter's time series ([[profile]], a replug's ramp): samples (t_k, v_k) per
// column, interpolated linearly or held between them, held before the first and after
// the last sample, or repeated with a period. A study reads each profile's CSV once;
// every run evaluates it at the integrator's times (engine/src/assembly/schedule.h).
#ifndef KRON_ENGINE_SRC_ASSEMBLY_TIME_SERIES_H_
#define KRON_ENGINE_SRC_ASSEMBLY_TIME_SERIES_H_

#include <cstddef>
#include <string>
#include <vector>

namespace kron::assembly {

struct TimeSeries {
  std::vector<std::string> columns;  // the names of the value columns
  std::vector<double> t;             // strictly increasing sample times (s)
  std::vector<double> values;        // t.size() × columns.size(), row-major
  std::vector<size_t> lines;         // the file line of each sample, for messages
  size_t header_line = 0;
  bool step = false;  // hold each sample until the next (else linear)
  double period = 0;  // > 0: the series repeats (period ≥ t.back() − t[0])
  double offset = 0;  // the series' time at simulation time 0

  // Where simulation time `time` falls: between samples i and j with weight w on j.
  struct Point {
    size_t i = 0, j = 0;
    double w = 0;
  };
  Point Locate(double time) const;
  double At(const Point& p, size_t column) const {
    const size_t n = columns.size();
    return p.w == 0 ? values[p.i * n + column]
                    : (1 - p.w) * values[p.i * n + column] + p.w * values[p.j * n + column];
  }
  double Value(size_t column, double time) const { return At(Locate(time), column); }
  // The first simulation time after `time` where the series has a sample (its slope, or
  // stepping its value, changes there); +inf when none.
  double NextBreakpoint(double time) const;
};

// Reads a profile CSV: a header "t,<name>,..." (one column `value`, or one per bus), then
// one row per sample. Refused with file:line: a missing or malformed header, a row with
// the wrong number of fields, a value that is not a finite number, times that do not
// increase, no sample at all.
TimeSeries ReadTimeSeries(const std::string& path);

}  // namespace kron::assembly

#endif  // KRON_ENGINE_SRC_ASSEMBLY_TIME_SERIES_H_
