// kron sweep: the cases of a kron-sweep/1 file into one table (DIR/cases.csv, with
// DIR/sweep.json saying which sweep wrote it), or one case's results folder (--case).
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "kron/engine/error.h"
#include "kron/engine/results.h"
#include "kron/engine/sweep.h"
#include "sweep_hdf5.h"
#include "sweep_ranks.h"

namespace kron::cli {
namespace {

namespace fs = std::filesystem;

// The rows of an earlier run of the same sweep in `dir`, by case index (complete lines
// only: a sweep killed mid-row left its last line unfinished). Refuses a table that
// another sweep (or another base scenario) wrote.
std::map<size_t, std::string> ReadTable(const kron::Sweep& sweep, const std::string& dir) {
  const fs::path meta = fs::path(dir) / "sweep.json", table = fs::path(dir) / "cases.csv";
  std::map<size_t, std::string> rows;
  if (!fs::exists(meta) || !fs::exists(table)) return rows;  // nothing to resume
  nlohmann::json j;
  try {
    std::ifstream in(meta);
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw Error(meta.string() + ": not a sweep's record: " + e.what());
  }
  const std::string theirs = j.value("fingerprint", std::string());
  if (theirs != sweep.fingerprint())
    throw Error(table.string() + " was written by the sweep " + j.value("sweep", std::string("?")) +
                " (fingerprint " + theirs + "), not by " + sweep.path() + " (fingerprint " +
                sweep.fingerprint() + ", its text and its base scenario's): refusing to resume it");
  std::ifstream in(table, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = SweepCsvHeader(sweep);
  size_t at = 0, line_no = 0;
  for (size_t end; (end = text.find('\n', at)) != std::string::npos; at = end + 1) {
    const std::string line = text.substr(at, end - at);
    if (line_no++ == 0) {
      if (line != header)
        throw Error(table.string() + ":1: the header is not this sweep's columns");
      continue;
    }
    const std::vector<std::string> fields = SweepCsvFields(line);
    char* end_of_index = nullptr;
    const unsigned long long index = std::strtoull(fields[0].c_str(), &end_of_index, 10);
    if (fields.size() != sweep.Columns().size() || fields[0].empty() || *end_of_index != '\0' ||
        index >= sweep.size())
      throw Error(table.string() + ":" + std::to_string(line_no) + ": not a row of this sweep");
    rows[size_t(index)] = line;
  }
  return rows;
}

// The table anew: the header and `rows` in case order; the file stays open for more.
FILE* WriteTable(const fs::path& table, const kron::Sweep& sweep,
                 const std::map<size_t, std::string>& rows) {
  FILE* f = std::fopen(table.c_str(), "wb");
  if (!f) throw Error(table.string() + ": cannot write: " + std::strerror(errno));
  std::fprintf(f, "%s\n", SweepCsvHeader(sweep).c_str());
  for (const auto& [index, line] : rows) std::fprintf(f, "%s\n", line.c_str());
  return f;
}

void WriteMeta(const kron::Sweep& sweep, const std::string& dir,
               const std::map<size_t, std::string>& rows, double wall, int ranks, int jobs) {
  std::map<std::string, size_t> status;
  const std::vector<std::string> columns = sweep.Columns();
  const size_t at = size_t(std::find(columns.begin(), columns.end(), "status") - columns.begin());
  for (const auto& [index, line] : rows) ++status[SweepCsvFields(line).at(at)];
  nlohmann::json j = {{"format", "kron-sweep-results/1"},
                      {"sweep", sweep.path()},
                      {"name", sweep.name()},
                      {"fingerprint", sweep.fingerprint()},
                      {"cases", sweep.size()},
                      {"rows", rows.size()},
                      {"status", status},
                      {"columns", sweep.Columns()},
                      {"wall_s", wall},
                      {"ranks", ranks},
                      {"jobs", jobs},
                      {"mpi_built_in", Ranks::BuiltIn()},
                      {"hdf5_built_in", SweepHdf5::BuiltIn()}};
  std::ofstream(fs::path(dir) / "sweep.json") << j.dump(2) << "\n";
}

int OneCase(const kron::Sweep& sweep, const SweepCommand& o) {
  const std::string out =
      o.out.empty() ? "results/" + sweep.name() + "-case-" + std::to_string(o.case_index) : o.out;
  ResultFiles files(out);
  SweepOptions options;
  options.case_timeout = o.case_timeout;
  const SweepRow row = sweep.Run(size_t(o.case_index), options, {&files});
  const std::vector<std::string> columns = sweep.Columns();
  std::ofstream(fs::path(out) / "case.csv") << SweepCsvHeader(sweep) << "\n"
                                            << SweepCsvRow(row) << "\n";
  std::printf("kron sweep: %s, case %ld of %zu\n", sweep.name().c_str(), o.case_index,
              sweep.size());
  for (size_t k = 0; k < row.params.size(); ++k)
    std::printf("  %-18s %s\n", columns[1 + k].c_str(), row.params[k].c_str());
  std::printf("  %-18s %s%s%s\n", "status", row.status.c_str(), row.error.empty() ? "" : ": ",
              row.error.c_str());
  // The metrics as its row in the table has them (after case, the axes, status and error).
  const std::vector<std::string> fields = SweepCsvFields(SweepCsvRow(row));
  for (size_t k = 3 + row.params.size(); k < columns.size(); ++k)
    if (!fields[k].empty()) std::printf("  %-18s %s\n", columns[k].c_str(), fields[k].c_str());
  std::printf("wrote %s (timeseries.csv, summary.json, case.csv)\n", out.c_str());
  return row.status == "ok" ? 0 : 1;
}

}  // namespace

int SweepCases(const Common& c, const SweepCommand& o) {
  const Ranks ranks;  // refuses an mpirun launch when kron has no MPI
  try {
    PluginRegistry registry;
    RequirePlugins(registry, c);
    const std::unique_ptr<kron::Sweep> sweep = kron::Sweep::Read(o.file, registry);
    if (o.case_index >= 0) {
      if (ranks.size() > 1) throw Error("--case runs one case: start it without mpirun");
      sweep->CaseParams(size_t(o.case_index));  // refuses an index out of range
      return OneCase(*sweep, o);
    }
    if (ranks.size() > 1 && o.jobs > 1)
      throw Error("--jobs is for one process; under mpirun, start one rank per core instead");
    SweepOptions options;
    options.jobs = o.jobs;
    options.case_timeout = o.case_timeout;
    options.series = o.timeseries;
    ranks.Barrier();
    if (ranks.rank() != 0) {
      ranks.Run(*sweep, {}, options, {});
      return 0;
    }
    const std::string dir = o.out.empty() ? "results/" + sweep->name() : o.out;
    std::map<size_t, std::string> rows;
    if (o.resume) rows = ReadTable(*sweep, dir);
    std::vector<size_t> todo;
    for (size_t k = 0; k < sweep->size(); ++k)
      if (!rows.count(k)) todo.push_back(k);
    std::error_code ec;
    fs::create_directories(dir, ec);
    const fs::path table = fs::path(dir) / "cases.csv";
    // The rows kept (without a line a killed sweep left unfinished), then the new rows
    // appended as they come, so that a killed sweep resumes from them; the table is
    // rewritten in case order at the end.
    FILE* f = WriteTable(table, *sweep, rows);
    std::fflush(f);
    WriteMeta(*sweep, dir, rows, 0, ranks.size(), o.jobs);
    std::printf("kron sweep: %s, %zu cases (%zu to run) on %d rank%s × %d job%s\n",
                sweep->name().c_str(), sweep->size(), todo.size(), ranks.size(),
                ranks.size() > 1 ? "s" : "", o.jobs, o.jobs > 1 ? "s" : "");
    const auto start = std::chrono::steady_clock::now();
    auto last_note = start;
    size_t failed = 0, ran = 0;
    std::unique_ptr<SweepHdf5> h5;
    if (o.hdf5 || o.timeseries)
      h5 = std::make_unique<SweepHdf5>((fs::path(dir) / "cases.h5").string(), *sweep, o.resume);
    ranks.Run(*sweep, todo, options,
              [&](size_t index, const std::string& line, const SweepSeries* series) {
                if (h5 && series) h5->Series(index, *series);
                std::fprintf(f, "%s\n", line.c_str());
                std::fflush(f);
                rows[index] = line;
                ++ran;
                if (line.find(",ok,") == std::string::npos) ++failed;
                const auto now = std::chrono::steady_clock::now();
                if (now - last_note > std::chrono::seconds(2) && !o.quiet) {
                  std::fprintf(stderr, "kron sweep: %zu of %zu cases, %zu not ok\n", ran,
                               todo.size(), failed);
                  last_note = now;
                }
              });
    std::fclose(f);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fclose(WriteTable(table, *sweep, rows));
    WriteMeta(*sweep, dir, rows, wall, ranks.size(), o.jobs);
    if (h5) h5->Table(rows);
    std::printf("ran %zu cases in %.3f s (%.2f cases/s), %zu not ok; wrote %s%s and sweep.json\n",
                ran, wall, wall > 0 ? double(ran) / wall : 0.0, failed, table.c_str(),
                h5 ? ", cases.h5" : "");
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "kron: error: %s\n", e.what());
    if (ranks.size() > 1) ranks.Abort(1);
    return 1;
  }
}

}  // namespace kron::cli
