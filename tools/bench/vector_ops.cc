// Benchmark of the N_Vector operations IDA spends its own time in: Debian's SUNDIALS
// serial kernels against the ones kron installs (engine/src/solver/fast_vector_ops.cc).
//
//   build/bin/kron_bench_vector_ops
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <chrono>
#include <cstdio>
#include <initializer_list>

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
  SUNContext_Free(&ctx);
  return 0;
}
