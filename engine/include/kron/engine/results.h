/// @file
/// The result files of a run, written by an observer: timeseries.csv (a row every
/// [record] interval), steps.csv (a row per integration step, when [record] steps =
/// true) and summary.json (at the end, completed or not). Formats: docs/formats.md.
/// The CSV files are flushed row by row, so a run that fails keeps what it wrote.
#ifndef KRON_ENGINE_RESULTS_H_
#define KRON_ENGINE_RESULTS_H_

#include <cstdio>
#include <string>
#include <vector>

#include "kron/engine/observer.h"

namespace kron {

class ResultFiles : public Observer {
 public:
  /// The folder is created, and its files opened, when the run starts; Start throws
  /// Error when it cannot be.
  explicit ResultFiles(std::string dir);
  ~ResultFiles() override;
  ResultFiles(const ResultFiles&) = delete;
  ResultFiles& operator=(const ResultFiles&) = delete;

  void Start(const Study& study, const RecordLayout& layout) override;
  void Row(double t, const std::vector<double>& values) override;
  void Step(const StepReport& step) override;
  void Finish(const Study& study, const SimulationResult& result) override;

 private:
  std::string dir_;
  FILE* timeseries_ = nullptr;
  FILE* steps_ = nullptr;
};

}  // namespace kron

#endif  // KRON_ENGINE_RESULTS_H_
