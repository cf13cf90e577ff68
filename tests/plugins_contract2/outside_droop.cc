// test.outside.droop: the droop inverter of eq. (4)/(7) as an outside author might name
// its parameters, Kp (droop), Pref (setpoint) and Pmax (rating), declared by role so that
// steady, analyze and dispatch treat it as they treat kron.inverter.droop.
//
//     Kp θ̇ = Pref − P_e + u
#include <array>

#include "kron/sdk/model.h"

namespace {

struct OutsideDroop {
  static constexpr const char* kId = "test.outside.droop";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDoc = "Droop inverter with parameters Kp, Pref, Pmax (roles).";

  enum ParamIndex { kKp, kPref, kPmax };
  static constexpr std::array<kron::sdk::Param, 3> kParams{{
      kron::sdk::Required("Kp", "pu*s/rad", "droop", 0.0, kron::sdk::kInf,
                          KRON_PARAM_MIN_EXCLUSIVE)
          .As(kron::sdk::kRoleDroop),
      kron::sdk::Required("Pref", "pu", "setpoint").As(kron::sdk::kRolePowerSetpoint),
      kron::sdk::Optional("Pmax", "pu", "rating", 0.0, 0.0).As(kron::sdk::kRoleRating),
  }};
  enum VarIndex { kTheta };
  static constexpr std::array<kron::sdk::Var, 1> kVars{
      {kron::sdk::Differential("theta", "rad", kron::sdk::kAngle)}};
  enum InputIndex { kU };
  static constexpr std::array<kron::sdk::Input, 1> kInputs{
      {kron::sdk::Subscribe("u", "pu", "secondary input")}};
  static constexpr std::array<kron::sdk::Output, 1> kOutputs{
      {kron::sdk::Publish("omega", "rad/s", kron::sdk::RateOf(kTheta))}};
  static constexpr const char* kLayer = "electrical";
  static constexpr std::array<kron::sdk::PortQuantity, 1> kPort{
      {kron::sdk::Port("theta", kTheta)}};

  template <class T>
  static void Residual(const double* p, const T*, const T* yp, const T* in, T* r) {
    r[kTheta] = p[kKp] * yp[kTheta] - p[kPref] - in[kU];
  }
};

}  // namespace

KRON_SDK_PLUGIN("outside_droop", OutsideDroop)
