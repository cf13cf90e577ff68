#include "dapi_control.h"

KRON_SDK_PLUGIN("kron_secondary_dapi", kron::plugins::DapiControl)
