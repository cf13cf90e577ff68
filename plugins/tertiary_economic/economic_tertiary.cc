#include "economic_tertiary.h"

KRON_SDK_PLUGIN("kron_tertiary_economic", kron::plugins::EconomicTertiary)
