#include "droop_inverter.h"

KRON_SDK_PLUGIN("kron_inverter_droop", kron::plugins::DroopInverter)
