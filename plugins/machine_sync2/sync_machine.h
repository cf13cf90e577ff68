/// @file
/// kron.machine.sync2 — synchronous machine, second-order (swing) model.
///
/// Paper (Dörfler, Simpson-Porco, Bullo, TCNS 2016), eq. (10), with the secondary input
/// of eq. (7):
///
///     M_i θ̈_i + D_i θ̇_i = P*_i − P_e,i(θ) + u_i
///
/// in the states θ_i (rotor angle, rad) and ω_i = θ̇_i (frequency deviation, rad/s).
/// Residual, as the engine sees it (the engine adds P_e,i to the swing row):
///
///     F_θ = θ̇ − ω
///     F_ω = M ω̇ + D ω − P* − u   (+ P_e,i)
///
/// In a synchronized state ω = ω_sync and the swing row is the droop row of
/// kron.inverter.droop: the machine has the same equilibria, with D_i counted in
/// ω_sync = Σ P* / Σ D (eq. 6). It publishes ω as `omega` and takes `u`, like the droop
/// inverter, so every secondary controller drives it unchanged.
///
/// | kind      | name   | unit       | meaning                                   |
/// |-----------|--------|------------|-------------------------------------------|
/// | variable  | theta  | rad        | rotor angle, differential, rotating       |
/// | variable  | omega  | rad/s      | frequency deviation, differential         |
/// | input     | u      | pu         | secondary control input                   |
/// | output    | omega  | rad/s      | ω (for controllers)                       |
/// | parameter | M      | pu·s²/rad  | inertia M_i, > 0                          |
/// | parameter | D      | pu·s/rad   | damping and governor droop D_i, > 0       |
/// | parameter | P_star | pu         | mechanical power setpoint P*_i            |
/// | parameter | rating | pu         | rating P̄_i, ≥ 0 (for sharing checks only) |
#ifndef KRON_PLUGINS_MACHINE_SYNC2_SYNC_MACHINE_H_
#define KRON_PLUGINS_MACHINE_SYNC2_SYNC_MACHINE_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct SyncMachine {
  static constexpr const char* kId = "kron.machine.sync2";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc =
      "Synchronous machine, eq. (10): M d2theta/dt2 + D dtheta/dt = P* - P_e(theta) + u.";

  enum ParamIndex { kM, kD, kPStar, kRating };
  static constexpr std::array<sdk::Param, 4> kParams{{
      sdk::Required("M", "pu*s^2/rad", "inertia M_i", 0.0, sdk::kInf, KRON_PARAM_MIN_EXCLUSIVE),
      sdk::Required("D", "pu*s/rad", "damping and droop D_i", 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE)
          .As(sdk::kRoleDroop),
      sdk::Required("P_star", "pu", "mechanical power setpoint P*_i").As(sdk::kRolePowerSetpoint),
      sdk::Optional("rating", "pu", "rating P-bar_i (used by sharing checks)", 0.0, 0.0)
          .As(sdk::kRoleRating),
  }};
  enum VarIndex { kTheta, kOmega };
  static constexpr std::array<sdk::Var, 2> kVars{{
      sdk::Differential("theta", "rad", sdk::kAngle),
      sdk::Differential("omega", "rad/s"),
  }};
  enum InputIndex { kU };
  static constexpr std::array<sdk::Input, 1> kInputs{{
      sdk::Subscribe("u", "pu", "secondary control input u_i"),
  }};
  static constexpr std::array<sdk::Output, 1> kOutputs{
      {sdk::Publish("omega", "rad/s", sdk::ValueOf(kOmega))}};
  static constexpr const char* kLayer = "electrical";
  static constexpr std::array<sdk::PortQuantity, 1> kPort{
      {sdk::Port("theta", kTheta).FlowInto(kOmega)}};

  template <class T>
  static void Residual(const double* p, const T* y, const T* yp, const T* in, T* r) {
    r[kTheta] = yp[kTheta] - y[kOmega];
    r[kOmega] = p[kM] * yp[kOmega] + p[kD] * y[kOmega] - p[kPStar] - in[kU];
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_MACHINE_SYNC2_SYNC_MACHINE_H_
