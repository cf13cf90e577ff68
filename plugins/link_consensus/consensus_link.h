/// @file
/// kron.link.consensus — a communication link of a consensus protocol.
///
///     flow_ij = w_ij (z_i − z_j),   flow_ji = −flow_ij
///
/// Summed over the links at a node, Σ_j w_ij (z_i − z_j) = (L^c z)_i: the Laplacian term of
/// DAPI, eq. (27). The engine adds it to the row of the node's port on the link's layer.
///
/// | kind      | name | unit | meaning                          |
/// |-----------|------|------|----------------------------------|
/// | potential | z    | —    | the compared quantity at each end |
/// | parameter | w    | pu   | link weight w_ij ≥ 0             |
#ifndef KRON_PLUGINS_LINK_CONSENSUS_CONSENSUS_LINK_H_
#define KRON_PLUGINS_LINK_CONSENSUS_CONSENSUS_LINK_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct ConsensusLink {
  static constexpr const char* kId = "kron.link.consensus";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc = "Consensus link: flow_ij = w_ij (z_i - z_j).";

  enum ParamIndex { kW };
  static constexpr std::array<sdk::Param, 1> kParams{{
      sdk::Optional("w", "pu", "link weight w_ij", 1.0, 0.0),
  }};
  static constexpr const char* kLayer = "comm";
  static constexpr std::array<const char*, 1> kQuantities{{"z"}};

  template <class T>
  static void Flows(const double* p, const T* from, const T* to, T* flow_from, T* flow_to) {
    flow_from[0] = p[kW] * (from[0] - to[0]);
    flow_to[0] = -flow_from[0];
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_LINK_CONSENSUS_CONSENSUS_LINK_H_
