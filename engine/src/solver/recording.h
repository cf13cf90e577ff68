// What a run records: the columns of its rows ("omega:<bus>" and "P_e:<bus>" at the
// recorded buses, then the [record] variables), and every variable of the nodes at a
// bus for the summaries.
#ifndef KRON_ENGINE_SRC_SOLVER_RECORDING_H_
#define KRON_ENGINE_SRC_SOLVER_RECORDING_H_

#include <string>
#include <utility>
#include <vector>

#include "kron/engine/context.h"
#include "kron/engine/study.h"

namespace kron::solver {

class Recording {
 public:
  /// Resolves [record] variables at `buses`; throws Error naming the list's line when a
  /// name matches no node at any of them, or two layers at one bus.
  Recording(const Context& context, const std::vector<size_t>& buses);
  const std::vector<std::string>& columns() const { return columns_; }
  /// The row at (y, y'), in column order, with the parameters of `context` (output gains).
  void Row(const Context& context, const double* y, const double* yp,
           std::vector<double>* row) const;

 private:
  struct Column {
    enum class Kind { kValue, kInjection } kind = Kind::kValue;
    long index = -1;  // kValue: the variable (in y, or in y' when derivative)
    bool derivative = false;
    double gain = 1.0;     // an output's constant gain ...
    long gain_block = -1;  // ... and the node block and parameter index of its factor
    size_t gain_param = 0;
    size_t bus = 0;  // kInjection: the bus and the quantity of the lines' flows
    size_t quantity = 0;
  };
  std::vector<std::string> columns_;
  std::vector<Column> spec_;
  std::vector<size_t> buses_;
};

/// The buses [record] buses selects (none for an empty list).
std::vector<size_t> RecordedBuses(const Study& study);

/// Every variable of every node at `bus`: (layer, [(name, value)]) in layer order, the
/// electrical layer first; where a layer has several devices at the bus, each variable is
/// named "<model>.<name>".
std::vector<std::pair<std::string, std::vector<std::pair<std::string, double>>>> NodeVariables(
    const Context& context, size_t bus, const std::vector<double>& y);

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_RECORDING_H_
