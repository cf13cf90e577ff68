// test.ramping_load: a constant-power load whose demand ramps up without bound after
// t = 0.5 s (P*(t) = P* (1 + 10 (t − 0.5))), so that the network loses its
// synchronized solution and the solver must fail, with a useful report. Its residual
// takes the time t (the SDK's timed signature).
#include <algorithm>

#include "load_constant_power/constant_power_load.h"

namespace {

struct RampingLoad : kron::plugins::ConstantPowerLoad {
  static constexpr const char* kId = "test.ramping_load";

  template <class T>
  static void Residual(double t, const double* p, const T*, const T*, const T*, T* r) {
    r[kTheta] = T(-p[kPStar] * (1.0 + 10.0 * std::max(0.0, t - 0.5)));
  }
};

}  // namespace

KRON_SDK_PLUGIN("ramping_load", RampingLoad)
