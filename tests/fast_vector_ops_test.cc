// The waiting vector operations (engine/src/solver/fast_vector_ops.cc) against SUNDIALS'
// serial ones: a run of them as IDA issues them, to the bit; a masked norm whose mask is
// changed between norms in each way a mask can be written (the compact copy of the mask
// must follow it); a caller's kernel that reads its vector at any entry, between writes to
// that vector; a linear solve in place, whose copy and scratch vector are not written; a
// vector nothing reads, whose writes are dropped and whose reading stops the process.
#include "solver/fast_vector_ops.h"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <random>
#include <vector>

namespace kron {
namespace {

// Not a multiple of the chunk (512) nor of the norm's four partial sums.
constexpr sunindextype kN = 1283;

class FastVectorOps : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(SUNContext_Create(nullptr, &ctx_), 0); }
  void TearDown() override {
    solver::FlushVectorOps();
    for (N_Vector v : made_) N_VDestroy(v);
    SUNContext_Free(&ctx_);
  }
  // A vector of random values in [-1, 1], with kron's operations or SUNDIALS' own.
  N_Vector Vector(bool fast, unsigned seed) {
    N_Vector v = N_VNew_Serial(kN, ctx_);
    if (fast) solver::UseFastVectorOps(v);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double* d = N_VGetArrayPointer(v);
    for (sunindextype i = 0; i < kN; ++i) d[i] = u(rng);
    made_.push_back(v);
    return v;
  }
  static std::vector<double> Values(N_Vector v) {
    const double* d = N_VGetArrayPointer(v);
    return {d, d + kN};
  }
  // The masked weighted RMS norm, summed in long double.
  static double MaskedNorm(N_Vector x, N_Vector w, N_Vector m) {
    const double *xd = N_VGetArrayPointer(x), *wd = N_VGetArrayPointer(w),
                 *md = N_VGetArrayPointer(m);
    long double s = 0;
    for (sunindextype i = 0; i < kN; ++i)
      if (md[i] > 0) s += (long double)(xd[i] * wd[i]) * (xd[i] * wd[i]);
    return double(std::sqrt(s / kN));
  }

  SUNContext ctx_ = nullptr;
  std::vector<N_Vector> made_;
};

TEST_F(FastVectorOps, ARunOfOperationsGivesSundialsResultsToTheBit) {
  // IDA's step: the history update, a predictor of six terms, a zero correction, the
  // iterate, then the values asked for.
  N_Vector fast[8], ref[8];
  for (int k = 0; k < 8; ++k) fast[k] = Vector(true, 7 + k), ref[k] = Vector(false, 7 + k);
  for (N_Vector* v : {fast, ref}) {
    N_VLinearSumVectorArray(3, 1.0, v, 1.0, v + 1, v + 1);
    double c[6] = {1.0, 0.7, -0.3, 0.2, 1.0 / 3.0, -0.05};
    N_VLinearCombination(6, c, v, v[6]);
    N_VConst(0.0, v[7]);
    N_VLinearSum(1.0, v[6], 1.0, v[7], v[0]);
    N_VLinearSum(1.0, v[6], 2.5, v[7], v[5]);
    N_VScale(-0.75, v[5], v[4]);
  }
  for (int k = 0; k < 8; ++k) EXPECT_EQ(Values(fast[k]), Values(ref[k])) << "vector " << k;
}

TEST_F(FastVectorOps, AConstantIsReadForItsEntriesAndWrittenWhereTheyAreNeeded) {
  // Every operation that can read a vector set to a constant, against SUNDIALS' own.
  N_Vector fast[8], ref[8];
  for (int k = 0; k < 8; ++k) fast[k] = Vector(true, 20 + k), ref[k] = Vector(false, 20 + k);
  std::vector<double> norms[2];
  for (int f = 0; f < 2; ++f) {
    N_Vector* v = f == 0 ? fast : ref;
    N_VConst(-0.5, v[0]);
    N_VConst(3.0, v[1]);
    N_VLinearSum(2.0, v[0], 0.3, v[2], v[3]);  // x constant
    N_VLinearSum(0.7, v[2], -1.5, v[0], v[4]);  // y constant
    N_VLinearSum(1.0, v[0], 1.0, v[1], v[5]);   // both: a constant
    N_VScale(0.1, v[5], v[6]);                   // a constant's scale: a constant
    N_VLinearSum(1.0, v[0], 1.0, v[2], v[0]);   // written over, from its constant
    double c[3] = {1.0, -2.0, 0.25};
    N_Vector terms[3] = {v[6], v[2], v[1]};
    N_VLinearCombination(3, c, terms, v[7]);    // terms constant
    norms[f].push_back(N_VWrmsNorm(v[1], v[2]));  // a constant's norm
    norms[f].push_back(N_VMaxNorm(v[6]));         // one of the serial vector's own
    N_VConst(4.0, v[6]);
  }
  for (int k = 0; k < 8; ++k) EXPECT_EQ(Values(fast[k]), Values(ref[k])) << "vector " << k;
  EXPECT_NEAR(norms[0][0], norms[1][0], 1e-15 * norms[1][0]);
  EXPECT_EQ(norms[0][1], norms[1][1]);
}

