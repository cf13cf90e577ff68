// test.logging_load: a constant-power load (eq. 2) that reports through the host table
// (kron_host::log): once when it is bound, and at every residual evaluation after
// t = 0.5 s, so the log's de-duplication shows in the count.
#include "load_constant_power/constant_power_load.h"

namespace {

struct LoggingLoad : kron::plugins::ConstantPowerLoad {
  static constexpr const char* kId = "test.logging_load";

  template <class T>
  static void Residual(double t, const double* p, const T* y, const T* yp, const T* in, T* r) {
    if constexpr (std::is_same_v<T, double>)
      if (t > 0.5) kron::sdk::Log("past its horizon of 0.5 s");
    ConstantPowerLoad::Residual(p, y, yp, in, r);
  }
};

}  // namespace

KRON_SDK_PLUGIN("logging_load", LoggingLoad)
