/// @file
/// kron.secondary.integral — decentralized integral (AGC-like) secondary control.
///
/// Paper (Dörfler, Simpson-Porco, Bullo, TCNS 2016), eq. (20), with the leak of eq. (21):
///
///     k_i ṗ_i = θ̇_i − ε p_i,      u_i = −p_i
///
/// With ε = 0 the frequency is restored exactly, but the steady state is a family
/// (Lemma 4.1): the injections depend on the initial p. With ε > 0 the steady state is
/// unique and the frequency is only approximately restored:
///     ω_sync = Σ_V P*_i / (Σ D_i + Σ_{controllers} 1/ε_i).
///
/// Placed on its own layer at the bus of the device it controls; its input "omega" is
/// wired to the device's output "omega", the device's input "u" to its output "u".
/// Residual row:
///     F_p = k ṗ − ω + ε p
/// and u = −p is published as an output with gain −1 (no variable of its own).
///
/// | kind      | name    | unit        | meaning                                   |
/// |-----------|---------|-------------|-------------------------------------------|
/// | variable  | p       | pu          | integral state, differential              |
/// | input     | omega   | rad/s       | the device's frequency θ̇                  |
/// | output    | u       | pu          | = −p (an output gain, no variable)        |
/// | parameter | k       | rad/pu      | integral gain k_i, > 0                    |
/// | parameter | epsilon | rad/(s·pu)  | leak ε ≥ 0 (eq. 21); 0: pure integral     |
#ifndef KRON_PLUGINS_SECONDARY_INTEGRAL_INTEGRAL_CONTROL_H_
#define KRON_PLUGINS_SECONDARY_INTEGRAL_INTEGRAL_CONTROL_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct IntegralControl {
  static constexpr const char* kId = "kron.secondary.integral";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc =
      "Decentralized integral control, eq. (20)/(21): k dp/dt = omega - eps p, u = -p.";

  enum ParamIndex { kK, kEpsilon };
  static constexpr std::array<sdk::Param, 2> kParams{{
      sdk::Required("k", "rad/pu", "integral gain k_i", 0.0, sdk::kInf, KRON_PARAM_MIN_EXCLUSIVE),
      sdk::Optional("epsilon", "rad/(s*pu)", "leak of eq. (21); 0 for pure integral control", 0.0,
                    0.0),
  }};
  enum VarIndex { kP };
  static constexpr std::array<sdk::Var, 1> kVars{{
      sdk::Differential("p", "pu"),
  }};
  enum InputIndex { kOmega };
  static constexpr std::array<sdk::Input, 1> kInputs{{
      sdk::Subscribe("omega", "rad/s", "frequency of the controlled device"),
  }};
  static constexpr std::array<sdk::Output, 1> kOutputs{
      {sdk::Publish("u", "pu", sdk::ValueOf(kP).Times(-1.0))}};
  static constexpr const char* kLayer = "control";
  static constexpr std::array<sdk::PortQuantity, 0> kPort{};

  template <class T>
  static void Residual(const double* p, const T* y, const T* yp, const T* in, T* r) {
    r[kP] = p[kK] * yp[kP] - in[kOmega] + p[kEpsilon] * y[kP];
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_SECONDARY_INTEGRAL_INTEGRAL_CONTROL_H_
