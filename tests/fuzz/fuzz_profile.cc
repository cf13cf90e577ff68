// Fuzz harness: a [[profile]]'s CSV, then the series evaluated and walked from sample to
// sample, linear and stepping, once and repeating. The walk must advance: a breakpoint
// that does not lie after the time asked would stall the integrator (a finding: abort).
#include <cmath>
#include <cstdlib>

#include "assembly/time_series.h"
#include "fuzz_input.h"
#include "kron/engine/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      kron::fuzz::Write("profile.csv", std::string(reinterpret_cast<const char*>(data), size));
  kron::assembly::TimeSeries s;
  try {
    s = kron::assembly::ReadTimeSeries(path);
  } catch (const kron::Error&) {
    return 0;
  }
  const double span = s.t.back() - s.t.front();
  for (int variant = 0; variant < 4; ++variant) {
    s.step = variant & 1;
    s.period = variant & 2 ? span + 1.0 : 0.0;
    s.offset = variant & 2 ? -s.t.front() : 0.0;
    double t = -1.0;
    for (int k = 0; k < 64; ++k) {
      for (size_t c = 0; c < s.columns.size(); ++c)
        if (!std::isfinite(s.Value(c, t))) std::abort();
      const double next = s.NextBreakpoint(t);
      if (!(next > t)) std::abort();
      if (std::isinf(next)) break;
      t = next;
    }
  }
  return 0;
}
