// A compressed-sparse-column pattern built once from a list of (row, column)
// contributions, with the map from each contribution to its nonzero slot.
#ifndef KRON_ENGINE_SRC_ASSEMBLY_SPARSE_PATTERN_H_
#define KRON_ENGINE_SRC_ASSEMBLY_SPARSE_PATTERN_H_

#include <cstdint>
#include <vector>

namespace kron::assembly {

struct SparsePattern {
  int64_t n = 0;                // square: n × n
  std::vector<int32_t> colptr;  // n + 1
  std::vector<int32_t> rowind;  // nnz, sorted within each column
  std::vector<int32_t> slot;    // per contribution: nonzero index, or -1 if skipped
  int64_t nnz() const { return static_cast<int64_t>(rowind.size()); }
};

/// Contributions with a negative row or column are skipped (slot -1). 32-bit indices
/// throughout (KLU's and AMD's int interfaces take them as they are): throws for 2³¹
/// contributions or more (about 4·10⁸ buses), which they cannot number.
SparsePattern BuildPattern(int64_t n, const std::vector<int32_t>& rows,
                           const std::vector<int32_t>& cols);

}  // namespace kron::assembly

#endif  // KRON_ENGINE_SRC_ASSEMBLY_SPARSE_PATTERN_H_
