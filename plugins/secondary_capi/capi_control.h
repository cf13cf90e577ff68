/// @file
/// kron.secondary.capi — centralized averaging proportional-integral control: the
/// participant's side (kron.secondary.capi_hub is the central integrator, kron.link.capi
/// the links between them).
///
/// Paper (Dörfler, Simpson-Porco, Bullo, TCNS 2016), eq. (22)–(23), with u_i = −p_i and
/// k_i = k / D_i:
///
///     k_i ṗ_i = Σ_j D_j θ̇_j / Σ_j D_j     ⇔     p_i = D_i q,   k q̇ = Σ_j D_j θ̇_j / Σ_j D_j
///
/// with one central state q held by the hub. A participant reports D_i θ̇_i and D_i to the
/// hub through its port on the CAPI layer and receives q back:
///
///     F_m = m − D ω        m = D_i θ̇_i, the port potential "x" the hub sums
///     F_d = d − D          d = D_i,      the port potential "d" the hub sums (Σ_j D_j)
///     F_u = u / D  (+ q, delivered by the link into this row), so u = −D_i q
///
/// Steady state (Theorem 4.2, Corollary 4.5): ω = 0, q = Σ_V P* / Σ_{V_IS} D_i, and the
/// participants inject P*_i − D_i q. A participant out of service drops out of both sums.
///
/// | kind      | name  | unit      | meaning                                       |
/// |-----------|-------|-----------|-----------------------------------------------|
/// | variable  | m     | pu        | D_i θ̇_i, algebraic; layer potential "x"        |
/// | variable  | d     | pu·s/rad  | D_i, algebraic; layer potential "d"            |
/// | variable  | u     | pu        | control input to the inverter, algebraic      |
/// | input     | omega | rad/s     | the inverter's frequency θ̇                     |
/// | output    | u     | pu        | = −D_i q                                      |
/// | parameter | D     | pu·s/rad  | the inverter's droop coefficient D_i, > 0     |
#ifndef KRON_PLUGINS_SECONDARY_CAPI_CAPI_CONTROL_H_
#define KRON_PLUGINS_SECONDARY_CAPI_CAPI_CONTROL_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct CapiControl {
  static constexpr const char* kId = "kron.secondary.capi";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc =
      "CAPI participant, eq. (22)-(23): reports D omega and D to the hub, u = -D q.";

  enum ParamIndex { kD };
  static constexpr std::array<sdk::Param, 1> kParams{{
      sdk::Required("D", "pu*s/rad", "droop coefficient D_i of the inverter", 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE)
          .As(sdk::kRoleDroop),
  }};
  enum VarIndex { kM, kDv, kU };
  static constexpr std::array<sdk::Var, 3> kVars{{
      sdk::Algebraic("m", "pu"),
      sdk::Algebraic("d", "pu*s/rad"),
      sdk::Algebraic("u", "pu"),
  }};
  enum InputIndex { kOmega };
  static constexpr std::array<sdk::Input, 1> kInputs{{
      sdk::Subscribe("omega", "rad/s", "frequency of the controlled inverter"),
  }};
  static constexpr std::array<sdk::Output, 1> kOutputs{{sdk::Publish("u", "pu", sdk::ValueOf(kU))}};
  static constexpr const char* kLayer = "capi";
  // A consensus over the layer: its participants must form one connected graph.
  static constexpr uint32_t kLayerNeeds = KRON_NEED_CONNECTED_LAYER;
  static constexpr std::array<sdk::PortQuantity, 2> kPort{
      {sdk::Port("x", kM).FlowInto(kU), sdk::Port("d", kDv)}};

  template <class T>
  static void Residual(const double* p, const T* y, const T*, const T* in, T* r) {
    r[kM] = y[kM] - p[kD] * in[kOmega];
    r[kDv] = y[kDv] - p[kD];
    r[kU] = y[kU] / p[kD];
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_SECONDARY_CAPI_CAPI_CONTROL_H_
