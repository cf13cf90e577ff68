/// @file
/// kron.inverter.droop_lag — droop inverter with a low-pass filter on its power
/// measurement.
///
/// Paper (Dörfler, Simpson-Porco, Bullo, TCNS 2016), eq. (11), with the secondary input
/// of eq. (7):
///
///     D_i θ̇_i = P*_i − s_i + u_i,     T_i ṡ_i = P_e,i(θ) − s_i
///
/// s_i is the measured (filtered) injection. Residual, as the engine sees it (the engine
/// adds −P_e,i to the filter row, flow coefficient −1):
///
///     F_θ = D θ̇ − P* + s − u
///     F_s = T ṡ + s   (− P_e,i)
///
/// In a synchronized state s = P_e,i, so the equilibria are those of kron.inverter.droop.
/// It publishes θ̇ as `omega` and takes `u`, like the droop inverter.
///
/// | kind      | name   | unit     | meaning                                   |
/// |-----------|--------|----------|-------------------------------------------|
/// | variable  | theta  | rad      | bus angle, differential, rotating         |
/// | variable  | s      | pu       | filtered power measurement, differential  |
/// | input     | u      | pu       | secondary control input                   |
/// | output    | omega  | rad/s    | frequency θ̇ (for controllers)             |
/// | parameter | D      | pu·s/rad | inverse droop coefficient D_i, > 0        |
/// | parameter | T      | s        | measurement time constant T_i, > 0        |
/// | parameter | P_star | pu       | active-power setpoint P*_i                |
/// | parameter | rating | pu       | rating P̄_i, ≥ 0 (for sharing checks only) |
#ifndef KRON_PLUGINS_INVERTER_DROOP_LAG_DROOP_LAG_INVERTER_H_
#define KRON_PLUGINS_INVERTER_DROOP_LAG_DROOP_LAG_INVERTER_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct DroopLagInverter {
  static constexpr const char* kId = "kron.inverter.droop_lag";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc =
      "Droop inverter with measurement lag, eq. (11): D dtheta/dt = P* - s + u, "
      "T ds/dt = P_e - s.";

  enum ParamIndex { kD, kT, kPStar, kRating };
  static constexpr std::array<sdk::Param, 4> kParams{{
      sdk::Required("D", "pu*s/rad", "inverse droop coefficient D_i", 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE)
          .As(sdk::kRoleDroop),
      sdk::Required("T", "s", "measurement time constant T_i", 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE),
      sdk::Required("P_star", "pu", "active-power setpoint P*_i").As(sdk::kRolePowerSetpoint),
      sdk::Optional("rating", "pu", "rating P-bar_i (used by sharing checks)", 0.0, 0.0)
          .As(sdk::kRoleRating),
  }};
  enum VarIndex { kTheta, kS };
  static constexpr std::array<sdk::Var, 2> kVars{{
      sdk::Differential("theta", "rad", sdk::kAngle),
      sdk::Differential("s", "pu"),
  }};
  enum InputIndex { kU };
  static constexpr std::array<sdk::Input, 1> kInputs{{
      sdk::Subscribe("u", "pu", "secondary control input u_i"),
  }};
  static constexpr std::array<sdk::Output, 1> kOutputs{
      {sdk::Publish("omega", "rad/s", sdk::RateOf(kTheta))}};
  static constexpr const char* kLayer = "electrical";
  static constexpr std::array<sdk::PortQuantity, 1> kPort{
      {sdk::Port("theta", kTheta).FlowInto(kS).Coefficient(-1.0)}};

  template <class T>
  static void Residual(const double* p, const T* y, const T* yp, const T* in, T* r) {
    r[kTheta] = p[kD] * yp[kTheta] - p[kPStar] + y[kS] - in[kU];
    r[kS] = p[kT] * yp[kS] + y[kS];
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_INVERTER_DROOP_LAG_DROOP_LAG_INVERTER_H_
