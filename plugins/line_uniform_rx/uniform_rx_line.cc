#include "uniform_rx_line.h"

KRON_SDK_PLUGIN("kron_line_uniform_rx", kron::plugins::UniformRxLine)
