#include "kron/engine/results.h"

#include <cerrno>
#include <cmath>
#include <cstring>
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

// A write that failed (a full disk) stops the run: what was written before stays.
static void Flush(FILE* f, const std::string& path) {
  if (std::fflush(f) != 0 || std::ferror(f))
    throw Error(path + ": write failed: " + std::strerror(errno));
}

void ResultFiles::Row(double t, const std::vector<double>& values) {
  if (!timeseries_) return;
  std::fprintf(timeseries_, "%.10g", t);
  for (double v : values) std::fprintf(timeseries_, ",%.12g", v);
  std::fprintf(timeseries_, "\n");
  Flush(timeseries_, dir_ + "/timeseries.csv");  // what was written survives a failure
}

void ResultFiles::Step(const StepReport& s) {
  if (!steps_) return;
  std::fprintf(steps_, "%.12g,%.12g,%d,%.4g,\"%s\"\n", s.t, s.h, s.order, s.worst_error,
               s.worst_variable.c_str());
  Flush(steps_, dir_ + "/steps.csv");
}

void ResultFiles::Finish(const Study& study, const SimulationResult& r) {
  // Written beside and renamed: a reader never sees half a summary.
  const std::string path = dir_ + "/summary.json", part = path + ".part";
  {
    std::ofstream out(part);
    out << SummaryJson(study, r) << "\n";
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(part, ec);
      throw Error(path + ": cannot write");
    }
  }
  std::error_code ec;
  std::filesystem::rename(part, path, ec);
  if (ec) throw Error(path + ": cannot write: " + ec.message());
}

}  // namespace kron
