#include "finite_difference.h"

#include <cmath>

namespace kron::assembly {
namespace {

// Central differences in one local direction for every instance at once: x (count × w)
// is perturbed in column j; the residual (count × rows) goes to res_plus / res_minus.
template <class Eval>
int Differences(std::vector<double>& x, size_t count, size_t w, size_t j,
                FiniteDifferenceScratch& s, const Eval& eval) {
  s.step.resize(count);
  for (size_t k = 0; k < count; ++k) {
    const double x0 = x[k * w + j];
    s.step[k] = 1e-6 * (1.0 + std::abs(x0));
    x[k * w + j] = x0 + s.step[k];
  }
  if (int rc = eval(s.res_plus.data())) return rc;
  for (size_t k = 0; k < count; ++k) x[k * w + j] -= 2 * s.step[k];
  if (int rc = eval(s.res_minus.data())) return rc;
  for (size_t k = 0; k < count; ++k) x[k * w + j] += s.step[k];
  return 0;
}

}  // namespace

int NodeJacobianByDifferences(const kron_model& m, const kron_batch& b, size_t nv, size_t ni,
                              double t, double* d_y, double* d_yp, double* d_in,
                              FiniteDifferenceScratch& s) {
  const size_t n = b.count;
  s.y.assign(b.y, b.y + n * nv);
  s.yp.assign(b.yp, b.yp + n * nv);
  s.in.assign(b.inputs, b.inputs + n * ni);
  s.res_plus.resize(n * nv);
  s.res_minus.resize(n * nv);
  kron_batch pb{sizeof(kron_batch), n, b.params, s.y.data(), s.yp.data(), s.in.data(), b.host};
  auto eval = [&](double* r) { return m.residual(m.model_data, &pb, t, r); };
  // Block 0: y, 1: y', 2: inputs.
  struct Block {
    std::vector<double>* x;
    size_t w;
    double* d;
  } blocks[3] = {{&s.y, nv, d_y}, {&s.yp, nv, d_yp}, {&s.in, ni, d_in}};
  for (const Block& blk : blocks) {
    for (size_t j = 0; j < blk.w; ++j) {
      if (int rc = Differences(*blk.x, n, blk.w, j, s, eval)) return rc;
      for (size_t k = 0; k < n; ++k)
        for (size_t i = 0; i < nv; ++i)
          blk.d[(k * nv + i) * blk.w + j] =
              (s.res_plus[k * nv + i] - s.res_minus[k * nv + i]) / (2 * s.step[k]);
    }
  }
  return 0;
}

int EdgeJacobianByDifferences(const kron_model& m, const kron_batch& b, size_t nq, double t,
                              double* d, FiniteDifferenceScratch& s) {
  const size_t n = b.count, w = 2 * nq;
  s.y.assign(b.y, b.y + n * w);
  s.res_plus.resize(n * w);
  s.res_minus.resize(n * w);
  kron_batch pb{sizeof(kron_batch), n, b.params, s.y.data(), nullptr, nullptr, b.host};
  auto eval = [&](double* r) { return m.residual(m.model_data, &pb, t, r); };
  for (size_t j = 0; j < w; ++j) {
    if (int rc = Differences(s.y, n, w, j, s, eval)) return rc;
    for (size_t k = 0; k < n; ++k)
      for (size_t i = 0; i < w; ++i)
        d[(k * w + i) * w + j] = (s.res_plus[k * w + i] - s.res_minus[k * w + i]) / (2 * s.step[k]);
  }
  return 0;
}

}  // namespace kron::assembly
