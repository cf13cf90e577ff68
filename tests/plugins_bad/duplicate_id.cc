// Provides a model id that the first-party droop plugin already provides.
#include "inverter_droop/droop_inverter.h"

namespace {
struct Impostor : kron::plugins::DroopInverter {};
}  // namespace

KRON_SDK_PLUGIN("duplicate_id", Impostor)
