/// @file
/// kron.line.inductive — lossless inductive line, eq. (1a).
///
///     P_ij = a_ij sin(θ_i − θ_j),   a_ij = E_i E_j / x_ij   (|Y_ij| = 1/x_ij)
///
/// The flow leaving bus i is P_ij, the flow leaving bus j is P_ji = −P_ij; summed over
/// the lines at a bus they give P_e,i(θ) = Σ_j a_ij sin(θ_i − θ_j). The resistance r of
/// the network file is ignored by this model (the paper's lossless assumption).
///
/// | kind      | name   | unit | meaning                                         |
/// |-----------|--------|------|-------------------------------------------------|
/// | potential | theta  | rad  | bus angle at each end                           |
/// | parameter | x      | pu   | series reactance x_ij, > 0 (from the network)   |
/// | parameter | E_from | pu   | voltage magnitude E_i, > 0 (bus key "E", or 1)  |
/// | parameter | E_to   | pu   | voltage magnitude E_j, > 0 (bus key "E", or 1)  |
#ifndef KRON_PLUGINS_LINE_INDUCTIVE_INDUCTIVE_LINE_H_
#define KRON_PLUGINS_LINE_INDUCTIVE_INDUCTIVE_LINE_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct InductiveLine {
  static constexpr const char* kId = "kron.line.inductive";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDoc =
      "Lossless line, eq. (1a): P_ij = E_i E_j / x_ij * sin(theta_i - theta_j).";

  enum ParamIndex { kX, kEFrom, kETo };
  static constexpr std::array<sdk::Param, 3> kParams{{
      sdk::Required("x", "pu", "series reactance x_ij", 0.0, sdk::kInf, KRON_PARAM_MIN_EXCLUSIVE),
      sdk::Optional("E_from", "pu", "voltage magnitude at the from bus", 1.0, 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE),
      sdk::Optional("E_to", "pu", "voltage magnitude at the to bus", 1.0, 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE),
  }};
  static constexpr const char* kLayer = "electrical";
  static constexpr std::array<const char*, 1> kQuantities{{"theta"}};

  template <class T>
  static void Flows(const double* p, const T* from, const T* to, T* flow_from, T* flow_to) {
    const double a = p[kEFrom] * p[kETo] / p[kX];
    flow_from[0] = a * sdk::sin(from[0] - to[0]);
    flow_to[0] = -flow_from[0];
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_LINE_INDUCTIVE_INDUCTIVE_LINE_H_
