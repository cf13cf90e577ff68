#include "frequency_dependent_load.h"

KRON_SDK_PLUGIN("kron_load_frequency_dependent", kron::plugins::FrequencyDependentLoad)
