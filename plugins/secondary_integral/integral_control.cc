#include "integral_control.h"

KRON_SDK_PLUGIN("kron_secondary_integral", kron::plugins::IntegralControl)
