// The max norm of a residual, and where it is largest; a NaN entry makes it NaN (so a
// residual that is not finite is never taken for a small one).
#ifndef KRON_ENGINE_SRC_SOLVER_NORM_H_
#define KRON_ENGINE_SRC_SOLVER_NORM_H_

#include <cmath>
#include <cstddef>
#include <vector>

namespace kron::solver {

inline double NormInf(const std::vector<double>& v, size_t* at = nullptr) {
  double m = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if (!(std::abs(v[i]) <= m)) {
      m = std::abs(v[i]);
      if (at) *at = i;
    }
  return m;
}

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_NORM_H_
