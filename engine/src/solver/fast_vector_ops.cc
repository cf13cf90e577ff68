#include "fast_vector_ops.h"

#include <nvector/nvector_serial.h>

#include <algorithm>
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

// z_i = c (IDA zeroes its Newton correction before every step's iteration).
void Const(sunrealtype c, N_Vector zv) { std::fill_n(NV_DATA_S(zv), NV_LENGTH_S(zv), c); }

// z = Σ_j c_j X_j, in one pass over memory: chunk by chunk (in the first-level cache),
// z = c_0 X_0, then z = c_j X_j + z for j = 1, 2, ..., the very operations and order of
// SUNDIALS' fallback (a scale, then linear sums), so the result is the same to the bit,
// but each vector is read once instead of z being read and written nvec times. IDA's
// predictor combines k + 1 of its history vectors this way at every step. z may be X_0.
int LinearCombination(int nvec, sunrealtype* c, N_Vector* xv, N_Vector zv) {
  constexpr sunindextype kChunk = 512;
  const sunindextype n = NV_LENGTH_S(zv);
  double* z = NV_DATA_S(zv);
  for (sunindextype i0 = 0; i0 < n; i0 += kChunk) {
    const sunindextype i1 = std::min(n, i0 + kChunk);
    const double* x0 = NV_DATA_S(xv[0]);
    for (sunindextype i = i0; i < i1; ++i) z[i] = c[0] * x0[i];
    for (int j = 1; j < nvec; ++j) {
      const double* x = NV_DATA_S(xv[j]);
      const double a = c[j];
      for (sunindextype i = i0; i < i1; ++i) z[i] = a * x[i] + 1.0 * z[i];
    }
  }
  return 0;
}

// Z_j = a X_j + b Y_j for j = 0, 1, ..., chunk by chunk with j in order within each: the
// fallback's operations to the bit, in one pass over memory. IDA's step completion
// updates its history this way at every step with Y_j = X_{j−1} (just updated, still in
// the cache): phi[k] += e, phi[k−1] += phi[k], ..., which the fallback's k + 1 separate
// linear sums read from memory again.
int LinearSumVectorArray(int nvec, sunrealtype a, N_Vector* xv, sunrealtype b, N_Vector* yv,
                         N_Vector* zv) {
  constexpr sunindextype kChunk = 512;
  const sunindextype n = NV_LENGTH_S(zv[0]);
  for (sunindextype i0 = 0; i0 < n; i0 += kChunk) {
    const sunindextype i1 = std::min(n, i0 + kChunk);
    for (int j = 0; j < nvec; ++j) {
      const double* x = NV_DATA_S(xv[j]);
      const double* y = NV_DATA_S(yv[j]);
      double* z = NV_DATA_S(zv[j]);
      for (sunindextype i = i0; i < i1; ++i) z[i] = a * x[i] + b * y[i];
    }
  }
  return 0;
}

}  // namespace

void UseFastVectorOps(N_Vector v) {
  v->ops->nvwrmsnorm = &WrmsNorm;
  v->ops->nvwrmsnormmask = &WrmsNormMask;
  v->ops->nvwsqrsumlocal = &WSqrSumLocal;
  v->ops->nvwsqrsummasklocal = &WSqrSumMaskLocal;
  v->ops->nvlinearsum = &LinearSum;
  v->ops->nvscale = &Scale;
  v->ops->nvlinearcombination = &LinearCombination;
  v->ops->nvlinearsumvectorarray = &LinearSumVectorArray;
  v->ops->nvconst = &Const;
}

}  // namespace kron::solver
