#include "ac_line.h"

KRON_SDK_PLUGIN("kron_line_ac", kron::plugins::AcLine)
