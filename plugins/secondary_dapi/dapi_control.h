/// @file
/// kron.secondary.dapi — distributed averaging proportional-integral control.
///
/// Paper (Dörfler, Simpson-Porco, Bullo, TCNS 2016), eq. (27), with u_i = −p_i:
///
///     k_i ṗ_i = D_i θ̇_i − Σ_j w_ij (p_i/D_i − p_j/D_j)
///
/// a consensus on the marginal p_i/D_i over a communication graph with link weights
/// w_ij ≥ 0 (the links are `kron.link.consensus` edges on the controller's layer). In the
/// variable z_i = p_i / D_i that the links compare:
///
///     F_z = k D ż − D ω   (+ Σ_j w_ij (z_i − z_j), added by the engine through the port)
///
/// and publishes u = −D z as an output with gain −1 times its parameter D (no variable).
///
/// Steady state (Theorem 4.3), for a connected graph among the participants V_IS:
/// ω = 0 and z_i = Σ_V P* / Σ_{V_IS} D_i, so the participants inject P*_i − D_i z and share
/// in proportion to D_i. D_i here must be the droop coefficient of the inverter it drives.
///
/// | kind      | name  | unit      | meaning                                      |
/// |-----------|-------|-----------|----------------------------------------------|
/// | variable  | z     | rad/s     | p_i / D_i, differential; the layer potential |
/// | input     | omega | rad/s     | the inverter's frequency θ̇                   |
/// | output    | u     | pu        | = −p = −D z (output gain −D)                 |
/// | parameter | k     | rad/pu    | integral gain k_i, > 0                       |
/// | parameter | D     | pu·s/rad  | the inverter's droop coefficient D_i, > 0    |
#ifndef KRON_PLUGINS_SECONDARY_DAPI_DAPI_CONTROL_H_
#define KRON_PLUGINS_SECONDARY_DAPI_DAPI_CONTROL_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct DapiControl {
  static constexpr const char* kId = "kron.secondary.dapi";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc =
      "DAPI, eq. (27): k dp/dt = D omega - sum_j w_ij (p_i/D_i - p_j/D_j), u = -p.";

  enum ParamIndex { kK, kD };
  static constexpr std::array<sdk::Param, 2> kParams{{
      sdk::Required("k", "rad/pu", "integral gain k_i", 0.0, sdk::kInf, KRON_PARAM_MIN_EXCLUSIVE),
      sdk::Required("D", "pu*s/rad", "droop coefficient D_i of the inverter", 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE)
          .As(sdk::kRoleDroop),
  }};
  enum VarIndex { kZ };
  static constexpr std::array<sdk::Var, 1> kVars{{
      sdk::Differential("z", "rad/s"),
  }};
  enum InputIndex { kOmega };
  static constexpr std::array<sdk::Input, 1> kInputs{{
      sdk::Subscribe("omega", "rad/s", "frequency of the controlled inverter"),
  }};
  static constexpr std::array<sdk::Output, 1> kOutputs{
      {sdk::Publish("u", "pu", sdk::ValueOf(kZ).Times(-1.0).TimesParam(kD))}};
  static constexpr const char* kLayer = "comm";
  // A consensus over the layer: its participants must form one connected graph.
  static constexpr uint32_t kLayerNeeds = KRON_NEED_CONNECTED_LAYER;
  static constexpr std::array<sdk::PortQuantity, 1> kPort{{sdk::Port("z", kZ)}};

  template <class T>
  static void Residual(const double* p, const T* y, const T* yp, const T* in, T* r) {
    (void)y;
    r[kZ] = p[kK] * p[kD] * yp[kZ] - p[kD] * in[kOmega];
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_SECONDARY_DAPI_DAPI_CONTROL_H_
