/// @file
/// kron.load.frequency_dependent — a load whose consumption falls with the frequency.
///
/// Paper (Dörfler, Simpson-Porco, Bullo, TCNS 2016), the frequency-dependent load of
/// section II (the droop row without a controller):
///
///     D_i θ̇_i = P*_i − P_e,i(θ)        (P*_i < 0 consumes)
///
/// It is the droop row of kron.inverter.droop, with which it shares its residual, so its
/// D_i counts in ω_sync = Σ P* / Σ D (eq. 6). It takes `u` and publishes `omega` in the
/// same way (u is 0 unless a controller is wired). For a load without frequency
/// dependence (D = 0) use kron.load.constant_power.
///
/// | kind      | name   | unit     | meaning                                   |
/// |-----------|--------|----------|-------------------------------------------|
/// | variable  | theta  | rad      | bus angle, differential, rotating         |
/// | input     | u      | pu       | control input (0 when nothing is wired)   |
/// | output    | omega  | rad/s    | frequency θ̇                               |
/// | parameter | D      | pu·s/rad | frequency sensitivity D_i, > 0            |
/// | parameter | P_star | pu       | consumption at nominal frequency, P*_i    |
#ifndef KRON_PLUGINS_LOAD_FREQUENCY_DEPENDENT_FREQUENCY_DEPENDENT_LOAD_H_
#define KRON_PLUGINS_LOAD_FREQUENCY_DEPENDENT_FREQUENCY_DEPENDENT_LOAD_H_

#include <array>

#include "inverter_droop/droop_inverter.h"
#include "kron/sdk/model.h"

namespace kron::plugins {

struct FrequencyDependentLoad : DroopInverter {
  static constexpr const char* kId = "kron.load.frequency_dependent";
  static constexpr const char* kVersion = "0.1.0";
  static constexpr const char* kDoc =
      "Frequency-dependent load: D dtheta/dt = P* - P_e(theta) (+ u).";

  // The first two parameters of DroopInverter, at the same indices. D is the load's
  // physical sensitivity, not a unit's droop: no role, so the droop design, the tertiary
  // and the dispatch leave it alone (it still counts in ω_sync through the steady state).
  static constexpr std::array<sdk::Param, 2> kParams{{
      sdk::Required("D", "pu*s/rad", "frequency sensitivity D_i", 0.0, sdk::kInf,
                    KRON_PARAM_MIN_EXCLUSIVE),
      sdk::Required("P_star", "pu", "consumption at nominal frequency P*_i (< 0 consumes)")
          .As(sdk::kRolePowerSetpoint),
  }};
  static_assert(kD == 0 && kPStar == 1);
};

}  // namespace kron::plugins

#endif  // KRON_PLUGINS_LOAD_FREQUENCY_DEPENDENT_FREQUENCY_DEPENDENT_LOAD_H_
