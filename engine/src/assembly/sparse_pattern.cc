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
  constexpr int32_t kMax = std::numeric_limits<int32_t>::max();
  if (m >= size_t(kMax) || n >= kMax)
    throw Error("the Jacobian has " + std::to_string(m) +
                " contributions, more than the 2^31 - 1 its pattern can number");
  // Bucket the contributions by column (a counting sort: start[j + 1] counts column j,
  // then serves as its cursor, ending at column j + 1's start), then order rows in a
  // column. 32-bit throughout: 4 bytes per contribution of scratch, not 16.
  std::vector<int32_t> start(size_t(n) + 2, 0);
  for (size_t c = 0; c < m; ++c)
    if (rows[c] >= 0 && cols[c] >= 0) ++start[size_t(cols[c]) + 2];
  for (int64_t j = 0; j < n; ++j) start[size_t(j) + 2] += start[size_t(j) + 1];
  std::vector<int32_t> order(static_cast<size_t>(start[size_t(n) + 1]));
  for (size_t c = 0; c < m; ++c)
    if (rows[c] >= 0 && cols[c] >= 0) order[size_t(start[size_t(cols[c]) + 1]++)] = int32_t(c);
  // Now start[j] is column j's first contribution and start[j + 1] one past its last.

  p.slot.assign(m, -1);
  p.colptr.assign(size_t(n) + 1, 0);
  p.rowind.reserve(order.size());
  for (int64_t j = 0; j < n; ++j) {
    auto first = order.begin() + start[size_t(j)], last = order.begin() + start[size_t(j) + 1];
    std::sort(first, last, [&](int32_t a, int32_t b) {
      return rows[size_t(a)] < rows[size_t(b)] || (rows[size_t(a)] == rows[size_t(b)] && a < b);
    });
    for (auto it = first; it != last; ++it) {
      const int32_t r = rows[size_t(*it)];
      if (p.rowind.size() == static_cast<size_t>(p.colptr[size_t(j)]) || p.rowind.back() != r)
        p.rowind.push_back(r);
      p.slot[size_t(*it)] = static_cast<int32_t>(p.rowind.size() - 1);
    }
    p.colptr[size_t(j) + 1] = static_cast<int32_t>(p.rowind.size());
  }
  p.rowind.shrink_to_fit();  // reserved for every contribution; repeats share an entry
  return p;
}

}  // namespace kron::assembly
