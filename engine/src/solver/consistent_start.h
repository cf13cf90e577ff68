// Consistent values after an event: with the differential variables held, Newton's
// method (the sparse LU, on the study's Jacobian pattern) solves F(t, y, y') = 0 for the algebraic
// variables and the derivatives of the differential ones, the problem IDACalcIC solves
// with IDA_YA_YDP_INIT. Its convergence test is on the residual itself, independent of
// the user's tolerances: IDACalcIC's weighted test sits at round-off when atol is tiny
// (1e-14), and fails there for reasons that are not physical.
#ifndef KRON_ENGINE_SRC_SOLVER_CONSISTENT_START_H_
#define KRON_ENGINE_SRC_SOLVER_CONSISTENT_START_H_

#include <memory>
#include <string>
#include <vector>

#include "../assembly/sparse_pattern.h"
#include "../assembly/system.h"
#include "sparse_lu.h"

namespace kron::solver {

class ConsistentStart {
 public:
  /// `lu`: a sparse LU planned for `pattern`, and `values`, room for its nonzeros, not
  /// owned. The integrator's own serve: every consistent start is followed by IDAReInit,
  /// whose first step evaluates and factors its Newton matrix anew (72 bytes per unknown
  /// not held twice). Its vectors are held only while Solve runs (after an event, while
  /// IDA's memory is freed).
  ConsistentStart(assembly::System& sys, const assembly::SparsePattern& pattern, SparseLu& lu,
                  double* values);
  /// Updates the algebraic components of y and the differential components of y' in
  /// place. Throws Error naming the worst residual row when Newton does not reach
  /// ‖F‖∞ ≤ 1e-10 (the Jacobian singular, or no convergence in 50 damped steps).
  int Solve(double t, double* y, double* yp);

 private:
  assembly::System& sys_;
  const assembly::SparsePattern& pattern_;
  SparseLu& lu_;
  double* values_;
  std::vector<double> f_, ft_;
  // The Newton step, and the unknowns (y algebraic, y' differential) before it.
  std::vector<double> step_, before_;
};

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_CONSISTENT_START_H_
