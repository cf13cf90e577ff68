/// acme.load.freqdep — a load whose demand rises with frequency.
///
///     0 = P*_i (1 + k_f θ̇_i) − P_e,i(θ)
///
/// With P*_i < 0 (a load) and k_f > 0 this is a damping term D_i = −P*_i k_f > 0, so the
/// load takes part in frequency regulation: ω_sync = Σ P* / (Σ D_inverters + Σ D_loads).
///
/// | kind      | name   | unit  | meaning                                    |
/// |-----------|--------|-------|--------------------------------------------|
/// | variable  | theta  | rad   | bus angle, differential (θ̇ appears)        |
/// | parameter | P_star | pu    | demand at nominal frequency (< 0 consumes) |
/// | parameter | k_f    | s/rad | relative demand change per rad/s, ≥ 0      |
#include <array>

#include "kron/sdk/model.h"

namespace acme {

struct FreqDepLoad {
  static constexpr const char* kId = "acme.load.freqdep";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc = "Frequency-dependent load: 0 = P* (1 + k_f dtheta/dt) - P_e.";

  enum ParamIndex { kPStar, kKf };
  static constexpr std::array<kron::sdk::Param, 2> kParams{{
      kron::sdk::Required("P_star", "pu", "demand at nominal frequency (negative consumes)")
          .As(kron::sdk::kRolePowerSetpoint),  // a load, for the loading margin
      kron::sdk::Optional("k_f", "s/rad", "relative demand change per rad/s", 0.02, 0.0),
  }};
  enum VarIndex { kTheta };
  static constexpr std::array<kron::sdk::Var, 1> kVars{{
      kron::sdk::Differential("theta", "rad", kron::sdk::kAngle),
  }};
  static constexpr std::array<kron::sdk::Input, 0> kInputs{};
  static constexpr std::array<kron::sdk::Output, 1> kOutputs{{
      kron::sdk::Publish("omega", "rad/s", kron::sdk::RateOf(kTheta)),
  }};
  static constexpr const char* kLayer = "electrical";
  // θ is the bus angle the lines read; its row receives + P_e from them.
  static constexpr std::array<kron::sdk::PortQuantity, 1> kPort{{
      kron::sdk::Port("theta", kTheta),
  }};

  template <class T>
  static void Residual(const double* p, const T*, const T* yp, const T*, T* r) {
    r[kTheta] = -p[kPStar] * (1.0 + p[kKf] * yp[kTheta]);
  }

  static const char* Validate(const double* p) {
    return p[kPStar] > 0 && p[kKf] > 0 ? "a source (P_star > 0) with k_f > 0 would be anti-damping"
                                       : nullptr;
  }
};

}  // namespace acme

KRON_SDK_PLUGIN("acme_load_freqdep", acme::FreqDepLoad)