TEST_F(FastVectorOps, AMaskedNormFollowsEveryChangeOfItsMask) {
  N_Vector x = Vector(true, 1), w = Vector(true, 2), m = Vector(true, 3), other = Vector(true, 4);
  auto norm = [&] { return N_VWrmsNormMask(x, w, m); };
  auto expect = [&](const char* after) {
    const double got = norm(), want = MaskedNorm(x, w, m);
    EXPECT_NEAR(got, want, 1e-14 * want) << after;
    EXPECT_EQ(norm(), got) << after << ", asked twice";
  };
  expect("the first norm");
  N_VConst(1.0, m);  // an operation that waits, into the mask
  expect("a constant into the mask");
  N_VGetArrayPointer(m)[5] = -1.0;  // its values written by a pointer asked for anew
  N_VGetArrayPointer(m)[kN - 1] = 0.0;
  expect("entries written by a pointer");
  N_VScale(1.0, other, m);  // as IDASetId copies the caller's id into IDA's
  expect("a copy into the mask");
  N_VAbs(other, m);  // one of the serial vector's operations
  expect("an absolute value into the mask");
  N_VLinearSum(1.0, x, 1.0, w, other);  // another vector's changes keep the mask
  N_VGetArrayPointer(other)[0] = 3.0;
  expect("another vector changed");
}

TEST_F(FastVectorOps, ASolveInPlaceDropsIdasCopyAndWritesOfItsScratch) {
  // idaLsSolve's calls around the linear solver: x zeroed, the solve (here b halved, by
  // pointer, in place), x copied into b, b scaled for a change of cj.
  N_Vector a = Vector(true, 1), b = Vector(true, 2), x = Vector(true, 3), z = Vector(true, 4);
  const std::vector<double> av = Values(a), xv = Values(x);
  std::vector<double> bv = Values(b);
  N_VConst(0.0, x);  // a constant, waiting
  double* bd = N_VGetArrayPointer(b);
  for (sunindextype i = 0; i < kN; ++i) bd[i] *= 0.5, bv[size_t(i)] *= 0.5;
  solver::SolvedInPlace(x, b);
  N_VScale(1.0, x, b);  // b holds the answer: nothing to do
  N_VScale(0.25, b, b);
  N_VLinearSum(1.0, b, 1.0, a, z);
  N_VConst(7.0, x);  // the next solve's zeros: dropped
  for (sunindextype i = 0; i < kN; ++i) bv[size_t(i)] *= 0.25;
  EXPECT_EQ(Values(b), bv);
  for (sunindextype i = 0; i < kN; ++i) ASSERT_EQ(N_VGetArrayPointer(z)[i], bv[size_t(i)] + av[i]);
  // Not written (nor its waiting zeros); asked for by pointer (here, by Values), it is
  // written again.
  EXPECT_EQ(Values(x), xv);
  N_VConst(7.0, x);
  EXPECT_EQ(Values(x), std::vector<double>(kN, 7.0));
}

TEST_F(FastVectorOps, AVectorNothingReadsIsNotWrittenAndReadingItStops) {
  N_Vector a = Vector(true, 1), r = Vector(true, 2), z = Vector(true, 3);
  const std::vector<double> rv = Values(r);
  N_VScale(2.0, a, r);  // waiting when the vector is declared: dropped too
  solver::DiscardWrites(r);
  N_VScale(1.0, a, r);  // as IDA saves each residual for its difference-quotient Jacobian
  N_VConst(0.0, r);
  N_VLinearSum(1.0, a, 2.0, a, z);
  solver::FlushVectorOps();
  EXPECT_DEATH(N_VLinearSum(1.0, r, 1.0, a, z), "whose writes were dropped");
  EXPECT_DEATH(N_VWrmsNorm(r, a), "whose writes were dropped");
  EXPECT_EQ(Values(r), rv);  // asked for by pointer: forgotten, and written again
  N_VScale(1.0, a, r);
  EXPECT_EQ(Values(r), Values(a));
  // A waiting write that a waiting operation reads after it is kept, and so is what that
  // operation computes.
  N_Vector s = Vector(true, 4);
  const std::vector<double> av = Values(a);
  N_VScale(2.0, a, s);
  N_VLinearSum(1.0, s, 1.0, a, z);
  solver::DiscardWrites(s);
  const std::vector<double> zv = Values(z);
  for (size_t i = 0; i < size_t(kN); ++i) ASSERT_EQ(zv[i], 2.0 * av[i] + av[i]);
}

