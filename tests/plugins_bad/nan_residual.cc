// test.nan_load: a constant-power load (eq. 2) whose residual turns NaN at t ≥ 0.5 s on
// the bus whose P* is −0.085 pu exactly (one bus of the IEEE 37 feeder): the run must stop
// naming the model, the bus and the variable, not end in a silent solver failure.
#include <cmath>

#include "load_constant_power/constant_power_load.h"

namespace {

struct NanLoad : kron::plugins::ConstantPowerLoad {
  static constexpr const char* kId = "test.nan_load";

  template <class T>
  static void Residual(double t, const double* p, const T*, const T*, const T*, T* r) {
    r[kTheta] = T(t >= 0.5 && p[kPStar] == -0.085 ? std::nan("") : -p[kPStar]);
  }
};

}  // namespace

KRON_SDK_PLUGIN("nan_residual", NanLoad)
