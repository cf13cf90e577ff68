#include "kron/engine/results.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "kron/engine/error.h"
#include "kron/engine/reports.h"
#include "kron/engine/simulation.h"
#include "kron/engine/study.h"

namespace kron {
namespace {

// dir/name opened for writing, the folder created if need be.
FILE* OpenInResults(const std::string& dir, const char* name) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the results folder: " + ec.message());
  const std::string path = dir + "/" + name;
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw Error(path + ": cannot write");
  return f;
}

}  // namespace

ResultFiles::ResultFiles(std::string dir) : dir_(std::move(dir)) {}

ResultFiles::~ResultFiles() {
  for (FILE* f : {timeseries_, steps_})
    if (f) std::fclose(f);
}

void ResultFiles::Start(const Study& study, const RecordLayout& layout) {
  timeseries_ = OpenInResults(dir_, "timeseries.csv");
  std::fprintf(timeseries_, "t");
  for (const std::string& c : layout.columns) std::fprintf(timeseries_, ",%s", c.c_str());
  std::fprintf(timeseries_, "\n");
  if (study.scenario().record.steps) {
    steps_ = OpenInResults(dir_, "steps.csv");
    std::fprintf(steps_, "t,h,order,worst_error,worst_variable\n");
  }
}

void ResultFiles::Row(double t, const std::vector<double>& values) {
  if (!timeseries_) return;
  std::fprintf(timeseries_, "%.10g", t);
  for (double v : values) std::fprintf(timeseries_, ",%.12g", v);
  std::fprintf(timeseries_, "\n");
  std::fflush(timeseries_);  // what was written survives a failure
}

void ResultFiles::Step(const StepReport& s) {
  if (!steps_) return;
  std::fprintf(steps_, "%.12g,%.12g,%d,%.4g,\"%s\"\n", s.t, s.h, s.order, s.worst_error,
               s.worst_variable.c_str());
  std::fflush(steps_);
}

void ResultFiles::Finish(const Study& study, const SimulationResult& r) {
  const std::string& dir = dir_;
  std::ofstream out(dir + "/summary.json");
  out << SummaryJson(study, r) << "\n";
  if (!out) throw Error(dir + "/summary.json: cannot write");
}

}  // namespace kron
