// Benchmark of the N_Vector operations IDA spends its own time in: Debian's SUNDIALS
// serial kernels against the ones kron installs (engine/src/solver/fast_vector_ops.cc).
// Then kron's linear sum with its three vectors taken in turn from a set of 3 or of 16
// (about the vectors an IDA step goes through): whether they stay in the processor's
// caches from one call to the next or stream from memory, at 10^5 and 10^6 entries.
//
//   build/bin/kron_bench_vector_ops
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <chrono>
#include <cstdio>
#include <initializer_list>
#include <vector>

#include "solver/fast_vector_ops.h"

namespace {

template <class F>
double Ms(F&& f, int reps) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) f();
  return 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
}

}  // namespace

int main() {
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  std::printf("%9s %-10s %12s %12s   (ms per call)\n", "entries", "operation", "SUNDIALS", "kron");
  for (long n : {100000L, 1000000L}) {
    N_Vector x[2], y[2], z[2];
    for (int k = 0; k < 2; ++k) {
      x[k] = N_VNew_Serial(n, ctx), y[k] = N_VNew_Serial(n, ctx), z[k] = N_VNew_Serial(n, ctx);
      N_VConst(1.1, x[k]), N_VConst(0.5, y[k]), N_VConst(0.0, z[k]);
    }
    for (N_Vector v : {x[1], y[1], z[1]}) kron::solver::UseFastVectorOps(v);
    const int reps = int(200000000 / n);
    double sink = 0;
    double t[2][4];
    for (int k = 0; k < 2; ++k) {
      // kron's wait until asked for: each is carried out within its timing.
      t[k][0] = Ms([&] {
        N_VLinearSum(0.3, x[k], 0.7, y[k], z[k]);
        kron::solver::FlushVectorOps();
      }, reps);
      t[k][1] = Ms([&] {
        N_VScale(0.3, x[k], z[k]);
        kron::solver::FlushVectorOps();
      }, reps);
      t[k][2] = Ms([&] { sink += N_VWrmsNorm(x[k], y[k]); }, reps);
      t[k][3] = Ms([&] { sink += N_VWrmsNormMask(x[k], y[k], x[k]); }, reps);
    }
    const char* names[4] = {"linearsum", "scale", "wrmsnorm", "wrmsmask"};
    for (int op = 0; op < 4; ++op)
      std::printf("%9ld %-10s %12.3f %12.3f\n", n, names[op], t[0][op], t[1][op]);
    if (sink < 0) std::printf("%g\n", sink);
    for (int k = 0; k < 2; ++k) N_VDestroy(x[k]), N_VDestroy(y[k]), N_VDestroy(z[k]);
  }
  std::printf("\n%9s %8s %12s %12s   (kron's linear sum; GB/s as 3 x 8 bytes an entry)\n",
              "entries", "vectors", "ms per call", "GB/s");
  for (int set : {3, 16}) {
    for (long n : {100000L, 1000000L}) {
      std::vector<N_Vector> v(static_cast<size_t>(set));
      for (N_Vector& x : v) {
        x = N_VNew_Serial(n, ctx);
        kron::solver::UseFastVectorOps(x);
        N_VConst(0.5, x);
      }
      kron::solver::FlushVectorOps();
      const int reps = int(400000000 / n);
      int call = 0;
      const double ms = Ms([&] {
        const int k = 3 * call++;
        N_VLinearSum(0.5, v[size_t(k % set)], 0.5, v[size_t((k + 1) % set)],
                     v[size_t((k + 2) % set)]);
        kron::solver::FlushVectorOps();
      }, reps);
      std::printf("%9ld %8d %12.3f %12.1f\n", n, set, ms, 24e-6 * double(n) / ms);
      for (N_Vector x : v) N_VDestroy(x);
    }
  }
  SUNContext_Free(&ctx);
  return 0;
}
