#include "pq_load.h"

KRON_SDK_PLUGIN("kron_load_pq", kron::plugins::PqLoad)
