/// @file
/// kron.inverter.droop — grid-forming inverter under primary droop control.
///
/// Paper (Dörfler, Simpson-Porco, Bullo, TCNS 2016), eq. (4) with the secondary input
/// of eq. (7):
///
///     D_i θ̇_i = P*_i − P_e,i(θ) + u_i
///
/// θ̇_i is the frequency deviation ω_i − ω* (rad/s), P_e,i(θ) the electrical injection
/// delivered by the network (eq. 1a), u_i the secondary-control input (0 when no
/// controller is wired). Residual, as the engine sees it (the engine adds P_e,i):
///
///     F_θ = D θ̇ − P* − u   (+ P_e,i, added by the engine through the port)
///
/// | kind      | name   | unit       | meaning                                      |
/// |-----------|--------|------------|----------------------------------------------|
/// | variable  | theta  | rad        | bus angle, differential, rotating            |
/// | input     | u      | pu         | secondary control input (eq. 7)              |
/// | output    | omega  | rad/s      | frequency measurement θ̇ (for controllers)    |
/// | parameter | D      | pu·s/rad   | inverse droop coefficient, > 0               |
/// | parameter | P_star | pu         | active-power setpoint P*_i                   |
/// | parameter | rating | pu         | rating P̄_i, ≥ 0 (for sharing checks only)    |
#ifndef KRON_PLUGINS_INVERTER_DROOP_DROOP_INVERTER_H_
#define KRON_PLUGINS_INVERTER_DROOP_DROOP_INVERTER_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct DroopInverter {
  static constexpr const char* kId = "kron.inverter.droop";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDoc =
      "Droop inverter, eq. (4)/(7): D dtheta/dt = P* - P_e(theta) + u.";

  enum ParamIndex { kD, kPStar, kRating };
  static constexpr std::array<sdk::Param, 3> kParams{{
      sdk::Required("D", "pu*s/rad", "inverse droop coefficient D_i", 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE)
          .As(sdk::kRoleDroop),
      sdk::Required("P_star", "pu", "active-power setpoint P*_i").As(sdk::kRolePowerSetpoint),
      sdk::Optional("rating", "pu", "rating P-bar_i (used by sharing checks)", 0.0, 0.0)
          .As(sdk::kRoleRating),
  }};
  enum VarIndex { kTheta };
  static constexpr std::array<sdk::Var, 1> kVars{{
      sdk::Differential("theta", "rad", sdk::kAngle),
  }};
  enum InputIndex { kU };
  static constexpr std::array<sdk::Input, 1> kInputs{{
      sdk::Subscribe("u", "pu", "secondary control input u_i"),
  }};
  static constexpr std::array<sdk::Output, 1> kOutputs{{
      sdk::Publish("omega", "rad/s", sdk::RateOf(kTheta)),
  }};
  static constexpr const char* kLayer = "electrical";
  static constexpr std::array<sdk::PortQuantity, 1> kPort{{sdk::Port("theta", kTheta)}};

  template <class T>
  static void Residual(const double* p, const T* y, const T* yp, const T* in, T* r) {
    (void)y;
    r[kTheta] = p[kD] * yp[kTheta] - p[kPStar] - in[kU];
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_INVERTER_DROOP_DROOP_INVERTER_H_