// z_i = x_i − x_r, r at `data`, as the error weights take an angle relative to its
// island's reference.
void Relative(const void* data, const double* x, sunindextype i0, sunindextype i1, double* z) {
  const sunindextype r = *static_cast<const sunindextype*>(data);
  for (sunindextype i = i0; i < i1; ++i) z[i] = x[i] - x[r];
}

TEST_F(FastVectorOps, ACallersKernelReadsItsVectorAsTheOperationsAroundItLeaveIt) {
  N_Vector x = Vector(true, 1), z = Vector(true, 2), w = Vector(true, 3);
  auto expect_relative = [&](const std::vector<double>& from, sunindextype r, const char* when) {
    const double* zd = N_VGetArrayPointer(z);
    for (sunindextype i = 0; i < kN; ++i)
      ASSERT_EQ(zd[i], from[size_t(i)] - from[size_t(r)]) << when << ", entry " << i;
  };
  // Written after, the reference in the first chunk (which the write reaches first): the
  // kernel reads the values before.
  const sunindextype first = 0, last = kN - 1;
  const std::vector<double> xv = Values(x);
  solver::EnqueueKernel(x, z, &Relative, &first);
  N_VConst(5.0, x);
  expect_relative(xv, first, "x written after the kernel");
  // Written before, the reference in the last chunk: the kernel reads the new values.
  N_VScale(-2.0, w, x);
  solver::EnqueueKernel(x, z, &Relative, &last);
  const std::vector<double> wv = Values(w);
  std::vector<double> scaled(wv.size());
  for (size_t i = 0; i < wv.size(); ++i) scaled[i] = -2.0 * wv[i];
  expect_relative(scaled, last, "x written before the kernel");
  // A norm in the kernel's pass sums what the kernel wrote.
  solver::EnqueueKernel(x, z, &Relative, &last);
  const double fused = N_VWrmsNorm(z, w);
  EXPECT_EQ(N_VWrmsNorm(z, w), fused);
  // x set to a constant: the kernel reads its entries, written first.
  N_VConst(2.0, x);
  solver::EnqueueKernel(x, z, &Relative, &last);
  EXPECT_EQ(Values(z), std::vector<double>(kN, 0.0));
}

// A step's operations and norms over 200 003 entries (beyond the 65 536 shared between
// threads; not a multiple of a block): the same values at 1, 2 and 3 threads, to the bit.
TEST(FastVectorOpsThreads, EveryThreadCountGivesTheSameResults) {
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  constexpr sunindextype n = 200003;
  auto run = [&](int threads) {
    solver::SetVectorOpsThreads(threads);
    std::vector<N_Vector> v(6);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (N_Vector& x : v) {
      x = N_VNew_Serial(n, ctx);
      solver::UseFastVectorOps(x);
      double* d = N_VGetArrayPointer(x);
      for (sunindextype i = 0; i < n; ++i) d[i] = u(rng);
    }
    double* m = N_VGetArrayPointer(v[5]);
    for (sunindextype i = 0; i < n; ++i) m[i] = i % 3 == 0 ? 0.0 : 1.0;
    std::vector<double> out;
    double c[4] = {1.0, -0.5, 0.25, 1.0 / 3.0};
    N_VLinearCombination(4, c, v.data(), v[4]);
    N_VLinearSum(1.0, v[4], 2.0, v[1], v[0]);
    const sunindextype r = n - 1;
    solver::EnqueueKernel(v[2], v[3], &Relative, &r);
    out.push_back(N_VWrmsNorm(v[0], v[3]));
    out.push_back(N_VWrmsNormMask(v[4], v[3], v[5]));
    N_VScale(3.0, v[0], v[1]);
    out.push_back(N_VWrmsNormMask(v[1], v[3], v[5]));
    for (int k : {0, 1, 3, 4}) {
      const double* d = N_VGetArrayPointer(v[size_t(k)]);
      out.insert(out.end(), d, d + n);
    }
    for (N_Vector x : v) N_VDestroy(x);
    solver::SetVectorOpsThreads(1);
    return out;
  };
  const std::vector<double> one = run(1);
  EXPECT_TRUE(run(2) == one) << "2 threads";
  EXPECT_TRUE(run(3) == one) << "3 threads";
  SUNContext_Free(&ctx);
}

}  // namespace
}  // namespace kron
