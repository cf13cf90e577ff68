#include "sparse_pattern.h"

#include <algorithm>
#include <limits>
#include <string>

#include "kron/engine/error.h"

namespace kron::assembly {

SparsePattern BuildPattern(int64_t n, const std::vector<int32_t>& rows,
                           const std::vector<int32_t>& cols) {
  SparsePattern p;
  p.n = n;
  const size_t m = rows.size();
  // Bucket the contributions by column (counting sort), then order rows in a column.
  std::vector<int64_t> start(n + 1, 0);
  for (size_t c = 0; c < m; ++c)
    if (rows[c] >= 0 && cols[c] >= 0) ++start[cols[c] + 1];
  for (int64_t j = 0; j < n; ++j) start[j + 1] += start[j];
  if (start[n] >= std::numeric_limits<int32_t>::max())
    throw Error("the Jacobian has " + std::to_string(start[n]) +
                " contributions, more than the 2^31 - 1 its pattern can number");
  std::vector<int64_t> order(start[n]);
  std::vector<int64_t> fill(start.begin(), start.end() - 1);
  for (size_t c = 0; c < m; ++c)
    if (rows[c] >= 0 && cols[c] >= 0) order[fill[cols[c]]++] = static_cast<int64_t>(c);

  p.slot.assign(m, -1);
  p.colptr.assign(n + 1, 0);
  p.rowind.reserve(order.size());
  for (int64_t j = 0; j < n; ++j) {
    auto first = order.begin() + start[j], last = order.begin() + start[j + 1];
    std::sort(first, last, [&](int64_t a, int64_t b) {
      return rows[a] < rows[b] || (rows[a] == rows[b] && a < b);
    });
    for (auto it = first; it != last; ++it) {
      if (p.rowind.size() == static_cast<size_t>(p.colptr[j]) || p.rowind.back() != rows[*it])
        p.rowind.push_back(rows[*it]);
      p.slot[*it] = static_cast<int32_t>(p.rowind.size() - 1);
    }
    p.colptr[j + 1] = static_cast<int64_t>(p.rowind.size());
  }
  return p;
}

}  // namespace kron::assembly
