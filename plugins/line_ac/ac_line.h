/// @file
/// kron.line.ac — a general lossy AC line (series impedance, no shunt), with the bus
/// voltage magnitudes as variables.
///
/// Beyond the paper's model: the paper assumes constant voltage magnitudes and lossless
/// (or uniformly lossy) lines; this line carries the full AC power flow
///
///     P_ij = E_i² g − E_i E_j (g cos θ_ij + b sin θ_ij)
///     Q_ij = −E_i² b − E_i E_j (g sin θ_ij − b cos θ_ij),     θ_ij = θ_i − θ_j,
///
/// with the series admittance g + j b = 1 / (r + j x). It reads the potentials "theta" and
/// "E" at both ends and delivers P into the rows of "theta" and Q into the rows of "E", so
/// the nodes at its ends need both (kron.inverter.droop_qv, kron.load.pq). With r = 0 and
/// E = 1 it is kron.line.inductive.
///
/// | kind      | name  | unit | meaning                                     |
/// |-----------|-------|------|---------------------------------------------|
/// | potential | theta | rad  | bus angle at each end                       |
/// | potential | E     | pu   | voltage magnitude at each end (nominal 1)   |
/// | parameter | r     | pu   | series resistance r_ij ≥ 0 (from the network) |
/// | parameter | x     | pu   | series reactance x_ij > 0 (from the network)  |
#ifndef KRON_PLUGINS_LINE_AC_AC_LINE_H_
#define KRON_PLUGINS_LINE_AC_AC_LINE_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct AcLine {
  static constexpr const char* kId = "kron.line.ac";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc =
      "AC line: P and Q from g + jb = 1/(r + jx) with voltage magnitudes as variables.";

  enum ParamIndex { kR, kX };
  static constexpr std::array<sdk::Param, 2> kParams{{
      sdk::Required("r", "pu", "series resistance r_ij", 0.0, sdk::kInf),
      sdk::Required("x", "pu", "series reactance x_ij", 0.0, sdk::kInf, KRON_PARAM_MIN_EXCLUSIVE),
  }};
  static constexpr const char* kLayer = "electrical";
  enum Quantity { kTheta, kE };
  static constexpr std::array<const char*, 2> kQuantities{{"theta", "E"}};

  template <class T>
  static void Flows(const double* p, const T* from, const T* to, T* flow_from, T* flow_to) {
    const double z2 = p[kR] * p[kR] + p[kX] * p[kX], g = p[kR] / z2, b = -p[kX] / z2;
    const T t = from[kTheta] - to[kTheta];
    const T ee = from[kE] * to[kE], c = sdk::cos(t), s = sdk::sin(t);
    flow_from[kTheta] = from[kE] * from[kE] * g - ee * (g * c + b * s);
    flow_from[kE] = -from[kE] * from[kE] * b - ee * (g * s - b * c);
    // The to end sees θ_ji = −θ_ij: cos unchanged, sin reversed.
    flow_to[kTheta] = to[kE] * to[kE] * g - ee * (g * c - b * s);
    flow_to[kE] = -to[kE] * to[kE] * b - ee * (-g * s - b * c);
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_LINE_AC_AC_LINE_H_
