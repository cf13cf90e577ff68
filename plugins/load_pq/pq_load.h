/// @file
/// kron.load.pq — constant-power load with active and reactive power, for kron.line.ac.
///
///     0 = P*_i − P_e,i                     (eq. 2)
///     0 = Q*_i − Q_e,i                     PQ bus (E_fixed = 0)
///     0 = E_i − E_fixed                    voltage held (E_fixed > 0: Q_e,i is free)
///
/// Q_e,i arrives in the row of the helper variable q (F_q = −q + Q_e, so q = Q_e). Holding
/// E at 1 pu on every bus, with r = 0, is the paper's constant-voltage network
/// (tests: kron.line.ac then reproduces kron.line.inductive).
///
///     F_θ = −P*                 (+ P_e)
///     F_q = −q                  (+ Q_e)
///     F_E = q − Q*   or   E − E_fixed
///
/// | kind      | name    | unit | meaning                                          |
/// |-----------|---------|------|--------------------------------------------------|
/// | variable  | theta   | rad  | bus angle, algebraic, rotating                   |
/// | variable  | E       | pu   | voltage magnitude, algebraic                     |
/// | variable  | q       | pu   | reactive injection Q_e, algebraic                |
/// | output    | omega   | rad/s| θ̇                                                |
/// | parameter | P_star  | pu   | active injection P*_i (< 0 consumes)             |
/// | parameter | Q_star  | pu   | reactive injection Q*_i (< 0 consumes)           |
/// | parameter | E_fixed | pu   | 0: PQ bus; > 0: the magnitude is held there      |
#ifndef KRON_PLUGINS_LOAD_PQ_PQ_LOAD_H_
#define KRON_PLUGINS_LOAD_PQ_PQ_LOAD_H_

#include <array>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct PqLoad {
  static constexpr const char* kId = "kron.load.pq";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc = "PQ load: 0 = P* - P_e, 0 = Q* - Q_e (or E held at E_fixed).";

  enum ParamIndex { kPStar, kQStar, kEFixed };
  static constexpr std::array<sdk::Param, 3> kParams{{
      sdk::Required("P_star", "pu", "active injection P*_i (negative for consumption)")
          .As(sdk::kRolePowerSetpoint),
      sdk::Optional("Q_star", "pu", "reactive injection Q*_i (negative for consumption)", 0.0),
      sdk::Optional("E_fixed", "pu", "0: PQ bus; > 0: voltage magnitude held at this value", 0.0,
                    0.0),
  }};
  enum VarIndex { kTheta, kE, kQ };
  static constexpr std::array<sdk::Var, 3> kVars{{
      sdk::Algebraic("theta", "rad", sdk::kAngle),
      sdk::Algebraic("E", "pu"),
      sdk::Algebraic("q", "pu"),
  }};
  static constexpr std::array<sdk::Input, 0> kInputs{};
  static constexpr std::array<sdk::Output, 1> kOutputs{
      {sdk::Publish("omega", "rad/s", sdk::RateOf(kTheta))}};
  static constexpr const char* kLayer = "electrical";
  static constexpr std::array<sdk::PortQuantity, 2> kPort{
      {sdk::Port("theta", kTheta), sdk::Port("E", kE).FlowInto(kQ).Nominal(1.0)}};

  template <class T>
  static void Residual(const double* p, const T* y, const T*, const T*, T* r) {
    r[kTheta] = T(-p[kPStar]);
    r[kQ] = -y[kQ];
    r[kE] = p[kEFixed] > 0 ? y[kE] - p[kEFixed] : y[kQ] - p[kQStar];
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_LOAD_PQ_PQ_LOAD_H_
