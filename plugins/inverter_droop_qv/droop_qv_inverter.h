/// @file
/// kron.inverter.droop_qv — droop inverter with voltage dynamics, for kron.line.ac.
///
/// Frequency droop as in kron.inverter.droop (eq. 4, 7), and a voltage-magnitude loop:
///
///     D_i θ̇_i = P*_i − P_e,i + u_i
///     τ_i Ė_i = −(E_i − E*_i) − n_Q,i Q_e,i                 conventional Q–V droop
///     τ_i Ė_i = −E_i (E_i − E*_i) / E*_i − n_Q,i Q_e,i      quadratic droop (quadratic = 1)
///
/// Q_e,i, the reactive injection the lines deliver, arrives in the row of the helper
/// variable q (F_q = −q + Q_e, so q = Q_e). With n_Q = 0 the magnitude settles at E*
/// (from the synchronized start it stays there). Beyond the paper, whose analysis holds
/// E constant.
///
///     F_θ = D θ̇ − P* − u   (+ P_e)
///     F_E = τ Ė + v(E) + n_Q q
///     F_q = −q             (+ Q_e)
///
/// | kind      | name      | unit     | meaning                                   |
/// |-----------|-----------|----------|-------------------------------------------|
/// | variable  | theta     | rad      | bus angle, differential, rotating         |
/// | variable  | E         | pu       | voltage magnitude, differential           |
/// | variable  | q         | pu       | reactive injection Q_e, algebraic         |
/// | input     | u         | pu       | secondary control input                   |
/// | output    | omega     | rad/s    | frequency θ̇                               |
/// | parameter | D         | pu·s/rad | inverse frequency droop D_i, > 0          |
/// | parameter | P_star    | pu       | active-power setpoint                     |
/// | parameter | rating    | pu       | rating P̄_i ≥ 0 (for sharing checks only)  |
/// | parameter | E_star    | pu       | voltage setpoint E*_i, > 0 (default 1)    |
/// | parameter | tau       | s        | voltage time constant τ_i, > 0 (0.05)     |
/// | parameter | n_Q       | pu/pu    | Q–V droop coefficient, ≥ 0 (default 0)    |
/// | parameter | quadratic | —        | 0: conventional, 1: quadratic droop       |
#ifndef KRON_PLUGINS_INVERTER_DROOP_QV_DROOP_QV_INVERTER_H_
#define KRON_PLUGINS_INVERTER_DROOP_QV_DROOP_QV_INVERTER_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct DroopQvInverter {
  static constexpr const char* kId = "kron.inverter.droop_qv";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc =
      "Droop inverter with Q-V droop: D dtheta/dt = P* - P_e + u, "
      "tau dE/dt = -(E - E*) - n_Q Q (or quadratic).";

  enum ParamIndex { kD, kPStar, kRating, kEStar, kTau, kNQ, kQuadratic };
  static constexpr std::array<sdk::Param, 7> kParams{{
      sdk::Required("D", "pu*s/rad", "inverse frequency droop D_i", 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE)
          .As(sdk::kRoleDroop),
      sdk::Required("P_star", "pu", "active-power setpoint P*_i").As(sdk::kRolePowerSetpoint),
      sdk::Optional("rating", "pu", "rating P-bar_i (used by sharing checks)", 0.0, 0.0)
          .As(sdk::kRoleRating),
      sdk::Optional("E_star", "pu", "voltage setpoint E*_i", 1.0, 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE)
          .As(sdk::kRoleVoltageSetpoint),
      sdk::Optional("tau", "s", "voltage time constant tau_i", 0.05, 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE),
      sdk::Optional("n_Q", "pu/pu", "Q-V droop coefficient", 0.0, 0.0),
      sdk::Optional("quadratic", "-", "0: conventional Q-V droop, 1: quadratic droop", 0.0, 0.0,
                    1.0),
  }};
  enum VarIndex { kTheta, kE, kQ };
  static constexpr std::array<sdk::Var, 3> kVars{{
      sdk::Differential("theta", "rad", sdk::kAngle),
      sdk::Differential("E", "pu"),
      sdk::Algebraic("q", "pu"),
  }};
  enum InputIndex { kU };
  static constexpr std::array<sdk::Input, 1> kInputs{{
      sdk::Subscribe("u", "pu", "secondary control input u_i"),
  }};
  static constexpr std::array<sdk::Output, 1> kOutputs{
      {sdk::Publish("omega", "rad/s", sdk::RateOf(kTheta))}};
  static constexpr const char* kLayer = "electrical";
  static constexpr std::array<sdk::PortQuantity, 2> kPort{
      {sdk::Port("theta", kTheta), sdk::Port("E", kE).FlowInto(kQ).Nominal(1.0)}};

  static const char* Validate(const double* p) {
    return p[kQuadratic] == 0.0 || p[kQuadratic] == 1.0 ? nullptr : "quadratic must be 0 or 1";
  }

  template <class T>
  static void Residual(const double* p, const T* y, const T* yp, const T* in, T* r) {
    const T dev = y[kE] - p[kEStar];
    const T v = p[kQuadratic] == 1.0 ? y[kE] * dev / p[kEStar] : dev;
    r[kTheta] = p[kD] * yp[kTheta] - p[kPStar] - in[kU];
    r[kE] = p[kTau] * yp[kE] + v + p[kNQ] * y[kQ];
    r[kQ] = -y[kQ];
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_INVERTER_DROOP_QV_DROOP_QV_INVERTER_H_
