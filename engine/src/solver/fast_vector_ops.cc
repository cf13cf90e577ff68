#include "fast_vector_ops.h"

#include <nvector/nvector_serial.h>

#include <cmath>

namespace kron::solver {
namespace {

// Σ (x_i w_i)² over the entries with mask_i > 0 (all entries when mask is null), in four
// independent partial sums.
double WeightedSquareSum(N_Vector xv, N_Vector wv, N_Vector maskv) {
  const sunindextype n = NV_LENGTH_S(xv);
  const double* x = NV_DATA_S(xv);
  const double* w = NV_DATA_S(wv);
  const double* m = maskv ? NV_DATA_S(maskv) : nullptr;
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  sunindextype i = 0;
  auto term = [&](sunindextype k) {
    const double p = x[k] * w[k];
    return (m == nullptr || m[k] > 0) ? p * p : 0.0;
  };
  for (; i + 4 <= n; i += 4) {
    s0 += term(i);
    s1 += term(i + 1);
    s2 += term(i + 2);
    s3 += term(i + 3);
  }
  for (; i < n; ++i) s0 += term(i);
  return (s0 + s1) + (s2 + s3);
}

sunrealtype WSqrSumLocal(N_Vector x, N_Vector w) { return WeightedSquareSum(x, w, nullptr); }
sunrealtype WSqrSumMaskLocal(N_Vector x, N_Vector w, N_Vector id) {
  return WeightedSquareSum(x, w, id);
}
sunrealtype WrmsNorm(N_Vector x, N_Vector w) {
  return std::sqrt(WeightedSquareSum(x, w, nullptr) / double(NV_LENGTH_S(x)));
}
sunrealtype WrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(WeightedSquareSum(x, w, id) / double(NV_LENGTH_S(x)));
}

// z = a x + b y; z may be x or y.
void LinearSum(sunrealtype a, N_Vector xv, sunrealtype b, N_Vector yv, N_Vector zv) {
  const sunindextype n = NV_LENGTH_S(xv);
  const double* x = NV_DATA_S(xv);
  const double* y = NV_DATA_S(yv);
  double* z = NV_DATA_S(zv);
  for (sunindextype i = 0; i < n; ++i) z[i] = a * x[i] + b * y[i];
}

// z = c x; z may be x.
void Scale(sunrealtype c, N_Vector xv, N_Vector zv) {
  const sunindextype n = NV_LENGTH_S(xv);
  const double* x = NV_DATA_S(xv);
  double* z = NV_DATA_S(zv);
  for (sunindextype i = 0; i < n; ++i) z[i] = c * x[i];
}

}  // namespace

void UseFastVectorOps(N_Vector v) {
  v->ops->nvwrmsnorm = &WrmsNorm;
  v->ops->nvwrmsnormmask = &WrmsNormMask;
  v->ops->nvwsqrsumlocal = &WSqrSumLocal;
  v->ops->nvwsqrsummasklocal = &WSqrSumMaskLocal;
  v->ops->nvlinearsum = &LinearSum;
  v->ops->nvscale = &Scale;
}

}  // namespace kron::solver
