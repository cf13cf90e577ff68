// The subset of MATLAB that MATPOWER case files use: a script of statements, each
//
//   function mpc = NAME                       the case's name
//   mpc.FIELD = [ rows ];  or = { ... };      a matrix (rows by ';' or newline, entries
//                                             by spaces or ',', each an expression)
//   mpc.FIELD = expr;  / mpc.FIELD = 'text';  a scalar or a string
//   NAME = expr;                              a scalar variable
//   [A, B, ...] = idx_bus | idx_brch | idx_gen | idx_cost;   MATPOWER's column names
//   mpc.FIELD(rows, cols) = expr;             assignment to part of a matrix
//
// with expressions over numbers, variables, mpc.FIELD, mpc.FIELD(rows, cols) (':' for all,
// a vector [a b] or a scalar), + − * / ^ .* ./ .^, unary minus, parentheses and sin cos
// tan asin acos atan sqrt exp log abs. Anything else is refused naming the file and line,
// so a conversion the reader cannot follow is never skipped silently.
#ifndef KRON_ENGINE_SRC_NETWORK_MATLAB_SUBSET_H_
#define KRON_ENGINE_SRC_NETWORK_MATLAB_SUBSET_H_

#include <map>
#include <string>
#include <vector>

namespace kron::matlab {

/// A real matrix, row-major; a scalar is 1 × 1.
struct Matrix {
  size_t rows = 0, cols = 0;
  std::vector<double> v;
  double& at(size_t r, size_t c) { return v[r * cols + c]; }
  double at(size_t r, size_t c) const { return v[r * cols + c]; }
  bool scalar() const { return rows == 1 && cols == 1; }
};

struct Script {
  std::string function_name;
  std::map<std::string, Matrix> fields;        ///< mpc.FIELD matrices and scalars
  std::map<std::string, std::string> strings;  ///< mpc.FIELD = 'text'
  /// The statements after the data, as written, with their lines ("conversions").
  std::vector<std::pair<int, std::string>> statements;
};

/// Run a case file. Throws Error naming `path` and the line.
Script Run(const std::string& path);

}  // namespace kron::matlab

#endif  // KRON_ENGINE_SRC_NETWORK_MATLAB_SUBSET_H_
