#include "inductive_line.h"

KRON_SDK_PLUGIN("kron_line_inductive", kron::plugins::InductiveLine)
