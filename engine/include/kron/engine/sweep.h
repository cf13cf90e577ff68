/// @file
/// A sweep (TOML, format kron-sweep/1, docs/formats.md): a base scenario and the axes
/// that vary it — a node parameter over selected buses (listed values, a range, or
/// seeded random draws), the scale of every load, the placement of K units among
/// candidate buses, an event's time, and N-1 contingencies over units, lines or links.
/// The product (or the zip) of the axes gives the cases, each with a stable index: case
/// k is the same run alone, in any thread, rank or order, because every random draw is
/// a function of (seed, axis, element) and every case runs in a Context of its own.
///
/// A case reuses the study of its placement (bound once per distinct placement); its
/// parameters, load scale and events act on its own Context. Its row in the results
/// table holds its parameters, its status and its metrics (SweepMetrics).
#ifndef KRON_ENGINE_SWEEP_H_
#define KRON_ENGINE_SWEEP_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kron/engine/observer.h"
#include "kron/engine/plugin_registry.h"
#include "kron/engine/study.h"

namespace kron {

/// What one case measured, from its recorded frequencies (the [record] buses' ω, as
/// deviations from nominal, in Hz: f = ω / 2π; NaN when it records no bus) and from the
/// state at every step.
struct SweepMetrics {
  double f_final_hz = 0;      ///< the mean recorded frequency at t_end
  double f_nadir_hz = 0;      ///< the lowest recorded frequency ...
  double t_nadir_s = 0;       ///< ... and when
  double rocof_max_hz_s = 0;  ///< max |f(t) − f(t − W)| / W over the buses (W: rocof_window)
  /// From the case's last event (or 0): how long until every recorded frequency stays
  /// within band_hz of its final value.
  double settling_time_s = 0;
  double line_loading_max = 0;   ///< max over steps and lines in service of |θ_i − θ_j| / γ
  double sharing_error_max = 0;  ///< max |u_i/D_i − u_j/D_j| at t_end, within each island
  double gamma_initial = 0;      ///< Γ at t = 0 (the feasibility test)
  long steps = 0;
  /// Wall times, the only columns that differ between runs: the whole case (its context,
  /// its changes, its run and its metrics), and of that the integration (Simulate's).
  double wall_s = 0;
  double simulate_s = 0;
};

/// A case's recorded rows, when SweepOptions::series asks for them: t, and values
/// (t.size() × columns.size(), row-major) in the columns of its timeseries.csv.
struct SweepSeries {
  std::vector<std::string> columns;
  std::vector<double> t, values;
};

/// A case's row: its index, its parameters (as the table writes them), its status
/// ("ok", "failed" or "timeout") with the reason, and its metrics (when it ran).
struct SweepRow {
  size_t index = 0;
  std::vector<std::string> params;
  std::string status;
  std::string error;
  bool has_metrics = false;  ///< false when the case failed before its run started
  SweepMetrics metrics;
  std::shared_ptr<const SweepSeries> series;  ///< with SweepOptions::series
};

struct SweepOptions {
  int jobs = 1;             ///< threads, each running one case at a time in its own Context
  double case_timeout = 0;  ///< s of wall time per case; 0: none
  bool series = false;      ///< keep each case's recorded rows (SweepRow::series)
};

class Sweep {
 public:
  /// Read a sweep file, its base scenario and network; bind the base study and check
  /// every axis against it. Throws Error naming the sweep file's line.
  static std::unique_ptr<Sweep> Read(const std::string& path, const PluginRegistry& registry);
  /// The same from TOML text; relative paths resolve against `base_dir`.
  static std::unique_ptr<Sweep> Parse(const std::string& text, const std::string& base_dir,
                                      const std::string& name, const PluginRegistry& registry);
  ~Sweep();

  const std::string& path() const;
  const std::string& name() const;
  /// A digest of the sweep file's text and its base scenario's: a results table from
  /// another sweep has another.
  const std::string& fingerprint() const;
  /// Number of cases.
  size_t size() const;
  /// The table's columns: case, one per axis, status, error, then the metrics.
  std::vector<std::string> Columns() const;
  /// The axes' values of case `index` (as the table writes them). Throws Error when the
  /// index is out of range.
  std::vector<std::string> CaseParams(size_t index) const;
  /// The base study (the first placement's, when the sweep places units).
  const Study& base() const;

  /// Run case `index` (thread-safe): its row, with `observers` attached to its run (a
  /// results folder for `kron sweep --case`). A failure is the row's status, not an
  /// exception; an index out of range throws Error.
  SweepRow Run(size_t index, const SweepOptions& options,
               const std::vector<Observer*>& observers = {}) const;
  /// Run `cases` in options.jobs threads, handing each its next case as it finishes (cases
  /// differ in cost); `done` is called for every row, one call at a time, in completion
  /// order.
  void Run(const std::vector<size_t>& cases, const SweepOptions& options,
           const std::function<void(const SweepRow&)>& done) const;

 private:
  Sweep();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The table's header line and a row's line (CSV, numbers with 17 significant digits so
/// that a table read back is bit-identical), without the newline.
std::string SweepCsvHeader(const Sweep& sweep);
std::string SweepCsvRow(const SweepRow& row);
/// The fields of such a line, unquoted.
std::vector<std::string> SweepCsvFields(const std::string& line);

}  // namespace kron

#endif  // KRON_ENGINE_SWEEP_H_
