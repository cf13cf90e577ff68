// Stamps ABI major 99 into its note; the loader must refuse it before dlopen.
#include "kron/abi/kron_plugin.h"

__attribute__((section(KRON_NOTE_SECTION), used, aligned(4))) static const kron_abi_note note = {
    5u, 8u, KRON_NOTE_TYPE_ABI, "kron", 99u, 0u};

// If this ever ran, the loader would have loaded the library: it must not.
extern "C" KRON_PLUGIN_EXPORT const kron_plugin* kron_plugin_entry(uint32_t) { __builtin_trap(); }
