// The SUNDIALS linear solver over kron's SparseLu (engine/src/solver/linear_solver.h), as
// IDA's linear-solver interface calls it (idaLsSolve, SUNDIALS 6.4): x zeroed, the solve,
// x copied into b. The answer is left in b and the copy dropped; −b waiting to be negated
// is solved as such; a right-hand side that is not finite fails the solve, unrecoverably,
// after the caller's callback has seen the answer.
#include "solver/linear_solver.h"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <vector>

#include "assembly/sparse_pattern.h"
#include "lu_test_util.h"
#include "solver/fast_vector_ops.h"

namespace kron {
namespace {

// A tridiagonal, diagonally dominant matrix of n unknowns in pattern order.
struct Tridiagonal {
  assembly::SparsePattern pattern;
  std::vector<double> values;
  explicit Tridiagonal(int32_t n) {
    std::vector<int32_t> rows, cols;
    std::vector<double> v;
    for (int32_t i = 0; i < n; ++i) {
      rows.push_back(i), cols.push_back(i), v.push_back(4.0 + 0.1 * i);
      if (i + 1 < n) {
        rows.push_back(i), cols.push_back(i + 1), v.push_back(-1.0);
        rows.push_back(i + 1), cols.push_back(i), v.push_back(-1.5);
      }
    }
    pattern = assembly::BuildPattern(n, rows, cols);
    values.assign(size_t(pattern.nnz()), 0.0);
    for (size_t q = 0; q < v.size(); ++q) values[size_t(pattern.slot[q])] += v[q];
  }
};

class LinearSolver : public ::testing::TestWithParam<const char*> {
 protected:
  static constexpr int32_t kN = 700;
  void SetUp() override {
    ASSERT_EQ(SUNContext_Create(nullptr, &ctx_), 0);
    lu_ = std::make_unique<solver::SparseLu>(m_.pattern, solver::Elimination{}, GetParam());
    ls_ = solver::MakeLinearSolver(lu_.get(), &times_, ctx_,
                                   [this](const double* answer) {
                                     ++not_finite_;
                                     first_ = answer[0];
                                   });
    a_ = solver::MakeNewtonMatrix(size_t(m_.pattern.nnz()), ctx_);
    std::copy(m_.values.begin(), m_.values.end(), solver::NewtonMatrixValues(a_));
    for (N_Vector* v : {&x_, &b_}) {
      *v = N_VNew_Serial(kN, ctx_);
      solver::UseFastVectorOps(*v);
    }
    ASSERT_EQ(SUNLinSolSetup(ls_, a_), SUNLS_SUCCESS);
  }
  void TearDown() override {
    solver::FlushVectorOps();
    N_VDestroy(x_), N_VDestroy(b_);
    SUNMatDestroy(a_);
    SUNLinSolFree(ls_);
    SUNContext_Free(&ctx_);
  }
  // As idaLsSolve: x zeroed, the solve, x copied into b.
  int IdaSolve() {
    N_VConst(0.0, x_);
    const int rc = SUNLinSolSolve(ls_, a_, x_, b_, 0.0);
    N_VScale(1.0, x_, b_);
    return rc;
  }
  std::vector<double> B() {
    const double* d = N_VGetArrayPointer(b_);
    return {d, d + kN};
  }
  void SetB(const std::vector<double>& v) {
    std::copy(v.begin(), v.end(), N_VGetArrayPointer(b_));
  }

  Tridiagonal m_{kN};
  SUNContext ctx_ = nullptr;
  std::unique_ptr<solver::SparseLu> lu_;
  solver::LuTimes times_;
  SUNLinearSolver ls_ = nullptr;
  SUNMatrix a_ = nullptr;
  N_Vector x_ = nullptr, b_ = nullptr;
  int not_finite_ = 0;
  double first_ = 0.0;
};

TEST_P(LinearSolver, LeavesTheAnswerInBAsIdaAsksForIt) {
  std::vector<double> x(kN);
  for (int32_t i = 0; i < kN; ++i) x[size_t(i)] = std::sin(0.37 * i);
  const std::vector<double> b = test::Times(m_.pattern, m_.values, x);
  for (int round = 0; round < 3; ++round) {  // x known to be unread from the second on
    SetB(b);
    ASSERT_EQ(IdaSolve(), SUNLS_SUCCESS);
    const std::vector<double> got = B();
    for (int32_t i = 0; i < kN; ++i) ASSERT_NEAR(got[size_t(i)], x[size_t(i)], 1e-12) << i;
  }
  // −b, as Newton's iteration asks (b ← −b waiting): −x, the same as the negation after.
  SetB(b);
  ASSERT_EQ(IdaSolve(), SUNLS_SUCCESS);
  const std::vector<double> plus = B();
  SetB(b);
  N_VScale(-1.0, b_, b_);
  ASSERT_EQ(IdaSolve(), SUNLS_SUCCESS);
  const std::vector<double> minus = B();
  for (int32_t i = 0; i < kN; ++i) ASSERT_EQ(minus[size_t(i)], -plus[size_t(i)]) << i;
  EXPECT_EQ(not_finite_, 0);
  EXPECT_GT(times_.solve_s, 0.0);
}

TEST_P(LinearSolver, ARightHandSideThatIsNotFiniteFailsTheSolve) {
  std::vector<double> b(kN, 1.0);
  b[kN / 2] = std::nan("");
  SetB(b);
  EXPECT_EQ(IdaSolve(), SUNLS_PACKAGE_FAIL_UNREC);
  EXPECT_EQ(not_finite_, 1);
  b[kN / 2] = 1.0, b[0] = -1.0 / 0.0;
  SetB(b);
  EXPECT_EQ(IdaSolve(), SUNLS_PACKAGE_FAIL_UNREC);
  EXPECT_EQ(not_finite_, 2);
  EXPECT_FALSE(std::isfinite(first_));
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, LinearSolver, ::testing::Values("auto", "klu"));

}  // namespace
}  // namespace kron
