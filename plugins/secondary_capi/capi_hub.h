/// @file
/// kron.secondary.capi_hub — the central integrator of CAPI, eq. (22)–(23).
///
///     k (Σ_j D_j) q̇ = Σ_j D_j θ̇_j
///
/// summed over the participants in service, which report D_j θ̇_j (potential "x") and D_j
/// (potential "d") over kron.link.capi links. In rows (the sums arrive as link flows):
///
///     F_q = k s q̇  (− Σ_j m_j)          F_s = s  (− Σ_j d_j),  so s = Σ_j D_j
///
/// The hub sits on its own bus of the CAPI layer (a bus that is not a participant); it has
/// no inputs or outputs. At steady state Σ_j D_j θ̇_j = 0, so the frequency is restored.
///
/// | kind      | name | unit     | meaning                                         |
/// |-----------|------|----------|-------------------------------------------------|
/// | variable  | q    | rad/s    | the common p_i / D_i, differential; potential "x" |
/// | variable  | s    | pu·s/rad | Σ_j D_j of the participants, algebraic; potential "d" |
/// | parameter | k    | s        | integral gain k (k_i = k / D_i), > 0            |
#ifndef KRON_PLUGINS_SECONDARY_CAPI_CAPI_HUB_H_
#define KRON_PLUGINS_SECONDARY_CAPI_CAPI_HUB_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct CapiHub {
  static constexpr const char* kId = "kron.secondary.capi_hub";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc =
      "CAPI hub, eq. (22)-(23): k (sum_j D_j) dq/dt = sum_j D_j omega_j.";

  enum ParamIndex { kK };
  static constexpr std::array<sdk::Param, 1> kParams{{
      sdk::Required("k", "s", "integral gain k of the central state", 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE),
  }};
  enum VarIndex { kQ, kS };
  static constexpr std::array<sdk::Var, 2> kVars{{
      sdk::Differential("q", "rad/s"),
      sdk::Algebraic("s", "pu*s/rad"),
  }};
  static constexpr std::array<sdk::Input, 0> kInputs{};
  static constexpr std::array<sdk::Output, 0> kOutputs{};
  static constexpr const char* kLayer = "capi";
  // A consensus over the layer: its participants must form one connected graph.
  static constexpr uint32_t kLayerNeeds = KRON_NEED_CONNECTED_LAYER;
  static constexpr std::array<sdk::PortQuantity, 2> kPort{{sdk::Port("x", kQ), sdk::Port("d", kS)}};

  template <class T>
  static void Residual(const double* p, const T* y, const T* yp, const T*, T* r) {
    r[kQ] = p[kK] * y[kS] * yp[kQ];
    r[kS] = y[kS];
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_SECONDARY_CAPI_CAPI_HUB_H_
