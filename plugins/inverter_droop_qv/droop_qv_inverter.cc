#include "droop_qv_inverter.h"

KRON_SDK_PLUGIN("kron_inverter_droop_qv", kron::plugins::DroopQvInverter)
