// The ranks of `mpirun -n K kron sweep`: rank 0 hands out cases one at a time as ranks
// ask for them (cases differ in cost) and gathers their rows; it runs cases itself between
// requests. Without MPI (not built in, or not launched by mpirun) there is one rank.
#ifndef KRON_TOOLS_KRON_SWEEP_RANKS_H_
#define KRON_TOOLS_KRON_SWEEP_RANKS_H_

#include <functional>
#include <string>
#include <vector>

#include "kron/engine/sweep.h"

namespace kron::cli {

class Ranks {
 public:
  /// Joins the MPI launch this process belongs to, if any.
  Ranks();
  ~Ranks();
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Whether this kron was built with MPI (OpenMPI found when it was configured).
  static bool BuiltIn();
  /// Waits until every rank is there (all have read the sweep and bound its base study).
  void Barrier() const;
  /// Ends every rank at once after an error on one of them (a no-op on one rank).
  [[noreturn]] void Abort(int code) const;

  /// Rank 0: runs `cases` over every rank (and `options.jobs` threads on one rank) and
  /// calls `done` with each row's index, CSV line and (with options.series) recorded rows,
  /// one call at a time. The other ranks: run what rank 0 hands them, and return when it
  /// has no more.
  using Done = std::function<void(size_t, const std::string&, const SweepSeries*)>;
  void Run(const kron::Sweep& sweep, const std::vector<size_t>& cases, const SweepOptions& options,
           const Done& done) const;

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace kron::cli

#endif  // KRON_TOOLS_KRON_SWEEP_RANKS_H_
