// Refused when its plugin loads: two parameters declare the droop role.
#include "inverter_droop/droop_inverter.h"

namespace {

struct TwoDroops : kron::plugins::DroopInverter {
  static constexpr const char* kId = "test.two_droops";
  static constexpr std::array<kron::sdk::Param, 3> kParams{{
      DroopInverter::kParams[0],
      DroopInverter::kParams[1].As(kron::sdk::kRoleDroop),
      DroopInverter::kParams[2],
  }};
};

}  // namespace

KRON_SDK_PLUGIN("roles_twice", TwoDroops)
