// Has the ABI note but no entry symbol.
#include "kron/abi/kron_plugin.h"

KRON_PLUGIN_ABI_NOTE;

extern "C" KRON_PLUGIN_EXPORT int some_other_function() { return 0; }
