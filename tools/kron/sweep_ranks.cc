// Cases over MPI ranks (sweep_ranks.h). Only the main thread of a rank calls MPI; on rank 0
// a worker thread runs cases beside it, and the main thread polls for requests with
// pauses (OpenMPI's blocking calls spin, which would take the core the worker needs).
#include "sweep_ranks.h"

#include "kron/engine/error.h"

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <thread>

#ifdef KRON_WITH_MPI
#include <mpi.h>
#endif

namespace kron::cli {
namespace {

// Launched by mpirun (OpenMPI or another runtime that says so in the environment)?
bool Launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

#ifdef KRON_WITH_MPI
enum Tag { kAsk = 1, kCase = 2, kRow = 3, kColumns = 4, kValues = 5 };

// A row's series follows it: its column names (one per line), then t and the values.
void SendSeries(const SweepSeries& s) {
  std::string names;
  for (const std::string& c : s.columns) names += c + "\n";
  std::vector<double> data = s.t;
  data.insert(data.end(), s.values.begin(), s.values.end());
  MPI_Send(names.data(), int(names.size()), MPI_CHAR, 0, kColumns, MPI_COMM_WORLD);
  MPI_Send(data.data(), int(data.size()), MPI_DOUBLE, 0, kValues, MPI_COMM_WORLD);
}

SweepSeries ReceiveSeries(int source) {
  SweepSeries s;
  MPI_Status status;
  int n = 0;
  MPI_Probe(source, kColumns, MPI_COMM_WORLD, &status);
  MPI_Get_count(&status, MPI_CHAR, &n);
  std::string names(size_t(n), '\0');
  MPI_Recv(names.data(), n, MPI_CHAR, source, kColumns, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  for (size_t at = 0, end; (end = names.find('\n', at)) != std::string::npos; at = end + 1)
    s.columns.push_back(names.substr(at, end - at));
  MPI_Probe(source, kValues, MPI_COMM_WORLD, &status);
  MPI_Get_count(&status, MPI_DOUBLE, &n);
  std::vector<double> data(static_cast<size_t>(n));
  MPI_Recv(data.data(), n, MPI_DOUBLE, source, kValues, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  const size_t rows = s.columns.empty() ? 0 : size_t(n) / (1 + s.columns.size());
  s.t.assign(data.begin(), data.begin() + long(rows));
  s.values.assign(data.begin() + long(rows), data.end());
  return s;
}
#endif

}  // namespace

Ranks::Ranks() {
#ifndef KRON_WITH_MPI
  // Every copy mpirun started would run the whole sweep into the same files.
  if (Launched())
    throw Error("this kron was built without MPI (install libopenmpi-dev and build again): "
                "start kron sweep without mpirun, with --jobs N for the cores of one machine");
#else
  if (!Launched()) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

Ranks::~Ranks() {
#ifdef KRON_WITH_MPI
  int on = 0;
  MPI_Initialized(&on);
  if (on) MPI_Finalize();
#endif
}

bool Ranks::BuiltIn() {
#ifdef KRON_WITH_MPI
  return true;
#else
  return false;
#endif
}

void Ranks::Barrier() const {
#ifdef KRON_WITH_MPI
  if (size_ > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

void Ranks::Abort(int code) const {
#ifdef KRON_WITH_MPI
  if (size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

void Ranks::Run(const kron::Sweep& sweep, const std::vector<size_t>& cases,
                const SweepOptions& options, const Done& done) const {
  if (size_ == 1) {
    sweep.Run(cases, options,
              [&](const SweepRow& row) { done(row.index, SweepCsvRow(row), row.series.get()); });
    return;
  }
#ifdef KRON_WITH_MPI
  SweepOptions one = options;
  one.jobs = 1;
  if (rank_ != 0) {
    // Ask for the next case before running this one (the answer's latency hides behind
    // the run), send the row; rank 0 answers −1 when no case is left.
    MPI_Send(nullptr, 0, MPI_CHAR, 0, kAsk, MPI_COMM_WORLD);
    for (;;) {
      long index = -1;
      MPI_Recv(&index, 1, MPI_LONG, 0, kCase, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (index < 0) return;
      MPI_Send(nullptr, 0, MPI_CHAR, 0, kAsk, MPI_COMM_WORLD);
      const SweepRow row = sweep.Run(size_t(index), one);
      const std::string line = SweepCsvRow(row);
      MPI_Send(line.data(), int(line.size()), MPI_CHAR, 0, kRow, MPI_COMM_WORLD);
      if (one.series) SendSeries(row.series ? *row.series : SweepSeries());
    }
  }
  std::atomic<size_t> next{0};
  std::mutex done_mutex;
  // Rank 0's own share, on a thread of its own.
  std::thread local([&] {
    for (size_t i; (i = next++) < cases.size();) {
      const SweepRow row = sweep.Run(cases[i], one);
      const std::string line = SweepCsvRow(row);
      std::lock_guard<std::mutex> lock(done_mutex);
      done(row.index, line, row.series.get());
    }
  });
  int finished = 0;        // ranks told to stop
  size_t outstanding = 0;  // cases handed to other ranks whose rows have not come
  while (finished < size_ - 1 || outstanding > 0) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    if (status.MPI_TAG == kAsk) {
      MPI_Recv(nullptr, 0, MPI_CHAR, status.MPI_SOURCE, kAsk, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      const size_t i = next++;
      const long index = i < cases.size() ? long(cases[i]) : -1;
      MPI_Send(&index, 1, MPI_LONG, status.MPI_SOURCE, kCase, MPI_COMM_WORLD);
      if (index < 0)
        ++finished;
      else
        ++outstanding;
    } else {
      int n = 0;
      MPI_Get_count(&status, MPI_CHAR, &n);
      std::string line(size_t(n), '\0');
      MPI_Recv(line.data(), n, MPI_CHAR, status.MPI_SOURCE, kRow, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      --outstanding;
      SweepSeries series;
      if (one.series) series = ReceiveSeries(status.MPI_SOURCE);
      std::lock_guard<std::mutex> lock(done_mutex);
      done(size_t(std::stol(line)), line, one.series ? &series : nullptr);
    }
  }
  local.join();
#endif
}

}  // namespace kron::cli
