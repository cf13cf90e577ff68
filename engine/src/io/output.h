// Result files: timeseries.csv (t, omega:<bus>, P_e:<bus>) and summary.json.
#ifndef KRON_ENGINE_SRC_IO_OUTPUT_H_
#define KRON_ENGINE_SRC_IO_OUTPUT_H_

#include <cstdio>
#include <string>
#include <vector>

#include "kron/engine/simulation.h"

namespace kron::io {

class TimeseriesWriter {
 public:
  /// Opens dir/timeseries.csv and writes the header; an empty dir writes nothing.
  TimeseriesWriter(const std::string& dir, const std::vector<std::string>& bus_ids);
  ~TimeseriesWriter();
  void Row(double t, const std::vector<double>& omega, const std::vector<double>& p_e);

 private:
  FILE* f_ = nullptr;
};

/// dir/steps.csv: one row per integration step (t at its end, h, BDF order, and the
/// differential variable with the largest weighted local error estimate, with that
/// error: above 1 it alone would fail the test). Flushed row by row.
class StepWriter {
 public:
  /// Opens dir/steps.csv and writes the header; an empty dir writes nothing.
  explicit StepWriter(const std::string& dir);
  ~StepWriter();
  StepWriter(const StepWriter&) = delete;
  StepWriter& operator=(const StepWriter&) = delete;
  bool enabled() const { return f_ != nullptr; }
  void Row(double t, double h, int order, double worst_error, const std::string& worst);

 private:
  FILE* f_ = nullptr;
};

/// Writes dir/summary.json for the recorded buses.
void WriteSummary(const std::string& dir, const Study& study, const SimulationResult& r,
                  const std::vector<size_t>& buses);

}  // namespace kron::io

#endif  // KRON_ENGINE_SRC_IO_OUTPUT_H_
