// A sweep's results in HDF5 (Debian's libhdf5, when kron was built with it): DIR/cases.h5
// holds /table, one dataset per column of cases.csv (numbers as float64, text as UTF-8
// strings), and with --timeseries /cases/<index>/{t, values} with the columns as an
// attribute of values.
#ifndef KRON_TOOLS_KRON_SWEEP_HDF5_H_
#define KRON_TOOLS_KRON_SWEEP_HDF5_H_

#include <map>
#include <string>
#include <vector>

#include "kron/engine/sweep.h"

namespace kron::cli {

class SweepHdf5 {
 public:
  /// Opens `path` (keeping its cases when `keep`, as --resume does) or creates it.
  /// Throws Error when kron was built without HDF5 or the file cannot be written.
  SweepHdf5(const std::string& path, const kron::Sweep& sweep, bool keep);
  ~SweepHdf5();
  SweepHdf5(const SweepHdf5&) = delete;
  SweepHdf5& operator=(const SweepHdf5&) = delete;
  static bool BuiltIn();

  /// /cases/<index>: the case's rows.
  void Series(size_t index, const SweepSeries& series);
  /// /table from the table's rows (CSV lines, in case order).
  void Table(const std::map<size_t, std::string>& rows);

 private:
  std::string path_;
  std::vector<std::string> columns_;
  long file_ = -1;
};

}  // namespace kron::cli

#endif  // KRON_TOOLS_KRON_SWEEP_HDF5_H_
