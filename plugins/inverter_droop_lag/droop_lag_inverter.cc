#include "droop_lag_inverter.h"

KRON_SDK_PLUGIN("kron_inverter_droop_lag", kron::plugins::DroopLagInverter)
