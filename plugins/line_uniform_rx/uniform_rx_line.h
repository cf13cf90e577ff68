/// @file
/// kron.line.uniform_rx — lossy lines with one R/X ratio, reduced exactly to the lossless
/// model by the rotation of eq. (5).
///
/// A line z_ij = r_ij + j x_ij = |z_ij| e^{jφ} with the same φ on every line carries, at
/// constant voltage magnitudes,
///
///     P_ij = (E_i² cos φ − E_i E_j cos(θ_ij + φ)) / |z_ij|
///     Q_ij = (E_i² sin φ − E_i E_j sin(θ_ij + φ)) / |z_ij|,     θ_ij = θ_i − θ_j.
///
/// The rotated injection of eq. (5), P̃ = sin φ · P − cos φ · Q, is exactly the lossless
/// flow with a_ij = E_i E_j / |z_ij|:
///
///     P̃_ij = E_i E_j / |z_ij| · sin(θ_i − θ_j)
///
/// and this is the flow the line delivers: droop acts on the rotated powers, as the
/// paper's reduction prescribes, so every result for lossless networks carries over in the
/// rotated coordinates. The real injections follow back: P = sin φ · P̃ + cos φ · Q̃ with
/// Q̃ = cos φ · P + sin φ · Q = (E_i² − E_i E_j cos θ_ij) / |z_ij|.
///
/// Every line must have the same φ = atan2(r, x) to within 1e-6 rad; otherwise the model
/// refuses the network, naming the line that departs most and the range of φ (use
/// kron.line.ac for general lossy lines).
///
/// | kind      | name   | unit | meaning                                      |
/// |-----------|--------|------|----------------------------------------------|
/// | potential | theta  | rad  | bus angle at each end                        |
/// | parameter | r      | pu   | series resistance r_ij ≥ 0 (from the network) |
/// | parameter | x      | pu   | series reactance x_ij > 0 (from the network)  |
/// | parameter | E_from | pu   | voltage magnitude E_i > 0 (bus key "E", or 1) |
/// | parameter | E_to   | pu   | voltage magnitude E_j > 0 (bus key "E", or 1) |
#ifndef KRON_PLUGINS_LINE_UNIFORM_RX_UNIFORM_RX_LINE_H_
#define KRON_PLUGINS_LINE_UNIFORM_RX_UNIFORM_RX_LINE_H_

#include <array>
#include <cmath>
#include <string>

#include "kron/sdk/model.h"

namespace kron::plugins {

struct UniformRxLine {
  static constexpr const char* kId = "kron.line.uniform_rx";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc =
      "Lossy lines with one R/X ratio, eq. (5): rotated flow E_i E_j / |z_ij| sin(theta_ij).";

  enum ParamIndex { kR, kX, kEFrom, kETo };
  static constexpr std::array<sdk::Param, 4> kParams{{
      sdk::Required("r", "pu", "series resistance r_ij", 0.0, sdk::kInf),
      sdk::Required("x", "pu", "series reactance x_ij", 0.0, sdk::kInf, KRON_PARAM_MIN_EXCLUSIVE),
      sdk::Optional("E_from", "pu", "voltage magnitude at the from bus", 1.0, 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE),
      sdk::Optional("E_to", "pu", "voltage magnitude at the to bus", 1.0, 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE),
  }};
  static constexpr const char* kLayer = "electrical";
  static constexpr std::array<const char*, 1> kQuantities{{"theta"}};
  static constexpr double kTolerance = 1e-6;  ///< rad, on φ

  static double Phi(const double* p) { return std::atan2(p[kR], p[kX]); }

  /// One φ for every line: the line farthest from the first one's φ decides.
  static std::string ValidateAll(const double* params, size_t count, size_t* bad) {
    if (count == 0) return "";
    const size_t np = kParams.size();
    const double phi0 = Phi(params);
    double lo = phi0, hi = phi0, worst = 0;
    for (size_t k = 0; k < count; ++k) {
      const double phi = Phi(params + k * np);
      lo = std::fmin(lo, phi), hi = std::fmax(hi, phi);
      if (std::fabs(phi - phi0) > worst) worst = std::fabs(phi - phi0), *bad = k;
    }
    if (worst <= kTolerance) return "";
    char msg[320];
    std::snprintf(msg, sizeof msg,
                  "the R/X ratio is not uniform: phi = atan2(r, x) ranges over [%.6f, %.6f] rad "
                  "(%.3f to %.3f degrees), this line departs most (phi = %.6f rad against %.6f); "
                  "kron.line.uniform_rx needs one phi to within %.0e rad, kron.line.ac takes any",
                  lo, hi, lo * 180 / M_PI, hi * 180 / M_PI, Phi(params + *bad * np), phi0,
                  kTolerance);
    return msg;
  }

  template <class T>
  static void Flows(const double* p, const T* from, const T* to, T* flow_from, T* flow_to) {
    const double a = p[kEFrom] * p[kETo] / std::hypot(p[kR], p[kX]);
    flow_from[0] = a * sdk::sin(from[0] - to[0]);
    flow_to[0] = -flow_from[0];
  }
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_LINE_UNIFORM_RX_UNIFORM_RX_LINE_H_
