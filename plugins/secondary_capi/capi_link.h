/// @file
/// kron.link.capi — a CAPI link from the hub (from end) to one participant (to end).
///
/// Quantities "x" and "d". Into the hub it delivers what the participant reports, with the
/// sign the hub's rows sum: flow_x = −m_j = −D_j θ̇_j and flow_d = −d_j = −D_j. Into the
/// participant it delivers the central state: flow_x = q, flow_d = 0. Linear in the
/// potentials, so the steady-state Newton solve starts well from zero.
///
/// | kind      | name | meaning                                    |
/// |-----------|------|--------------------------------------------|
/// | potential | x    | hub: q; participant: D_j θ̇_j                |
/// | potential | d    | hub: Σ D; participant: D_j                  |
#ifndef KRON_PLUGINS_SECONDARY_CAPI_CAPI_LINK_H_
#define KRON_PLUGINS_SECONDARY_CAPI_CAPI_LINK_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct CapiLink {
  static constexpr const char* kId = "kron.link.capi";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc =
      "CAPI link hub -> participant: sums D omega and D into the hub, returns q.";

  static constexpr std::array<sdk::Param, 0> kParams{};
  static constexpr const char* kLayer = "capi";
  static constexpr std::array<const char*, 2> kQuantities{{"x", "d"}};

  template <class T>
  static void Flows(const double*, const T* hub, const T* unit, T* into_hub, T* into_unit) {
    into_hub[0] = -unit[0];
    into_hub[1] = -unit[1];
    into_unit[0] = hub[0];
    into_unit[1] = T(0.0);
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_SECONDARY_CAPI_CAPI_LINK_H_
