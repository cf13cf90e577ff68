/// @file
/// kron.tertiary.economic — tertiary control: the droop coefficients of the economic
/// dispatch (Section V of the paper).
///
/// A supervisor at a unit's bus, on its own layer. When the study is built (t = 0) and
/// every `period` seconds after (0: at t = 0 only) its discrete step sets, in every other
/// node at the bus with a parameter D (the inverter, and its DAPI controller),
///
///     D_i = β / α_i                                                              (33)
///
/// so that the droop steady state, and with DAPI the one at ω = 0, is the minimizer of
/// the economic dispatch (9) with costs ½ α_i u_i² (Theorem 5.2): every unit at the
/// marginal cost −λ, λ = Σ_V P*_i / Σ 1/α_i. A cost change (an [[event]] on α_i of this
/// layer) takes effect at the next step: primary and secondary control continuous,
/// tertiary discrete, in one run.
///
/// It also carries the unit's marginal cost as an algebraic variable,
///
///     λ_i = α_i u_i − β ω_i        (= α_i (P_e,i − P*_i) once D_i = β/α_i, by eq. (4))
///
/// from the secondary input u_i (0 without secondary control) and the unit's frequency.
///
/// | kind      | name   | unit       | meaning                                         |
/// |-----------|--------|------------|-------------------------------------------------|
/// | variable  | lambda | pu         | marginal cost α_i u_i − β ω_i, algebraic        |
/// | input     | u      | pu         | the secondary input of the unit                 |
/// | input     | omega  | rad/s      | the unit's frequency θ̇                          |
/// | target    | D      | pu·s/rad   | set to β/α_i at each step                       |
/// | parameter | alpha  | 1/pu       | cost coefficient α_i of ½ α_i u_i², > 0         |
/// | parameter | beta   | pu·s/rad   | β > 0 of D_i = β/α_i (pu·s/rad per 1/pu)        |
/// | parameter | period | s          | re-dispatch period Δt ≥ 0; 0: at t = 0 only     |
#ifndef KRON_PLUGINS_TERTIARY_ECONOMIC_ECONOMIC_TERTIARY_H_
#define KRON_PLUGINS_TERTIARY_ECONOMIC_ECONOMIC_TERTIARY_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct EconomicTertiary {
  static constexpr const char* kId = "kron.tertiary.economic";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc =
      "Tertiary economic control, eq. (33): sets D = beta / alpha in the unit at t = 0 and "
      "every period; lambda = alpha u - beta omega is the marginal cost.";

  enum ParamIndex { kAlpha, kBeta, kPeriod };
  static constexpr std::array<sdk::Param, 3> kParams{{
      sdk::Required("alpha", "1/pu", "cost coefficient alpha_i of alpha_i u_i^2 / 2", 0.0,
                    sdk::kInf, KRON_PARAM_MIN_EXCLUSIVE)
          .As(sdk::kRoleCost),
      sdk::Required("beta", "pu*s/rad", "beta of D_i = beta / alpha_i", 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE),
      sdk::Optional("period", "s", "re-dispatch period; 0: at t = 0 only", 0.0, 0.0, sdk::kInf),
  }};
  enum VarIndex { kLambda };
  static constexpr std::array<sdk::Var, 1> kVars{{
      sdk::Algebraic("lambda", "pu"),
  }};
  enum InputIndex { kU, kOmega };
  static constexpr std::array<sdk::Input, 2> kInputs{{
      sdk::Subscribe("u", "pu", "secondary input of the unit"),
      sdk::Subscribe("omega", "rad/s", "frequency of the unit"),
  }};
  static constexpr std::array<sdk::Output, 0> kOutputs{};
  static constexpr const char* kLayer = "tertiary";
  static constexpr std::array<sdk::PortQuantity, 0> kPort{};

  static constexpr std::array<sdk::Target, 1> kTargets{{
      sdk::SetsRole(sdk::kRoleDroop,
                    "droop coefficient of the unit (and of its secondary controller)"),
  }};
  static constexpr int kPeriodParam = kPeriod;

  template <class T>
  static void Residual(const double* p, const T* y, const T* yp, const T* in, T* r) {
    (void)yp;
    r[kLambda] = y[kLambda] - (p[kAlpha] * in[kU] - p[kBeta] * in[kOmega]);
  }

  static const char* Event(const double* p, const double* y, const double* yp, const double* in,
                           double t, double* targets) {
    (void)y, (void)yp, (void)in, (void)t;
    targets[0] = p[kBeta] / p[kAlpha];
    return nullptr;
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_TERTIARY_ECONOMIC_ECONOMIC_TERTIARY_H_
