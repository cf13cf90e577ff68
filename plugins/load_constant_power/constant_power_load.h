/// @file
/// kron.load.constant_power — constant-power load (or a PV-type source), eq. (2).
///
///     0 = P*_i − P_e,i(θ)
///
/// P*_i < 0 for a load (consumption −P*_i), P*_i > 0 for a constant-power source, 0 for a
/// bus without injection. θ_i is algebraic: the load follows the network instantly.
/// Residual, as the engine sees it (the engine adds P_e,i through the port):
///
///     F_θ = −P*   (+ P_e,i)
///
/// | kind      | name   | unit | meaning                                   |
/// |-----------|--------|------|-------------------------------------------|
/// | variable  | theta  | rad  | bus angle, algebraic, rotating            |
/// | output    | omega  | rad/s| θ̇ of the bus (the local frequency)        |
/// | parameter | P_star | pu   | injection setpoint P*_i (< 0 consumes)    |
#ifndef KRON_PLUGINS_LOAD_CONSTANT_POWER_CONSTANT_POWER_LOAD_H_
#define KRON_PLUGINS_LOAD_CONSTANT_POWER_CONSTANT_POWER_LOAD_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct ConstantPowerLoad {
  static constexpr const char* kId = "kron.load.constant_power";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDoc = "Constant-power load, eq. (2): 0 = P* - P_e(theta).";

  enum ParamIndex { kPStar };
  static constexpr std::array<sdk::Param, 1> kParams{{
      sdk::Required("P_star", "pu", "injection P*_i (negative for consumption)")
          .As(sdk::kRolePowerSetpoint),
  }};
  enum VarIndex { kTheta };
  static constexpr std::array<sdk::Var, 1> kVars{{
      sdk::Algebraic("theta", "rad", sdk::kAngle),
  }};
  static constexpr std::array<sdk::Input, 0> kInputs{};
  static constexpr std::array<sdk::Output, 1> kOutputs{
      {sdk::Publish("omega", "rad/s", sdk::RateOf(kTheta))}};
  static constexpr const char* kLayer = "electrical";
  static constexpr std::array<sdk::PortQuantity, 1> kPort{{sdk::Port("theta", kTheta)}};

  template <class T>
  static void Residual(const double* p, const T* y, const T* yp, const T* in, T* r) {
    (void)y, (void)yp, (void)in;
    r[kTheta] = T(-p[kPStar]);
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_LOAD_CONSTANT_POWER_CONSTANT_POWER_LOAD_H_
