#include "capi_control.h"
#include "capi_hub.h"
#include "capi_link.h"

KRON_SDK_PLUGIN("kron_secondary_capi", kron::plugins::CapiControl, kron::plugins::CapiHub,
                kron::plugins::CapiLink)
