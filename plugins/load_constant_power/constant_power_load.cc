#include "constant_power_load.h"

KRON_SDK_PLUGIN("kron_load_constant_power", kron::plugins::ConstantPowerLoad)
